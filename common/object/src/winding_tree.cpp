// The generalised winding number by brute force and on a hierarchy with rigorous far-field
// bounds (docs/algorithm.md, "Fast inside test").
#include "uavinspect/object/winding_tree.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace uavinspect {

double triangle_solid_angle(const Vec3& a0, const Vec3& b0, const Vec3& c0, const Vec3& x) {
  const Vec3 a = a0 - x;
  const Vec3 b = b0 - x;
  const Vec3 c = c0 - x;
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double det = a.dot(b.cross(c));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(det, den);
}

namespace {

constexpr int kLeafSize = 8;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();
/// A node is taken by its expansion first only when x is at least this many box diagonals away
/// from its box (nearer ones are opened at once: their bounds would be refined anyway).
constexpr double kFar = 1.0;

Vec3 vector_area(const std::array<Vec3, 3>& t) { return 0.5 * (t[1] - t[0]).cross(t[2] - t[0]); }
Vec3 centroid(const std::array<Vec3, 3>& t) { return (t[0] + t[1] + t[2]) / 3.0; }

}  // namespace

/// A far-field node on the heap: its contribution, its error bound, and the bound on the sum of
/// its triangles' |solid angle| (for the rounding allowance).
struct WindingTree::Open {
  double error;
  double value;
  double magnitude;
  int node;
  bool operator<(const Open& o) const { return error < o.error; }
};

/// The state of one query: exact terms so far, the far-field nodes open on a max-heap of their
/// error bounds, and running sums over that heap.
struct WindingTree::Walk {
  std::vector<Open>& heap;
  double exact = 0.0, exact_abs = 0.0;                ///< sum of exact terms and of their |.|
  double approx = 0.0, error = 0.0, magnitude = 0.0;  ///< running sums over the heap
  void resum() {
    approx = error = magnitude = 0.0;
    for (const Open& o : heap) {
      approx += o.value;
      error += o.error;
      magnitude += o.magnitude;
    }
  }
};

WindingTree::WindingTree(std::span<const Vec3> vertices,
                         std::span<const std::array<int, 3>> faces) {
  tri_.reserve(faces.size());
  for (const auto& f : faces) {
    tri_.push_back({vertices[static_cast<std::size_t>(f[0])],
                    vertices[static_cast<std::size_t>(f[1])],
                    vertices[static_cast<std::size_t>(f[2])]});
  }
  ordered_ = tri_;
  if (tri_.empty()) return;
  nodes_.reserve(2 * (tri_.size() / kLeafSize + 1));
  build(0, static_cast<int>(ordered_.size()));
}

int WindingTree::build(int first, int count) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_[static_cast<std::size_t>(id)].first = first;
  nodes_[static_cast<std::size_t>(id)].count = count;
  if (count > kLeafSize) {
    // Median split of the centroids along the longest axis of their bounding box.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int k = first; k < first + count; ++k) {
      const Vec3 g = centroid(ordered_[static_cast<std::size_t>(k)]);
      lo = lo.cwiseMin(g);
      hi = hi.cwiseMax(g);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const auto begin = ordered_.begin() + first;
    std::nth_element(begin, begin + count / 2, begin + count,
                     [axis](const std::array<Vec3, 3>& s, const std::array<Vec3, 3>& t) {
                       return centroid(s)[axis] < centroid(t)[axis];
                     });
    const int left = build(first, count / 2);
    const int right = build(first + count / 2, count - count / 2);
    nodes_[static_cast<std::size_t>(id)].left = left;
    nodes_[static_cast<std::size_t>(id)].right = right;
  }
  fill_node(nodes_[static_cast<std::size_t>(id)]);
  return id;
}

void WindingTree::fill_node(Node& node) const {
  node.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  const auto begin = static_cast<std::size_t>(node.first);
  const auto end = begin + static_cast<std::size_t>(node.count);
  for (std::size_t k = begin; k < end; ++k) {
    for (const Vec3& v : ordered_[k]) {
      node.lo = node.lo.cwiseMin(v);
      node.hi = node.hi.cwiseMax(v);
    }
  }
  node.centre = 0.5 * (node.lo + node.hi);
  for (std::size_t k = begin; k < end; ++k) {
    const auto& t = ordered_[k];
    const Vec3 a = vector_area(t);
    const double area = a.norm();
    node.area += a;
    node.moment += a * (centroid(t) - node.centre).transpose();
    node.abs_area += area;
    // int_t |y - c|^2 dA = area / 12 (sum |p_i|^2 + |sum p_i|^2), p_i = vertex - c.
    const Vec3 p0 = t[0] - node.centre, p1 = t[1] - node.centre, p2 = t[2] - node.centre;
    node.spread +=
        area / 12.0 *
        (p0.squaredNorm() + p1.squaredNorm() + p2.squaredNorm() + (p0 + p1 + p2).squaredNorm());
  }
  // Rounding of the sums above: a relative 1e-12 more keeps the bounds rigorous.
  node.spread *= 1.0 + 1e-12;
  node.abs_area *= 1.0 + 1e-12;
}

double WindingTree::winding(const Vec3& x) const {
  double sum = 0.0;
  for (const auto& t : tri_) sum += triangle_solid_angle(t[0], t[1], t[2], x);
  return sum / (4.0 * std::numbers::pi);
}

void WindingTree::add_leaf(const Node& n, const Vec3& x, Walk& w) const {
  const auto begin = static_cast<std::size_t>(n.first);
  for (std::size_t k = begin; k < begin + static_cast<std::size_t>(n.count); ++k) {
    const auto& t = ordered_[k];
    const double s = triangle_solid_angle(t[0], t[1], t[2], x);
    w.exact += s;
    w.exact_abs += std::abs(s);
  }
}

void WindingTree::visit(int id, const Vec3& x, Walk& w) const {
  const Node& n = nodes_[static_cast<std::size_t>(id)];
  // rho: distance from x to the node's box (the segment from c to any triangle point lies in it).
  const double rho2 = (n.lo - x).cwiseMax(x - n.hi).cwiseMax(0.0).squaredNorm();
  if (rho2 > kFar * kFar * (n.hi - n.lo).squaredNorm()) {
    // First-order expansion of sum_t int_t f(z + d) dA, f(z) = z.n / |z|^3, z = c - x, about
    // d = 0; the remainder is at most 1/2 |d|^2 sup |D^2 f| <= 3 |d|^2 / rho^4 per unit area
    // (D^2 f is a third derivative of 1/|z|, bounded by 3! / |z|^4: Legendre polynomials).
    const Vec3 z = n.centre - x;
    const double r2 = z.squaredNorm();
    const double inv3 = 1.0 / (r2 * std::sqrt(r2));
    const double value =
        (z.dot(n.area) + n.moment.trace()) * inv3 - 3.0 * z.dot(n.moment * z) * inv3 / r2;
    const double err = 3.0 * n.spread / (rho2 * rho2) * (1.0 + 1e-12);
    // n.abs_area / rho2 bounds the sum of |solid angle| of its triangles.
    const double mag = n.abs_area / rho2 + std::abs(value);
    w.approx += value;
    w.error += err;
    w.magnitude += mag;
    w.heap.push_back({err, value, mag, id});
    std::push_heap(w.heap.begin(), w.heap.end());
  } else if (n.left < 0) {
    add_leaf(n, x, w);
  } else {
    visit(n.left, x, w);
    visit(n.right, x, w);
  }
}

bool WindingTree::at_least_half(const Vec3& x) const {
  queries_.fetch_add(1, std::memory_order_relaxed);
  if (nodes_.empty()) return false;
  thread_local std::vector<Open> heap;
  heap.clear();
  Walk w{heap};
  visit(0, x, w);
  const double n = static_cast<double>(tri_.size());
  // Decided when the sum is farther from 2 pi than the bounds plus a rounding allowance: the
  // brute force's recursive sum of n terms is within (n - 1) eps sum |t| of the exact sum of its
  // terms, ours (another order, plus the far-field values) within as much again.
  const auto decided = [&] {
    const double tau =
        4.0 * (n + static_cast<double>(heap.size()) + 8.0) * kEps * (w.exact_abs + w.magnitude) +
        1e-12;
    return std::abs(std::abs(w.exact + w.approx) - kTwoPi) > w.error + tau;
  };
  std::size_t refined = 0;
  bool result = false;
  while (true) {
    // The running sums lose digits when large far-field terms come and go: a decision is
    // confirmed with sums over what is open now.
    if (decided()) {
      w.resum();
      if (decided()) {
        result = std::abs(w.exact + w.approx) >= kTwoPi;
        break;
      }
    }
    if (heap.empty()) {
      brute_force_.fetch_add(1, std::memory_order_relaxed);
      result = std::abs(winding(x)) >= 0.5;
      break;
    }
    std::pop_heap(heap.begin(), heap.end());
    const Open o = heap.back();
    heap.pop_back();
    ++refined;
    w.approx -= o.value;
    w.error -= o.error;
    w.magnitude -= o.magnitude;
    const Node& nd = nodes_[static_cast<std::size_t>(o.node)];
    if (nd.left < 0) {
      add_leaf(nd, x, w);
    } else {
      visit(nd.left, x, w);
      visit(nd.right, x, w);
    }
    if (heap.empty()) w.approx = w.error = w.magnitude = 0.0;
  }
  refinements_.fetch_add(refined, std::memory_order_relaxed);
  return result;
}

WindingCounters WindingTree::counters() const {
  return {queries_.load(std::memory_order_relaxed), refinements_.load(std::memory_order_relaxed),
          brute_force_.load(std::memory_order_relaxed)};
}

void WindingTree::reset_counters() const {
  queries_.store(0, std::memory_order_relaxed);
  refinements_.store(0, std::memory_order_relaxed);
  brute_force_.store(0, std::memory_order_relaxed);
}

}  // namespace uavinspect
