// Tests of the surface queries (SurfaceDistance, CGAL AABB tree): distance and closest point
// against analytic answers, and inside() under each InsideRule (ray parity for closed meshes and
// for the stand-in, open along the ground; the generalised winding number for meshes with holes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "mesh_fixtures.hpp"
#include "uavinspect/object/object_model.hpp"

namespace uavinspect {
namespace {

using test::box_mesh;
using test::tetrahedron;

// Exact distance from x to the boundary of the box [lo, hi].
double box_boundary_distance(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  const Vec3 outside = (lo - x).cwiseMax(x - hi).cwiseMax(Vec3::Zero());
  if (outside.squaredNorm() > 0) return outside.norm();
  return std::min((x - lo).minCoeff(), (hi - x).minCoeff());
}

TEST(SurfaceDistanceTest, StandinDistancesAndInside) {
  const SurfaceMesh m = make_paper_standin(Box{});  // x in [12, 168], y in [51, 129], z in [0, 26]
  const SurfaceDistance sd(m);
  const Vec3 above(91.3, 92.1, 31.0);
  EXPECT_NEAR(sd.distance(above), 5.0, 1e-9);
  EXPECT_LT((sd.closest_point(above) - Vec3(91.3, 92.1, 26.0)).norm(), 1e-9);
  EXPECT_FALSE(sd.inside(above));
  const Vec3 in(160.0, 100.0, 5.0);  // 8 m from the +x wall, 21 from the roof, 29 from +y
  EXPECT_NEAR(sd.distance(in), 8.0, 1e-9);
  EXPECT_LT((sd.closest_point(in) - Vec3(168.0, 100.0, 5.0)).norm(), 1e-9);
  EXPECT_TRUE(sd.inside(in));
  EXPECT_FALSE(sd.inside(Vec3(170.0, 100.0, 5.0)));
  EXPECT_FALSE(sd.inside(Vec3(90.0, 90.0, -1.0)));  // below the ground
  EXPECT_NEAR(sd.distance(Vec3(90.0, 20.0, 10.0)), 31.0, 1e-9);

  // Exhaustive lattice through the roof grid lines and vertices (rays through edges/vertices).
  const Vec3 lo(12, 51, 0), hi(168, 129, 26);
  int checked = 0;
  for (int i = -1; i <= 10; ++i) {
    for (int j = -1; j <= 3; ++j) {
      for (const double z : {0.25, 1.0, 13.0, 25.5, 26.5, 39.0}) {
        const Vec3 x(12.0 + 156.0 / 9.0 * i, 51.0 + 39.0 * j, z);
        const Vec3 p = Vec3(std::clamp(x.x(), 2.0, 178.0), std::clamp(x.y(), 41.0, 139.0), z);
        // Stay off the walls themselves: nudge grid-line points on a wall 0.5 m inwards.
        Vec3 q = p;
        if (std::abs(q.x() - lo.x()) < 1e-9) q.x() += 0.5;
        if (std::abs(q.x() - hi.x()) < 1e-9) q.x() -= 0.5;
        if (std::abs(q.y() - lo.y()) < 1e-9) q.y() += 0.5;
        if (std::abs(q.y() - hi.y()) < 1e-9) q.y() -= 0.5;
        const bool expected = (q.array() > lo.array()).all() && (q.array() < hi.array()).all();
        EXPECT_EQ(sd.inside(q), expected) << q.transpose();
        // Outside (z > 0) the nearest point of the solid box is on a wall or the roof; inside,
        // the nearest of the walls and the roof (there is no bottom face).
        const double d = !expected ? box_boundary_distance(q, lo, hi)
                                   : std::min({q.x() - lo.x(), hi.x() - q.x(), q.y() - lo.y(),
                                               hi.y() - q.y(), hi.z() - q.z()});
        EXPECT_NEAR(sd.distance(q), d, 1e-9) << q.transpose();
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 12 * 5 * 6);

  // A point whose first (tilted) ray meets the roof at the roof vertex (12 + 3 * 156 / 9, 90, 26)
  // within rounding: the edge-graze guard must fall back to another direction.
  const double h = 13.0;
  const Vec3 aimed(12.0 + 3.0 * 156.0 / 9.0 - 1.4142135623e-3 * h, 90.0 - 1.7320508075e-3 * h, h);
  EXPECT_TRUE(sd.inside(aimed));
  EXPECT_FALSE(sd.inside(aimed + Vec3(0, 0, 2 * h)));  // the same column above the roof
}

TEST(SurfaceDistanceTest, ClosedBoxMatchesAnalyticDistanceAndContainment) {
  const Vec3 lo(0, 0, 0), hi(4, 3, 2);
  const SurfaceDistance sd(box_mesh(lo, hi));
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> ux(-2, 6), uy(-2, 5), uz(-2, 4);
  for (int n = 0; n < 2000; ++n) {
    const Vec3 x(ux(rng), uy(rng), uz(rng));
    EXPECT_NEAR(sd.distance(x), box_boundary_distance(x, lo, hi), 1e-9) << x.transpose();
    if (box_boundary_distance(x, lo, hi) > 1e-6) {
      const bool in = (x.array() > lo.array()).all() && (x.array() < hi.array()).all();
      EXPECT_EQ(sd.inside(x), in) << x.transpose();
    }
  }
  // Vertical rays would run through the box's face diagonals.
  EXPECT_TRUE(sd.inside(Vec3(2, 1.5, 1)));
  EXPECT_TRUE(sd.inside(Vec3(1, 1, 1)));
  EXPECT_FALSE(sd.inside(Vec3(0, 0, -1)));
  EXPECT_FALSE(sd.inside(Vec3(4, 3, -1)));
}

// A reconstruction has holes away from the ground. A unit box lifted to z in [1, 2] with its
// bottom face missing, plus a closed tetrahedron on the ground far away (so the holes are not on
// the ground): an upward ray from below the box enters through the hole and crosses the lid
// once, so ray parity would call the point below the box inside. The winding number (the
// analytic value from the solid angle of a unit square seen on its axis from distance d,
// 4 asin(1 / (1 + 4 d^2))) calls it outside and the box's centre inside.
TEST(SurfaceDistanceTest, MeshWithAHoleUsesTheWindingNumberNotTheRayParity) {
  SurfaceMesh m = box_mesh(Vec3(0, 0, 1), Vec3(1, 1, 2));
  // Drop the bottom quad (both of its triangles have every vertex at z = 1).
  std::vector<std::array<int, 3>> kept;
  for (const auto& f : m.faces) {
    bool bottom = true;
    for (int v : f) bottom = bottom && m.vertices[static_cast<std::size_t>(v)].z() == 1.0;
    if (!bottom) kept.push_back(f);
  }
  ASSERT_EQ(kept.size(), 10u);
  m.faces = kept;
  const SurfaceMesh tet = tetrahedron();
  const int base = static_cast<int>(m.vertices.size());
  for (const Vec3& v : tet.vertices)
    m.vertices.push_back(v + Vec3(20, 20, -7.75));  // base at z = 0
  for (auto f : tet.faces) m.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  ASSERT_EQ(inside_rule_of(m), InsideRule::kWindingNumber);
  const SurfaceDistance sd(m);
  EXPECT_EQ(sd.rule(), InsideRule::kWindingNumber);
  auto square_seen_from = [](double d) { return 4.0 * std::asin(1.0 / (1.0 + 4.0 * d * d)); };
  // Below the hole, 0.5 m under it: the five faces subtend what the hole does, w = -Omega / 4 pi.
  const Vec3 below(0.5, 0.5, 0.5);
  EXPECT_NEAR(std::abs(sd.winding(below)), square_seen_from(0.5) / (4 * std::numbers::pi), 1e-3);
  EXPECT_FALSE(sd.inside(below));
  // The centre: w = 1 - (hole seen from 0.5 m) / 4 pi = 5/6.
  const Vec3 centre(0.5, 0.5, 1.5);
  EXPECT_NEAR(std::abs(sd.winding(centre)), 1.0 - square_seen_from(0.5) / (4 * std::numbers::pi),
              1e-3);
  EXPECT_TRUE(sd.inside(centre));
  EXPECT_FALSE(sd.inside(Vec3(0.5, 0.5, 3.0)));  // above the lid
  EXPECT_FALSE(sd.inside(Vec3(3.0, 0.5, 1.5)));  // beside the box
}

// An airborne scan's kind of surface: a ground sheet with a courtyard's four walls standing on it
// (10 x 10 m, 40 m tall, open at the top). From the courtyard's floor the ground and the walls
// fill almost the whole sphere (the top opening subtends 4 asin(25 / 1546) = 0.065 sr), so the
// winding number calls the air there inside; the upward ray leaves through the opening and
// calls it outside, and under the ground inside.
TEST(SurfaceDistanceTest, AirborneScanUsesTheUpwardRayNotTheWindingNumber) {
  SurfaceMesh m;
  const auto quad = [&m](Vec3 a, Vec3 b, Vec3 c, Vec3 d, const Vec3& normal) {
    if ((b - a).cross(c - a).dot(normal) < 0) std::swap(b, d);
    const int k = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, c, d});
    m.faces.push_back({k, k + 1, k + 2});
    m.faces.push_back({k, k + 2, k + 3});
  };
  quad({-100, -100, 0}, {100, -100, 0}, {100, 100, 0}, {-100, 100, 0}, {0, 0, 1});
  quad({-5, -5, 0}, {-5, 5, 0}, {-5, 5, 40}, {-5, -5, 40}, {1, 0, 0});
  quad({5, -5, 0}, {5, 5, 0}, {5, 5, 40}, {5, -5, 40}, {-1, 0, 0});
  quad({-5, -5, 0}, {5, -5, 0}, {5, -5, 40}, {-5, -5, 40}, {0, 1, 0});
  quad({-5, 5, 0}, {5, 5, 0}, {5, 5, 40}, {-5, 5, 40}, {0, -1, 0});
  const Vec3 courtyard(0, 0, 1);
  const SurfaceDistance by_winding(m);
  ASSERT_EQ(by_winding.rule(), InsideRule::kWindingNumber);
  // Every direction but the opening's meets the ground or a wall (those just below the horizon,
  // towards the walls' lowest metre, meet both): |w| >= 1 - opening / 4 pi, well above 1/2.
  const double opening = 4.0 * std::asin(25.0 / (25.0 + 39.0 * 39.0));
  EXPECT_GE(std::abs(by_winding.winding(courtyard)), 1.0 - opening / (4 * std::numbers::pi) - 1e-3);
  EXPECT_TRUE(by_winding.inside(courtyard)) << "the winding number's mistake";
  const SurfaceDistance by_ray(m, InsideRule::kUpwardParity);
  EXPECT_EQ(by_ray.rule(), InsideRule::kUpwardParity);
  EXPECT_FALSE(by_ray.inside(courtyard));
  EXPECT_FALSE(by_ray.inside(Vec3(50, 50, 1)));                     // open ground
  EXPECT_FALSE(by_ray.inside(Vec3(0, 0, 45)));                      // above the walls
  EXPECT_TRUE(by_ray.inside(Vec3(0, 0, -1)));                       // under the courtyard's floor
  EXPECT_TRUE(by_ray.inside(Vec3(50, -30, -2)));                    // under the open ground
  const SurfaceDistance covered(m, InsideRule::kCoveredFromAbove);  // the scan's own rule agrees
  EXPECT_FALSE(covered.inside(courtyard));
  EXPECT_FALSE(covered.inside(Vec3(50, 50, 1)));
  EXPECT_FALSE(covered.inside(Vec3(0, 0, 45)));
  EXPECT_TRUE(covered.inside(Vec3(0, 0, -1)));
  EXPECT_TRUE(covered.inside(Vec3(50, -30, -2)));
}

// What the b9 airborne scan's reconstruction does to some roofs: the roof comes out as a thin slab
// (a lower sheet at 14.3 m facing down, an upper one at 17 m facing up) over the ground, with no
// walls. An upward ray from the building's inside crosses both sheets, so the parity calls it
// air; the scan's rule calls everything under any surface inside, as a sensor above could not
// see it.
TEST(SurfaceDistanceTest, AirborneScanIsSolidUnderARoofReconstructedAsASlab) {
  SurfaceMesh m;
  const auto quad = [&m](double z, double h, double up) {
    const int k = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(),
                      {Vec3(-h, -h, z), Vec3(h, -h, z), Vec3(h, h, z), Vec3(-h, h, z)});
    if (up > 0) {
      m.faces.push_back({k, k + 1, k + 2});
      m.faces.push_back({k, k + 2, k + 3});
    } else {
      m.faces.push_back({k, k + 2, k + 1});
      m.faces.push_back({k, k + 3, k + 2});
    }
  };
  quad(0.0, 60.0, 1.0);    // the ground
  quad(14.3, 10.0, -1.0);  // the slab's underside
  quad(17.0, 10.0, 1.0);   // the roof
  const SurfaceDistance parity(m, InsideRule::kUpwardParity);
  const SurfaceDistance covered(m, InsideRule::kCoveredFromAbove);
  EXPECT_EQ(covered.rule(), InsideRule::kCoveredFromAbove);
  const Vec3 in_the_building(2, -3, 8);
  EXPECT_FALSE(parity.inside(in_the_building)) << "two crossings: the parity's mistake";
  EXPECT_TRUE(covered.inside(in_the_building));
  EXPECT_TRUE(covered.inside(Vec3(9.9, 9.9, 0.5)));  // just under the roof's corner
  EXPECT_TRUE(covered.inside(Vec3(0, 0, 15.5)));     // inside the slab
  EXPECT_FALSE(covered.inside(Vec3(10.1, 0, 8)));    // just beside the building
  EXPECT_FALSE(covered.inside(Vec3(0, 0, 17.5)));    // above the roof
  EXPECT_FALSE(covered.inside(Vec3(30, 30, 1)));     // over open ground
  EXPECT_TRUE(covered.inside(Vec3(30, 30, -1)));     // under the ground
  EXPECT_FALSE(covered.inside(Vec3(80, 0, -1)));     // beyond the scan, nothing above
}

// The stand-in's kind of open mesh (open only along the ground) keeps the ray parity with the
// ground closing it, and a closed mesh keeps the plain parity.
TEST(SurfaceDistanceTest, InsideRuleFollowsWhereTheMeshIsOpen) {
  EXPECT_EQ(inside_rule_of(box_mesh(Vec3(0, 0, 0), Vec3(4, 3, 2))), InsideRule::kRayParity);
  EXPECT_EQ(inside_rule_of(make_paper_standin(Box{})), InsideRule::kGroundParity);
}

TEST(SurfaceDistanceTest, RejectsAnEmptyMeshAndIsMovable) {
  EXPECT_THROW(SurfaceDistance{SurfaceMesh{}}, InputError);
  SurfaceDistance a(tetrahedron());
  SurfaceDistance b = std::move(a);
  EXPECT_NEAR(b.distance(tetrahedron().vertices[0] - Vec3(0, 0, 1)), 1.0, 1e-12);
}

}  // namespace
}  // namespace uavinspect
