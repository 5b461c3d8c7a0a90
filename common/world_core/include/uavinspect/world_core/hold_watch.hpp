#pragma once
// Watches the autopilots' failsafe across the fleet (docs/runtime.md, "The vehicle's autopilot"):
// a step in which the failsafe holds every live UAV is a step in which the mission stands still.
#include <cstdint>
#include <vector>

#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect::worldsim {

/// Counts the steps in which every live UAV was in the failsafe hold (real time: every agent's
/// command came too late) and the streaks of such steps that lasted `long_streak` steps.
class FleetHoldWatch {
 public:
  /// `long_streak`: the steps after which a streak counts as long (the world: 1 s); at least 1.
  explicit FleetHoldWatch(std::int64_t long_streak);
  /// After WorldCore::end_step(): a UAV alive in `alive` was held this step when its
  /// failsafe_steps grew since the last call. Returns true exactly when the current streak has
  /// just reached long_streak steps (once per streak).
  bool after_step(const std::vector<std::uint8_t>& alive,
                  const std::vector<AutopilotCounters>& autopilot);
  /// Steps with every live UAV held (runtime.json all_held_steps).
  [[nodiscard]] std::int64_t held_steps() const { return held_steps_; }
  /// Streaks that reached long_streak (runtime.json all_held_streaks).
  [[nodiscard]] std::int64_t long_streaks() const { return long_streaks_; }
  /// The current streak [steps].
  [[nodiscard]] std::int64_t streak() const { return streak_; }

 private:
  std::int64_t long_streak_;
  std::int64_t held_steps_ = 0, streak_ = 0, long_streaks_ = 0;
  std::vector<std::int64_t> before_;  ///< each UAV's failsafe_steps at the last call
};

}  // namespace uavinspect::worldsim
