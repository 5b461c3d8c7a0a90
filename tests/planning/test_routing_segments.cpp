// The routing graph's segment test (RoutingGraph::sight_clear: clearance by sphere tracing, then
// inside() every 0.5 m) against dense sampling of the distance and the inside test, on a mesh
// with holes (winding-number rule) and on the stand-in (ground parity).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <span>
#include <vector>

#include "mesh_fixtures.hpp"
#include "uavinspect/object/object_model.hpp"
#include "uavinspect/planning/routing.hpp"

namespace uavinspect {
namespace {

struct Dense {
  double min_distance = 1e300;
  bool any_inside = false;
};

// Every 2 mm along a-b: the smallest distance to the surface and whether any sample is inside.
Dense sample(const SurfaceDistance& s, const Vec3& a, const Vec3& b) {
  Dense d;
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.002));
  for (int k = 0; k <= n; ++k) {
    const Vec3 x = a + (static_cast<double>(k) / n) * (b - a);
    d.min_distance = std::min(d.min_distance, s.distance(x));
    d.any_inside = d.any_inside || s.inside(x);
  }
  return d;
}

// Checks sight_clear on random 5-25 m segments in `box`: false whenever dense sampling finds a
// point nearer than the clearance; true whenever every dense sample keeps the clearance plus the
// sphere tracer's 1 cm grazing margin and the 2 mm sampling's 1 mm slack, and none is inside.
void check_segments(const SurfaceMesh& mesh, const Box& region, const Box& box, int count) {
  const SurfaceDistance surface(mesh);
  RoutingOptions opt;
  opt.lattice_spacing = 40.0;  // a coarse graph: only its segment test is used
  const RoutingGraph graph(surface, region, std::span<const Vec3>{}, opt);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double clearance = 3.0;
  int blocked = 0, clear = 0;
  for (int k = 0; k < count; ++k) {
    const Vec3 a = box.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.size());
    const Vec3 dir = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const Vec3 b = a + (5.0 + 20.0 * u(rng)) * dir;
    const bool answer = graph.sight_clear(a, b, clearance);
    const Dense d = sample(surface, a, b);
    if (d.min_distance < clearance) {
      EXPECT_FALSE(answer) << a.transpose() << " -> " << b.transpose();
      ++blocked;
    } else if (d.min_distance > clearance + 0.011 && !d.any_inside) {
      EXPECT_TRUE(answer) << a.transpose() << " -> " << b.transpose();
      ++clear;
    }
  }
  EXPECT_GT(blocked, count / 10);  // both cases occur in numbers
  EXPECT_GT(clear, count / 10);
}

TEST(RoutingTest, SegmentTestAgreesWithDenseSamplingOnAMeshWithHoles) {
  const SurfaceMesh m = test::holey_spheres(30, 50);
  ASSERT_EQ(inside_rule_of(m), InsideRule::kWindingNumber);
  const Box region{Vec3(-30, -30, -30), Vec3(40, 30, 30)};
  check_segments(m, region, Box{Vec3(-16, -14, -14), Vec3(20, 14, 14)}, 300);
}

TEST(RoutingTest, SegmentTestAgreesWithDenseSamplingOnTheStandin) {
  const Box region{};
  const SurfaceMesh m = make_paper_standin(region);
  check_segments(m, region, Box{Vec3(5, 45, 1), Vec3(175, 135, 35)}, 300);
}

}  // namespace
}  // namespace uavinspect
