#pragma once
// The tools' set-up reporter: a line on stderr per set-up stage with its counts and times, and
// for long stages a progress line with an ETA at most once a second. It reads the clock; the
// core it is handed to does not.
#include <chrono>
#include <string>
#include <vector>

#include "uavinspect/base/progress.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect {

class StderrSetupProgress final : public SetupProgress {
 public:
  /// `prefix` starts every line (e.g. "uavinspect-sim").
  explicit StderrSetupProgress(std::string prefix);
  void begin(const std::string& name, std::size_t total) override;
  void advance(std::size_t done) override;
  void end(const std::string& counts) override;
  /// The stages that ended, in order.
  [[nodiscard]] const std::vector<StageTime>& stages() const { return stages_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::string prefix_;
  std::vector<StageTime> stages_;
  StageTime current_;
  Clock::time_point start_, last_line_;
  double cpu_start_ = 0.0;
};

/// Process CPU time (user + system) [s] (getrusage; the peak memory: process::peak_rss_kib()).
double process_cpu_seconds();

}  // namespace uavinspect
