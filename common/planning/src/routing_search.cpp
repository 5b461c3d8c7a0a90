// The routing graph's shortest-path searches (the graph itself is built in routing.cpp): Dijkstra
// from a node, from a free point joined to its visible nodes, and to a few targets only.
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include "uavinspect/planning/routing.hpp"

namespace uavinspect {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

void RoutingGraph::dijkstra(std::vector<double>& dist, std::vector<int>& parent) const {
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (std::size_t v = 0; v < dist.size(); ++v) {
    if (std::isfinite(dist[v])) heap.emplace(dist[v], static_cast<int>(v));
  }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[static_cast<std::size_t>(v)]) continue;
    const auto adj = adjacent(v);
    const auto len = adjacent_lengths(v);
    for (std::size_t e = 0; e < adj.size(); ++e) {
      const double nd = d + len[e];
      const auto w = static_cast<std::size_t>(adj[e]);
      if (nd < dist[w]) {
        dist[w] = nd;
        parent[w] = v;
        heap.emplace(nd, adj[e]);
      }
    }
  }
}

ShortestPaths RoutingGraph::from_point(const Vec3& x) const {
  ShortestPaths sp;
  sp.source = x;
  sp.dist.assign(nodes_.size(), kInf);
  sp.parent.assign(nodes_.size(), -1);
  // The UAV may be nearer the surface than the planning clearance (or nearer Q's boundary than
  // the inset): join with the clearance it has, so that a path exists from wherever it is.
  const double here = surface_->distance(x);
  const double join_clearance = std::min(opt_.clearance, 0.9 * here);
  int joined = 0;
  for (double radius = 4.0 * opt_.lattice_spacing; joined == 0; radius *= 2.0) {
    const std::vector<int> near = nodes_near(x, radius);
    int tried = 0;
    for (const int v : near) {
      if (joined >= 8 || tried >= 32) break;
      ++tried;
      if (sight_clear(x, node(v), join_clearance)) {
        sp.dist[static_cast<std::size_t>(v)] = (node(v) - x).norm();
        ++joined;
      }
    }
    if (joined == 0 && radius > 2.0 * region_.diameter()) {
      // Nothing visible at all (x boxed in): join the nearest valid node straight; the safety
      // filter of the law keeps the UAV clear while it moves.
      if (!near.empty()) {
        sp.dist[static_cast<std::size_t>(near.front())] = (node(near.front()) - x).norm();
      }
      break;
    }
  }
  dijkstra(sp.dist, sp.parent);
  return sp;
}

std::vector<double> RoutingGraph::distances_to(int s, std::span<const int> targets) const {
  std::vector<double> out(targets.size(), kInf);
  const std::size_t n = nodes_.size();
  if (s < 0 || static_cast<std::size_t>(s) >= n || !valid_[static_cast<std::size_t>(s)]) return out;
  // Dense Dijkstra state kept per thread across calls (the complete law runs kCellTour of these
  // per step; hash maps made them a sixth of the step at 10^4 targets, docs/performance.md); only
  // the entries this call touched are reset, so a call costs what it explores.
  struct Scratch {
    std::vector<double> dist;
    std::vector<unsigned char> flags;
    std::vector<std::size_t> touched;
  };
  thread_local Scratch w;
  if (w.dist.size() < n) {
    w.dist.resize(n, kInf);
    w.flags.resize(n, 0);
  }
  constexpr unsigned char kTouched = 1, kWanted = 2, kDone = 4;
  const auto touch = [&](std::size_t v) {
    if ((w.flags[v] & kTouched) == 0) {
      w.flags[v] |= kTouched;
      w.touched.push_back(v);
    }
  };
  std::size_t remaining = 0;
  for (const int t : targets) {
    if (t < 0 || static_cast<std::size_t>(t) >= n) continue;  // never settled: +inf
    const auto u = static_cast<std::size_t>(t);
    touch(u);
    if ((w.flags[u] & kWanted) == 0) {
      w.flags[u] |= kWanted;
      ++remaining;
    }
  }
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  touch(static_cast<std::size_t>(s));
  w.dist[static_cast<std::size_t>(s)] = 0.0;
  heap.emplace(0.0, s);
  while (!heap.empty() && remaining > 0) {
    const auto [d, v] = heap.top();
    heap.pop();
    const auto u = static_cast<std::size_t>(v);
    if ((w.flags[u] & kDone) != 0) continue;
    w.flags[u] |= kDone;  // d == w.dist[u]: the first pop is the smallest push
    if ((w.flags[u] & kWanted) != 0) --remaining;
    const auto adj = adjacent(v);
    const auto len = adjacent_lengths(v);
    for (std::size_t e = 0; e < adj.size(); ++e) {
      const double nd = d + len[e];
      const auto a = static_cast<std::size_t>(adj[e]);
      touch(a);
      if (nd < w.dist[a]) {
        w.dist[a] = nd;
        heap.emplace(nd, adj[e]);
      }
    }
  }
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const int t = targets[k];
    if (t < 0 || static_cast<std::size_t>(t) >= n) continue;
    const auto u = static_cast<std::size_t>(t);
    if ((w.flags[u] & kDone) != 0) out[k] = w.dist[u];
  }
  for (const std::size_t v : w.touched) {
    w.dist[v] = kInf;
    w.flags[v] = 0;
  }
  w.touched.clear();
  return out;
}

std::vector<double> RoutingGraph::from_node(int s) const {
  std::vector<double> dist(nodes_.size(), kInf);
  std::vector<int> parent(nodes_.size(), -1);
  if (s >= 0 && static_cast<std::size_t>(s) < nodes_.size() && valid_[static_cast<std::size_t>(s)])
    dist[static_cast<std::size_t>(s)] = 0.0;
  dijkstra(dist, parent);
  return dist;
}

}  // namespace uavinspect
