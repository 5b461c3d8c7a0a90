#pragma once
/// @file polytope.hpp Convex polytopes as cut from a box by half-spaces (used for Voronoi cells).
#include <vector>

#include "uavinspect/box.hpp"

namespace uavinspect {

/// Half-space {x : normal . x <= offset}; normal has unit length.
struct HalfSpace {
  Vec3 normal;
  double offset = 0.0;
  [[nodiscard]] double signed_distance(const Vec3& x) const { return normal.dot(x) - offset; }
};

/// Source of a face: >= 0 is the id of the generator whose bisector made the face; negative values
/// are the faces of the box Q: -1 x=lo, -2 x=hi, -3 y=lo, -4 y=hi, -5 z=lo, -6 z=hi.
inline constexpr int kBoxFaceXLo = -1;

struct PolytopeFace {
  std::vector<int> vertices;  ///< indices into ConvexPolytope::vertices, counter-clockwise seen from outside
  HalfSpace plane;            ///< outward normal
  int source = kBoxFaceXLo;
};

/// A closed convex polytope. An empty polytope has no vertices and no faces.
struct ConvexPolytope {
  std::vector<Vec3> vertices;
  std::vector<PolytopeFace> faces;

  [[nodiscard]] bool empty() const { return faces.empty(); }
  [[nodiscard]] double volume() const;
  /// Geometric (uniform-density) centroid; the vertex mean for a degenerate polytope.
  [[nodiscard]] Vec3 centroid() const;
  /// Largest distance between two vertices.
  [[nodiscard]] double diameter() const;
  /// Largest distance from x to a vertex.
  [[nodiscard]] double max_distance_from(const Vec3& x) const;
  /// True when x satisfies every face's half-space within tol.
  [[nodiscard]] bool contains(const Vec3& x, double tol = 1e-9) const;
  /// Ids (>= 0) of the generators that made at least one face, sorted, unique.
  [[nodiscard]] std::vector<int> neighbour_ids() const;
  /// Tetrahedra (a, b, c, d) covering the polytope exactly (fan from a vertex over the faces).
  [[nodiscard]] std::vector<std::array<Vec3, 4>> tetrahedra() const;
};

/// The box as a polytope with its six faces (sources -1..-6).
ConvexPolytope make_box_polytope(const Box& box);

/// P intersected with h. Vertices within tol of the plane are snapped onto it so repeated cuts
/// through a shared vertex (lattices) stay exact. A face whose every vertex lies on the plane is
/// kept only once. Returns an empty polytope when nothing remains.
ConvexPolytope clip(const ConvexPolytope& p, const HalfSpace& h, int source, double tol = 1e-9);

}  // namespace uavinspect
