// FleetHoldWatch: the world's count of steps in which the failsafe holds every live UAV.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "uavinspect/world_core/hold_watch.hpp"

namespace uavinspect::worldsim {
namespace {

// Three UAVs; `held` says which were in the hold this step (their failsafe_steps grow by one).
struct Fleet {
  std::vector<std::uint8_t> alive{1, 1, 1};
  std::vector<AutopilotCounters> ap = std::vector<AutopilotCounters>(3);
  bool step(FleetHoldWatch& w, std::vector<int> held) {
    for (int i : held) ++ap[static_cast<std::size_t>(i)].failsafe_steps;
    return w.after_step(alive, ap);
  }
};

TEST(FleetHoldWatch, CountsOnlyStepsWithEveryLiveUavHeldAndSaysOncePerLongStreak) {
  FleetHoldWatch w(3);
  Fleet f;
  EXPECT_FALSE(f.step(w, {0, 1}));     // one UAV still flies
  EXPECT_FALSE(f.step(w, {0, 1, 2}));  // streak 1
  EXPECT_FALSE(f.step(w, {0, 1, 2}));  // 2
  EXPECT_TRUE(f.step(w, {0, 1, 2}));   // 3: long, said once
  EXPECT_FALSE(f.step(w, {0, 1, 2}));  // 4
  EXPECT_EQ(w.held_steps(), 4);
  EXPECT_EQ(w.streak(), 4);
  EXPECT_EQ(w.long_streaks(), 1);
  EXPECT_FALSE(f.step(w, {}));  // ends the streak
  EXPECT_EQ(w.streak(), 0);
  for (int k = 0; k < 2; ++k) EXPECT_FALSE(f.step(w, {0, 1, 2}));
  EXPECT_TRUE(f.step(w, {0, 1, 2}));  // a second long streak
  EXPECT_EQ(w.held_steps(), 7);
  EXPECT_EQ(w.long_streaks(), 2);
}

// A dead UAV is held by the world for ever: it neither counts as held nor keeps a streak from
// ending; with nobody alive nothing counts.
TEST(FleetHoldWatch, DeadUavsDoNotCount) {
  FleetHoldWatch w(2);
  Fleet f;
  f.alive = {1, 0, 1};
  EXPECT_FALSE(f.step(w, {1}));     // only the dead one held
  EXPECT_FALSE(f.step(w, {0, 2}));  // every live one: streak 1 (the dead one not held: no matter)
  EXPECT_TRUE(f.step(w, {0, 1, 2}));
  EXPECT_EQ(w.held_steps(), 2);
  f.alive = {0, 0, 0};
  EXPECT_FALSE(f.step(w, {0, 1, 2}));
  EXPECT_EQ(w.streak(), 0);
  EXPECT_EQ(w.held_steps(), 2);
}

TEST(FleetHoldWatch, AStreakOfAtLeastOneStep) {
  FleetHoldWatch w(0);  // clamped to 1: the first fully held step is long
  Fleet f;
  EXPECT_TRUE(f.step(w, {0, 1, 2}));
  EXPECT_EQ(w.long_streaks(), 1);
}

}  // namespace
}  // namespace uavinspect::worldsim
