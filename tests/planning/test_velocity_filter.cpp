// The velocity safety filter of the goal-seeking laws (velocity_filter.hpp): the exact small QP,
// the braking envelope and the limits.
#include <gtest/gtest.h>

#include <cmath>

#include "uavinspect/planning/velocity_filter.hpp"

namespace uavinspect {
namespace {

// --- safety filter, exact small QP --------------------------------------------------------------

TEST(ProjectVelocity, OneConstraintIsTheOrthogonalProjection) {
  // v . e_x >= 2 from desired (-1, 3, 0): the nearest point is (2, 3, 0).
  const std::vector<VelocityConstraint> cs{{Vec3::UnitX(), 2.0, true, 1.0}};
  bool ok = false;
  const Vec3 v = project_velocity(Vec3(-1, 3, 0), cs, 100.0, &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR((v - Vec3(2, 3, 0)).norm(), 0.0, 1e-12);
  // A satisfied constraint leaves the desired velocity alone.
  EXPECT_NEAR((project_velocity(Vec3(5, 1, 1), cs, 100.0) - Vec3(5, 1, 1)).norm(), 0.0, 1e-15);
}

TEST(ProjectVelocity, TwoConstraintsMeetAtTheirEdge) {
  // x >= 1 and y >= 1 from (0, 0, 4): the nearest feasible point is (1, 1, 4).
  const std::vector<VelocityConstraint> cs{{Vec3::UnitX(), 1.0, true, 1.0},
                                           {Vec3::UnitY(), 1.0, true, 1.0}};
  const Vec3 v = project_velocity(Vec3(0, 0, 4), cs, 100.0);
  EXPECT_NEAR((v - Vec3(1, 1, 4)).norm(), 0.0, 1e-12);
  // An oblique pair: x + y >= sqrt(2) (unit normal (1,1,0)/sqrt 2, bound 1) and x >= 0 from
  // (-2, 0, 0): the projection onto the first plane, (-0.29, 1.71, 0) violates x >= 0, so both
  // bind: x = 0, y = sqrt(2).
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const std::vector<VelocityConstraint> cs2{{n, 1.0, true, 1.0}, {Vec3::UnitX(), 0.0, true, 1.0}};
  const Vec3 v2 = project_velocity(Vec3(-2, 0, 0), cs2, 100.0);
  EXPECT_NEAR((v2 - Vec3(0, std::sqrt(2.0), 0)).norm(), 0.0, 1e-12);
}

TEST(ProjectVelocity, ConflictingSoftConstraintIsGivenUpSmallestShareFirst) {
  // Hard x >= 1; soft x <= -1 (share 0.2) conflicts; soft y >= 2 (share 0.9) is kept.
  const std::vector<VelocityConstraint> cs{{Vec3::UnitX(), 1.0, true, 1.0},
                                           {-Vec3::UnitX(), 1.0, false, 0.2},
                                           {Vec3::UnitY(), 2.0, false, 0.9}};
  bool ok = true;
  const Vec3 v = project_velocity(Vec3::Zero(), cs, 100.0, &ok);
  EXPECT_FALSE(ok);
  EXPECT_NEAR((v - Vec3(1, 2, 0)).norm(), 0.0, 1e-12);
}

TEST(ProjectVelocity, SpeedIsCappedAfterwards) {
  const Vec3 v = project_velocity(Vec3(30, 40, 0), {}, 15.0);
  EXPECT_NEAR(v.norm(), 15.0, 1e-12);
  EXPECT_NEAR(v.x() / v.y(), 0.75, 1e-12);
}

TEST(ApproachLimit, BrakingEnvelope) {
  // sqrt(2 a s): from 10 m/s at 5 m/s^2 a UAV stops in exactly 10 m.
  EXPECT_NEAR(approach_limit(10.0, 5.0), 10.0, 1e-12);
  EXPECT_EQ(approach_limit(0.0, 5.0), 0.0);
  // Inside the buffer: an escape speed, 2 |room|, at most 2 m/s.
  EXPECT_NEAR(approach_limit(-0.25, 5.0), -0.5, 1e-12);
  EXPECT_NEAR(approach_limit(-3.0, 5.0), -2.0, 1e-12);
}

TEST(LimitCommand, NeverExceedsAccelerationOrSpeed) {
  const Vec3 u = limit_command(Vec3(100, 0, 0), Vec3(14.9, 0, 0), 15.0, 10.0, 0.05);
  EXPECT_LE(u.norm(), 10.0 + 1e-12);
  EXPECT_LE((Vec3(14.9, 0, 0) + 0.05 * u).norm(), 15.0 + 1e-12);
  const Vec3 u2 = limit_command(Vec3(0, 300, 0), Vec3(0, 0, 0), 15.0, 10.0, 0.05);
  EXPECT_NEAR(u2.norm(), 10.0, 1e-12);
}

// --- routing graph ------------------------------------------------------------------------------

TEST(LimitCommand, RespectsAccelerationAndSpeed) {
  const double dt = 0.01;
  const Vec3 u = limit_command(Vec3(100, 0, 0), Vec3::Zero(), 15.0, 10.0, dt);
  EXPECT_NEAR(u.norm(), 10.0, 1e-12);
  // At v_max, a command along v is cut so that |v + u dt| <= v_max.
  const Vec3 v(15, 0, 0);
  const Vec3 u2 = limit_command(Vec3(5, 5, 0), v, 15.0, 10.0, dt);
  EXPECT_LE((v + dt * u2).norm(), 15.0 + 1e-9);
  EXPECT_LE(u2.norm(), 10.0 + 1e-12);
}

}  // namespace
}  // namespace uavinspect
