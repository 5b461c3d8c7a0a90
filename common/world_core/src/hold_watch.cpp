#include "uavinspect/world_core/hold_watch.hpp"

#include <algorithm>

namespace uavinspect::worldsim {

FleetHoldWatch::FleetHoldWatch(std::int64_t long_streak)
    : long_streak_(std::max<std::int64_t>(1, long_streak)) {}

bool FleetHoldWatch::after_step(const std::vector<std::uint8_t>& alive,
                                const std::vector<AutopilotCounters>& autopilot) {
  before_.resize(autopilot.size(), 0);
  int live = 0, held = 0;
  for (std::size_t i = 0; i < autopilot.size(); ++i) {
    if (i < alive.size() && alive[i] != 0) {
      ++live;
      held += autopilot[i].failsafe_steps > before_[i] ? 1 : 0;
    }
    before_[i] = autopilot[i].failsafe_steps;
  }
  if (live == 0 || held < live) {
    streak_ = 0;
    return false;
  }
  ++held_steps_;
  if (++streak_ != long_streak_) return false;
  ++long_streaks_;
  return true;
}

}  // namespace uavinspect::worldsim
