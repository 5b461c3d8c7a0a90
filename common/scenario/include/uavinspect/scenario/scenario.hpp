#pragma once
/// @file scenario.hpp Everything a scenario fixes before the first step: Q, the object W, its
/// targets and their projections, the surface-distance structure and the start positions. Built
/// once per process from a ScenarioConfig; shared read-only by every agent core in that process.
/// (Called `World` before; renamed so that it does not read as the world simulator.)
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "uavinspect/base/progress.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/object/object_model.hpp"
#include "uavinspect/object/orientation.hpp"
#include "uavinspect/planning/planning_view.hpp"
#include "uavinspect/planning/routing.hpp"
#include "uavinspect/planning/tour.hpp"

namespace uavinspect {

struct Scenario {
  ScenarioConfig config;
  SurfaceMesh mesh;
  MeshReport mesh_report;
  TargetSet targets;
  std::vector<Vec3> projected;  ///< qbar_l, Section V-B
  std::unique_ptr<SurfaceDistance> surface;
  std::vector<Vec3> starts;        ///< one per UAV
  double inspection_radius = 0.0;  ///< eq. (13) as a distance [m]
  /// Routing graph of the goal-seeking laws (complete, greedy, centralised-tour; complete_law.hpp),
  /// built by build() for those laws: static map knowledge every agent derives identically.
  std::shared_ptr<const RoutingGraph> routing;
  /// The centralised-tour baseline's routes (built by build() for that law only).
  std::shared_ptr<const TourPlan> tour;
  /// How the object's pieces were oriented (empty for the built-in object).
  OrientationReport orientation;
  /// The independent check of the target normals against the object itself.
  NormalsCheck normals;
  /// object.reference_mesh (the mesh a scan was taken of), placed as the object, when given:
  /// the recorder measures clearance and "entered object" against it too.
  std::optional<SurfaceMesh> reference_mesh;
  std::unique_ptr<SurfaceDistance> reference;
  std::optional<NormalsCheck> normals_reference;  ///< the check against the reference mesh

  /// Loads the object, builds targets and projections, resolves start positions, and the
  /// routing graph (and tour) when the law needs them. Throws InputError for bad input.
  /// `progress` (optional) is told each stage (object, targets, surface index, routing graph's
  /// stages, tour) with its counts; it does not change the result.
  static std::shared_ptr<const Scenario> build(const ScenarioConfig& config,
                                               SetupProgress* progress = nullptr);

  /// What the goal-seeking laws read of the scenario (planning_view.hpp). Valid while this
  /// Scenario lives.
  [[nodiscard]] PlanningView planning_view() const;
};

/// Builds the object W the config names: the built-in stand-in, a mesh file, or a point cloud
/// reconstructed into a mesh; then applies scale, offset and centring. Errors (missing file,
/// malformed mesh, empty cloud, object not inside Q) are InputError naming the config file, the
/// key (object.mesh, object.point_cloud, ...) and the value.
SurfaceMesh load_object(const ScenarioConfig& config, MeshReport* report = nullptr);

/// load_object's mesh with what else it found: how its pieces were oriented (a point cloud with
/// a piece that cannot be oriented is an InputError naming the pieces), and the reference mesh.
struct LoadedObject {
  SurfaceMesh mesh;
  MeshReport report;
  OrientationReport orientation;
  std::optional<SurfaceMesh> reference;
};
LoadedObject load_placed_object(const ScenarioConfig& config);

/// object.rotate as a matrix (exact at multiples of 90 degrees): `up` turns that axis into +z
/// by a quarter turn about x (y) or y (x), or a half turn about x (-z).
Eigen::Matrix3d object_rotation(const ObjectRotation& rotation);
/// The centralised-tour baseline plans over at most `limit` reachable targets: InputError
/// "FILE: control.law: value 'centralised-tour': expected at most ..." with advice for the
/// object's kind otherwise. Scenario::build checks it before planning the tour.
void check_tour_size(const ScenarioConfig& config, std::size_t reachable, std::size_t limit);

/// The start positions: the explicit list, checked, or a seeded random placement (deterministic
/// for a seed, platform-independent). Every start must be inside Q, outside W, at least
/// clearance_margin from the surface and start.min_separation from the others; InputError names
/// the key (uavs.start[i]) and the value otherwise.
std::vector<Vec3> resolve_start_positions(const ScenarioConfig& config,
                                          const SurfaceDistance& surface);

}  // namespace uavinspect
