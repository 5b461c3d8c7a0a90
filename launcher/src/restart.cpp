#include "uavinspect/launcher/restart.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "uavinspect/base/types.hpp"

namespace uavinspect::launcher {

bool parse_restart_mode(const std::string& text) {
  if (text == "never") return false;
  if (text == "on-failure") return true;
  throw InputError("--restart: value '" + text + "': expected never or on-failure");
}

void check_restart_policy(const RestartPolicy& p) {
  if (p.limit < 0) {
    throw InputError("--restart-limit: value '" + std::to_string(p.limit) +
                     "': expected an integer >= 0");
  }
  if (!std::isfinite(p.delay_s) || p.delay_s < 0) {
    throw InputError("--restart-delay: value '" + std::to_string(p.delay_s) +
                     "': expected a number of seconds >= 0");
  }
}

Restarts::Restarts(RestartPolicy policy, int agents)
    : p_(policy),
      count_(static_cast<std::size_t>(agents), 0),
      due_(static_cast<std::size_t>(agents), Clock::time_point::max()) {}

std::string Restarts::on_exit(int id, int status, bool world_running, Clock::time_point now) {
  const auto i = static_cast<std::size_t>(id);
  const bool failed = !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  if (!p_.on_failure || !failed || !world_running) return "";
  if (count_[i] >= p_.limit) {
    return "agent " + std::to_string(id) + " is not restarted: it was restarted " +
           std::to_string(count_[i]) + " times (--restart-limit)";
  }
  due_[i] =
      now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(p_.delay_s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", p_.delay_s);
  return "agent " + std::to_string(id) + " restarts with the same id in " + buf + " s (restart " +
         std::to_string(count_[i] + 1) + " of at most " + std::to_string(p_.limit) + ")";
}

std::vector<int> Restarts::due(Clock::time_point now, bool world_running) {
  std::vector<int> out;
  for (std::size_t i = 0; i < due_.size(); ++i) {
    if (due_[i] == Clock::time_point::max()) continue;
    if (!world_running) {
      due_[i] = Clock::time_point::max();
    } else if (now >= due_[i]) {
      due_[i] = Clock::time_point::max();
      ++count_[i];
      out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

int Restarts::total() const { return std::accumulate(count_.begin(), count_.end(), 0); }

}  // namespace uavinspect::launcher
