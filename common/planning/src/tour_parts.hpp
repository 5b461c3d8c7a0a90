#pragma once
// The pieces of the centralised tour baseline shared by its dense planner (tour.cpp, an n x n
// table) and its sparse one (tour_sparse.cpp, neighbour lists and on-demand path lengths): both
// cost types offer operator()(a, b) (leg a -> b), bound(a, b) (a lower bound of it, exact for the
// dense table) and start(uav, b). Internal to the planning component.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "uavinspect/planning/routing.hpp"

namespace uavinspect::tour_detail {

inline constexpr double kEps = 1e-7;

template <class Costs>
double route_cost(const Costs& t, std::size_t uav, const std::vector<int>& r) {
  if (r.empty()) return 0.0;
  double c = t.start(uav, r.front());
  for (std::size_t k = 1; k < r.size(); ++k) c += t(r[k - 1], r[k]);
  return c;
}

/// A closed tour with the position of each target in it.
struct ClosedTour {
  std::vector<int> tour;
  std::vector<std::size_t> pos;

  void reindex() {
    for (std::size_t k = 0; k < tour.size(); ++k) pos[static_cast<std::size_t>(tour[k])] = k;
  }
  [[nodiscard]] int next(int v) const {
    return tour[(pos[static_cast<std::size_t>(v)] + 1) % tour.size()];
  }
  /// Reverses tour positions i..j (cyclic, inclusive).
  void reverse_cyclic(std::size_t i, std::size_t j) {
    const std::size_t n = tour.size();
    std::size_t len = (j + n - i) % n + 1;
    if (2 * len > n) {  // reversing the complement gives the same cycle, cheaper
      const std::size_t ni = (j + 1) % n, nj = (i + n - 1) % n;
      i = ni;
      j = nj;
      len = n - len;
    }
    for (std::size_t k = 0; k < len / 2; ++k) {
      const std::size_t a = (i + k) % n, b = (j + n - k) % n;
      std::swap(tour[a], tour[b]);
      pos[static_cast<std::size_t>(tour[a])] = a;
      pos[static_cast<std::size_t>(tour[b])] = b;
    }
  }
};

/// 2-opt with neighbour lists on the closed tour, first improvement, up to `rounds` passes.
/// nbr(a): the neighbours of a, nearest first.
template <class Costs, class Neighbours>
void two_opt_closed(const Costs& t, const Neighbours& nbr, ClosedTour& ct, int rounds) {
  const std::size_t n = ct.tour.size();
  const std::vector<int>& tour = ct.tour;
  for (int pass = 0; pass < rounds; ++pass) {
    bool improved = false;
    for (std::size_t i = 0; i < n; ++i) {
      const int a = tour[i];
      const int b = tour[(i + 1) % n];
      for (const int c : nbr(a)) {
        if (t(a, c) >= t(a, b)) break;
        const std::size_t j = ct.pos[static_cast<std::size_t>(c)];
        const int d = tour[(j + 1) % n];
        if (c == b || d == a) continue;
        // The lower bound first: it spares the sparse costs a path query for most pairs.
        if (t(a, c) + t.bound(b, d) - t(a, b) - t(c, d) >= -kEps) continue;
        const double delta = t(a, c) + t(b, d) - t(a, b) - t(c, d);
        if (delta < -kEps) {
          ct.reverse_cyclic((ct.pos[static_cast<std::size_t>(a)] + 1) % n, j);
          improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
}

/// The closed tour cut into `chunks` pieces of about equal arc length from tour position o
/// (prefix[k]: length tour[0] -> tour[k], cyclic; total = prefix[n]).
std::vector<std::vector<int>> cut_tour(const std::vector<int>& tour,
                                       const std::vector<double>& prefix, std::size_t o,
                                       std::size_t chunks);

/// Kuhn's augmenting paths on the bipartite graph {cost <= limit}. Returns the chunk of each UAV
/// (-1 none) when every chunk can be matched, else an empty vector.
std::vector<int> match_under(const std::vector<std::vector<double>>& cost, double limit);

/// The pieces assigned to the UAVs by bottleneck matching (each flown from its start, in the
/// cheaper direction); *span is the longest assigned open path.
template <class Costs>
std::vector<std::vector<int>> assign_pieces(const Costs& t,
                                            const std::vector<std::vector<int>>& pieces,
                                            std::size_t nu, double* span) {
  const std::size_t chunks = pieces.size();
  std::vector<std::vector<double>> cost(nu, std::vector<double>(chunks, 0.0));
  std::vector<std::vector<char>> reversed(nu, std::vector<char>(chunks, 0));
  std::vector<double> inner(chunks, 0.0);  // the same for every UAV
  for (std::size_t k = 0; k < chunks; ++k)
    for (std::size_t m = 1; m < pieces[k].size(); ++m)
      inner[k] += t(pieces[k][m - 1], pieces[k][m]);
  std::vector<double> all;
  for (std::size_t u = 0; u < nu; ++u) {
    for (std::size_t k = 0; k < chunks; ++k) {
      const auto& pc = pieces[k];
      const double fwd = t.start(u, pc.front()) + inner[k];
      const double rev = t.start(u, pc.back()) + inner[k];
      cost[u][k] = std::min(fwd, rev);
      reversed[u][k] = rev < fwd ? 1 : 0;
      all.push_back(cost[u][k]);
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  // Smallest threshold with a perfect matching of the chunks.
  std::size_t lo = 0, hi = all.size() - 1;
  std::vector<int> assign = match_under(cost, all[hi]);
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    std::vector<int> a = match_under(cost, all[mid]);
    if (!a.empty()) {
      hi = mid;
      assign = std::move(a);
    } else {
      lo = mid + 1;
    }
  }
  *span = all[hi];
  std::vector<std::vector<int>> routes(nu);
  for (std::size_t u = 0; u < nu; ++u) {
    if (assign[u] < 0) continue;
    const auto k = static_cast<std::size_t>(assign[u]);
    routes[u] = pieces[k];
    if (reversed[u][k]) std::reverse(routes[u].begin(), routes[u].end());
  }
  return routes;
}

/// Route-first cluster-second: the closed tour cut at up to 400 offsets into min(nu, n) pieces,
/// keeping the assignment with the shortest longest route.
template <class Costs>
std::vector<std::vector<int>> split_tour(const Costs& t, const std::vector<int>& tour,
                                         std::size_t nu) {
  const std::size_t n = tour.size();
  const std::size_t chunks = std::min(nu, n);
  std::vector<double> prefix(n + 1, 0.0);  // prefix[k]: length tour[0] -> tour[k] (cyclic)
  for (std::size_t k = 1; k <= n; ++k) prefix[k] = prefix[k - 1] + t(tour[k - 1], tour[k % n]);
  double best_span = std::numeric_limits<double>::infinity();
  std::vector<std::vector<int>> best_routes(nu);
  const std::size_t samples = std::min<std::size_t>(n, 400);
  for (std::size_t sidx = 0; sidx < samples; ++sidx) {
    const std::size_t o = sidx * n / samples;
    double span = 0.0;
    std::vector<std::vector<int>> routes =
        assign_pieces(t, cut_tour(tour, prefix, o, chunks), nu, &span);
    if (span < best_span - kEps) {
      best_span = span;
      best_routes = std::move(routes);
    }
  }
  return best_routes;
}

/// The sparse planner (tour_sparse.cpp): routes over the routed targets `ids` (local indices
/// into ids, like the dense planner's) and their true path lengths in *lengths.
std::vector<std::vector<int>> plan_sparse(const RoutingGraph& g, const std::vector<int>& ids,
                                          std::span<const Vec3> starts, std::size_t neighbours,
                                          int rounds, std::vector<double>* lengths);

}  // namespace uavinspect::tour_detail
