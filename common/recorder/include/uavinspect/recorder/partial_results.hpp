#pragma once
/// @file partial_results.hpp Keeps a run's results directory readable while the run goes (issue
/// 12, item 6): now and then the whole directory is written from a snapshot of the run, with
/// summary.json "ended": "running", so a run that is killed, or a reader that looks early, finds
/// every file of docs/results-format.md. The final write_results() of the run replaces them.
#include <filesystem>
#include <functional>

#include "uavinspect/recorder/results.hpp"

namespace uavinspect {

class PartialResults {
 public:
  /// Snapshots go to `dir` every `period_s` seconds of `wall_clock` (the caller's clock, in
  /// seconds; the core never reads one), or less often: the next one waits at least
  /// kCostFactor times what the last one took to write, so writing costs at most about 1 /
  /// kCostFactor of the run. `period_s` 0 writes none.
  PartialResults(std::filesystem::path dir, double period_s, std::function<double()> wall_clock);

  /// Writes a snapshot when one is due: `snapshot()` makes the result, `info` describes the run
  /// (its `ended` becomes "running"). Returns whether it wrote.
  bool maybe_write(const Scenario& world, const std::function<MissionResult()>& snapshot,
                   RunInfo info);
  [[nodiscard]] int written() const { return written_; }

  static constexpr double kCostFactor = 10.0;

 private:
  std::filesystem::path dir_;
  double period_s_;
  std::function<double()> clock_;
  double next_s_;
  int written_ = 0;
};

}  // namespace uavinspect
