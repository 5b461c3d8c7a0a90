#pragma once
/// @file launch.hpp One `uavinspect run` (docs/runtime.md): checks every option and the config
/// before anything starts, picks a free DDS domain, starts the world simulator and N agents
/// (Supervisor), forwards their output, shows the progress line from the world's status, stops
/// every child on Ctrl-C / SIGTERM (SIGKILL after a timeout), cleans stale shared memory, and
/// reports the outcome. With --view it also serves the live page (live_view.hpp).
///
/// The supervision loop is a sequence of small steps (poll, signals, exits, status, shutdown
/// timers) over the children the Supervisor holds, so that a restart policy can be one more step.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "console.hpp"
#include "supervisor.hpp"
#include "uavinspect/launcher/report.hpp"
#include "uavinspect/launcher/restart.hpp"
#include "uavinspect/launcher/run_options.hpp"
#include "uavinspect/launcher/watch.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect::launcher {

class Observer;
class LiveView;
}  // namespace uavinspect::launcher
namespace uavinspect::runtime {
class DiscoveryServer;
}
namespace uavinspect::launcher {

class Launch {
 public:
  /// Checks the options and the config (InputError on bad input; nothing is started yet).
  explicit Launch(RunOptions options);
  ~Launch();
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;
  /// Runs the mission; returns the exit code (docs/runtime.md).
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  /// --discovery server (or auto with many agents): starts the server, tells the children.
  void start_discovery();
  void start_children();
  void supervise();
  void on_signal(int sig);
  void report_exits();
  void tell_world_exit(int id, int status);
  void take_observations();
  void show_progress();
  void stop_when_due();
  /// --restart: starts the agents whose restart is due (restart.hpp).
  void restart_when_due();
  void stop_all(const std::string& why);
  void clean_shared_memory();
  /// Prints summary.json's outcome; true when the inspection completed.
  bool report_summary(double wall_s);
  /// Adds the agents' counters to runtime.json and prints the dead agents and lost messages.
  void report_runtime();
  [[nodiscard]] int exit_code(bool complete) const;

  RunOptions o_;
  std::shared_ptr<const Scenario> world_;
  int n_ = 0;
  int domain_ = -1;
  Console out_;
  MissionWatch watch_;
  std::unique_ptr<Supervisor> sup_;
  std::unique_ptr<runtime::DiscoveryServer> discovery_;  ///< --discovery server: its participant
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<LiveView> live_;
  std::unique_ptr<Restarts> restarts_;
  std::vector<bool> reported_exit_;
  std::optional<UdpDrops> udp_at_start_;  ///< /proc/net/snmp before the first child
  int signal_received_ = 0;
  bool stopping_ = false, world_done_ = false;
  Clock::time_point stop_since_{}, world_exit_at_{}, last_line_{};
};

}  // namespace uavinspect::launcher
