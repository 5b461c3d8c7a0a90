// The sparse planner's giant closed tour: nearest neighbour on the neighbour lists, then 2-opt and
// Or-opt moves that make a list edge.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "tour_parts.hpp"
#include "tour_sparse_parts.hpp"

namespace uavinspect::tour_detail {
namespace {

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

}  // namespace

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

}  // namespace uavinspect::tour_detail
