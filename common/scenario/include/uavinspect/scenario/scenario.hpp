#pragma once
/// @file scenario.hpp Everything a scenario fixes before the first step: Q, the object W, its targets
/// and their projections, the surface-distance structure and the start positions. Built once per
/// process from a ScenarioConfig; shared read-only by every agent core in that process. (Called
/// `World` before; renamed so that it does not read as the world simulator.)
#include <memory>
#include <vector>

#include "uavinspect/config/config.hpp"
#include "uavinspect/base/progress.hpp"
#include "uavinspect/object/object_model.hpp"
#include "uavinspect/planning/planning_view.hpp"
#include "uavinspect/planning/routing.hpp"
#include "uavinspect/planning/tour.hpp"

namespace uavinspect {

struct Scenario {
  ScenarioConfig config;
  SurfaceMesh mesh;
  MeshReport mesh_report;
  TargetSet targets;
  std::vector<Vec3> projected;        ///< qbar_l, Section V-B
  std::unique_ptr<SurfaceDistance> surface;
  std::vector<Vec3> starts;           ///< one per UAV
  double inspection_radius = 0.0;     ///< eq. (13) as a distance [m]
  /// Routing graph of the goal-seeking laws (complete, greedy, centralised-tour; complete_law.hpp),
  /// built by build() for those laws: static map knowledge every agent derives identically.
  std::shared_ptr<const RoutingGraph> routing;
  /// The centralised-tour baseline's routes (built by build() for that law only).
  std::shared_ptr<const TourPlan> tour;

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
/// The start positions: the explicit list, checked, or a seeded random placement (deterministic
/// for a seed, platform-independent). Every start must be inside Q, outside W, at least
/// clearance_margin from the surface and start.min_separation from the others; InputError names
/// the key (uavs.start[i]) and the value otherwise.
std::vector<Vec3> resolve_start_positions(const ScenarioConfig& config,
                                          const SurfaceDistance& surface);

}  // namespace uavinspect
