// Tests of the fast inside test (WindingTree::at_least_half): it must give exactly the answer of
// the brute-force winding number |w| >= 1/2 on meshes with holes, for points everywhere, near
// the surface and near the holes' rims, and the analytic answer on a closed sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "mesh_fixtures.hpp"
#include "uavinspect/object/object_model.hpp"
#include "uavinspect/object/winding_tree.hpp"

namespace uavinspect {
namespace {

using test::holey_spheres;
using test::sphere;

struct Agreement {
  int checked = 0, agreed = 0, skipped = 0, inside = 0;
};

// Compares the fast decision with the brute force at each point; a point whose | |w| - 1/2 | is
// below 1e-9 is skipped (there the two sums' rounding may legitimately differ).
Agreement compare(const WindingTree& tree, const std::vector<Vec3>& points) {
  Agreement a;
  for (const Vec3& x : points) {
    const double w = tree.winding(x);
    if (std::abs(std::abs(w) - 0.5) < 1e-9) {
      ++a.skipped;
      continue;
    }
    ++a.checked;
    const bool brute = std::abs(w) >= 0.5;
    a.inside += brute;
    const bool fast = tree.at_least_half(x);
    a.agreed += fast == brute;
    EXPECT_EQ(fast, brute) << "x = " << x.transpose() << ", w = " << w;
  }
  return a;
}

TEST(WindingTreeTest, EqualsTheBruteForceEverywhereOnAMeshWithHoles) {
  const SurfaceMesh m = holey_spheres();
  ASSERT_GT(m.faces.size(), 10000u);
  ASSERT_EQ(inside_rule_of(m), InsideRule::kWindingNumber);
  const WindingTree tree(m.vertices, m.faces);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points;
  // Uniform in a box 20 % larger than the mesh's.
  for (int k = 0; k < 3000; ++k) points.emplace_back(13 * u(rng) + 2, 13 * u(rng), 13 * u(rng));
  // Near the surface (1 mm to 1 m on either side) and near the vertices of the holes' rims.
  std::uniform_int_distribution<std::size_t> pick(0, m.vertices.size() - 1);
  for (int k = 0; k < 3000; ++k) {
    const Vec3& v = m.vertices[pick(rng)];
    const double scale = std::pow(10.0, -3.0 * std::abs(u(rng)));
    points.push_back(v + scale * Vec3(u(rng), u(rng), u(rng)));
  }
  const Agreement a = compare(tree, points);
  EXPECT_EQ(a.agreed, a.checked);
  EXPECT_GT(a.inside, 300);  // both answers occur in numbers
  EXPECT_GT(a.checked - a.inside, 300);
  EXPECT_LE(a.skipped, 3);
  // The far-field bounds decide nearly every query; the brute force is the rare exception.
  EXPECT_LT(tree.counters().brute_force, tree.counters().queries / 100 + 1);
}

TEST(WindingTreeTest, EqualsTheBruteForceOnTheMembraneOfAHole) {
  // Points on the disc spanning the cap hole of the big sphere and just above/below it, where
  // |w| passes through 1/2 and the bounds must be refined the most.
  const SurfaceMesh m = holey_spheres();
  const WindingTree tree(m.vertices, m.faces);
  const double rim_z = 10.0 * std::cos(std::numbers::pi * 6 / 60);
  const double rim_r = 10.0 * std::sin(std::numbers::pi * 6 / 60);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points;
  for (int k = 0; k < 2000; ++k) {
    const double rr = rim_r * std::sqrt(std::abs(u(rng)));
    const double ph = std::numbers::pi * u(rng);
    points.emplace_back(rr * std::cos(ph), rr * std::sin(ph), rim_z + 2.0 * u(rng));
  }
  const Agreement a = compare(tree, points);
  EXPECT_EQ(a.agreed, a.checked);
  EXPECT_GT(a.inside, 100);
  EXPECT_GT(a.checked - a.inside, 100);
}

TEST(WindingTreeTest, ClosedSphereGivesTheAnalyticInside) {
  const SurfaceMesh m = sphere(Vec3(1, 2, 3), 5.0, 40, 64, [](int, int) { return false; });
  const WindingTree tree(m.vertices, m.faces);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  int checked = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 x = Vec3(1, 2, 3) + Vec3(u(rng), u(rng), u(rng));
    const double r = (x - Vec3(1, 2, 3)).norm();
    // The polyhedron lies between radius 5 cos(pi / 40) and 5: skip the shell in between.
    if (r > 4.95 && r < 5.0) continue;
    ++checked;
    EXPECT_EQ(tree.at_least_half(x), r < 5.0) << x.transpose();
  }
  EXPECT_GT(checked, 1900);
  EXPECT_NEAR(tree.winding(Vec3(1, 2, 3)), 1.0, 1e-12);
  EXPECT_NEAR(tree.winding(Vec3(20, 2, 3)), 0.0, 1e-12);
}

TEST(WindingTreeTest, SolidAngleOfATriangleMatchesTheOctantOfASphere) {
  // The triangle (1,0,0), (0,1,0), (0,0,1) seen from the origin covers one octant, 4 pi / 8,
  // positive because the origin is on its inner side (its normal points away from the origin).
  EXPECT_NEAR(triangle_solid_angle(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3::Zero()),
              std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(triangle_solid_angle(Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 1, 0), Vec3::Zero()),
              -std::numbers::pi / 2, 1e-15);
}

}  // namespace
}  // namespace uavinspect
