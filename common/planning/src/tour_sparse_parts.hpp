#pragma once
// What crosses the files of the sparse planner (the design: tour_sparse.cpp): the leg costs
// (tour_sparse_costs.cpp) and the giant closed tour (tour_sparse_giant.cpp). Internal to the
// planning component.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "uavinspect/planning/routing.hpp"

namespace uavinspect::tour_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Shortest paths on the routing graph from one node at a time; the per-node state is kept
/// between searches and only the entries a search touched are reset.
class GraphSearch {
 public:
  explicit GraphSearch(const RoutingGraph& g);

  /// Settles nodes from s in order of path length (ties by node id), calling visit(v, d) for
  /// each until it returns false.
  template <class Visit>
  void dijkstra(int s, Visit visit);  // defined in tour_sparse_costs.cpp, its only user

  /// Path length s -> goal: A* with the straight-line distance to the goal, which no path
  /// undercuts (consistent), so the first time the goal is settled its length is exact.
  double between(int s, int goal);

 private:
  void reach(int v, double d, double key);
  /// Relaxes v's edges; keys are path lengths, plus the distance to *goal when given.
  void relax(int v, const Vec3* goal);
  void reset();

  using Item = std::pair<double, int>;
  const RoutingGraph* g_;
  std::vector<double> dist_;
  std::vector<char> done_;
  std::vector<int> touched_;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap_;
};

/// Leg costs of the sparse planner over the routed targets 0..n-1 (target ids[a], viewpoint node
/// ids[a]): the neighbour lists, the legs from the starts, and the other legs on demand.
class SparseCosts {
 public:
  SparseCosts(const RoutingGraph& g, const std::vector<int>& ids, std::span<const Vec3> starts,
              std::size_t k);

  std::size_t n;
  /// The path length a -> b (the same for b -> a).
  [[nodiscard]] double operator()(int a, int b) const {
    if (a == b) return 0.0;
    const int lo = std::min(a, b), hi = std::max(a, b);
    if (const double d = listed(lo, hi); d >= 0.0) return d;
    if (const double d = listed(hi, lo); d >= 0.0) return d;
    const std::uint64_t key =
        (static_cast<std::uint64_t>(lo) << 32U) | static_cast<std::uint32_t>(hi);
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    const double d =
        search_.between(ids_[static_cast<std::size_t>(lo)], ids_[static_cast<std::size_t>(hi)]);
    cache_.emplace(key, d);
    return d;
  }
  /// A lower bound of operator()(a, b): the straight line between the viewpoints.
  [[nodiscard]] double bound(int a, int b) const { return (point(a) - point(b)).norm(); }
  [[nodiscard]] double start(std::size_t uav, int b) const {
    return s_[uav][static_cast<std::size_t>(b)];
  }
  /// The neighbours of a, nearest first by path length (ties by id).
  [[nodiscard]] std::span<const int> neighbours(int a) const {
    return {nbr_.data() + static_cast<std::size_t>(a) * k_, count_[static_cast<std::size_t>(a)]};
  }
  [[nodiscard]] std::size_t starts() const { return s_.size(); }
  [[nodiscard]] const Vec3& point(int a) const {
    return g_->node(ids_[static_cast<std::size_t>(a)]);
  }

 private:
  /// The path length a -> b when b is in a's list, else -1.
  [[nodiscard]] double listed(int a, int b) const {
    const std::size_t row = static_cast<std::size_t>(a) * k_;
    for (std::size_t j = 0; j < count_[static_cast<std::size_t>(a)]; ++j)
      if (nbr_[row + j] == b) return len_[row + j];
    return -1.0;
  }

  const RoutingGraph* g_;
  std::vector<int> ids_;
  std::size_t k_;
  std::vector<int> nbr_;     // n x k, nearest first
  std::vector<double> len_;  // their path lengths
  std::vector<std::size_t> count_;
  std::vector<std::vector<double>> s_;  // start i -> target
  // A cache (looked up, never iterated: the plan does not depend on its order).
  mutable std::unordered_map<std::uint64_t, double> cache_;
  mutable GraphSearch search_;
};

/// The closed tour through all targets: nearest neighbour, then 2-opt and Or-opt that only make
/// an edge to a list neighbour (at most `rounds` passes each).
std::vector<int> giant_tour(const SparseCosts& t, int rounds);

}  // namespace uavinspect::tour_detail
