// The camera rule (inspection.rule: camera, issue 15) end to end: the world's yaw within its rate
// limit, a target behind the camera counted only once the yaw has turned to it, viewpoints that
// see their targets (and a target no viewpoint sees reported as occluded), and a stand-in
// mission whose every inspection the recorded pose confirms.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <set>

#include "test_support.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/scenario/camera_rule.hpp"
#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// A closed 10 m cube [-15, -5] x [-5, 5] x [0, 10] (faces outward) as an OFF file.
std::filesystem::path cube_file() {
  const auto dir = test::scratch_dir("test_camera_rule", "cube");
  const auto f = dir / "cube.off";
  std::ofstream os(f);
  os << "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i) {
    os << ((i & 1) ? -5 : -15) << ' ' << ((i & 2) ? 5 : -5) << ' ' << ((i & 4) ? 10 : 0) << '\n';
  }
  // Outward (counter-clockwise from outside) triangles of each face.
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& t : faces) os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return f;
}

ScenarioConfig one_uav_by_the_cube() {
  ScenarioConfig c = default_scenario();
  c.region = Box{{-40, -40, 0}, {40, 40, 30}};
  c.object.kind = ObjectKind::kMesh;
  c.object.file = cube_file();
  c.uav_count = 1;
  c.start.positions = {{5, 0, 5}};
  c.law = LawVariant::kPaperNormalised;
  c.inspection_rule = InspectionRule::kCamera;
  c.dt = 0.05;
  c.time_limit = 10;
  return c;
}

TEST(CameraRule, YawRateIsLimitedAndATargetBehindTheCameraCountsOnlyOnceTheYawTurnsToIt) {
  const auto s = Scenario::build(one_uav_by_the_cube());
  // The +x face of the cube (x = -5) faces the UAV 10 m away; the camera starts at yaw 0 (+x),
  // away from it. Its two facet centres lie 9.5 deg off the -x axis.
  std::set<std::size_t> face;
  for (std::size_t l = s->targets.vertex_count; l < s->targets.size(); ++l) {
    if (s->targets.normals[l].x() > 0.99) face.insert(l);
  }
  ASSERT_EQ(face.size(), 2u);
  worldsim::WorldCore w(s, worldsim::WorldOptions{});
  const double rate = s->config.yaw_rate_max_deg * kDeg;  // 45 deg/s
  for (int k = 0; k <= 100; ++k) {
    ASSERT_FALSE(w.begin_step());
    const runtime::StateMsg st = w.states().at(0);
    // The command asks for 10 rad/s; the autopilot turns at 45 deg/s.
    EXPECT_NEAR(angle_difference(st.heading, k * s->config.dt * rate), 0.0, 1e-9) << k;
    EXPECT_GT(st.heading, -kPi - 1e-12);
    EXPECT_LE(st.heading, kPi + 1e-12);
    EXPECT_EQ(st.gimbal_pitch, 0.0);
    // Nothing of the face is in view until its nearest target is within the half width
    // (35.8 deg) of the axis: yaw >= 180 - 35.8 - 9.5 - a step's 2.25 deg.
    const double yaw_deg = k * s->config.dt * s->config.yaw_rate_max_deg;
    if (yaw_deg < 180.0 - 35.8 - 9.5 - 2.25) {
      EXPECT_EQ(w.inspected(), 0u) << k;
    }
    // Facing the cube (yaw 180 deg at k = 80) both centres have been counted.
    if (k == 80) {
      const MissionResult now = w.snapshot();
      for (const std::size_t l : face) EXPECT_GE(now.target_time[l], 0.0) << l;
    }
    runtime::CommandMsg c;
    c.sender = 0;
    c.step = k;
    c.t = st.t;
    c.yaw_rate = 10.0;
    w.on_command(c);
    ASSERT_FALSE(w.end_step());
  }
  const MissionResult r = w.snapshot();
  for (const std::size_t l : face) {
    EXPECT_GE(r.target_time[l], (180.0 - 35.8 - 9.5 - 2.25) / s->config.yaw_rate_max_deg) << l;
    EXPECT_LE(r.target_time[l], 4.0 + 1e-9) << l;
    EXPECT_EQ(r.target_by[l], 0);
  }
}

/// A 60 x 60 m ground square with a 40 x 40 m plate 7 m above its middle (both facing up).
SurfaceMesh ground_under_a_plate() {
  SurfaceMesh m;
  m.vertices = {{-30, -30, 0}, {30, -30, 0}, {30, 30, 0}, {-30, 30, 0},
                {-20, -20, 7}, {20, -20, 7}, {20, 20, 7}, {-20, 20, 7}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  return m;
}

TEST(CameraRule, ViewpointsSeeTheirTargetsAndATargetUnderAPlateIsOccludedNotReachable) {
  const SurfaceMesh mesh = ground_under_a_plate();
  const SurfaceDistance surface(mesh);
  const TargetSet targets = make_targets(mesh);
  const std::vector<Vec3> projected = project_targets(targets, 12.0);
  const Box region{{-45, -45, 0}, {45, 45, 40}};
  ScenarioConfig c = default_scenario();
  c.inspection_rule = InspectionRule::kCamera;
  const RoutingOptions o = routing_options(c, 10.0);
  const RoutingGraph radius(surface, region, projected, o);
  const std::optional<ViewRequirement> view = view_requirement(c, targets.points, targets.normals);
  ASSERT_TRUE(view);
  const RoutingGraph camera(surface, region, projected, o, nullptr, &*view);
  // The ground's two facet centres, (10, -10, 0) and (-10, 10, 0), lie under the plate: every
  // view within 60 deg of the normal meets the plate (7 tan 60 = 12.1 m < 20 m), and below it
  // no point keeps 3.8 m from both. The radius rule's viewpoint above the plate "inspects" them.
  for (std::size_t l = targets.vertex_count; l < targets.size(); ++l) {
    if (targets.points[l].z() != 0.0) continue;
    EXPECT_TRUE(radius.reachable(l)) << l;
    EXPECT_FALSE(camera.reachable(l)) << l;
    EXPECT_EQ(camera.unreachable_reason(l), Unreachable::kOccluded) << l;
  }
  EXPECT_STREQ(to_string(Unreachable::kOccluded), "occluded");
  // Every reachable target's viewpoint sees it (the camera pointed at it).
  std::size_t reachable = 0;
  for (std::size_t l = 0; l < targets.size(); ++l) {
    if (!camera.reachable(l)) continue;
    ++reachable;
    EXPECT_EQ(check_view(c.camera, camera.viewpoint(l), targets.points[l], targets.normals[l],
                         std::nullopt, &surface),
              ViewVerdict::kSeen)
        << l;
  }
  EXPECT_GT(reachable, 0u);
}

TEST(CameraRule, StandinMissionInspectsEveryReachableTargetAndEachRecordedPoseSeesIt) {
  ScenarioConfig c = test::paper_scenario(120.0, LawVariant::kComplete, 0.05);
  c.inspection_rule = InspectionRule::kCamera;
  const auto s = Scenario::build(c);
  const MissionResult r = run_mission(s);
  EXPECT_GT(r.reachable_targets, 120);
  EXPECT_EQ(r.reachable_inspected, r.reachable_targets);
  EXPECT_FALSE(r.safety.any_violation());
  // Independently of the recorder: at each first inspection the inspector's recorded position
  // and pose (heading, gimbal pitch) see the target under the camera model.
  ASSERT_FALSE(r.series.empty());
  std::size_t checked = 0;
  for (std::size_t l = 0; l < s->targets.size(); ++l) {
    if (r.target_time[l] < 0) continue;
    const auto k = static_cast<std::size_t>(std::llround(r.target_time[l] / c.dt));
    ASSERT_LT(k, r.series.size());
    const StepRecord& row = r.series[k];
    ASSERT_NEAR(row.t, r.target_time[l], 1e-9);
    const auto i = static_cast<std::size_t>(r.target_by[l]);
    EXPECT_EQ(check_view(c.camera, row.p[i], s->targets.points[l], s->targets.normals[l],
                         row.camera[i], s->surface.get()),
              ViewVerdict::kSeen)
        << l;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<std::size_t>(std::llround(r.completeness * 132)));
}

}  // namespace
}  // namespace uavinspect
