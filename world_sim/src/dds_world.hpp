#pragma once
/// @file dds_world.hpp The world simulator process's DDS adapter: waits for the agents, runs the
/// clock (lock-step or real time), moves states out and commands in, declares silent agents
/// dead, publishes clock and mission status, and writes the results directory at the end.
#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/process.hpp"
#include "uavinspect/dds/world_link.hpp"
#include "uavinspect/recorder/partial_results.hpp"
#include "uavinspect/world_core/hold_watch.hpp"
#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect::worldsim {

struct WorldAppOptions {
  std::string config_file;
  int agents = 0;  ///< > 0 overrides uavs.count
  runtime::TransportOptions transport;
  std::filesystem::path out_dir = "results/run";
  WorldOptions world;
  double rate = 1.0;              ///< real time: simulated seconds per wall second
  double step_timeout = 10.0;     ///< [s] wall: lock-step wait for one step's commands
  double startup_timeout = 60.0;  ///< [s] wall: waiting for the agents to be ready
  double startup_grace = 30.0;    ///< [s] wall: after it, for agents that are still starting
  double status_period = 0.1;     ///< [s] wall: status and clock publication period
  /// [s] wall: no heartbeat this long: dead; 0: worldsim::default_heartbeat_timeout(N).
  double heartbeat_timeout = 0.0;
  /// [s] wall: every agent dead, wait this long for one that asks to rejoin before the run ends
  /// (an agent declared dead in a shared stall asks within a heartbeat; docs/runtime.md, "Rejoin")
  double rejoin_grace = 3.0;
  double flush_period = 10.0;  ///< [s] wall: partial results while running; 0: none
  /// Read the launcher's reports of agent exits on stdin (worldsim::parse_exit_report()).
  bool exit_reports = false;
};

enum ExitCode : int {
  kExitComplete = 0,  ///< every target inspected
  kExitInternal = 1,
  kExitInput = 2,
  kExitIncomplete = 3,  ///< time limit, stall or divergence before 100 %
  kExitNoAgents = 4,    ///< no agent became ready, or all died
};

class WorldApp {
 public:
  explicit WorldApp(WorldAppOptions options);
  ~WorldApp();
  int run();
  void stop();
  /// stop() after `signal` (SIGINT, SIGTERM): summary.json "ended" names it.
  void stop(int signal);

 private:
  int run_checked();
  /// Takes commands, hellos and losses from the link into the core.
  void pump();
  void publish_states();
  void publish_status(runtime::Phase phase, const std::string& message, bool force);
  /// The ground truth for observers (uavinspect/truth), with the status.
  void publish_truth(double wall_elapsed, std::int64_t stamp_ns);
  /// Waits until every agent is ready (or the start-up timeout passes); false when stopped.
  bool wait_for_agents();
  /// At the start-up timeout: declares dead the agents without a hello (never started, or left
  /// before the start) and tells the others; the number of them.
  int excuse_absent_agents();
  /// Lock-step: waits for every live agent's command of the step (or declares the missing dead).
  void await_commands();
  /// Real time: pumps until the wall-clock deadline of the step; counts an overrun when late.
  void await_tick(std::int64_t& overruns);
  /// Every agent dead and none readmitted: pumps (the clock paused, every UAV in its hold) until
  /// one asks to rejoin or `rejoin_grace` passes.
  void await_rejoin();
  /// Runs the clock until the mission ends; the error text when it was stopped.
  std::string run_clock(std::int64_t& overruns);
  void write_runtime_json(const MissionResult& r, double wall, std::int64_t overruns) const;
  /// Declares `uav` dead (once): the core holds its UAV, the link forgets its writers, the
  /// status says so at once.
  void read_exit_reports();
  /// Wall seconds since the last pump; a gap over stall_window() starts a settling.
  double note_held_loop();
  /// Declares dead the agents silent too long (worldsim::silent_agents()).
  void judge_silence();
  [[nodiscard]] double stall_window() const;
  /// Real time, after each step: counts the steps in which the failsafe held every live UAV
  /// (their commands too late to fly) and warns once such a streak lasts 1 s.
  void watch_failsafe();
  /// [s] since the stall of a stuck write ended (negative while it lasts; infinity: never).
  [[nodiscard]] double since_writes_stuck() const;
  void declare_dead(int uav, const std::string& reason);
  /// InputError unless `dir` can be created and written.
  static void check_out_dir(const std::filesystem::path& dir);

  WorldAppOptions opt_;
  std::shared_ptr<const Scenario> world_;
  std::unique_ptr<WorldCore> core_;
  runtime::Wakeup wake_;
  std::unique_ptr<runtime::Participant> participant_;
  std::unique_ptr<runtime::DdsWorldLink> link_;
  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
  std::unique_ptr<PartialResults> partial_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  /// Real time: wall time the clock stood still in await_rejoin(), added to each step's deadline.
  std::chrono::steady_clock::duration paused_{};
  std::chrono::steady_clock::time_point last_status_ =
      std::chrono::steady_clock::now() - std::chrono::hours(1);
  bool started_ = false;
  bool stalled_ = false;  ///< in a shared stall (worldsim::silent_agents()) since stall_t0_
  std::chrono::steady_clock::time_point stall_t0_, stall_t1_;  ///< the last stall's start, end
  bool stall_ended_ = false;
  bool write_stuck_ = false;  ///< a write has blocked longer than the stall window
  std::optional<std::chrono::steady_clock::time_point> write_stuck_at_;  ///< last seen so
  std::chrono::steady_clock::time_point last_pump_;
  bool pumped_ = false;
  std::string exit_input_;  ///< an incomplete line of the launcher's exit reports
  bool exit_input_open_ = true;
  /// The last time each agent was in a group of agents silent together (silent_agents()).
  std::map<int, std::chrono::steady_clock::time_point> together_at_;
  std::vector<int> together_;  ///< the group last logged
  /// The longest heartbeat silence of each agent seen by judge_silence() while it was alive [s]:
  /// runtime.json's heartbeat_links.agents[].longest_silence_s, against --heartbeat-timeout.
  std::map<int, double> longest_silence_;
  /// runtime::wall_ns() of each declare_dead, per UAV in order: runtime.json's
  /// dead_agents[].wall_ns, so a test that killed an agent can measure how long the world took to
  /// see it.
  std::map<int, std::vector<std::int64_t>> death_wall_ns_;
  /// Real time: the steps in which every live UAV was in the failsafe hold (watch_failsafe()).
  FleetHoldWatch hold_watch_{1};
  /// UAVINSPECT_TEST_MUTE=STEP:UAV (test only): UAV's states not sent from STEP on until it is
  /// declared dead; -1: none.
  int mute_uav_ = -1;
  long long mute_from_ = 0;
};

/// runtime.json's "autopilot" object: the options and what each UAV's autopilot did.
nlohmann::json autopilot_json(const WorldCore& core, const WorldOptions& options);
/// runtime.json's "command_links": what the world received of each agent's commands.
nlohmann::json command_links_json(const runtime::LinkTable& links);
/// runtime.json's "heartbeat_links": the agents' heartbeats received and expected, and the
/// datagram loss they measure.
/// `longest_silence`: each agent's longest silence as the heartbeat rule saw it [s].
nlohmann::json heartbeat_links_json(
    const std::map<int, runtime::DdsWorldLink::HeartbeatLink>& links,
    const std::map<int, double>& longest_silence = {});

}  // namespace uavinspect::worldsim
