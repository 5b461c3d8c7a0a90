// Distance and inside queries to the object's surface dW (paper Section III-B) with a CGAL AABB
// tree of its triangles; used for clearance checks at every integration step.
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include "uavinspect/object/object_model.hpp"
#include "uavinspect/object/winding_tree.hpp"

namespace uavinspect {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Ray = K::Ray_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// Slightly tilted "upward" ray directions: irrational-looking tilts of about 1e-3 rad make a ray
// through an edge or vertex, or parallel to a vertical face, a measure-zero event; if a ray still
// comes too close to an edge the next one is tried.
constexpr std::array<std::array<double, 2>, 5> kTilts{{{1.4142135623e-3, 1.7320508075e-3},
                                                       {-2.2360679775e-3, 0.8774964387e-3},
                                                       {0.6457513110e-3, -2.6457513110e-3},
                                                       {-1.1180339887e-3, -1.3228756555e-3},
                                                       {3.1622776601e-3, 0.3316624790e-3}}};

enum class Hit { kMiss, kHit, kAmbiguous };

// Moeller-Trumbore ray/triangle test in double, flagging hits within a relative 1e-9 of an edge,
// rays parallel to the triangle, and origins on the triangle (all would make the parity unsafe).
Hit ray_hits(const Vec3& o, const Vec3& d, const Triangle& t) {
  const Vec3 a(t[0].x(), t[0].y(), t[0].z());
  const Vec3 e1 = Vec3(t[1].x(), t[1].y(), t[1].z()) - a;
  const Vec3 e2 = Vec3(t[2].x(), t[2].y(), t[2].z()) - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  constexpr double kEps = 1e-9;
  if (std::abs(det) <= kEps * e1.norm() * e2.norm()) return Hit::kAmbiguous;  // parallel
  const Vec3 s = o - a;
  const double u = s.dot(pv) / det;
  const Vec3 qv = s.cross(e1);
  const double v = d.dot(qv) / det;
  const double w = 1.0 - u - v;
  const double tt = e2.dot(qv) / det;
  const double scale = std::max({e1.norm(), e2.norm(), 1.0});
  if (u < -kEps || v < -kEps || w < -kEps || tt < -kEps * scale) return Hit::kMiss;
  if (u <= kEps || v <= kEps || w <= kEps || tt <= kEps * scale) return Hit::kAmbiguous;
  return Hit::kHit;
}

}  // namespace

struct SurfaceDistance::Impl {
  std::vector<Triangle> triangles;
  Tree tree;
  std::optional<WindingTree> winding;  ///< the winding number (InsideRule::kWindingNumber)
  double zmin = 0.0;
  Box bounds;
  InsideRule rule = InsideRule::kRayParity;
};

SurfaceDistance::SurfaceDistance(const SurfaceMesh& mesh, std::optional<InsideRule> rule)
    : impl_(std::make_unique<Impl>()) {
  if (mesh.faces.empty())
    throw InputError("SurfaceDistance: the mesh has no face; expected a non-empty triangle mesh");
  const auto nv = static_cast<long long>(mesh.vertices.size());
  impl_->triangles.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    std::array<Point, 3> p;
    for (std::size_t k = 0; k < 3; ++k) {
      const int v = mesh.faces[f][k];
      if (v < 0 || v >= nv) {
        std::ostringstream msg;
        msg << "SurfaceDistance: face " << f << " refers to vertex " << v << "; expected an index "
            << "in [0, " << nv << ")";
        throw InputError(msg.str());
      }
      const Vec3& x = mesh.vertices[static_cast<std::size_t>(v)];
      p[k] = Point(x.x(), x.y(), x.z());
    }
    impl_->triangles.emplace_back(p[0], p[1], p[2]);
  }
  impl_->bounds = mesh.bounding_box();
  impl_->zmin = impl_->bounds.lo.z();
  impl_->rule = rule ? *rule : inside_rule_of(mesh);
  impl_->winding.emplace(mesh.vertices, mesh.faces);
  // Build the tree (rebuild) and its distance kd-tree now, so const queries never build lazily.
  impl_->tree.rebuild(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.accelerate_distance_queries();
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

double SurfaceDistance::distance(const Vec3& x) const {
  return std::sqrt(impl_->tree.squared_distance(Point(x.x(), x.y(), x.z())));
}

Vec3 SurfaceDistance::closest_point(const Vec3& x) const {
  const Point c = impl_->tree.closest_point(Point(x.x(), x.y(), x.z()));
  return {c.x(), c.y(), c.z()};
}

InsideRule SurfaceDistance::rule() const { return impl_->rule; }

double SurfaceDistance::winding(const Vec3& x) const { return impl_->winding->winding(x); }

bool SurfaceDistance::segment_meets(const Vec3& a, const Vec3& b) const {
  return impl_->tree.do_intersect(
      K::Segment_3(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z())));
}

bool SurfaceDistance::inside(const Vec3& x) const {
  if (impl_->rule == InsideRule::kWindingNumber) {
    // A mesh with holes away from the ground (a reconstruction): a ray through a hole flips the
    // parity, the winding number only changes near the hole. Below the ground and outside the
    // bounding box is outside.
    if (!impl_->bounds.contains(x, 0.0)) return false;
    return impl_->winding->at_least_half(x);
  }
  // An open mesh standing on the ground bounds a volume together with the plane z = zmin;
  // below that plane is outside. For either kind, a ray going up from x crosses the boundary an
  // odd number of times iff x is inside (the ground plane is never crossed going up). The
  // reference mesh of an airborne scan uses the same parity (kUpwardParity); the scan itself
  // calls inside whatever the upward ray finds covered at all (kCoveredFromAbove).
  if (impl_->rule == InsideRule::kGroundParity && x.z() < impl_->zmin) return false;
  const Point o(x.x(), x.y(), x.z());
  if (impl_->rule == InsideRule::kCoveredFromAbove) {
    // Whether the ray meets a triangle at all is an exact predicate (EPICK): no parity to spoil.
    const Vec3 d = Vec3(kTilts[0][0], kTilts[0][1], 1.0).normalized();
    return impl_->tree.do_intersect(Ray(o, K::Vector_3(d.x(), d.y(), d.z())));
  }
  int votes_inside = 0, votes = 0;
  std::vector<Primitive::Id> candidates;
  for (const auto& tilt : kTilts) {
    const Vec3 d = Vec3(tilt[0], tilt[1], 1.0).normalized();
    candidates.clear();
    impl_->tree.all_intersected_primitives(Ray(o, K::Vector_3(d.x(), d.y(), d.z())),
                                           std::back_inserter(candidates));
    int crossings = 0;
    bool ambiguous = false;
    for (const auto& id : candidates) {
      const Hit h = ray_hits(x, d, *id);
      ambiguous = ambiguous || h == Hit::kAmbiguous;
      crossings += h == Hit::kHit;
    }
    if (!ambiguous) return crossings % 2 == 1;
    ++votes;
    votes_inside += crossings % 2;
  }
  // Every ray grazed an edge (x is on or within ~1e-9 of the surface): majority of the parities.
  return 2 * votes_inside > votes;
}

}  // namespace uavinspect
