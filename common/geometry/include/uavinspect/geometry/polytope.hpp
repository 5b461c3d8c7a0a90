#pragma once
/// @file polytope.hpp Convex polytopes as cut from a box by half-spaces (used for Voronoi cells).
///
/// Representation: a vertex list and faces that index it (boundary representation). Every face is
/// a convex polygon listed counter-clockwise seen from outside, carries its outward plane and the
/// id of what made it. All lengths are in metres.
#include <Eigen/Geometry>  // cross products of Vec3
#include <array>
#include <cstddef>
#include <vector>

#include "uavinspect/geometry/box.hpp"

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
/// Source of a face thinner than the clip tolerance that a generator made (a zero-area contact,
/// see clip()). It is kept so that the boundary stays closed (volume() and tetrahedra() stay
/// exact) but it belongs to no generator.
inline constexpr int kSliverFace = -7;

struct PolytopeFace {
  /// Indices into ConvexPolytope::vertices, counter-clockwise seen from outside.
  std::vector<int> vertices;
  HalfSpace plane;  ///< outward normal
  int source = kBoxFaceXLo;
};

/// A closed convex polytope. An empty polytope has no vertices and no faces.
struct ConvexPolytope {
  std::vector<Vec3> vertices;
  std::vector<PolytopeFace> faces;

  [[nodiscard]] bool empty() const { return faces.empty(); }
  /// Volume [m^3] (divergence theorem over the faces; 0 when empty).
  [[nodiscard]] double volume() const;
  /// Geometric (uniform-density) centroid; the vertex mean for a degenerate polytope, (0, 0, 0)
  /// for an empty one.
  [[nodiscard]] Vec3 centroid() const;
  /// Largest distance between two vertices.
  [[nodiscard]] double diameter() const;
  /// Largest distance from x to a vertex.
  [[nodiscard]] double max_distance_from(const Vec3& x) const;
  /// True when x satisfies every face's half-space within tol.
  [[nodiscard]] bool contains(const Vec3& x, double tol = 1e-9) const;
  /// Ids (>= 0) of the generators that made at least one face (slivers excluded), sorted, unique.
  [[nodiscard]] std::vector<int> neighbour_ids() const;
  /// Tetrahedra (a, b, c, d) covering the polytope exactly (fan from a vertex over the faces).
  /// a is vertices[0]; every tetrahedron is positively oriented, (b-a).((c-a)x(d-a)) >= 0.
  [[nodiscard]] std::vector<std::array<Vec3, 4>> tetrahedra() const;
  /// Area of faces[face] [m^2]. Precondition: face < faces.size().
  [[nodiscard]] double face_area(std::size_t face) const;
};

/// The box as a polytope with its six faces (sources -1..-6). Throws InputError unless
/// box.lo < box.hi in every coordinate (finite).
ConvexPolytope make_box_polytope(const Box& box);

/// P intersected with h; the new face (if any) gets `source`. Robustness rules, tol in metres:
/// - A vertex within tol of the plane is snapped onto it: it is classified as lying on the plane
///   (its coordinates are kept), so repeated cuts through a shared vertex (lattices) stay exact
///   and create no sliver. New vertices (on edges crossing the plane) are projected onto it.
/// - When no vertex is farther than tol outside, P is returned unchanged: a plane that only
///   touches P (at a vertex, along an edge, or over a whole face) makes no face. A face whose
///   every vertex lies on the plane is therefore kept only once, with its old source.
/// - When no vertex is farther than tol inside, the result is empty (at most a zero-volume
///   contact remains).
/// - A face made by a generator (source >= 0, the new one or a clipped old one) that is thinner
///   than tol (2 * area / perimeter < tol) is a zero-area contact: it stays in the boundary but
///   its source becomes kSliverFace, so its generator is not a neighbour through it.
/// Returns an empty polytope when nothing remains. Throws InputError when |h.normal| differs from
/// 1 by more than 1e-6 or tol < 0.
ConvexPolytope clip(const ConvexPolytope& p, const HalfSpace& h, int source, double tol = 1e-9);

/// Outcome of clip_into().
enum class ClipResult {
  kUnchanged,  ///< h does not cut p; `out` was not written
  kClipped,    ///< `out` holds the (non-empty) cut polytope
  kEmpty,      ///< nothing remains; `out` was cleared
};

/// Same as clip(), for repeated cutting without heap churn: writes into `out`, reusing its
/// storage, and skips the copy when nothing changes. Precondition: &out != &p.
ClipResult clip_into(const ConvexPolytope& p, const HalfSpace& h, int source, ConvexPolytope& out,
                     double tol = 1e-9);

}  // namespace uavinspect
