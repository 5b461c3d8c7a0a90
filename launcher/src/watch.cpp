#include "uavinspect/launcher/watch.hpp"

#include <algorithm>
#include <cstdio>

namespace uavinspect::launcher {

MissionWatch::MissionWatch(int agents) : alive_(static_cast<std::size_t>(agents), 1) {}

std::vector<std::string> MissionWatch::on_status(const runtime::StatusMsg& s) {
  last_ = s;
  has_status_ = true;
  std::vector<std::string> lines;
  if (s.phase == runtime::Phase::kWaiting) return lines;
  for (std::size_t j = 0; j < s.alive.size() && j < alive_.size(); ++j) {
    if (alive_[j] && !s.alive[j]) {
      char t[32];
      std::snprintf(t, sizeof t, "%.2f", s.t);
      lines.push_back("agent " + std::to_string(j) + " declared dead by the world at t = " + t +
                      " s");
    }
    alive_[j] = s.alive[j];
  }
  return lines;
}

int MissionWatch::alive_count() const {
  return static_cast<int>(std::count(alive_.begin(), alive_.end(), std::uint8_t{1}));
}

double MissionWatch::real_time_factor() const {
  return last_.wall_elapsed > 0 ? last_.t / last_.wall_elapsed : 0.0;
}

std::string MissionWatch::progress_line() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "[launcher] t = %.2f s | %.1f %% inspected | agents alive %d/%zu | real-time "
                "factor %.2fx",
                last_.t, 100.0 * last_.completeness, alive_count(), alive_.size(),
                real_time_factor());
  return buf;
}

}  // namespace uavinspect::launcher
