#pragma once
/// @file tour.hpp The centralised offline tour baseline (comparison only; the default law
/// never uses it): every reachable target split among the N UAVs and ordered, balanced by the
/// longest route. Route-first, cluster-second: one closed tour over all viewpoints (nearest
/// neighbour, then 2-opt and Or-opt), cut into N contiguous chunks assigned to the UAVs by a
/// bottleneck matching, then a min-max local search (relocate a target out of the longest route,
/// 2-opt and Or-opt inside each open route). Distances are shortest paths on the RoutingGraph,
/// so no leg passes through the object. Deterministic. Up to TourOptions::dense_max_targets the
/// searches see every pair (an n x n table); above, the same stages run on neighbour lists (k
/// nearest by path length) with other legs' lengths computed on demand, in about n k log n time
/// and O(n (k + N)) memory.
#include <span>
#include <vector>

#include "uavinspect/planning/routing.hpp"

namespace uavinspect {

struct TourOptions {
  /// Largest number of reachable targets accepted (the sparse planner's memory is about
  /// n (k + N) x 12 bytes plus a cache of the path lengths it queried; docs/algorithm.md).
  std::size_t max_targets = 100000;
  /// Up to this many reachable targets the dense planner runs: an n x n table of path lengths
  /// (4 bytes each, 36 MB at 3000) and local searches over all pairs. Above it, the sparse one:
  /// the `neighbours` nearest targets of each by path length, other legs' lengths computed on
  /// demand, and the same searches restricted to moves that make a neighbour-list edge.
  std::size_t dense_max_targets = 3000;
  std::size_t neighbours = 12;  ///< k of the sparse planner's neighbour lists
  int max_rounds = 200;         ///< bound on improvement rounds of each local search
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
/// options.max_targets targets are reachable or `starts` is empty. TourPlan::lengths are the
/// routing-graph path lengths of the legs (start to first target, then viewpoint to viewpoint).
TourPlan plan_centralised_tours(const RoutingGraph& graph, std::span<const Vec3> starts,
                                const TourOptions& options = {});

}  // namespace uavinspect
