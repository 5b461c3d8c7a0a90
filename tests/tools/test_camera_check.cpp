// The camera re-check of a run (tools/camera_check.cpp) on a hand-made run: a ground square
// with a wall, two UAVs, three targets whose verdicts follow from the geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "camera_check.hpp"

namespace uavinspect::tools {
namespace {

runfiles::RunFiles wall_run() {
  runfiles::RunFiles r;
  // Ground z = 0 over [-20, 20]^2 and a 10 m wall at x = 5 (as tests/camera/test_camera.cpp).
  r.mesh.vertices = {{-20, -20, 0}, {20, -20, 0}, {20, 20, 0}, {-20, 20, 0},
                     {5, -20, 0},   {5, 20, 0},   {5, 20, 10}, {5, -20, 10}};
  r.mesh.faces = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  // UAV 0 stays at x = 0, 8 m up (behind the wall for targets at x > 5) and moves along y;
  // UAV 1 flies from (14, 0, 6) to (14, 10, 6) on the targets' side. Rows at t = 0, 1, 2.
  r.series.t = {0.0, 1.0, 2.0};
  r.series.p = {{{0, 0, 8}, {0, 5, 8}, {0, 10, 8}}, {{14, 0, 6}, {14, 5, 6}, {14, 10, 6}}};
  r.series.v = {{{0, 5, 0}, {0, 5, 0}, {0, 5, 0}}, {{0, 5, 0}, {0, 5, 0}, {0, 5, 0}}};
  const auto target = [](runfiles::P3 q, double t, int by) {
    runfiles::Target x;
    x.q = q;
    x.n = {0, 0, 1};
    x.time = t;
    x.by = by;
    return x;
  };
  // 0: behind the wall, counted for UAV 0 at t = 0.5 (occluded then); UAV 1 sees it at row 0
  //    (4 m away from (14, 0, 6), 34 deg from the normal).
  // 1: 45 m along y, counted for UAV 0 at t = 1.5: out of every UAV's range at every row.
  // 2: in front of the wall, counted for UAV 0 at t = 0: 8.2 m, 14 deg: seen.
  // 3: never inspected.
  r.targets = {target({10, 0, 0}, 0.5, 0), target({10, 45, 0}, 1.5, 0), target({-2, 0, 0}, 0.0, 0),
               target({0, 0, 0}, -1.0, -1)};
  return r;
}

TEST(CameraCheck, CountsWhatTheCameraWouldNotSeeAtInspectionAndAtAnyCheckedStep) {
  const runfiles::RunFiles run = wall_run();
  const CameraCheck c = camera_check(run, CameraModel{}, 1);
  EXPECT_EQ(c.targets, 4U);
  EXPECT_EQ(c.inspected, 3U);
  // At inspection: target 0 occluded (UAV 0 at (0, 2.5, 8) behind the wall), target 1 too far
  // (UAV 0 at (0, 7.5, 8) is 39.6 m away), target 2 seen.
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kSeen)], 1U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kOccluded)], 1U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kTooFar)], 1U);
  // At any row: target 0 is seen by UAV 1 from (14, 0, 6); target 1 stays out of range (UAV 1
  // at (14, 10, 6) is 35.7 m away): never seen, nearest miss "too far".
  EXPECT_EQ(c.never_seen, 1U);
  EXPECT_EQ(c.never_reason[static_cast<std::size_t>(ViewVerdict::kTooFar)], 1U);
  const std::string row = camera_check_row("wall", c);
  EXPECT_EQ(row, "| wall | 4 | 3 | 2 (66.7 %) | too far 1, occluded 1 | 1 (33.3 %) | too far 1 |\n")
      << row;
  // Stride 3: only row 0 is checked; UAV 1 sees target 0 there, so the same.
  EXPECT_EQ(camera_check(run, CameraModel{}, 3).never_seen, 1U);
}

TEST(CameraCheck, ACameraYawedAlongTheFlightMissesWhatIsBesideIt) {
  // Both UAVs fly +y at 5 m/s, the camera looking along the velocity with the gimbal pitched
  // towards the target (half horizontal field of view 35.8 deg). Target 2 lies 8 m below UAV 0
  // (pitch 76 deg down): in view although it is 90 deg off the heading. Target 0 is 10 m to the
  // side (pitch 38 deg): out of view from every position of both UAVs. Target 1: out of range.
  const CameraCheck c = camera_check(wall_run(), CameraModel{}, 1, CameraYaw::kVelocity);
  EXPECT_EQ(c.inspected, 3U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kSeen)], 1U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kOutsideFov)], 1U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kTooFar)], 1U);
  EXPECT_EQ(c.never_seen, 2U);
  EXPECT_EQ(c.never_reason[static_cast<std::size_t>(ViewVerdict::kOutsideFov)], 1U);
  // Hovering UAVs (no heading) may point the camera anywhere: as kFree.
  runfiles::RunFiles hover = wall_run();
  for (auto& uav : hover.series.v)
    for (auto& v : uav) v = {0, 0, 0};
  const CameraCheck h = camera_check(hover, CameraModel{}, 1, CameraYaw::kVelocity);
  const CameraCheck f = camera_check(hover, CameraModel{}, 1, CameraYaw::kFree);
  EXPECT_EQ(h.at_inspection, f.at_inspection);
  EXPECT_EQ(h.never_seen, f.never_seen);
}

TEST(CameraCheck, TheRecordedPosesCountOnlyWhatTheCamerasFaced) {
  // A camera-rule run's own headings and gimbal pitches. UAV 0 looks along -x, 76 deg down (at
  // target 2, 8 m below and 2 m behind its start); UAV 1 along -x, 56.3 deg down (at target 0 from
  // (14, 0, 6)). Target 0, counted for UAV 0, is behind UAV 0's camera then; UAV 1 sees it at row
  // 0. Target 1 stays out of range.
  runfiles::RunFiles run = wall_run();
  const double pi = 3.14159265358979323846;
  run.series.yaw = {{pi, pi, pi}, {pi, pi, pi}};
  const double down0 = std::atan2(8.0, 2.0), down1 = std::atan2(6.0, 4.0);
  run.series.pitch = {{down0, down0, down0}, {down1, down1, down1}};
  const CameraCheck c = camera_check(run, CameraModel{}, 1, CameraYaw::kRecorded);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kSeen)], 1U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kOutsideFov)], 1U);
  EXPECT_EQ(c.at_inspection[static_cast<std::size_t>(ViewVerdict::kTooFar)], 1U);
  EXPECT_EQ(c.never_seen, 1U);
  EXPECT_EQ(c.never_reason[static_cast<std::size_t>(ViewVerdict::kTooFar)], 1U);
  // UAV 1 turned the other way (+x): target 0 is behind every camera at every row.
  run.series.yaw[1] = {0.0, 0.0, 0.0};
  EXPECT_EQ(camera_check(run, CameraModel{}, 1, CameraYaw::kRecorded).never_seen, 2U);
  // A run without recorded poses (the radius rule's) cannot be re-checked so.
  runfiles::RunFiles radius = wall_run();
  radius.summary.inspection_rule = "radius";
  EXPECT_THROW((void)camera_check(radius, CameraModel{}, 1, CameraYaw::kRecorded), InputError);
}

TEST(CameraCheck, ABadStrideOrModelIsAnInputError) {
  const runfiles::RunFiles run = wall_run();
  EXPECT_THROW((void)camera_check(run, CameraModel{}, 0), InputError);
  CameraModel m;
  m.d_max = -1;
  EXPECT_THROW((void)camera_check(run, m, 1), InputError);
}

}  // namespace
}  // namespace uavinspect::tools
