// The routing graph of the goal-seeking laws (clear of the real surface) and the centralised
// tour baseline's planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "../object/mesh_fixtures.hpp"
#include "test_support.hpp"
#include "uavinspect/planning/complete_law.hpp"
#include "uavinspect/planning/tour.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {
namespace {

ScenarioConfig standin(LawVariant law, double time_limit) {
  return test::paper_scenario(time_limit, law, 0.05);
}

TEST(RoutingGraph, EveryEdgeKeepsItsClearanceAndViewpointsAreWithinReach) {
  const auto world = Scenario::build(standin(LawVariant::kComplete, 1.0));
  const RoutingGraph& g = *world->routing;
  ASSERT_EQ(g.target_count(), 132U);
  EXPECT_EQ(g.unreachable_count(), 0U);
  // Independent check of each edge by dense sampling (0.25 m): distance >= its clearance - 1 cm
  // (the sampling cannot see between samples, the 1-Lipschitz bound gives 0.125 m at most).
  std::size_t edges = 0;
  for (std::size_t v = 0; v < g.node_count(); ++v) {
    const auto adj = g.adjacent(static_cast<int>(v));
    for (const int w : adj) {
      if (w < static_cast<int>(v)) continue;
      ++edges;
      const Vec3 a = g.node(static_cast<int>(v)), b = g.node(w);
      const double need = std::min(g.node_clearance(static_cast<int>(v)), g.node_clearance(w));
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.25)));
      double worst = 1e300;
      for (int k = 0; k <= n; ++k)
        worst = std::min(worst, world->surface->distance(a + (b - a) * (double(k) / n)));
      // Narrow edges keep min_clearance, the others the node clearance.
      EXPECT_GE(worst, std::min(need, g.options().min_clearance) - 0.06) << v << "-" << w;
    }
  }
  EXPECT_EQ(edges, g.edge_count());
  for (std::size_t l = 0; l < g.target_count(); ++l) {
    EXPECT_LE((g.viewpoint(l) - world->projected[l]).norm(),
              g.options().viewpoint_reach_max + 1e-9);
    EXPECT_GE(world->surface->distance(g.viewpoint(l)),
              g.node_clearance(static_cast<int>(l)) - 1e-9);
  }
}

// Each way of having no reachable viewpoint, named: a shell (a 60 m box with a 20 m cavity,
// its inner faces turned inward) in Q = 100 x 100 x 80 m, and four projected targets.
TEST(RoutingGraph, EachUnreachableTargetSaysWhy) {
  SurfaceMesh shell = test::box_mesh({20, 20, 10}, {80, 80, 70});
  SurfaceMesh cavity = test::box_mesh({40, 40, 30}, {60, 60, 50});
  const int off = static_cast<int>(shell.vertices.size());
  shell.vertices.insert(shell.vertices.end(), cavity.vertices.begin(), cavity.vertices.end());
  for (const auto& f : cavity.faces) shell.faces.push_back({f[0] + off, f[2] + off, f[1] + off});
  const SurfaceDistance surface(shell);
  const Box region{{0, 0, 0}, {100, 100, 80}};
  const std::vector<Vec3> projected = {
      {10, 50, 40},   // open space beside the shell: reachable
      {10, 50, -40},  // 40 m under Q's floor: nothing within reach
      {30, 50, 40},   // in the shell's wall, 10 m deep: no point within reach keeps clearance
      {50, 50, 40},   // in the middle of the cavity: feasible, but shut in
  };
  const RoutingGraph g(surface, region, projected, RoutingOptions{});
  ASSERT_EQ(g.target_count(), 4u);
  EXPECT_TRUE(g.reachable(0));
  EXPECT_EQ(g.unreachable_reason(0), Unreachable::kNo);
  EXPECT_EQ(g.unreachable_reason(1), Unreachable::kProjectionOutsideQ);
  EXPECT_EQ(g.unreachable_reason(2), Unreachable::kNoClearance);
  EXPECT_EQ(g.unreachable_reason(3), Unreachable::kEnclosed);
  EXPECT_EQ(g.unreachable_count(), 3u);
  EXPECT_EQ(g.enclosed_count(), 1u);
  EXPECT_STREQ(to_string(Unreachable::kProjectionOutsideQ), "projection_outside_q");
  EXPECT_STREQ(to_string(Unreachable::kNo), "");
}

TEST(RoutingGraph, ShortestPathGoesAroundTheStandinNotThroughIt) {
  const auto world = Scenario::build(standin(LawVariant::kComplete, 1.0));
  const RoutingGraph& g = *world->routing;
  // From the middle of the south side to the middle of the north side at mid height: the straight
  // line crosses the 156 x 78 x 26 m box; any clear path goes over the roof or round an end.
  const Vec3 a(90, 30, 10), b(90, 150, 10);
  EXPECT_FALSE(g.sight_clear(a, b, 0.0));
  const ShortestPaths sp = g.from_point(a);
  int best = -1;
  double bd = 1e300;
  for (const int v : g.nodes_near(b, 15.0)) {
    if (sp.dist[static_cast<std::size_t>(v)] < bd) {
      bd = sp.dist[static_cast<std::size_t>(v)];
      best = v;
    }
  }
  ASSERT_GE(best, 0);
  const GraphPath path = sp.path_to(best);
  Vec3 prev = a;
  for (const int v : path.nodes) {
    EXPECT_TRUE(g.sight_clear(prev, g.node(v), g.options().min_clearance - 0.06));
    prev = g.node(v);
  }
  // Over the roof (26 m + 5 m clearance) the path is at least the 120 m straight distance plus
  // the climb: longer than 120 m.
  EXPECT_GT(path.length, 120.0);
}

TEST(RoutingGraph, DistancesToTargetsEqualTheFullDijkstraFromEverySourceInTurn) {
  // distances_to stops once its targets are settled and reuses its state across calls: each
  // answer must be the full search's (from_node), whatever was asked before, also with a target
  // repeated, out of range or unreachable.
  const auto world = Scenario::build(standin(LawVariant::kComplete, 1.0));
  const RoutingGraph& g = *world->routing;
  const int n = static_cast<int>(g.node_count());
  ASSERT_GT(n, 100);
  std::vector<int> targets;
  for (int k = 0; k < 40; ++k) targets.push_back((k * 7919) % n);
  targets.push_back(targets[3]);
  targets.push_back(-1);
  targets.push_back(n + 5);
  int compared = 0;
  for (int k = 0; k < 25; ++k) {
    const int src = (k * 104729 + 11) % n;
    const std::vector<double> near = g.distances_to(src, targets);
    const std::vector<double> full = g.from_node(src);
    ASSERT_EQ(near.size(), targets.size());
    for (std::size_t j = 0; j < targets.size(); ++j) {
      const int t = targets[j];
      const double want = t >= 0 && t < n ? full[static_cast<std::size_t>(t)]
                                          : std::numeric_limits<double>::infinity();
      if (std::isfinite(want)) {
        EXPECT_NEAR(near[j], want, 1e-9 * (1.0 + want)) << "from " << src << " to " << t;
        ++compared;
      } else {
        EXPECT_FALSE(std::isfinite(near[j])) << "from " << src << " to " << t;
      }
    }
  }
  EXPECT_GT(compared, 500);
}

// --- tour planner -------------------------------------------------------------------------------

TEST(OrderOpenPath, PointsOnALineAreVisitedInOrder) {
  // Start at 0, points at 5, 1, 3, 2, 4 (1-D): the best open path visits 1, 2, 3, 4, 5 (length 5).
  const std::vector<double> xs{5, 1, 3, 2, 4};
  const std::size_t m = xs.size();
  std::vector<float> d(m * m);
  std::vector<double> start(m);
  for (std::size_t a = 0; a < m; ++a) {
    start[a] = xs[a];
    for (std::size_t b = 0; b < m; ++b) d[a * m + b] = static_cast<float>(std::abs(xs[a] - xs[b]));
  }
  const std::vector<int> order = order_open_path(d, start, 20);
  std::vector<double> visited;
  for (const int k : order) visited.push_back(xs[static_cast<std::size_t>(k)]);
  EXPECT_EQ(visited, (std::vector<double>{1, 2, 3, 4, 5}));
}

TEST(OrderOpenPath, PointsOnACircleFollowTheCircle) {
  // 12 points on a circle of radius 10, start at the first one's position: the optimal open path
  // walks round the circle, 11 chords of 2 R sin(pi / 12).
  const std::size_t m = 12;
  std::vector<Vec3> pts;
  for (std::size_t k = 0; k < m; ++k) {
    const double a = 2.0 * M_PI * static_cast<double>((k * 5) % m) / m;  // shuffled order
    pts.emplace_back(10 * std::cos(a), 10 * std::sin(a), 0);
  }
  std::vector<float> d(m * m);
  std::vector<double> start(m);
  for (std::size_t a = 0; a < m; ++a) {
    start[a] = (pts[a] - Vec3(10, 0, 0)).norm();
    for (std::size_t b = 0; b < m; ++b) d[a * m + b] = static_cast<float>((pts[a] - pts[b]).norm());
  }
  const std::vector<int> order = order_open_path(d, start, 50);
  double len = start[static_cast<std::size_t>(order[0])];
  for (std::size_t k = 1; k < order.size(); ++k)
    len += d[static_cast<std::size_t>(order[k - 1]) * m + static_cast<std::size_t>(order[k])];
  EXPECT_NEAR(len, 11.0 * 2.0 * 10.0 * std::sin(M_PI / 12.0), 1e-4);
}

TEST(CentralisedTour, EveryReachableTargetIsRoutedOnceAndTheLongestRouteIsBalanced) {
  const auto world = Scenario::build(standin(LawVariant::kCentralisedTour, 1.0));
  ASSERT_TRUE(world->tour);
  const TourPlan& plan = *world->tour;
  ASSERT_EQ(plan.routes.size(), 5U);
  std::vector<int> all;
  for (const auto& r : plan.routes) all.insert(all.end(), r.begin(), r.end());
  std::sort(all.begin(), all.end());
  std::vector<int> expect(132);
  std::iota(expect.begin(), expect.end(), 0);
  EXPECT_EQ(all, expect);
  // Min-max: no route is much shorter than the longest unless moving any target would not help;
  // the plan's longest route beats an even split of the total by at most 25 %.
  const double total = std::accumulate(plan.lengths.begin(), plan.lengths.end(), 0.0);
  EXPECT_LE(plan.longest, 1.25 * total / 5.0);
  EXPECT_EQ(plan.longest, *std::max_element(plan.lengths.begin(), plan.lengths.end()));
}

// --- missions -----------------------------------------------------------------------------------

}  // namespace
}  // namespace uavinspect
