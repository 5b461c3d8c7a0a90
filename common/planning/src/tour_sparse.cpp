// The centralised tour baseline for large n (docs/algorithm.md, "Baselines"): the dense
// planner's algorithm on a sparse candidate structure, so that memory and time grow like
// n k log n instead of n^2.
//
// Candidates: the k nearest other targets of each target BY PATH LENGTH, from a Dijkstra on the
// routing graph that starts at the target's viewpoint and stops once k targets are settled. Not
// the k nearest by straight-line distance (a kd-tree query, then path lengths to those): near the
// object two viewpoints a wall apart are near in space but far by path, and such a list misses
// the target across the corner that is truly next. The path-length list is exact, so its first
// unvisited entry is the true nearest unvisited target of the nearest-neighbour tour; and the
// search costs about the same as the k path lengths the other choice needs anyway.
// Other legs: exact path lengths on demand (A* on the routing graph, cached). The straight-line
// distance between viewpoints is a lower bound of every path (no edge costs less than its
// length) and only prunes moves before a query; it is never a reported length.
//
// In three files: tour_sparse_costs.cpp (the leg costs), tour_sparse_giant.cpp (the giant closed
// tour) and this one (the min-max stage on open routes, and plan_sparse); tour_sparse_parts.hpp
// declares what crosses them.
#include <algorithm>
#include <array>
#include <cstddef>
#include <numeric>
#include <span>
#include <vector>

#include "tour_parts.hpp"
#include "tour_sparse_parts.hpp"

namespace uavinspect::tour_detail {
namespace {

// ---- open routes: the min-max stage ---------------------------------------------------------

/// The route and the position in it of each target.
struct Where {
  std::vector<int> route;
  std::vector<std::size_t> pos;
  void index(std::size_t u, const std::vector<int>& r, std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      route[static_cast<std::size_t>(r[k])] = static_cast<int>(u);
      pos[static_cast<std::size_t>(r[k])] = k;
    }
  }
};

/// One open route (UAV u from its start) with the leg costs into a position.
struct OpenRoute {
  const SparseCosts& t;
  std::size_t u;
  std::vector<int>& r;
  Where& where;
  /// The leg from the target at position k - 1 (the start when k == 0) to y, exact or bound.
  [[nodiscard]] double into(std::size_t k, int y) const {
    return k == 0 ? t.start(u, y) : t(r[k - 1], y);
  }
  [[nodiscard]] double into_bound(std::size_t k, int y) const {
    return k == 0 ? t.start(u, y) : t.bound(r[k - 1], y);
  }
  [[nodiscard]] bool has(int c) const {
    return where.route[static_cast<std::size_t>(c)] == static_cast<int>(u);
  }
  [[nodiscard]] std::size_t at(int c) const { return where.pos[static_cast<std::size_t>(c)]; }
  void reverse(std::size_t from, std::size_t to) {  // positions from..to inclusive
    std::reverse(r.begin() + static_cast<std::ptrdiff_t>(from),
                 r.begin() + static_cast<std::ptrdiff_t>(to) + 1);
    where.index(u, r, from, to + 1);
  }
};

/// The 2-opt moves of an open route that make x, c (at positions lo < hi - 1) adjacent: reverse
/// lo+1..hi (x, c and the old successors joined) or lo..hi-1 (the old predecessors joined).
bool two_opt_pair(OpenRoute& o, std::size_t lo, std::size_t hi) {
  const SparseCosts& t = o.t;
  const std::vector<int>& r = o.r;
  const int a = r[lo], b = r[hi];
  const double ab = t(a, b);
  const bool tail = hi + 1 < r.size();
  double old = t(a, r[lo + 1]) + (tail ? t(b, r[hi + 1]) : 0.0);
  if (ab + (tail ? t.bound(r[lo + 1], r[hi + 1]) : 0.0) < old - kEps &&
      ab + (tail ? t(r[lo + 1], r[hi + 1]) : 0.0) < old - kEps) {
    o.reverse(lo + 1, hi);
    return true;
  }
  old = o.into(lo, a) + t(r[hi - 1], b);
  if (ab + o.into_bound(lo, r[hi - 1]) < old - kEps && ab + o.into(lo, r[hi - 1]) < old - kEps) {
    o.reverse(lo, hi - 1);
    return true;
  }
  return false;
}

bool two_opt_open(OpenRoute& o, int rounds) {
  bool any = false;
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < o.r.size(); ++i) {
      for (const int c : o.t.neighbours(o.r[i])) {
        if (!o.has(c)) continue;
        const std::size_t j = o.at(c), lo = std::min(i, j), hi = std::max(i, j);
        if (hi < lo + 2 || !two_opt_pair(o, lo, hi)) continue;
        improved = any = true;
        break;
      }
    }
    if (!improved) break;
  }
  return any;
}

/// The best gap (insert before position *gap) by the neighbour lists for the segment of `len`
/// targets at position i of an open route, reversed or not; false when no gap gains.
bool best_open_gap(const OpenRoute& o, std::size_t i, std::size_t len, std::size_t* gap,
                   bool* reversed) {
  const SparseCosts& t = o.t;
  const std::vector<int>& r = o.r;
  const std::size_t m = r.size();
  const int s0 = r[i], sl = r[i + len - 1];
  const bool has_next = i + len < m;
  const int nx = has_next ? r[i + len] : -1;
  const double out = has_next ? t(sl, nx) : 0.0;
  if (has_next && o.into(i, s0) + out - o.into_bound(i, nx) <= kEps) return false;
  const double gain = o.into(i, s0) + out - (has_next ? o.into(i, nx) : 0.0);
  double best = gain - kEps;
  bool found = false;
  for (const int end : {s0, sl}) {
    if (len == 1 && end != s0) break;
    for (const int c : t.neighbours(end)) {
      if (!o.has(c)) continue;
      for (const std::size_t g : {o.at(c), o.at(c) + 1}) {
        if (g >= i && g <= i + len) continue;  // inside or next to the segment
        const int nn = g < m ? r[g] : -1;
        const double base = nn >= 0 ? o.into(g, nn) : 0.0;
        for (const bool rev : {false, true}) {
          const int first = rev ? sl : s0, last = rev ? s0 : sl;
          const double lb = o.into_bound(g, first) + (nn >= 0 ? t.bound(last, nn) : 0.0) - base;
          if (lb >= best) continue;
          const double add = o.into(g, first) + (nn >= 0 ? t(last, nn) : 0.0) - base;
          if (add < best) {
            best = add;
            *gap = g;
            *reversed = rev;
            found = true;
          }
        }
      }
    }
  }
  return found;
}

/// Or-opt on an open route: segments of 1-3 moved next to a neighbour of an end (rotations).
bool or_opt_open(OpenRoute& o, int rounds) {
  bool any = false;
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t len = 1; len <= 3; ++len) {
      for (std::size_t i = 0; i + len <= o.r.size(); ++i) {
        std::size_t g = 0;
        bool rev = false;
        if (!best_open_gap(o, i, len, &g, &rev)) continue;
        const auto it = [&](std::size_t k) { return o.r.begin() + static_cast<std::ptrdiff_t>(k); };
        std::size_t from = 0, to = 0, seg = 0;  // the range that moved, the segment's new place
        if (g > i + len) {
          std::rotate(it(i), it(i + len), it(g));
          from = i, to = g, seg = g - len;
        } else {
          std::rotate(it(g), it(i), it(i + len));
          from = g, to = i + len, seg = g;
        }
        if (rev) std::reverse(it(seg), it(seg + len));
        o.where.index(o.u, o.r, from, to);
        improved = any = true;
      }
    }
    if (!improved) break;
  }
  return any;
}

/// Moves one target out of the longest route, next to one of its neighbours in another route
/// (or into an empty route), where that shortens the longest of the two most; as the dense
/// planner's relocate_best with the candidate places taken from the neighbour lists.
class Relocation {
 public:
  Relocation(const SparseCosts& t, std::vector<std::vector<int>>& routes, std::vector<double>& cost,
             Where& where)
      : t_(t), routes_(routes), cost_(cost), where_(where) {}

  bool run() {
    const std::size_t nu = routes_.size();
    L_ = static_cast<std::size_t>(std::max_element(cost_.begin(), cost_.end()) - cost_.begin());
    order_.resize(nu);
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
      return cost_[a] > cost_[b] || (cost_[a] == cost_[b] && a < b);
    });
    std::vector<std::size_t> empty;
    for (std::size_t k = 0; k < nu; ++k)
      if (k != L_ && routes_[k].empty()) empty.push_back(k);
    best_new_ = cost_[L_] - kEps;
    found_ = false;
    const std::vector<int>& rl = routes_[L_];
    for (std::size_t p = 0; p < rl.size(); ++p) {
      if (!removal(p)) continue;
      for (const int c : t_.neighbours(rl[p])) {
        const auto k = static_cast<std::size_t>(where_.route[static_cast<std::size_t>(c)]);
        if (k == L_) continue;
        const std::size_t q = where_.pos[static_cast<std::size_t>(c)];
        consider(p, k, q);
        consider(p, k, q + 1);
      }
      for (const std::size_t k : empty) consider(p, k, 0);
    }
    if (found_) apply();
    return found_;
  }

 private:
  /// The longest route's cost without the target at position p into cl_; false when that
  /// cannot beat the best move so far.
  bool removal(std::size_t p) {
    const std::vector<int>& rl = routes_[L_];
    const int x = rl[p];
    const bool last = p + 1 == rl.size();
    const double in = p == 0 ? t_.start(L_, x) : t_(rl[p - 1], x);
    const double out = last ? 0.0 : t_(x, rl[p + 1]);
    const double lb = last ? 0.0 : (p == 0 ? t_.start(L_, rl[1]) : t_.bound(rl[p - 1], rl[p + 1]));
    if (cost_[L_] - in - out + lb >= best_new_) return false;
    const double bridge = last ? 0.0 : (p == 0 ? t_.start(L_, rl[1]) : t_(rl[p - 1], rl[p + 1]));
    cl_ = cost_[L_] - in - out + bridge;
    return cl_ < best_new_;
  }
  [[nodiscard]] double max_except(std::size_t a, std::size_t b) const {
    for (const std::size_t u : order_)
      if (u != a && u != b) return cost_[u];
    return 0.0;
  }
  /// Target p of the longest route inserted into route k before position q.
  void consider(std::size_t p, std::size_t k, std::size_t q) {
    const double rest = std::max(cl_, max_except(L_, k));
    if (rest >= best_new_) return;
    const int x = routes_[L_][p];
    const std::vector<int>& rk = routes_[k];
    const bool inner = q < rk.size();
    const double removed = inner ? (q == 0 ? t_.start(k, rk[0]) : t_(rk[q - 1], rk[q])) : 0.0;
    const double lb = (q == 0 ? t_.start(k, x) : t_.bound(rk[q - 1], x)) +
                      (inner ? t_.bound(x, rk[q]) : 0.0) - removed;
    if (std::max(rest, cost_[k] + lb) >= best_new_) return;
    const double add = (q == 0 ? t_.start(k, x) : t_(rk[q - 1], x)) + (inner ? t_(x, rk[q]) : 0.0);
    const double nm = std::max(rest, cost_[k] + add - removed);
    if (nm < best_new_) {
      best_new_ = nm;
      best_ = {p, k, q};
      found_ = true;
    }
  }
  void apply() {
    const auto [p, k, q] = best_;
    std::vector<int>& rl = routes_[L_];
    std::vector<int>& rk = routes_[k];
    const int x = rl[p];
    rl.erase(rl.begin() + static_cast<std::ptrdiff_t>(p));
    rk.insert(rk.begin() + static_cast<std::ptrdiff_t>(q), x);
    cost_[L_] = route_cost(t_, L_, rl);
    cost_[k] = route_cost(t_, k, rk);
    where_.index(L_, rl, p, rl.size());
    where_.index(k, rk, q, rk.size());
  }

  const SparseCosts& t_;
  std::vector<std::vector<int>>& routes_;
  std::vector<double>& cost_;
  Where& where_;
  std::size_t L_ = 0;
  std::vector<std::size_t> order_;
  double best_new_ = 0.0, cl_ = 0.0;
  bool found_ = false;
  std::array<std::size_t, 3> best_{};
};

/// As the dense planner's min_max_search, with the moves above.
void min_max_search(const SparseCosts& t, std::vector<std::vector<int>>& routes, int rounds) {
  const std::size_t nu = routes.size();
  Where where{std::vector<int>(t.n, -1), std::vector<std::size_t>(t.n, 0)};
  for (std::size_t u = 0; u < nu; ++u) where.index(u, routes[u], 0, routes[u].size());
  std::vector<double> cost(nu);
  for (int cycle = 0; cycle < rounds; ++cycle) {
    for (std::size_t u = 0; u < nu; ++u) {
      OpenRoute o{t, u, routes[u], where};
      for (int k = 0; k < rounds; ++k) {
        const bool a = two_opt_open(o, rounds);
        const bool b = or_opt_open(o, rounds);
        if (!a && !b) break;
      }
      cost[u] = route_cost(t, u, routes[u]);
    }
    Relocation relocation(t, routes, cost, where);
    int moves = 0;
    while (moves < 50 && relocation.run()) ++moves;
    if (moves == 0) break;
  }
}

}  // namespace

std::vector<std::vector<int>> plan_sparse(const RoutingGraph& g, const std::vector<int>& ids,
                                          std::span<const Vec3> starts, std::size_t neighbours,
                                          int rounds, std::vector<double>* lengths) {
  const std::size_t nu = starts.size();
  const SparseCosts t(g, ids, starts, std::max<std::size_t>(1, neighbours));
  std::vector<std::vector<int>> routes(nu);
  if (t.n > 0) {
    routes = split_tour(t, giant_tour(t, rounds), nu);
    min_max_search(t, routes, rounds);
  }
  lengths->assign(nu, 0.0);
  for (std::size_t u = 0; u < nu; ++u) (*lengths)[u] = route_cost(t, u, routes[u]);
  return routes;
}

}  // namespace uavinspect::tour_detail
