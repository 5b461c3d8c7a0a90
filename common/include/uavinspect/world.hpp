#pragma once
/// @file world.hpp Everything a scenario fixes before the first step: Q, the object W, its targets
/// and their projections, the surface-distance structure and the start positions. Built once per
/// process from a ScenarioConfig; shared read-only by every agent core in that process.
#include <memory>
#include <vector>

#include "uavinspect/config.hpp"
#include "uavinspect/object_model.hpp"
#include "uavinspect/progress.hpp"
#include "uavinspect/routing.hpp"
#include "uavinspect/tour.hpp"

namespace uavinspect {

struct World {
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

  /// Loads the object, builds targets and projections, resolves start positions, and the
  /// routing graph (and tour) when the law needs them. Throws InputError for bad input.
  /// `progress` (optional) is told each stage (object, targets, surface index, routing graph's
  /// stages, tour) with its counts; it does not change the result.
  static std::shared_ptr<const World> build(const ScenarioConfig& config,
                                            SetupProgress* progress = nullptr);
};

}  // namespace uavinspect
