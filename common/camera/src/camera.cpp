// The camera's view conditions (issue 15): range band, incidence, field of view, line of sight.
#include "uavinspect/camera/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "uavinspect/object/object_model.hpp"

namespace uavinspect {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

[[noreturn]] void bad(const char* field, double value, const char* expected) {
  std::ostringstream s;
  s << "camera model: " << field << " = " << value << ": expected " << expected;
  throw InputError(s.str());
}

/// q - p in the camera's frame (right, up, forward) for the pose: yaw about +z from +x, pitch
/// below the horizontal.
bool inside_fov(const CameraModel& m, const Vec3& d, const CameraPose& pose) {
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  const double cp = std::cos(pose.pitch), sp = std::sin(pose.pitch);
  const Vec3 forward(cp * cy, cp * sy, -sp);
  const Vec3 right(sy, -cy, 0.0);
  const Vec3 up = right.cross(forward);
  const double z = d.dot(forward);
  if (!(z > 0.0)) return false;
  return std::abs(d.dot(right)) <= z * std::tan(0.5 * m.fov_h_deg * kDegree) &&
         std::abs(d.dot(up)) <= z * std::tan(0.5 * m.fov_v_deg * kDegree);
}

}  // namespace

std::string_view to_string(ViewVerdict v) {
  switch (v) {
    case ViewVerdict::kSeen:
      return "seen";
    case ViewVerdict::kTooNear:
      return "too near";
    case ViewVerdict::kTooFar:
      return "too far";
    case ViewVerdict::kBehind:
      return "behind the surface";
    case ViewVerdict::kGrazing:
      return "grazing";
    case ViewVerdict::kOutsideFov:
      return "outside the field of view";
    case ViewVerdict::kOccluded:
      return "occluded";
  }
  return "unknown";
}

void validate(const CameraModel& m) {
  if (!(m.d_min >= 0.0) || !std::isfinite(m.d_min)) bad("d_min", m.d_min, "a number >= 0 [m]");
  if (!(m.d_max > m.d_min) || !std::isfinite(m.d_max)) {
    bad("d_max", m.d_max, "a finite number > d_min [m]");
  }
  if (!(m.max_incidence_deg > 0.0 && m.max_incidence_deg <= 90.0)) {
    bad("max_incidence_deg", m.max_incidence_deg, "a number in (0, 90] [deg]");
  }
  if (!(m.fov_h_deg > 0.0 && m.fov_h_deg < 180.0)) {
    bad("fov_h_deg", m.fov_h_deg, "a number in (0, 180) [deg]");
  }
  if (!(m.fov_v_deg > 0.0 && m.fov_v_deg < 180.0)) {
    bad("fov_v_deg", m.fov_v_deg, "a number in (0, 180) [deg]");
  }
  if (!(m.occlusion_tolerance >= 0.0) || !std::isfinite(m.occlusion_tolerance)) {
    bad("occlusion_tolerance", m.occlusion_tolerance, "a number >= 0 [m]");
  }
  if (!(m.gimbal_pitch_min_deg >= -90.0 && m.gimbal_pitch_min_deg <= 90.0)) {
    bad("gimbal_pitch_min_deg", m.gimbal_pitch_min_deg, "a number in [-90, 90] [deg]");
  }
  if (!(m.gimbal_pitch_max_deg >= m.gimbal_pitch_min_deg && m.gimbal_pitch_max_deg <= 90.0)) {
    bad("gimbal_pitch_max_deg", m.gimbal_pitch_max_deg,
        "a number in [gimbal_pitch_min_deg, 90] [deg]");
  }
}

double angle_difference(double a, double b) {
  constexpr double kPi = 3.14159265358979323846;
  double d = std::remainder(a - b, 2.0 * kPi);
  if (d <= -kPi) d += 2.0 * kPi;
  return d;
}

CameraPose pose_towards(const CameraModel& m, const Vec3& p, const Vec3& q, double yaw_hold) {
  const Vec3 d = q - p;
  const double horizontal = std::hypot(d.x(), d.y());
  CameraPose pose;
  pose.yaw = horizontal > 1e-9 ? std::atan2(d.y(), d.x()) : yaw_hold;
  pose.pitch = std::clamp(std::atan2(-d.z(), horizontal), m.gimbal_pitch_min_deg * kDegree,
                          m.gimbal_pitch_max_deg * kDegree);
  return pose;
}

ViewVerdict check_view(const CameraModel& m, const Vec3& p, const Vec3& q, const Vec3& n,
                       const std::optional<CameraPose>& pose, const SurfaceDistance* surface) {
  const Vec3 d = q - p;
  const double range = d.norm();
  if (range < m.d_min) return ViewVerdict::kTooNear;
  if (range > m.d_max) return ViewVerdict::kTooFar;
  const Vec3 w = -d / range;  // from q towards the camera
  const double c = w.dot(n);
  if (!(c > 0.0)) return ViewVerdict::kBehind;
  if (c < std::cos(m.max_incidence_deg * kDegree)) return ViewVerdict::kGrazing;
  if (pose ? !inside_fov(m, d, *pose) : !inside_fov(m, d, pose_towards(m, p, q, 0.0))) {
    return ViewVerdict::kOutsideFov;
  }
  // The line of sight, less the tolerance at q (the surface there is the target's own).
  if (surface && range > m.occlusion_tolerance &&
      surface->segment_meets(p, q + m.occlusion_tolerance * w)) {
    return ViewVerdict::kOccluded;
  }
  return ViewVerdict::kSeen;
}

}  // namespace uavinspect
