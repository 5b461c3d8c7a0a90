#pragma once
/// @file tour.hpp The centralised offline tour baseline (comparison only; the default law
/// never uses it): every reachable target split among the N UAVs and ordered, balanced by the
/// longest route. Route-first, cluster-second: one closed tour over all viewpoints (nearest
/// neighbour, then 2-opt and Or-opt), cut into N contiguous chunks assigned to the UAVs by a
/// bottleneck matching, then a min-max local search (relocate a target out of the longest route,
/// 2-opt and Or-opt inside each open route). Distances are shortest paths on the RoutingGraph,
/// so no leg passes through the object. Deterministic.
#include <span>
#include <vector>

#include "uavinspect/planning/routing.hpp"

namespace uavinspect {

struct TourOptions {
  /// Largest number of reachable targets accepted: the planner keeps an n x n table of path
  /// lengths (4 bytes each), 36 MB at 3000.
  std::size_t max_targets = 3000;
  int max_rounds = 200;  ///< bound on improvement rounds of each local search
};

struct TourPlan {
  /// Per UAV, the target ids in visiting order (open path from the UAV's start).
  std::vector<std::vector<int>> routes;
  std::vector<double> lengths;          ///< [m] planned path length of each route, start included
  double longest = 0.0;                 ///< [m] max of lengths
  std::size_t skipped_unreachable = 0;  ///< targets without a feasible viewpoint (not routed)
};

/// Orders m points for one vehicle as an open path from a fixed start with a free end: nearest
/// neighbour, then 2-opt and Or-opt (at most `rounds` passes each). `dist` is the m x m
/// row-major table of leg costs, `start` the cost from the start to each point. Returns the
/// visiting order (indices 0..m-1). Used by the complete law to order its own cell's targets.
std::vector<int> order_open_path(std::span<const float> dist, std::span<const double> start,
                                 int rounds);

/// Plans the routes for UAVs starting at `starts`. Throws InputError when more than
/// options.max_targets targets are reachable or `starts` is empty.
TourPlan plan_centralised_tours(const RoutingGraph& graph, std::span<const Vec3> starts,
                                const TourOptions& options = {});

}  // namespace uavinspect
