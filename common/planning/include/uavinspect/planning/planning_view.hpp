#pragma once
/// @file planning_view.hpp What the goal-seeking laws read of a scenario: the config, the real
/// surface, the projected targets, the start positions, and the routing graph and tour when the
/// scenario built them. A view of references (the scenario owns everything), so that the
/// planning component does not depend on the scenario component that builds its graph.
#include <span>

#include "uavinspect/base/types.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/object/object_model.hpp"

namespace uavinspect {

class RoutingGraph;
struct TourPlan;

struct PlanningView {
  const ScenarioConfig& config;
  const SurfaceDistance& surface;
  std::span<const Vec3> projected;        ///< qbar_l, Section V-B
  std::span<const Vec3> starts;           ///< one per UAV
  double inspection_radius = 0.0;         ///< eq. (13) as a distance [m]
  const RoutingGraph* routing = nullptr;  ///< nullptr: the law builds its own
  const TourPlan* tour = nullptr;         ///< nullptr: centralised-tour plans its own
  std::span<const Vec3> points;           ///< q_l (the camera rule's viewpoints need them)
  std::span<const Vec3> normals;          ///< n_l
};

}  // namespace uavinspect
