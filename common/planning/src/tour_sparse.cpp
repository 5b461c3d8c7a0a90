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
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tour_parts.hpp"

namespace uavinspect::tour_detail {
namespace {

constexpr double kNoPath = 1e7;  // [m] "no path", as in the dense table
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Shortest paths on the routing graph from one node at a time; the per-node state is kept
/// between searches and only the entries a search touched are reset.
class GraphSearch {
 public:
  explicit GraphSearch(const RoutingGraph& g)
      : g_(&g), dist_(g.node_count(), kInf), done_(g.node_count(), 0) {}

  /// Settles nodes from s in order of path length (ties by node id), calling visit(v, d) for
  /// each until it returns false.
  template <class Visit>
  void dijkstra(int s, Visit visit) {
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

  /// Path length s -> goal: A* with the straight-line distance to the goal, which no path
  /// undercuts (consistent), so the first time the goal is settled its length is exact.
  double between(int s, int goal) {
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

 private:
  void reach(int v, double d, double key) {
    if (dist_[static_cast<std::size_t>(v)] == kInf) touched_.push_back(v);
    dist_[static_cast<std::size_t>(v)] = d;
    heap_.emplace(key, v);
  }
  /// Relaxes v's edges; keys are path lengths, plus the distance to *goal when given.
  void relax(int v, const Vec3* goal) {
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
  void reset() {
    for (const int v : touched_) {
      dist_[static_cast<std::size_t>(v)] = kInf;
      done_[static_cast<std::size_t>(v)] = 0;
    }
    touched_.clear();
    heap_ = {};
  }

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
              std::size_t k)
      : n(ids.size()), g_(&g), ids_(ids), k_(k), search_(g) {
    std::vector<int> local(g.target_count(), -1);
    for (std::size_t a = 0; a < n; ++a)
      local[static_cast<std::size_t>(ids[a])] = static_cast<int>(a);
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

// ---- the giant closed tour ------------------------------------------------------------------

/// The targets not yet visited, in a uniform grid (about two per cell) for the nearest one by
/// straight-line distance.
class PointGrid {
 public:
  explicit PointGrid(const SparseCosts& t) : t_(&t), alive_(t.n) {
    Vec3 lo = t.point(0), hi = t.point(0);
    for (std::size_t a = 0; a < t.n; ++a) {
      lo = lo.cwiseMin(t.point(static_cast<int>(a)));
      hi = hi.cwiseMax(t.point(static_cast<int>(a)));
    }
    const Vec3 size = (hi - lo).cwiseMax(Vec3::Constant(1e-3));
    h_ = std::cbrt(size.prod() * 2.0 / static_cast<double>(t.n));
    h_ = std::max({h_, size.maxCoeff() / 1000.0, 1e-3});
    lo_ = lo;
    for (int d = 0; d < 3; ++d) dims_[d] = static_cast<int>(size[d] / h_) + 1;
    cells_.resize(static_cast<std::size_t>(dims_.prod()));
    for (std::size_t a = 0; a < t.n; ++a)
      cells_[index(cell(t.point(static_cast<int>(a))))].push_back(static_cast<int>(a));
  }
  void erase(int a) {
    auto& c = cells_[index(cell(t_->point(a)))];
    c.erase(std::find(c.begin(), c.end(), a));
    --alive_;
  }
  /// The nearest remaining target to x (ties by id), -1 when none remains.
  [[nodiscard]] int nearest(const Vec3& x) const {
    if (alive_ == 0) return -1;
    const Eigen::Vector3i c = cell(x);
    int best = -1;
    double bd = kInf;
    for (int r = 0; r <= dims_.maxCoeff(); ++r) {
      shell(c, r, [&](const std::vector<int>& ids) {
        for (const int a : ids) {
          const double d = (t_->point(a) - x).norm();
          if (d < bd || (d == bd && a < best)) {
            bd = d;
            best = a;
          }
        }
      });
      if (best >= 0 && bd <= static_cast<double>(r) * h_) break;  // farther rings are farther
    }
    return best;
  }

 private:
  [[nodiscard]] Eigen::Vector3i cell(const Vec3& x) const {
    Eigen::Vector3i c;
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(std::floor((x[d] - lo_[d]) / h_)), 0, dims_[d] - 1);
    return c;
  }
  [[nodiscard]] std::size_t index(const Eigen::Vector3i& c) const {
    return static_cast<std::size_t>((c.z() * dims_.y() + c.y()) * dims_.x() + c.x());
  }
  /// Calls f on the cells at Chebyshev distance r from c.
  template <class F>
  void shell(const Eigen::Vector3i& c, int r, F f) const {
    for (int dz = -r; dz <= r; ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        const bool face = std::abs(dz) == r || std::abs(dy) == r;
        for (int dx = -r; dx <= r; dx += (face || r == 0) ? 1 : 2 * r) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(dx, dy, dz);
          if ((q.array() < 0).any() || (q.array() >= dims_.array()).any()) continue;
          f(cells_[index(q)]);
        }
      }
    }
  }

  const SparseCosts* t_;
  std::size_t alive_;
  Vec3 lo_;
  double h_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
  std::vector<std::vector<int>> cells_;
};

/// Nearest neighbour from the target nearest to the starts overall (as the dense planner): the
/// first unvisited entry of the current target's list, which is the true nearest by path; when
/// the whole list is visited, the nearest unvisited one by straight-line distance.
std::vector<int> nearest_neighbour_tour(const SparseCosts& t) {
  int first = 0;
  double best = kInf;
  for (std::size_t l = 0; l < t.n; ++l) {
    double s = 0.0;
    for (std::size_t i = 0; i < t.starts(); ++i) s += t.start(i, static_cast<int>(l));
    if (s < best) {
      best = s;
      first = static_cast<int>(l);
    }
  }
  PointGrid unvisited(t);
  std::vector<char> used(t.n, 0);
  std::vector<int> tour{first};
  used[static_cast<std::size_t>(first)] = 1;
  unvisited.erase(first);
  while (tour.size() < t.n) {
    const int a = tour.back();
    int next = -1;
    for (const int c : t.neighbours(a)) {
      if (!used[static_cast<std::size_t>(c)]) {
        next = c;
        break;
      }
    }
    if (next < 0) next = unvisited.nearest(t.point(a));
    used[static_cast<std::size_t>(next)] = 1;
    unvisited.erase(next);
    tour.push_back(next);
  }
  return tour;
}

/// The 2-opt move that replaces tour edges (x1, x2) and (y1, y2), both read in one direction
/// (x2 after x1 and y2 after y1, or both before), by (x1, y1) and (x2, y2).
void exchange(ClosedTour& ct, int x1, int x2, int y1, int y2) {
  const auto at = [&](int v) { return ct.pos[static_cast<std::size_t>(v)]; };
  if (ct.next(x1) == x2) {
    ct.reverse_cyclic(at(x2), at(y1));
  } else {
    ct.reverse_cyclic(at(x1), at(y2));
  }
}

/// As the dense planner's best_reinsertion: the best place, by the neighbour lists, for the
/// segment of `len` targets at tour position i (after target *at, reversed or not).
bool best_reinsertion(const SparseCosts& t, const ClosedTour& ct, std::size_t i, std::size_t len,
                      int* at, bool* reversed) {
  const std::vector<int>& tour = ct.tour;
  const std::size_t n = tour.size();
  const int p = tour[(i + n - 1) % n];
  const int s0 = tour[i], sl = tour[(i + len - 1) % n];
  const int nx = tour[(i + len) % n];
  const auto inseg = [&](int v) {
    for (std::size_t k = 0; k < len; ++k)
      if (tour[(i + k) % n] == v) return true;
    return false;
  };
  if (t(p, s0) + t(sl, nx) - t.bound(p, nx) <= kEps) return false;  // no gain possible
  const double gain = t(p, s0) + t(sl, nx) - t(p, nx);
  double best_c = gain - kEps;
  *at = -1;
  for (const int end : {s0, sl}) {
    if (len == 1 && end != s0) break;
    for (const int c : t.neighbours(end)) {
      if (inseg(c) || c == p) continue;
      const int e = ct.next(c);
      if (inseg(e) || e == p) continue;  // e == p: moving p would do; not done here
      const double ce = t(c, e);
      for (const bool rev : {false, true}) {
        const int first = rev ? sl : s0, last = rev ? s0 : sl;
        if (t.bound(c, first) + t.bound(last, e) - ce >= best_c) continue;
        const double c_new = t(c, first) + t(last, e) - ce;
        if (c_new < best_c) {
          best_c = c_new;
          *at = c;
          *reversed = rev;
        }
      }
    }
  }
  return *at >= 0;
}

/// Moves the segment at tour position i (len targets) to after c (reversed or not), by two or
/// three 2-opt moves, each reversing the shorter side of the cycle.
void move_segment(ClosedTour& ct, std::size_t i, std::size_t len, int c, bool reversed) {
  const std::size_t n = ct.tour.size();
  const int p = ct.tour[(i + n - 1) % n];
  const int s0 = ct.tour[i], sl = ct.tour[(i + len - 1) % n];
  const int nx = ct.tour[(i + len) % n];
  const int e = ct.next(c);
  exchange(ct, p, s0, c, e);                             // p c ... nx sl..s0 e
  if (c != nx) exchange(ct, p, c, nx, sl);               // p nx ... c sl..s0 e
  if (!reversed && len > 1) exchange(ct, c, sl, s0, e);  // c s0..sl e
}

/// Or-opt on the closed tour: segments of 1-3 targets moved next to a neighbour of an end.
void or_opt_closed(const SparseCosts& t, ClosedTour& ct, int rounds) {
  const std::size_t n = ct.tour.size();
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t len = 1; len <= 3 && len + 2 < n; ++len) {
      for (std::size_t i = 0; i < n; ++i) {
        int at = -1;
        bool rev = false;
        if (!best_reinsertion(t, ct, i, len, &at, &rev)) continue;
        move_segment(ct, i, len, at, rev);
        improved = true;
      }
    }
    if (!improved) break;
  }
}

std::vector<int> giant_tour(const SparseCosts& t, int rounds) {
  if (t.n == 0) return {};
  ClosedTour ct{nearest_neighbour_tour(t), std::vector<std::size_t>(t.n)};
  if (t.n < 4) return ct.tour;
  ct.reindex();
  two_opt_closed(
      t, [&](int a) { return t.neighbours(a); }, ct, rounds);
  or_opt_closed(t, ct, rounds);
  return ct.tour;
}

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
