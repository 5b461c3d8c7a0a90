#pragma once
/// @file dds_agent.hpp The agent process's DDS adapter: creates the entities in order, checks
/// that its id is free, waits for the world and its peers, then runs the AgentDriver over the
/// Fast DDS link whenever a reader wakes it. docs/runtime.md describes the life cycle.
#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "uavinspect/agent_node/agent_driver.hpp"
#include "uavinspect/dds/agent_link.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/process.hpp"

namespace uavinspect::agent {

struct AgentOptions {
  std::string config_file;
  int id = -1;
  int agents = 0;  ///< > 0 overrides uavs.count
  runtime::TransportOptions transport;
  double startup_timeout = 60.0;  ///< [s] wall: waiting for the world and the peers
  double ack_timeout = 5.0;       ///< [s] wall: lock-step wait for acknowledgements (a
                                  ///< dead reader is unmatched within the 3 s lease), and
                                  ///< for the replies to a position query
  /// --lockstep-delivery: acknowledged or ordered (runtime::parse_delivery).
  std::string lockstep_delivery = "acknowledged";
  double id_check_time = 1.0;  ///< [s] wall: discovery time before the id is judged free
  /// [s] wall: the world unmatched this long, the agent rejoins with a new participant; then
  /// world_lost_timeout more without it, it gives up (exit 5).
  double world_reconnect = 1.5;
  double world_lost_timeout = 3.0;  ///< [s] wall: without the world before giving up
  /// [s] wall: alive in the world's view, the world matched, and no state for this long (real
  /// time; lock-step: four times as long, past a shared stall's 5 s), the agent rejoins with a
  /// new participant: the world's samples no longer reach it.
  double state_silence_reconnect = 2.5;
  /// [s] wall: asking to rejoin this long without being readmitted, the agent rejoins with a new
  /// participant (docs/runtime.md, "Rejoin").
  double rejoin_reconnect = 2.0;
  /// [s] wall: a control loop stopped this long (near the 3 s participant lease) rejoins with a
  /// new participant too.
  double frozen_reconnect = 2.5;
  std::string debug_log;  ///< empty: none
  /// Empty: none. Else the end-of-run counters as one JSON object (the launcher merges them into
  /// runtime.json, docs/runtime.md), written when the agent stops stepping for any reason.
  std::string stats_file;
};

/// Exit codes of uavinspect-agent.
enum ExitCode : int {
  kExitOk = 0,  ///< the world ended the mission
  kExitInternal = 1,
  kExitInput = 2,      ///< bad config or command line
  kExitRefused = 4,    ///< id outside 0..N-1 or already alive
  kExitWorldLost = 5,  ///< no world within startup_timeout, or the world disappeared
};

class AgentApp {
 public:
  /// Loads the config and builds the world (InputError on bad input, naming file and key).
  explicit AgentApp(AgentOptions options);
  ~AgentApp();
  /// Creates the DDS entities and runs until the world ends the mission, stop() is called or
  /// the world is lost. Returns an ExitCode.
  int run();
  /// Thread-safe; returns from run() soon.
  void stop();

 private:
  struct Dds;
  int run_checked();
  /// Checks the id against the other agents' status samples; false (with `who`) when a live
  /// agent holds it.
  bool id_is_free(std::string& who);
  bool claim_id();
  void create_data_path();
  void publish_hello(runtime::AgentPhase phase, std::uint32_t peers);
  bool wait_ready();
  /// Steps on what arrived; in lock-step gives up a position query after ack_timeout.
  void pump();
  /// Runs until the world ends the mission; kExitOk or kExitWorldLost.
  int run_mission_loop();
  /// Asks for a reconnect() when the world is matched, has this agent alive, and no state has
  /// come for state_silence_reconnect (docs/runtime.md, "Rejoin").
  void watch_state_silence();
  void print_figures(double stepping_s) const;
  /// The test-only hang of the control loop (UAVINSPECT_TEST_HANG, docs/runtime.md).
  void test_hang();
  /// Called each time the driver asks the world to readmit this agent; a reconnect() is due
  /// (run after the pump) when it has asked for longer than rejoin_reconnect.
  void on_rejoin_request();
  /// A new participant and every entity again: the world never heard this agent's hello.
  void reconnect();
  /// The agent-status reader and writer on dds_->p.
  void create_status_entities();
  /// Writes opt_.stats_file (when set); `outcome` says why the agent stopped.
  /// Writes out what --debug-log buffered.
  void flush_debug_log();
  void write_stats(const char* outcome) const;

  AgentOptions opt_;
  std::shared_ptr<const Scenario> world_;
  runtime::Wakeup wake_;
  std::unique_ptr<Dds> dds_;
  std::unique_ptr<runtime::DdsAgentLink> link_;
  std::unique_ptr<AgentDriver> driver_;
  std::atomic<bool> stop_{false};
  std::ofstream debug_;
  std::int64_t start_ns_ = 0;
  std::int64_t hello_refusals_ = 0, hello_lost_ = 0;  ///< writes of the agent-status topic
  std::string who_;  ///< "uavinspect-agent I", the prefix of messages
  bool world_seen_ = false;
  std::string refused_by_;         ///< set when another live agent holds this id
  long long hang_at_ = -1;         ///< UAVINSPECT_TEST_HANG: the step after which the loop hangs
  double hang_s_ = 0.0;            ///< ... and for how long [s]
  std::int64_t hang_wall_ns_ = 0;  ///< runtime::wall_ns() when the hang began (for --stats)
  std::chrono::steady_clock::time_point rejoin_first_{}, rejoin_last_{};  ///< asking since, last
  int reconnects_ = 0;
  std::int64_t states_seen_ = -1;                      ///< states received at states_at_
  std::chrono::steady_clock::time_point states_at_{};  ///< when they were last seen to grow
  bool reconnect_due_ = false;
  /// When this process's AgentApp was made, and how long after that it said ready [s] (-1: not).
  std::chrono::steady_clock::time_point created_ = std::chrono::steady_clock::now();
  double ready_s_ = -1.0;
  long long forge_at_ = -1;   ///< UAVINSPECT_TEST_FORGE: the step whose command is forged
  double forge_accel_ = 0.0;  ///< ... to u = (this, 0, 0) [m/s^2]
};

/// The link figures of an agent's --stats file (docs/runtime.md, "runtime.json").
nlohmann::json link_json(const runtime::LinkCounters& c);
nlohmann::json link_json(const DriverCounters& d);

}  // namespace uavinspect::agent
