#pragma once
/// @file winding_tree.hpp The generalised winding number of a triangle mesh (Jacobson, Kavan and
/// Sorkine-Hornung 2013) by brute force, and the inside test |w| >= 1/2 decided on a bounding
/// volume hierarchy with rigorous far-field error bounds, so that it gives the brute force's
/// answer in about O(log n) per query (docs/algorithm.md, "Fast inside test"). CGAL-free.
#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstddef>
#include <span>
#include <vector>

#include "uavinspect/base/types.hpp"

namespace uavinspect {

/// Signed solid angle [sr] of the triangle (a, b, c) seen from x (Van Oosterom and Strackee's
/// formula 2 atan2(det, den)); positive when x sees the counter-clockwise side's back, i.e. when
/// x is on the inner side of an outward-facing triangle. The one formula that both the brute
/// force and the tree evaluate, so that their per-triangle terms are bit-identical.
double triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& x);

/// Counters of WindingTree::at_least_half (for benchmarks and tests).
struct WindingCounters {
  std::size_t queries = 0;      ///< calls of at_least_half
  std::size_t refinements = 0;  ///< far-field nodes replaced by their children or triangles
  std::size_t brute_force =
      0;  ///< calls decided by the brute-force sum (|w| - 1/2 within rounding)
};

class WindingTree {
 public:
  WindingTree() = default;
  /// Copies the triangles (indices into `vertices`, which the caller has validated) and builds
  /// the hierarchy: median splits of the triangle centroids along the longest axis, leaves of at
  /// most 8 triangles. O(n log n) time, O(n) memory.
  WindingTree(std::span<const Vec3> vertices, std::span<const std::array<int, 3>> faces);

  /// The brute-force generalised winding number at x: the triangles' solid angles summed in input
  /// order, over 4 pi. O(faces).
  [[nodiscard]] double winding(const Vec3& x) const;

  /// Exactly `std::abs(winding(x)) >= 0.5`, decided with far-field bounds. Each node whose
  /// bounding box does not contain x contributes a first-order expansion of its triangles' solid
  /// angles about the box centre c, with the rigorous remainder bound 3 S / rho^4 (S the sum of
  /// int |y - c|^2 dA over its triangles, rho the distance of x from the box); the nodes with the
  /// largest bounds are replaced by their children (leaves by their triangles, exactly) until
  /// the sum is farther from 2 pi than the bounds plus the summation's rounding allowance, and
  /// only when that never happens is the brute-force sum evaluated. Thread-safe.
  [[nodiscard]] bool at_least_half(const Vec3& x) const;

  /// The counters since construction (or reset_counters()).
  [[nodiscard]] WindingCounters counters() const;
  void reset_counters() const;
  [[nodiscard]] std::size_t size() const { return tri_.size(); }

 private:
  struct Node {
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< bounding box of the triangles
    Vec3 centre = Vec3::Zero();                 ///< the box's centre, the expansion point
    Vec3 area = Vec3::Zero();  ///< sum of the triangles' vector areas (normal times area)
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();  ///< sum of vector area (centroid - centre)^T
    double abs_area = 0.0;                             ///< sum of the triangles' areas
    double spread = 0.0;        ///< sum of int_t |y - centre|^2 dA over the triangles
    int left = -1, right = -1;  ///< children; -1 for a leaf
    int first = 0, count = 0;   ///< a leaf's triangles in ordered_
  };
  struct Open;
  struct Walk;
  int build(int first, int count);
  void fill_node(Node& node) const;
  /// Adds the contribution of node `id` at x: by its expansion (pushed on the heap) when x is far
  /// from its box, else exactly (a leaf) or through its children.
  void visit(int id, const Vec3& x, Walk& w) const;
  void add_leaf(const Node& n, const Vec3& x, Walk& w) const;

  std::vector<std::array<Vec3, 3>> tri_;      ///< input order (the brute force)
  std::vector<std::array<Vec3, 3>> ordered_;  ///< tree order (the leaves)
  std::vector<Node> nodes_;
  mutable std::atomic<std::size_t> queries_{0}, refinements_{0}, brute_force_{0};
};

}  // namespace uavinspect
