// The config as YAML text (docs/config.md's schema, with unit comments): what
// `uavinspect-sim --print-default-config` shows and what parse_config() reads back.
#include <sstream>

#include "uavinspect/config/config.hpp"
#include "uavinspect/config/text.hpp"

namespace uavinspect {
namespace {

using text::fmt;
using text::fmt_real;
using text::yes_no;

/// Quoted YAML string (double quotes, backslash escapes).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

/// One "key: value   # comment" line, comments aligned.
void line(std::ostringstream& os, const std::string& text, const std::string& comment = {}) {
  os << text;
  if (!comment.empty()) {
    constexpr std::size_t kColumn = 40;
    os << std::string(text.size() < kColumn ? kColumn - text.size() : 1, ' ') << "# " << comment;
  }
  os << '\n';
}

/// object.rotate, object.sensor_side, object.reference_mesh: written only when set, so that the
/// default text (config/paper-5.yaml) stays as it was before they existed.
void object_frame_lines(std::ostringstream& os, const ObjectConfig& o) {
  const ObjectRotation& rot = o.rotate;
  if (!rot.up.empty()) {
    line(os, "  rotate: {up: " + quoted(rot.up) + "}", "the file's axis that points up");
  } else if (!rot.identity()) {
    line(os, "  rotate: {axis: " + fmt(rot.axis) + ", angle_deg: " + fmt_real(rot.angle_deg) + "}",
         "about the origin, before scale");
  }
  if (o.sensor_side == SensorSide::kAbove) {
    line(os, "  sensor_side: above", "an airborne scan");
  }
  if (!o.reference_mesh.empty()) {
    line(os, "  reference_mesh: " + quoted(o.reference_mesh.string()),
         "the mesh the scan was taken of");
  }
}

void uav_lines(std::ostringstream& os, const ScenarioConfig& c) {
  line(os, "uavs:");
  line(os, "  count: " + std::to_string(c.uav_count), "1 to 256");
  if (c.start.random) {
    line(os, "  random:");
    line(os, "    seed: " + std::to_string(c.start.seed), "std::mt19937_64 seed");
    line(os, "    box: " + fmt(c.start.random_box), "[m], inside Q");
    line(os, "    min_separation: " + fmt_real(c.start.min_separation), ">= 0 [m]");
  } else {
    line(os, "  start:", "[m] inside Q, outside W (Section VI-B)");
    for (const Vec3& p : c.start.positions) line(os, "    - " + fmt(p));
    line(os,
         "  # random: {seed: 1, box: {min: [0, 0, 0], max: [50, 40, 20]}, min_separation: 2.0}");
  }
}

void camera_lines(std::ostringstream& os, const CameraModel& m) {
  line(os, "  camera:", "the camera rule's camera (docs/config.md)");
  line(os, "    d_min: " + fmt_real(m.d_min), ">= 0 [m] nearest range to q");
  line(os, "    d_max: " + fmt_real(m.d_max), "> d_min [m] farthest range");
  line(os, "    max_incidence_deg: " + fmt_real(m.max_incidence_deg), "(0, 90] view ray to normal");
  line(os, "    fov_h_deg: " + fmt_real(m.fov_h_deg), "(0, 180) horizontal field of view");
  line(os, "    fov_v_deg: " + fmt_real(m.fov_v_deg), "(0, 180) vertical field of view");
  line(os, "    occlusion_tolerance: " + fmt_real(m.occlusion_tolerance),
       ">= 0 [m] sight line stops short of q");
  line(os, "    gimbal_pitch_min_deg: " + fmt_real(m.gimbal_pitch_min_deg),
       "[-90, 90] below the horizontal");
  line(os, "    gimbal_pitch_max_deg: " + fmt_real(m.gimbal_pitch_max_deg), "[min, 90]");
}

}  // namespace

std::string to_yaml(const ScenarioConfig& c) {
  std::ostringstream os;
  line(os, "# uavinspect scenario. Schema: docs/config.md. Units: metres, seconds.");
  line(os, "region:", "Q, an axis-aligned box [m] (Section VI-A)");
  line(os, "  min: " + fmt(c.region.lo));
  line(os, "  max: " + fmt(c.region.hi));
  line(os, "object:", "exactly one of builtin / mesh / point_cloud");
  switch (c.object.kind) {
    case ObjectKind::kBuiltin:
      line(os, "  builtin: " + c.object.builtin, "156 x 78 x 26 m box, 132 targets");
      line(os, "  # mesh: path/to/file.obj", "OFF/OBJ/PLY/STL, relative to this file");
      line(os, "  # point_cloud: path/to/file.xyz", "XYZ or PLY");
      break;
    case ObjectKind::kMesh:
      line(os, "  mesh: " + quoted(c.object.file.string()),
           "OFF/OBJ/PLY/STL, relative to this file");
      break;
    case ObjectKind::kPointCloud:
      line(os, "  point_cloud: " + quoted(c.object.file.string()),
           "XYZ or PLY, relative to this file");
      break;
  }
  line(os, "  scale: " + fmt_real(c.object.scale), "> 0, about the origin");
  line(os, "  offset: " + fmt(c.object.offset), "[m], added after scale and centring");
  line(os, "  center_in_region: " + yes_no(c.object.center_in_region),
       "x-y centre to Q's centre, base on Q's floor");
  line(os, "  max_points: " + std::to_string(c.object.max_points),
       "point clouds: subsample beyond this");
  object_frame_lines(os, c.object);
  line(os, "targets:");
  line(os, "  projection_offset: " + fmt_real(c.projection_offset),
       "[m] qbar = q + offset n (Sec. V-B)");
  line(os, "density:", "eq. (12)");
  line(os, "  alpha: " + fmt_real(c.alpha), "> 0");
  line(os, "  beta: " + fmt_real(c.beta), "> 0 [1/m^2]");
  line(os, "  exclude_object: " + yes_no(c.exclude_object_from_density),
       "integrate over Q - W (7c)");
  line(os, "inspection:", "eq. (13)");
  line(os, std::string("  rule: ") + to_string(c.inspection_rule),
       "radius | paper-half-square | camera");
  line(os, "  r: " + fmt_real(c.inspection_r), "> 0 [m] (radius) or [m^2] (paper-half-square)");
  camera_lines(os, c.camera);
  line(os, "control:", "eqs. (15), (18)-(20)");
  line(os, std::string("  law: ") + to_string(c.law),
       "paper-literal | paper-normalised | complete | greedy | centralised-tour");
  line(os, "  kp: " + fmt_real(c.kp), "> 0");
  line(os, "  kd: " + fmt_real(c.kd), "> 0");
  line(os, "  mu_o: " + fmt_real(c.mu_o), ">= 0, eq. (19)");
  line(os, "  d_o: " + fmt_real(c.d_o), "> 0 [m], eqs. (19)-(20)");
  line(os, "limits:");
  line(os, "  v_max: " + fmt_real(c.v_max), "> 0 [m/s]");
  line(os, "  a_max: " + fmt_real(c.a_max), "> 0 [m/s^2]");
  line(os, "  clearance_margin: " + fmt_real(c.clearance_margin),
       ">= 0 [m] to the object's surface");
  line(os, "  separation: " + fmt_real(c.separation), ">= 0 [m] between two UAVs");
  line(os, "  yaw_rate_max: " + fmt_real(c.yaw_rate_max_deg), "(0, 3600] [deg/s] autopilot");
  line(os, "complete:", "complete law and its baselines");
  line(os, "  stall_speed: " + fmt_real(c.stall_speed), "> 0 [m/s] stuck: slower than this");
  line(os, "  stall_time: " + fmt_real(c.stall_time), "> 0 [s] ... without progress this long");
  line(os, "  plan_buffer: " + fmt_real(c.plan_buffer), ">= 0 [m] paths: margin + this");
  line(os, "  guard_buffer: " + fmt_real(c.guard_buffer), ">= 0 [m] safety filter floor");
  line(os, "  brake_fraction: " + fmt_real(c.brake_fraction), "(0, 1] of a_max for braking");
  line(os, "  claim_weight: " + fmt_real(c.claim_weight), "[0, 10] empty-cell goal choice");
  line(os, "  replan_period: " + fmt_real(c.replan_period), "> 0 [s]");
  line(os, "exchange:", "positions asked of the peers");
  line(os, std::string("  positions: ") + to_string(c.position_exchange),
       "adaptive-radius | flower");
  line(os, std::string("  filter: ") + to_string(c.exchange_filter),
       "box | balls (the flower rule's reader filter)");
  uav_lines(os, c);
  line(os, "simulation:");
  line(os, "  dt: " + fmt_real(c.dt), "(0, 1] [s]");
  line(os, "  time_limit: " + fmt_real(c.time_limit), "> 0 [s] simulated");
  line(os, "  cost_period: " + fmt_real(c.cost_period),
       "> 0 [s] H of eq. (9) recorded this often (goal-layer laws)");
  return os.str();
}

std::string default_config_yaml() { return to_yaml(default_scenario()); }

}  // namespace uavinspect
