#pragma once
/// @file camera_check.hpp Re-checks a results directory's inspections under the camera model
/// (issue 15, point 4): which targets the run's inspection rule counted that a camera would not
/// have seen — at the instant they were counted, and at any recorded position of any UAV.
#include <array>
#include <cstddef>
#include <string>

#include "run_files.hpp"
#include "uavinspect/camera/camera.hpp"

namespace uavinspect::tools {

/// Where the camera looks during the re-check.
enum class CameraYaw {
  kFree,      ///< pointed at each target (a gimbal free in yaw and pitch): no field of view
  kVelocity,  ///< yawed along the UAV's horizontal velocity (free while it is slower than
              ///< 0.1 m/s), the gimbal's pitch following the target within its range: the
              ///< horizontal field of view applies
  kRecorded,  ///< the run's own heading and gimbal pitch (a camera-rule run's yaw<i>, pitch<i>
              ///< columns; at the inspection instant, the nearest recorded row's)
};

struct CameraCheck {
  std::size_t targets = 0;    ///< all targets of the run
  std::size_t inspected = 0;  ///< counted by the run's rule
  /// Of those: the verdict for the UAV that inspected it, at the inspection time (its position
  /// interpolated between the recorded steps), camera pointed at the target.
  std::array<std::size_t, kViewVerdicts> at_inspection{};
  /// Of those: seen by no UAV at any checked step (every `stride`-th recorded row, and the
  /// inspection instant).
  std::size_t never_seen = 0;
  /// For the never-seen: the verdict of their nearest miss (the view that passed most checks:
  /// range < behind < grazing < occluded).
  std::array<std::size_t, kViewVerdicts> never_reason{};
  std::size_t rows = 0, stride = 1;
};

/// The check of one run: the mesh of object.off for the line of sight, targets.csv's surface
/// points and normals, timeseries.csv's positions (and velocities, for CameraYaw::kVelocity).
/// With kFree the camera can be pointed at each target, so the figures are a lower bound on what
/// a camera on a yawing UAV would miss; kVelocity is a forward-looking camera on a UAV that
/// yaws along its flight; kRecorded re-checks a camera-rule run with the poses it flew. Throws
/// InputError when stride is 0, the model is out of range, or kRecorded is asked of a run without
/// recorded poses.
CameraCheck camera_check(const runfiles::RunFiles& run, const CameraModel& model,
                         std::size_t stride, CameraYaw yaw = CameraYaw::kFree);

/// One Markdown table row: run, targets, inspected, not seen at inspection (count and share,
/// with the reasons), never seen (count, share, reasons).
std::string camera_check_row(const std::string& label, const CameraCheck& c);
/// The header of those rows.
std::string camera_check_header();

}  // namespace uavinspect::tools
