#pragma once
/// @file camera.hpp What a camera would see: the view conditions of issue 15 (range band,
/// incidence angle, field of view, line of sight), checked for one UAV position and one surface
/// point. The paper's inspection (eq. (13)) is a distance to the projected point q̄ = q + d n and
/// checks none of them; docs/algorithm.md, "The camera model", has the conditions and the
/// defaults with their source.
#include <optional>
#include <string_view>

#include "uavinspect/base/types.hpp"

namespace uavinspect {

class SurfaceDistance;

/// The camera. Defaults: the wide camera of a common inspection quadrotor (DJI Mavic 3
/// Enterprise: 4/3 CMOS, 24 mm equivalent focal length, 4:3 images, i.e. 84° diagonal, 71.6°
/// horizontal and 56.8° vertical field of view); range band and incidence limit are this
/// project's choices (docs/algorithm.md).
struct CameraModel {
  double d_min = 1.0;                 ///< [m] nearest usable distance from the UAV to q
  double d_max = 25.0;                ///< [m] farthest (beyond: too few pixels on the surface)
  double max_incidence_deg = 60.0;    ///< largest angle between the view ray and the normal
  double fov_h_deg = 71.6;            ///< horizontal field of view (full angle)
  double fov_v_deg = 56.8;            ///< vertical field of view (full angle)
  double occlusion_tolerance = 0.25;  ///< [m] the line of sight is checked up to this short of q
  /// The gimbal's pitch range, below the horizontal (Mavic 3 Enterprise: 35 deg up to 90 deg
  /// down): a free camera (no pose) sees q only when pointing at it needs a pitch in it.
  double gimbal_pitch_min_deg = -35.0;
  double gimbal_pitch_max_deg = 90.0;
};

/// Where the camera points: yaw about +z from +x, pitch below the horizontal (gimbal), in
/// radians.
struct CameraPose {
  double yaw = 0.0;
  double pitch = 0.0;
};

/// The first condition a view fails, in the order they are checked (cheapest first).
enum class ViewVerdict {
  kSeen,
  kTooNear,     ///< |p - q| < d_min
  kTooFar,      ///< |p - q| > d_max
  kBehind,      ///< p lies on the side of the surface the normal points away from
  kGrazing,     ///< the view ray is more than max_incidence from the normal
  kOutsideFov,  ///< q is outside the image given the pose
  kOccluded,    ///< the segment from p to q (less occlusion_tolerance) meets the surface
};
inline constexpr int kViewVerdicts = 7;
std::string_view to_string(ViewVerdict v);

/// Throws InputError naming the field and the range when a value is out of range: 0 <= d_min <
/// d_max, max_incidence in (0, 90], fields of view in (0, 180), tolerance >= 0.
void validate(const CameraModel& m);

/// The pose that points the camera from p at q: yaw towards q's horizontal direction (`yaw_hold`
/// when q is straight above or below), pitch below the horizontal clamped to the gimbal's range.
CameraPose pose_towards(const CameraModel& m, const Vec3& p, const Vec3& q, double yaw_hold);

/// The smallest signed angle a - b, in (-pi, pi] [rad].
double angle_difference(double a, double b);

/// Would a camera at p see the surface point q (unit outward normal n)? `pose` empty: the
/// camera can be pointed at q (free in yaw, the gimbal within its pitch range: kOutsideFov
/// otherwise), so only that range stands for the field of view. `surface` null: occlusion is not
/// checked. Precondition: n has unit length.
ViewVerdict check_view(const CameraModel& m, const Vec3& p, const Vec3& q, const Vec3& n,
                       const std::optional<CameraPose>& pose, const SurfaceDistance* surface);

}  // namespace uavinspect
