#pragma once
/// @file config.hpp One YAML schema for a whole scenario (parse and write only). Defaults (the
/// paper's, Section VI) live here and only here. Parsing is strict: unknown keys, wrong types and
/// out-of-range values are InputError with "FILE: KEY: value 'V': expected ...".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "uavinspect/base/variants.hpp"
#include "uavinspect/camera/camera.hpp"
#include "uavinspect/geometry/box.hpp"

namespace uavinspect {

/// Largest team a scenario may have (uavs.count); the wire format carries as many (the IDL's
/// MAX_UAVS, checked where the DDS types are converted).
inline constexpr int kMaxUavs = 256;

enum class ObjectKind { kBuiltin, kMesh, kPointCloud };

/// object.rotate (docs/config.md): the file's frame turned into Q's, about the origin, before
/// scale. Either `up` names the file's axis that points up (it becomes +z), or `axis` and
/// `angle_deg` give a rotation by the right-hand rule.
struct ObjectRotation {
  std::string up;             ///< "x", "-x", "y", "-y", "z", "-z"; empty: axis and angle
  Vec3 axis = Vec3::UnitZ();  ///< not normalised; non-zero
  double angle_deg = 0.0;     ///< [deg]
  [[nodiscard]] bool identity() const { return up.empty() ? angle_deg == 0.0 : up == "z"; }
};

/// object.sensor_side: where the sensor of a scan was, which decides the side of each piece of
/// the reconstruction that faces outward (docs/algorithm.md, "Orientation").
enum class SensorSide {
  kAny,    ///< seen from any direction that does not come through Q's floor
  kAbove,  ///< an airborne scan: seen from above (upward directions only)
};

struct ObjectConfig {
  ObjectKind kind = ObjectKind::kBuiltin;
  std::string builtin = "paper-standin";  ///< only built-in so far
  std::filesystem::path file;             ///< mesh or point cloud (relative to the config file)
  double scale = 1.0;                     ///< applied about the origin, before offset
  Vec3 offset = Vec3::Zero();             ///< [m], applied after scale
  bool center_in_region =
      false;  ///< place the scaled object's x-y centre at Q's centre, base on z=lo
  std::size_t max_points = 20000;             ///< point clouds: subsample before reconstruction
  ObjectRotation rotate;                      ///< applied first, about the origin
  SensorSide sensor_side = SensorSide::kAny;  ///< point clouds: orientation of the pieces
  /// Optional: the mesh a scan was taken of, in the file's frame (transformed as the object):
  /// safety and normals are also measured against it. Empty: none.
  std::filesystem::path reference_mesh;
};

struct StartConfig {
  std::vector<Vec3> positions;  ///< explicit start positions; size must equal uav_count
  bool random = false;          ///< seeded random placement in `random_box` instead
  std::uint64_t seed = 1;
  Box random_box{{0, 0, 0}, {50, 40, 20}};
  double min_separation = 2.0;  ///< [m] between random starts, and to the surface
};

struct ScenarioConfig {
  std::string source = "<built-in default>";  ///< file the config came from, for messages
  Box region;                                 ///< Q
  ObjectConfig object;
  double projection_offset = 12.0;  ///< [m] qbar = q + offset n; default d_o (docs/algorithm.md)
  double alpha = 1.0;               ///< eq. (12)
  double beta = 0.0075;             ///< eq. (12) [1/m^2]
  InspectionRule inspection_rule = InspectionRule::kRadius;
  double inspection_r = 10.0;  ///< r of eq. (13): [m] for kRadius, [m^2] for kPaperHalfSquare
  /// inspection.camera: the camera of the camera rule (and of `uavinspect camera-check`).
  CameraModel camera;
  double kp = 0.32, kd = 0.86;  ///< eq. (15)
  double mu_o = 1000.0;         ///< eq. (19)
  double d_o = 12.0;            ///< eqs. (19)-(20) [m]
  LawVariant law = LawVariant::kComplete;
  bool exclude_object_from_density = false;  ///< integrate over Q - W instead of Q (7c)
  /// exchange.positions: the positions each agent asks its peers for.
  PositionExchange position_exchange = PositionExchange::kAdaptiveRadius;
  /// exchange.filter: the reader's filter under the flower rule (the adaptive radius: a box).
  ExchangeFilter exchange_filter = ExchangeFilter::kBox;
  int uav_count = 5;
  StartConfig start;
  double dt = 0.01;           ///< [s] control and integration step
  double time_limit = 300.0;  ///< [s] simulated
  /// simulation.cost_period: how often the agents of the goal-layer laws (complete, greedy,
  /// centralised-tour) integrate eq. (9)'s cost of their cell for the record, which is all those
  /// laws use the integrals for (plus the centroid when one has no goal, integrated then). The
  /// paper's laws need M_V and C_V every step and record H every step.
  double cost_period = 0.5;  ///< [s]
  // Limits and safety (used by the complete law and checked by the runners).
  double v_max = 15.0;            ///< [m/s]
  double a_max = 10.0;            ///< [m/s^2]
  double clearance_margin = 3.0;  ///< [m] minimum distance to the object's surface
  double separation = 3.0;        ///< [m] minimum distance between two UAVs
  /// [deg/s] limits.yaw_rate_max: the autopilot's yaw-rate limit (PX4's MPC_YAWRAUTO_MAX
  /// default); the UAVs turn only under the camera rule.
  double yaw_rate_max_deg = 45.0;
  // Complete-law parameters (docs/algorithm.md, "The complete law"); the greedy and
  // centralised-tour baselines share them (same tracker and safety filter).
  double stall_speed = 0.5;  ///< [m/s] a UAV slower than this ...
  double stall_time =
      2.0;  ///< [s] ... without 1 m of progress to its goal for this long gives the goal up
  double plan_buffer = 2.0;     ///< [m] routing paths keep clearance_margin + this from the surface
  double guard_buffer = 0.5;    ///< [m] safety-filter floor above clearance_margin and separation
  double brake_fraction = 0.8;  ///< fraction of a_max the tracker's speed profile brakes with
  double claim_weight = 0.5;  ///< empty own cell: weight of the owner's distance in the goal choice
  double replan_period = 0.5;  ///< [s] goal re-choice period (and goal hysteresis)
};

/// The paper's scenario (Section VI): 5 UAVs at the Section VI-B start positions.
ScenarioConfig default_scenario();
/// The embedded default config as YAML text (what `uavinspect-sim --print-default-config` shows).
std::string default_config_yaml();
/// The config as YAML text in the schema of docs/config.md, with unit comments; parse_config()
/// of the result gives back `config` (all fields but `source`). File paths are written as stored.
std::string to_yaml(const ScenarioConfig& config);
/// Parses YAML text; `source` names it in messages. Relative file paths resolve against
/// `base_dir`. Throws InputError.
ScenarioConfig parse_config(const std::string& yaml_text, const std::string& source,
                            const std::filesystem::path& base_dir = {});
/// Reads and parses a YAML file. Throws InputError (also for a missing/unreadable file).
ScenarioConfig load_config(const std::filesystem::path& file);

}  // namespace uavinspect
