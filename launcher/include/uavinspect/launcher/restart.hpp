#pragma once
/// @file restart.hpp The launcher's `--restart` policy (docs/runtime.md, "Rejoin"): an agent
/// process that ends while the world still runs (killed, crashed) is started again with the same
/// id after a delay, at most `limit` times per id; the new process claims the id, asks the world
/// to readmit it and rejoins (docs/runtime.md). No DDS here, so it is tested on its own.
#include <chrono>
#include <string>
#include <vector>

namespace uavinspect::launcher {

struct RestartPolicy {
  bool on_failure = false;  ///< --restart on-failure (true) or never (false, the default)
  int limit = 3;            ///< --restart-limit: restarts per agent id at most
  /// --restart-delay [s]: longer than the participant lease (3 s, config/qos.xml), so that the
  /// dead process's hello is gone and the new one's claim for the id is not refused.
  double delay_s = 4.0;
};

/// "never" or "on-failure"; InputError naming --restart otherwise.
bool parse_restart_mode(const std::string& text);
/// InputError unless limit >= 0 and delay_s is a finite number >= 0.
void check_restart_policy(const RestartPolicy& p);

/// The restarts of one run: which agent is started again, and when.
class Restarts {
 public:
  using Clock = std::chrono::steady_clock;
  Restarts(RestartPolicy policy, int agents);

  /// Agent `id`'s process ended with waitpid() status `status`. Schedules its restart when the
  /// policy says so: it failed (a signal, or an exit code other than 0) while the world runs, and
  /// it was restarted fewer than `limit` times. Returns the line the launcher prints.
  std::string on_exit(int id, int status, bool world_running, Clock::time_point now);
  /// The ids whose restart is due at `now` (each returned once); none once the world ended.
  std::vector<int> due(Clock::time_point now, bool world_running);
  /// How often agent `id` was started again.
  [[nodiscard]] int count(int id) const { return count_.at(static_cast<std::size_t>(id)); }
  [[nodiscard]] int total() const;

 private:
  RestartPolicy p_;
  std::vector<int> count_;
  std::vector<Clock::time_point> due_;  ///< time_point::max(): none pending
};

}  // namespace uavinspect::launcher
