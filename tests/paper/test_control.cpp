#include <gtest/gtest.h>

#include "uavinspect/paper/control.hpp"

namespace uavinspect {
namespace {

TEST(CentroidalControl, LiteralEquation15) {
  const Vec3 C(10, -2, 3), p(1, 2, 3), v(0.5, -1, 2);
  const double kp = 0.32, kd = 0.86, M = 2500.0;
  const Vec3 u = centroidal_control(LawVariant::kPaperLiteral, kp, kd, M, C, p, v);
  const Vec3 expected = kp * M * C - (kp * M * p + kd * v);  // eq. (15)
  EXPECT_LT((u - expected).norm(), 1e-9 * expected.norm());
}

TEST(CentroidalControl, NormalisedIsPD) {
  const Vec3 C(10, -2, 3), p(1, 2, 3), v(0.5, -1, 2);
  const Vec3 u = centroidal_control(LawVariant::kPaperNormalised, 0.32, 0.86, 2500.0, C, p, v);
  EXPECT_LT((u - (0.32 * (C - p) - 0.86 * v)).norm(), 1e-12);
}

TEST(CentroidalControl, ZeroMassLeavesOnlyDamping) {
  const Vec3 C(10, -2, 3), p(1, 2, 3), v(0.5, -1, 2);
  for (auto law : {LawVariant::kPaperLiteral, LawVariant::kPaperNormalised}) {
    EXPECT_LT((centroidal_control(law, 0.32, 0.86, 0.0, C, p, v) + 0.86 * v).norm(), 1e-15);
    EXPECT_LT((centroidal_control(law, 0.32, 0.86, 1e-13, C, p, v) + 0.86 * v).norm(), 1e-15);
  }
}

TEST(ObstacleControl, WithZeroObstacleTermControlIsPD) {
  // Far from every point: u_o = 0 and eq. (18) reduces to the PD law.
  const std::vector<Vec3> pts = {Vec3(100, 100, 100)};
  EXPECT_EQ(obstacle_control(Vec3(0, 0, 0), pts, 1000.0, 12.0), Vec3::Zero());
}

TEST(ObstacleControl, ZeroBeyondDoAndPointsAway) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0)};
  EXPECT_EQ(obstacle_control(Vec3(12.0001, 0, 0), pts, 1000.0, 12.0), Vec3::Zero());
  EXPECT_EQ(obstacle_control(Vec3(0, 12.0, 0), pts, 1000.0, 12.0),
            Vec3::Zero());  // 1/d - 1/d_o = 0
  for (const Vec3& p : {Vec3(3, 0, 0), Vec3(-1, 2, 5), Vec3(0, 0, -11.9)}) {
    const Vec3 u = obstacle_control(p, pts, 1000.0, 12.0);
    EXPECT_GT(u.dot(p), 0.0);
    EXPECT_NEAR(u.normalized().dot(p.normalized()), 1.0, 1e-12);
    const double d = p.norm();
    EXPECT_NEAR(u.norm(), 1000.0 * (1.0 / d - 1.0 / 12.0) / d, 1e-9);  // eq. (19)
  }
}

TEST(ObstacleControl, SumsOverPointsWithinDo) {
  const std::vector<Vec3> pts = {Vec3(-3, 0, 0), Vec3(3, 0, 0), Vec3(0, 20, 0)};
  // Symmetric pair cancels; the third point is beyond d_o.
  EXPECT_LT(obstacle_control(Vec3(0, 0, 0), pts, 1000.0, 12.0).norm(), 1e-12);
}

TEST(ObstacleControl, NearZeroDistanceIsBoundedAndAtZeroHasNoDirection) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0)};
  const Vec3 u = obstacle_control(Vec3(1e-9, 0, 0), pts, 1000.0, 12.0, 1e-3);
  EXPECT_TRUE(u.allFinite());
  EXPECT_NEAR(u.x(), 1000.0 * (1.0 / 1e-3 - 1.0 / 12.0) / 1e-3, 1e-3);
  EXPECT_EQ(obstacle_control(Vec3(0, 0, 0), pts, 1000.0, 12.0), Vec3::Zero());
}

}  // namespace
}  // namespace uavinspect
