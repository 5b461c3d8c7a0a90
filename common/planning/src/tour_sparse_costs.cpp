// The sparse planner's leg costs: neighbour lists by path length, legs from the starts, and the
// other legs on demand (A* on the routing graph, cached).
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

#include "tour_sparse_parts.hpp"

namespace uavinspect::tour_detail {
namespace {

constexpr double kNoPath = 1e7;  // [m] "no path", as in the dense table

}  // namespace

GraphSearch::GraphSearch(const RoutingGraph& g)
    : g_(&g), dist_(g.node_count(), kInf), done_(g.node_count(), 0) {}

template <class Visit>
void GraphSearch::dijkstra(int s, Visit visit) {
  reach(s, 0.0, 0.0);
  while (!heap_.empty()) {
    const auto [d, v] = heap_.top();
    heap_.pop();
    if (done_[static_cast<std::size_t>(v)]) continue;
    done_[static_cast<std::size_t>(v)] = 1;
    if (!visit(v, d)) break;
    relax(v, nullptr);
  }
  reset();
}

double GraphSearch::between(int s, int goal) {
  const Vec3 target = g_->node(goal);
  reach(s, 0.0, (g_->node(s) - target).norm());
  double out = kNoPath;
  while (!heap_.empty()) {
    const int v = heap_.top().second;
    heap_.pop();
    if (done_[static_cast<std::size_t>(v)]) continue;
    done_[static_cast<std::size_t>(v)] = 1;
    if (v == goal) {
      out = dist_[static_cast<std::size_t>(v)];
      break;
    }
    relax(v, &target);
  }
  reset();
  return out;
}

void GraphSearch::reach(int v, double d, double key) {
  if (dist_[static_cast<std::size_t>(v)] == kInf) touched_.push_back(v);
  dist_[static_cast<std::size_t>(v)] = d;
  heap_.emplace(key, v);
}

void GraphSearch::relax(int v, const Vec3* goal) {
  const double d = dist_[static_cast<std::size_t>(v)];
  const auto adj = g_->adjacent(v);
  const auto len = g_->adjacent_lengths(v);
  for (std::size_t e = 0; e < adj.size(); ++e) {
    const double nd = d + len[e];
    if (nd < dist_[static_cast<std::size_t>(adj[e])]) {
      reach(adj[e], nd, goal ? nd + (g_->node(adj[e]) - *goal).norm() : nd);
    }
  }
}

void GraphSearch::reset() {
  for (const int v : touched_) {
    dist_[static_cast<std::size_t>(v)] = kInf;
    done_[static_cast<std::size_t>(v)] = 0;
  }
  touched_.clear();
  heap_ = {};
}

SparseCosts::SparseCosts(const RoutingGraph& g, const std::vector<int>& ids,
                         std::span<const Vec3> starts, std::size_t k)
    : n(ids.size()), g_(&g), ids_(ids), k_(k), search_(g) {
  std::vector<int> local(g.target_count(), -1);
  for (std::size_t a = 0; a < n; ++a) local[static_cast<std::size_t>(ids[a])] = static_cast<int>(a);
  nbr_.assign(n * k_, -1);
  len_.assign(n * k_, 0.0);
  count_.assign(n, 0);
  for (std::size_t a = 0; a < n; ++a) {
    std::size_t found = 0;
    search_.dijkstra(ids[a], [&](int v, double d) {
      const int l =
          static_cast<std::size_t>(v) < local.size() ? local[static_cast<std::size_t>(v)] : -1;
      if (l >= 0 && static_cast<std::size_t>(l) != a) {
        nbr_[a * k_ + found] = l;
        len_[a * k_ + found] = d;
        ++found;
      }
      return found < k_;
    });
    count_[a] = found;
  }
  for (const Vec3& x : starts) {
    const ShortestPaths sp = g.from_point(x);
    std::vector<double>& s = s_.emplace_back(n);
    for (std::size_t b = 0; b < n; ++b) {
      const double d = sp.dist[static_cast<std::size_t>(ids[b])];
      s[b] = std::isfinite(d) ? d : kNoPath;
    }
  }
}

}  // namespace uavinspect::tour_detail
