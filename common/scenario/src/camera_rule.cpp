// The camera rule (issue 15): what a UAV's camera sees, and where the UAV points it.
#include "uavinspect/scenario/camera_rule.hpp"

namespace uavinspect {

const std::vector<Vec3>& inspected_points(const Scenario& s) {
  return s.config.inspection_rule == InspectionRule::kCamera ? s.targets.points : s.projected;
}

double inspection_reach(const Scenario& s) {
  return s.config.inspection_rule == InspectionRule::kCamera ? s.config.camera.d_max
                                                             : s.inspection_radius;
}

std::vector<int> seen_targets(const Scenario& s, const Vec3& p, const CameraPose& pose,
                              const InspectionBits& bits) {
  std::vector<int> out;
  const CameraModel& m = s.config.camera;
  const double far2 = m.d_max * m.d_max;
  for (std::size_t l = 0; l < s.targets.size(); ++l) {
    if (bits.inspected(l) || (s.targets.points[l] - p).squaredNorm() > far2) continue;
    if (check_view(m, p, s.targets.points[l], s.targets.normals[l], pose, s.surface.get()) ==
        ViewVerdict::kSeen) {
      out.push_back(static_cast<int>(l));
    }
  }
  return out;
}

std::optional<int> camera_aim(const Scenario& s, const Vec3& p, int goal,
                              const InspectionBits& bits) {
  if (goal >= 0 && static_cast<std::size_t>(goal) < s.targets.size() &&
      !bits.inspected(static_cast<std::size_t>(goal))) {
    return goal;
  }
  const double far = s.config.camera.d_max;
  double best = far * far;
  std::optional<int> aim;
  for (std::size_t l = 0; l < s.targets.size(); ++l) {
    if (bits.inspected(l)) continue;
    const double d2 = (s.targets.points[l] - p).squaredNorm();
    if (d2 <= best) {
      best = d2;
      aim = static_cast<int>(l);
    }
  }
  return aim;
}

CameraCommand point_camera(const Scenario& s, const Vec3& p, const CameraPose& now, int aim,
                           double dt) {
  const CameraPose want =
      pose_towards(s.config.camera, p, s.targets.points[static_cast<std::size_t>(aim)], now.yaw);
  return {angle_difference(want.yaw, now.yaw) / dt, want.pitch};
}

}  // namespace uavinspect
