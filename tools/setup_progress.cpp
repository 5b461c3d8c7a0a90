#include "setup_progress.hpp"

#include <sys/resource.h>

#include <cstdio>
#include <utility>

namespace uavinspect {

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto sec = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * t.tv_usec;
  };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

StderrSetupProgress::StderrSetupProgress(std::string prefix) : prefix_(std::move(prefix)) {}

void StderrSetupProgress::begin(const std::string& name, std::size_t total) {
  current_ = StageTime{};
  current_.name = name;
  current_.items = total;
  start_ = last_line_ = Clock::now();
  cpu_start_ = process_cpu_seconds();
}

void StderrSetupProgress::advance(std::size_t done) {
  const Clock::time_point now = Clock::now();
  if (now - last_line_ < std::chrono::seconds(1) || current_.items == 0 || done == 0) return;
  last_line_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double frac = static_cast<double>(done) / static_cast<double>(current_.items);
  std::fprintf(stderr, "%s: set-up: %s: %zu of %zu (%.0f %%), %.0f s so far, ETA %.0f s\n",
               prefix_.c_str(), current_.name.c_str(), done, current_.items, 100.0 * frac, elapsed,
               elapsed * (1.0 - frac) / frac);
}

void StderrSetupProgress::end(const std::string& counts) {
  current_.wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
  current_.cpu_s = process_cpu_seconds() - cpu_start_;
  current_.counts = counts;
  std::fprintf(stderr, "%s: set-up: %s: %s (%.2f s wall, %.2f s CPU)\n", prefix_.c_str(),
               current_.name.c_str(), counts.c_str(), current_.wall_s, current_.cpu_s);
  stages_.push_back(current_);
}

}  // namespace uavinspect
