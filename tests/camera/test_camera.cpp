// The camera's view conditions against analytic cases: range band, incidence, field of view
// and yaw, line of sight past a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "uavinspect/camera/camera.hpp"
#include "uavinspect/object/object_model.hpp"

namespace uavinspect {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const Vec3 kUp(0, 0, 1);

/// p at `distance` from q = 0, `angle_deg` from the normal +z, in the x-z plane.
Vec3 at(double distance, double angle_deg) {
  return distance * Vec3(std::sin(angle_deg * kDeg), 0.0, std::cos(angle_deg * kDeg));
}

TEST(Camera, RangeBandIsDMinToDMax) {
  const CameraModel m;  // [1, 25] m
  EXPECT_EQ(check_view(m, at(0.9, 0), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kTooNear);
  EXPECT_EQ(check_view(m, at(1.1, 0), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, at(24.9, 0), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, at(25.1, 0), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kTooFar);
}

TEST(Camera, GrazingViewsBeyondTheIncidenceLimitAndViewsFromBehindAreNotCounted) {
  const CameraModel m;  // 60 deg
  for (double a : {0.0, 30.0, 59.5}) {
    EXPECT_EQ(check_view(m, at(10, a), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kSeen) << a;
  }
  for (double a : {60.5, 80.0, 89.9}) {
    EXPECT_EQ(check_view(m, at(10, a), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kGrazing) << a;
  }
  for (double a : {90.5, 120.0, 180.0}) {
    EXPECT_EQ(check_view(m, at(10, a), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kBehind) << a;
  }
  CameraModel wide = m;
  wide.max_incidence_deg = 85.0;
  EXPECT_EQ(check_view(wide, at(10, 80), Vec3::Zero(), kUp, {}, nullptr), ViewVerdict::kSeen);
}

TEST(Camera, TargetOutsideTheFieldOfViewCountsOnceTheYawTurnsToIt) {
  // A wall facing -x (normal -x) at x = 10; the UAV at the origin, camera level (pitch 0).
  const CameraModel m;  // 71.6 x 56.8 deg: half angles 35.8 and 28.4 deg
  const Vec3 n(-1, 0, 0);
  const auto q_at = [](double azimuth_deg, double elevation_deg) {
    return Vec3(10.0, 10.0 * std::tan(azimuth_deg * kDeg), 10.0 * std::tan(elevation_deg * kDeg));
  };
  const CameraPose ahead{0.0, 0.0};
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, 0), n, ahead, nullptr), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(35.0, 0), n, ahead, nullptr), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(36.5, 0), n, ahead, nullptr),
            ViewVerdict::kOutsideFov);
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(-36.5, 0), n, ahead, nullptr),
            ViewVerdict::kOutsideFov);
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, 28.0), n, ahead, nullptr), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, 29.0), n, ahead, nullptr),
            ViewVerdict::kOutsideFov);
  // Yaw 20 deg to the left (+y): the target at 36.5 deg is 16.5 deg off the axis now.
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(36.5, 0), n, CameraPose{20.0 * kDeg, 0.0}, nullptr),
            ViewVerdict::kSeen);
  // Pitched 20 deg down, a target 29 deg up is 49 deg off: out; one 10 deg down is in.
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, 29.0), n, CameraPose{0.0, -20.0 * kDeg}, nullptr),
            ViewVerdict::kSeen);  // pitch -20: 20 deg up, so 9 deg off
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, 29.0), n, CameraPose{0.0, 20.0 * kDeg}, nullptr),
            ViewVerdict::kOutsideFov);
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, -10.0), n, CameraPose{0.0, 20.0 * kDeg}, nullptr),
            ViewVerdict::kSeen);
  // Facing away (yaw 180 deg): nothing in front.
  EXPECT_EQ(check_view(m, Vec3::Zero(), q_at(0, 0), n, CameraPose{180.0 * kDeg, 0.0}, nullptr),
            ViewVerdict::kOutsideFov);
}

/// A 40 x 40 m ground square (z = 0) with a 10 m high wall across it at x = 5.
SurfaceMesh ground_and_wall() {
  SurfaceMesh m;
  m.vertices = {{-20, -20, 0}, {20, -20, 0}, {20, 20, 0}, {-20, 20, 0},
                {5, -20, 0},   {5, 20, 0},   {5, 20, 10}, {5, -20, 10}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  return m;
}

TEST(Camera, TargetBehindAWallIsNotSeenFromTheFarSideButFromItsOwnSide) {
  const SurfaceDistance surface(ground_and_wall());
  const CameraModel m;
  const Vec3 q(10, 0, 0);  // on the ground, 5 m behind the wall
  // From 8 m up at x = 0 (12.8 m, 51 deg from the normal: every other condition holds) the line
  // of sight crosses x = 5 at z = 4, through the 10 m wall.
  EXPECT_EQ(check_view(m, Vec3(0, 0, 8), q, kUp, {}, nullptr), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, Vec3(0, 0, 8), q, kUp, {}, &surface), ViewVerdict::kOccluded);
  // Over the wall: from (2, 0, 20) the ray crosses x = 5 at z = 12.5.
  EXPECT_EQ(check_view(m, Vec3(2, 0, 20), q, kUp, {}, &surface), ViewVerdict::kSeen);
  // From the target's own side: seen; the ground the target lies on does not occlude it.
  EXPECT_EQ(check_view(m, Vec3(14, 0, 6), q, kUp, {}, &surface), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, Vec3(12, 2, 3), q, kUp, {}, &surface), ViewVerdict::kSeen);
  // The wall's own face towards -x, seen from x < 5 but not from behind it.
  const Vec3 w(5, 0, 5), nw(-1, 0, 0);
  EXPECT_EQ(check_view(m, Vec3(-5, 0, 5), w, nw, {}, &surface), ViewVerdict::kSeen);
  EXPECT_EQ(check_view(m, Vec3(15, 0, 5), w, nw, {}, &surface), ViewVerdict::kBehind);
}

TEST(Camera, APointableCameraLooksUpOnlyAsFarAsItsGimbalTilts) {
  // q 10 m above the camera, 5 m away horizontally: 63.4 deg above the horizontal, beyond the
  // default gimbal's 35 deg up; a gimbal that tilts to 90 deg up sees it. q's normal points
  // down-and-back at the camera, so only the gimbal decides.
  const Vec3 q(5, 0, 10), n = Vec3(-1, 0, -2).normalized();
  CameraModel m;
  EXPECT_EQ(check_view(m, Vec3::Zero(), q, n, {}, nullptr), ViewVerdict::kOutsideFov);
  const CameraPose aim = pose_towards(m, Vec3::Zero(), q, 0.3);
  EXPECT_NEAR(aim.yaw, 0.0, 1e-15);
  EXPECT_NEAR(aim.pitch, -35.0 * kDeg, 1e-15);  // clamped at the gimbal's limit
  m.gimbal_pitch_min_deg = -90.0;
  EXPECT_EQ(check_view(m, Vec3::Zero(), q, n, {}, nullptr), ViewVerdict::kSeen);
  EXPECT_NEAR(pose_towards(m, Vec3::Zero(), q, 0.3).pitch, -std::atan2(10.0, 5.0), 1e-15);
  // Straight below: the yaw is held, the pitch is 90 deg down.
  const CameraPose down = pose_towards(m, Vec3(0, 0, 10), Vec3::Zero(), 0.3);
  EXPECT_EQ(down.yaw, 0.3);
  EXPECT_NEAR(down.pitch, 90.0 * kDeg, 1e-15);
  EXPECT_NEAR(angle_difference(3.0, -3.0), 6.0 - 2.0 * 3.14159265358979323846, 1e-15);
}

TEST(Camera, BadParametersNameTheFieldAndTheRange) {
  const auto message = [](CameraModel m) {
    try {
      validate(m);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(CameraModel{}), "");
  CameraModel m;
  m.d_max = 0.5;
  EXPECT_EQ(message(m), "camera model: d_max = 0.5: expected a finite number > d_min [m]");
  m = CameraModel{};
  m.max_incidence_deg = 95;
  EXPECT_EQ(message(m), "camera model: max_incidence_deg = 95: expected a number in (0, 90] [deg]");
  m = CameraModel{};
  m.fov_h_deg = 180;
  EXPECT_EQ(message(m), "camera model: fov_h_deg = 180: expected a number in (0, 180) [deg]");
  m = CameraModel{};
  m.occlusion_tolerance = -1;
  EXPECT_EQ(message(m), "camera model: occlusion_tolerance = -1: expected a number >= 0 [m]");
}

}  // namespace
}  // namespace uavinspect
