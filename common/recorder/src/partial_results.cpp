#include "uavinspect/recorder/partial_results.hpp"

#include <algorithm>
#include <utility>

namespace uavinspect {

PartialResults::PartialResults(std::filesystem::path dir, double period_s,
                               std::function<double()> wall_clock)
    : dir_(std::move(dir)),
      period_s_(period_s),
      clock_(std::move(wall_clock)),
      next_s_(period_s > 0 && clock_ ? clock_() + period_s : 0.0) {}

bool PartialResults::maybe_write(const Scenario& world,
                                 const std::function<MissionResult()>& snapshot, RunInfo info) {
  if (!(period_s_ > 0) || !clock_) return false;
  const double now = clock_();
  if (now < next_s_) return false;
  info.ended = "running";
  write_results(dir_, world, snapshot(), info);
  const double done = clock_();
  next_s_ = done + std::max(period_s_, kCostFactor * (done - now));
  ++written_;
  return true;
}

}  // namespace uavinspect
