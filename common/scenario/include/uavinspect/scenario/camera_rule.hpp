#pragma once
/// @file camera_rule.hpp The camera rule (inspection.rule: camera, issue 15), shared by the
/// agents (their own inspections) and the world (ground truth), so both count the same views: a
/// target is inspected at a step when the UAV's camera, at the UAV's position with its heading
/// and gimbal pitch, sees the surface point q itself (check_view: range band, incidence, field
/// of view, line of sight). It replaces eq. (13)'s distance to the projection q̄.
#include <vector>

#include "uavinspect/camera/camera.hpp"
#include "uavinspect/paper/inspection.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {

/// The points a UAV must come near to inspect, and how near [m]: the projections q̄ within the
/// inspection distance under the radius rules, the surface points q within the camera's d_max
/// under the camera rule (a necessary condition, for plausibility checks).
const std::vector<Vec3>& inspected_points(const Scenario& s);
double inspection_reach(const Scenario& s);

/// Targets not yet set in `bits` that a camera at p with `pose` sees, in increasing id. Cost:
/// one distance per target, the view conditions for those within d_max, a segment query for
/// those that pass the rest.
std::vector<int> seen_targets(const Scenario& s, const Vec3& p, const CameraPose& pose,
                              const InspectionBits& bits);

/// Where a UAV at p points its camera: at `goal` (a target id) when it is one not yet inspected,
/// else at the nearest target not yet inspected within the camera's d_max, else nowhere
/// (std::nullopt: hold the heading and the gimbal).
std::optional<int> camera_aim(const Scenario& s, const Vec3& p, int goal,
                              const InspectionBits& bits);

/// The yaw rate [rad/s] and gimbal pitch [rad] that turn the camera from `now` towards target
/// `aim` within one step of dt (the autopilot limits the rate).
struct CameraCommand {
  double yaw_rate = 0.0;
  double gimbal_pitch = 0.0;
};
CameraCommand point_camera(const Scenario& s, const Vec3& p, const CameraPose& now, int aim,
                           double dt);

}  // namespace uavinspect
