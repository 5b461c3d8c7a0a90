// Centralised offline tour baseline (docs/algorithm.md, "Baselines"): route-first cluster-second
// with a min-max local search. See tour.hpp.
#include "uavinspect/planning/tour.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "tour_parts.hpp"

namespace uavinspect {
namespace tour_detail {

std::vector<int> match_under(const std::vector<std::vector<double>>& cost, double limit) {
  const std::size_t nu = cost.size();
  const std::size_t nc = nu ? cost[0].size() : 0;
  std::vector<int> chunk_uav(nc, -1);
  std::function<bool(std::size_t, std::vector<char>&)> augment = [&](std::size_t c,
                                                                     std::vector<char>& seen) {
    for (std::size_t u = 0; u < nu; ++u) {
      if (cost[u][c] > limit || seen[u]) continue;
      seen[u] = 1;
      if (chunk_uav[u] < 0 || augment(static_cast<std::size_t>(chunk_uav[u]), seen)) {
        chunk_uav[u] = static_cast<int>(c);
        return true;
      }
    }
    return false;
  };
  // chunk_uav is indexed by UAV here (size nu >= nc).
  chunk_uav.assign(nu, -1);
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<char> seen(nu, 0);
    if (!augment(c, seen)) return {};
  }
  return chunk_uav;
}

std::vector<std::vector<int>> cut_tour(const std::vector<int>& tour,
                                       const std::vector<double>& prefix, std::size_t o,
                                       std::size_t chunks) {
  const std::size_t n = tour.size();
  const double total = prefix[n];
  std::vector<std::vector<int>> pieces(chunks);
  std::size_t c = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t idx = (o + k) % n;
    // Arc position of this target relative to the offset.
    double arc = prefix[idx] - prefix[o];
    if (arc < 0) arc += total;
    const std::size_t remaining_targets = n - k;
    const std::size_t remaining_chunks = chunks - c;
    while (c + 1 < chunks && !pieces[c].empty() &&
           (arc >= total * static_cast<double>(c + 1) / static_cast<double>(chunks) ||
            remaining_targets <= remaining_chunks - 1)) {
      ++c;
    }
    pieces[c].push_back(tour[idx]);
  }
  return pieces;
}

}  // namespace tour_detail

namespace {

using tour_detail::ClosedTour;
using tour_detail::kEps;
using tour_detail::route_cost;
constexpr float kUnreachable = 1e7F;  // [m] stands for "no path" in the table

/// Path lengths between the routed targets and from each start.
struct Table {
  std::size_t n = 0;
  std::vector<float> d;                // n x n
  std::vector<std::vector<double>> s;  // start i -> target
  [[nodiscard]] double operator()(int a, int b) const {
    return d[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)];
  }
  [[nodiscard]] double start(std::size_t i, int b) const {
    return s[i][static_cast<std::size_t>(b)];
  }
  [[nodiscard]] double bound(int a, int b) const { return (*this)(a, b); }  // exact here
};

// ---- open routes with a fixed start ---------------------------------------------------------

/// Cost of the edge into position a (from the start when a == 0).
double in_edge(const Table& t, std::size_t uav, const std::vector<int>& r, std::size_t a, int x) {
  return a == 0 ? t.start(uav, x) : t(r[a - 1], x);
}

/// 2-opt on an open route (segment reversals), first improvement, until none or `rounds` passes.
bool two_opt_open(const Table& t, std::size_t uav, std::vector<int>& r, int rounds) {
  bool any = false;
  const std::size_t m = r.size();
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t a = 0; a + 1 < m; ++a) {
      for (std::size_t b = a + 1; b < m; ++b) {
        const double before = in_edge(t, uav, r, a, r[a]) + (b + 1 < m ? t(r[b], r[b + 1]) : 0.0);
        const double after = in_edge(t, uav, r, a, r[b]) + (b + 1 < m ? t(r[a], r[b + 1]) : 0.0);
        if (after < before - kEps) {
          std::reverse(r.begin() + static_cast<std::ptrdiff_t>(a),
                       r.begin() + static_cast<std::ptrdiff_t>(b) + 1);
          improved = any = true;
        }
      }
    }
    if (!improved) break;
  }
  return any;
}

/// Or-opt on an open route: move a segment of 1-3 targets (either orientation) elsewhere.
bool or_opt_open(const Table& t, std::size_t uav, std::vector<int>& r, int rounds) {
  bool any = false;
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t len = 1; len <= 3; ++len) {
      for (std::size_t a = 0; a + len <= r.size(); ++a) {
        const double base = route_cost(t, uav, r);
        std::vector<int> seg(r.begin() + static_cast<std::ptrdiff_t>(a),
                             r.begin() + static_cast<std::ptrdiff_t>(a + len));
        std::vector<int> rest;
        rest.reserve(r.size() - len);
        rest.insert(rest.end(), r.begin(), r.begin() + static_cast<std::ptrdiff_t>(a));
        rest.insert(rest.end(), r.begin() + static_cast<std::ptrdiff_t>(a + len), r.end());
        const double rest_cost = route_cost(t, uav, rest);
        double best = base - kEps;
        std::size_t best_pos = 0;
        bool best_rev = false, found = false;
        for (std::size_t pos = 0; pos <= rest.size(); ++pos) {
          if (pos == a) continue;  // the same place
          for (const bool rev : {false, true}) {
            const int first = rev ? seg.back() : seg.front();
            const int last = rev ? seg.front() : seg.back();
            double inner = 0.0;
            for (std::size_t k = 1; k < len; ++k) inner += t(seg[k - 1], seg[k]);
            const double into = pos == 0 ? t.start(uav, first) : t(rest[pos - 1], first);
            const double out = pos < rest.size() ? t(last, rest[pos]) : 0.0;
            const double removed = pos == 0
                                       ? (rest.empty() ? 0.0 : t.start(uav, rest[0]))
                                       : (pos < rest.size() ? t(rest[pos - 1], rest[pos]) : 0.0);
            const double c = rest_cost - removed + into + inner + out;
            if (c < best) {
              best = c;
              best_pos = pos;
              best_rev = rev;
              found = true;
            }
          }
        }
        if (found) {
          if (best_rev) std::reverse(seg.begin(), seg.end());
          rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(best_pos), seg.begin(), seg.end());
          r = std::move(rest);
          improved = any = true;
        }
      }
    }
    if (!improved) break;
  }
  return any;
}

void improve_route(const Table& t, std::size_t uav, std::vector<int>& r, int rounds) {
  for (int k = 0; k < rounds; ++k) {
    const bool a = two_opt_open(t, uav, r, rounds);
    const bool b = or_opt_open(t, uav, r, rounds);
    if (!a && !b) break;
  }
}

// ---- the giant closed tour ------------------------------------------------------------------

/// Nearest neighbour from the target nearest to the starts overall.
std::vector<int> nearest_neighbour_tour(const Table& t) {
  const std::size_t n = t.n;
  std::vector<int> tour;
  int first = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t l = 0; l < n; ++l) {
    double s = 0.0;
    for (std::size_t i = 0; i < t.s.size(); ++i) s += t.start(i, static_cast<int>(l));
    if (s < best) {
      best = s;
      first = static_cast<int>(l);
    }
  }
  std::vector<char> used(n, 0);
  tour.push_back(first);
  used[static_cast<std::size_t>(first)] = 1;
  for (std::size_t k = 1; k < n; ++k) {
    const int a = tour.back();
    int next = -1;
    double dn = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n; ++b) {
      if (!used[b] && t(a, static_cast<int>(b)) < dn) {
        dn = t(a, static_cast<int>(b));
        next = static_cast<int>(b);
      }
    }
    used[static_cast<std::size_t>(next)] = 1;
    tour.push_back(next);
  }
  return tour;
}

/// The kn nearest other targets of each target, nearest first (ties by id).
std::vector<std::vector<int>> neighbour_lists(const Table& t, std::size_t kn) {
  const std::size_t n = t.n;
  std::vector<std::vector<int>> nbr(n);
  for (std::size_t a = 0; a < n; ++a) {
    std::vector<int> all;
    all.reserve(n - 1);
    for (std::size_t b = 0; b < n; ++b)
      if (b != a) all.push_back(static_cast<int>(b));
    std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kn), all.end(),
                      [&](int x, int y) {
                        const double dx = t(static_cast<int>(a), x), dy = t(static_cast<int>(a), y);
                        return dx < dy || (dx == dy && x < y);
                      });
    nbr[a].assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(kn));
  }
  return nbr;
}

/// The best place, by the neighbour lists, to put the segment of `len` targets at tour position
/// i back into the rest of the tour: after target *at, reversed or not; false when none gains.
bool best_reinsertion(const Table& t, const std::vector<std::vector<int>>& nbr,
                      const ClosedTour& ct, std::size_t i, std::size_t len,
                      const std::vector<char>& inseg, int* at, bool* reversed) {
  const std::vector<int>& tour = ct.tour;
  const std::size_t n = tour.size();
  const int p = tour[(i + n - 1) % n];
  const int s0 = tour[i], sl = tour[(i + len - 1) % n];
  const int nx = tour[(i + len) % n];
  const double gain = t(p, s0) + t(sl, nx) - t(p, nx);
  double best_c = gain - kEps;
  *at = -1;
  *reversed = false;
  for (const int end : {s0, sl}) {
    for (const int c : nbr[static_cast<std::size_t>(end)]) {
      if (inseg[static_cast<std::size_t>(c)] || c == p) continue;
      const int e = tour[(ct.pos[static_cast<std::size_t>(c)] + 1) % n];
      if (inseg[static_cast<std::size_t>(e)]) continue;
      const double fwd = t(c, s0) + t(sl, e) - t(c, e);
      const double rev = t(c, sl) + t(s0, e) - t(c, e);
      if (fwd < best_c) {
        best_c = fwd;
        *at = c;
        *reversed = false;
      }
      if (rev < best_c) {
        best_c = rev;
        *at = c;
        *reversed = true;
      }
    }
  }
  return *at >= 0;
}

/// Or-opt on the closed tour (segments of 1-3), by rebuilding the array for each move.
void or_opt_closed(const Table& t, const std::vector<std::vector<int>>& nbr, ClosedTour& ct,
                   int rounds) {
  const std::size_t n = ct.tour.size();
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t len = 1; len <= 3 && len + 2 < n; ++len) {
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<char> inseg(n, 0);
        for (std::size_t k = 0; k < len; ++k)
          inseg[static_cast<std::size_t>(ct.tour[(i + k) % n])] = 1;
        int best_at = -1;
        bool best_rev = false;
        if (!best_reinsertion(t, nbr, ct, i, len, inseg, &best_at, &best_rev)) continue;
        std::vector<int> seg;
        for (std::size_t k = 0; k < len; ++k) seg.push_back(ct.tour[(i + k) % n]);
        if (best_rev) std::reverse(seg.begin(), seg.end());
        std::vector<int> rest;
        rest.reserve(n);
        for (std::size_t k = 0; k < n; ++k)
          if (!inseg[static_cast<std::size_t>(ct.tour[k])]) rest.push_back(ct.tour[k]);
        const auto at = std::find(rest.begin(), rest.end(), best_at);
        rest.insert(at + 1, seg.begin(), seg.end());
        ct.tour = std::move(rest);
        ct.reindex();
        improved = true;
      }
    }
    if (!improved) break;
  }
}

std::vector<int> giant_tour(const Table& t, int rounds) {
  const std::size_t n = t.n;
  if (n == 0) return {};
  ClosedTour ct{nearest_neighbour_tour(t), std::vector<std::size_t>(n)};
  if (n < 4) return ct.tour;
  const std::vector<std::vector<int>> nbr = neighbour_lists(t, std::min<std::size_t>(16, n - 1));
  ct.reindex();
  tour_detail::two_opt_closed(
      t, [&](int a) -> const std::vector<int>& { return nbr[static_cast<std::size_t>(a)]; }, ct,
      rounds);
  or_opt_closed(t, nbr, ct, rounds);
  return ct.tour;
}

// ---- bottleneck assignment of chunks to UAVs ------------------------------------------------

/// The path table over the routed targets `ids` and from each start; "no path" is kUnreachable.
Table path_table(const RoutingGraph& g, const std::vector<int>& ids, std::span<const Vec3> starts) {
  const std::size_t nu = starts.size();
  Table t;
  t.n = ids.size();
  t.d.assign(t.n * t.n, kUnreachable);
  for (std::size_t a = 0; a < t.n; ++a) {
    const std::vector<double> dist = g.from_node(ids[a]);
    for (std::size_t b = 0; b < t.n; ++b) {
      const double x = dist[static_cast<std::size_t>(ids[b])];
      if (std::isfinite(x)) t.d[a * t.n + b] = static_cast<float>(x);
    }
  }
  // Symmetrise (float rounding of the two directions).
  for (std::size_t a = 0; a < t.n; ++a)
    for (std::size_t b = a + 1; b < t.n; ++b) {
      const float m = std::min(t.d[a * t.n + b], t.d[b * t.n + a]);
      t.d[a * t.n + b] = t.d[b * t.n + a] = m;
    }
  t.s.resize(nu);
  for (std::size_t i = 0; i < nu; ++i) {
    const ShortestPaths sp = g.from_point(starts[i]);
    t.s[i].resize(t.n);
    for (std::size_t b = 0; b < t.n; ++b) {
      const double x = sp.dist[static_cast<std::size_t>(ids[b])];
      t.s[i][b] = std::isfinite(x) ? x : static_cast<double>(kUnreachable);
    }
  }
  return t;
}

/// Moves the one target out of the longest route into another that shortens the longest of the
/// two most; false when no move does. cost[u]: the length of routes[u], kept up to date.
bool relocate_best(const Table& t, std::vector<std::vector<int>>& routes,
                   std::vector<double>& cost) {
  const std::size_t nu = routes.size();
  const std::size_t L =
      static_cast<std::size_t>(std::max_element(cost.begin(), cost.end()) - cost.begin());
  const double span = cost[L];
  // The largest cost among the routes other than L and k, in O(1): keep the top three.
  std::vector<std::size_t> order(nu);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cost[a] > cost[b] || (cost[a] == cost[b] && a < b);
  });
  const auto max_except = [&](std::size_t a, std::size_t b) {
    for (const std::size_t u : order)
      if (u != a && u != b) return cost[u];
    return 0.0;
  };
  double best_new = span - kEps;
  std::size_t best_p = 0, best_k = 0, best_q = 0;
  bool found = false;
  auto& rl = routes[L];
  for (std::size_t p = 0; p < rl.size(); ++p) {
    const int x = rl[p];
    const double in = p == 0 ? t.start(L, x) : t(rl[p - 1], x);
    const double out = p + 1 < rl.size() ? t(x, rl[p + 1]) : 0.0;
    const double bridge =
        p + 1 < rl.size() ? (p == 0 ? t.start(L, rl[p + 1]) : t(rl[p - 1], rl[p + 1])) : 0.0;
    const double cl = cost[L] - in - out + bridge;
    if (cl >= best_new) continue;
    for (std::size_t k = 0; k < nu; ++k) {
      if (k == L) continue;
      const double rest = std::max(cl, max_except(L, k));
      if (rest >= best_new) continue;
      const auto& rk = routes[k];
      for (std::size_t q = 0; q <= rk.size(); ++q) {
        const double add_in = q == 0 ? t.start(k, x) : t(rk[q - 1], x);
        const double add_out = q < rk.size() ? t(x, rk[q]) : 0.0;
        const double removed =
            q < rk.size() ? (q == 0 ? t.start(k, rk[0]) : t(rk[q - 1], rk[q])) : 0.0;
        const double nm = std::max(rest, cost[k] + add_in + add_out - removed);
        if (nm < best_new) {
          best_new = nm;
          best_p = p;
          best_k = k;
          best_q = q;
          found = true;
        }
      }
    }
  }
  if (!found) return false;
  const int x = rl[best_p];
  rl.erase(rl.begin() + static_cast<std::ptrdiff_t>(best_p));
  auto& rk = routes[best_k];
  rk.insert(rk.begin() + static_cast<std::ptrdiff_t>(best_q), x);
  cost[L] = route_cost(t, L, rl);
  cost[best_k] = route_cost(t, best_k, rk);
  return true;
}

/// Min-max local search: improve each route (2-opt, Or-opt), then move targets out of the
/// longest route into another one while the longest gets shorter; repeat until neither helps.
void min_max_search(const Table& t, std::vector<std::vector<int>>& routes, int rounds) {
  const std::size_t nu = routes.size();
  std::vector<double> cost(nu);
  for (int cycle = 0; cycle < rounds; ++cycle) {
    for (std::size_t u = 0; u < nu; ++u) {
      improve_route(t, u, routes[u], rounds);
      cost[u] = route_cost(t, u, routes[u]);
    }
    int moves = 0;
    while (moves < 50 && relocate_best(t, routes, cost)) ++moves;
    if (moves == 0) break;
  }
}

}  // namespace

std::vector<int> order_open_path(std::span<const float> dist, std::span<const double> start,
                                 int rounds) {
  Table t;
  t.n = start.size();
  if (dist.size() != t.n * t.n) {
    throw std::invalid_argument("order_open_path: dist has " + std::to_string(dist.size()) +
                                " entries, expected " + std::to_string(t.n * t.n));
  }
  t.d.assign(dist.begin(), dist.end());
  t.s.emplace_back(start.begin(), start.end());
  std::vector<int> r;
  std::vector<char> used(t.n, 0);
  // Nearest neighbour from the start.
  int last = -1;
  for (std::size_t k = 0; k < t.n; ++k) {
    int best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < t.n; ++b) {
      if (used[b]) continue;
      const double x = last < 0 ? t.start(0, static_cast<int>(b)) : t(last, static_cast<int>(b));
      if (x < bd) {
        bd = x;
        best = static_cast<int>(b);
      }
    }
    used[static_cast<std::size_t>(best)] = 1;
    r.push_back(best);
    last = best;
  }
  improve_route(t, 0, r, rounds);
  return r;
}

TourPlan plan_centralised_tours(const RoutingGraph& g, std::span<const Vec3> starts,
                                const TourOptions& opt) {
  if (starts.empty()) {
    throw InputError("plan_centralised_tours: uavs: value '0': expected at least one UAV");
  }
  TourPlan plan;
  const std::size_t nu = starts.size();
  std::vector<int> ids;  // routed target ids
  for (std::size_t l = 0; l < g.target_count(); ++l) {
    if (g.reachable(l)) ids.push_back(static_cast<int>(l));
  }
  plan.skipped_unreachable = g.target_count() - ids.size();
  if (ids.size() > opt.max_targets) {
    throw InputError("control.law: value 'centralised-tour': expected at most " +
                     std::to_string(opt.max_targets) +
                     " reachable targets for the centralised tour baseline (its sparse planner "
                     "is measured up to that size); the object has " +
                     std::to_string(ids.size()) +
                     " (use control.law: complete, or a smaller "
                     "object)");
  }
  std::vector<std::vector<int>> routes(nu);
  plan.lengths.assign(nu, 0.0);
  if (ids.size() <= opt.dense_max_targets) {
    const Table t = path_table(g, ids, starts);
    if (t.n > 0) {
      routes = tour_detail::split_tour(t, giant_tour(t, opt.max_rounds), nu);
      min_max_search(t, routes, opt.max_rounds);
    }
    for (std::size_t u = 0; u < nu; ++u) plan.lengths[u] = route_cost(t, u, routes[u]);
  } else {
    routes =
        tour_detail::plan_sparse(g, ids, starts, opt.neighbours, opt.max_rounds, &plan.lengths);
  }
  plan.routes.resize(nu);
  for (std::size_t u = 0; u < nu; ++u) {
    for (const int x : routes[u]) plan.routes[u].push_back(ids[static_cast<std::size_t>(x)]);
    plan.longest = std::max(plan.longest, plan.lengths[u]);
  }
  return plan;
}

}  // namespace uavinspect
