// The centralised tour baseline's sparse planner (above TourOptions::dense_max_targets): every
// target once, reported lengths equal to the routing-graph path lengths of the legs (recomputed
// here with RoutingGraph's own Dijkstra), the longest route against a lower bound on a grid, and
// against the dense planner where both run. World: tests/planning/tour_fixtures.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <vector>

#include "tour_fixtures.hpp"
#include "uavinspect/planning/tour.hpp"

namespace uavinspect {
namespace {

/// Path length of a route flown from `start`: the start's Dijkstra to the first viewpoint, then
/// RoutingGraph::distances_to for each leg (not the planner's searches).
double true_length(const RoutingGraph& g, const Vec3& start, const std::vector<int>& route) {
  if (route.empty()) return 0.0;
  double len = g.from_point(start).dist[static_cast<std::size_t>(route.front())];
  for (std::size_t k = 1; k < route.size(); ++k) {
    const int to[] = {route[k]};
    len += g.distances_to(route[k - 1], to)[0];
  }
  return len;
}

/// Every reachable target in exactly one route, and each reported length the true one (1e-9
/// relative: the same edge costs summed along possibly different equal-length paths).
void expect_valid_plan(const test::TourWorld& w, const std::vector<Vec3>& starts,
                       const TourPlan& plan) {
  ASSERT_EQ(plan.routes.size(), starts.size());
  ASSERT_EQ(plan.lengths.size(), starts.size());
  std::vector<int> all;
  for (const auto& r : plan.routes) all.insert(all.end(), r.begin(), r.end());
  std::sort(all.begin(), all.end());
  std::vector<int> expect;
  for (std::size_t l = 0; l < w.graph.target_count(); ++l)
    if (w.graph.reachable(l)) expect.push_back(static_cast<int>(l));
  EXPECT_EQ(all, expect);
  for (std::size_t u = 0; u < starts.size(); ++u) {
    const double truth = true_length(w.graph, starts[u], plan.routes[u]);
    EXPECT_NEAR(plan.lengths[u], truth, 1e-9 * truth) << "route " << u;
  }
  EXPECT_EQ(plan.longest, *std::max_element(plan.lengths.begin(), plan.lengths.end()));
}

// 20,000 targets on the 3 m grid round the box, 5 UAVs: the sparse planner (20,000 > 3000).
// Lower bound: every target is entered once, from another target (at least 3 m away: grid
// points) or from a start, so the routes total at least 3 (n - N) m and the longest at least a
// 1/N share. Measured at 26f1d84: longest / bound = 1.0021; allowed 1.05.
TEST(SparseTour, TwentyThousandGridTargetsEachOnceTrueLengthsAndNearTheLowerBound) {
  const test::TourWorld w(20000);
  ASSERT_EQ(w.projected.size(), 20000U);
  ASSERT_EQ(w.graph.unreachable_count(), 0U);
  const std::vector<Vec3> starts = w.starts(5);
  const TourPlan plan = plan_centralised_tours(w.graph, starts);
  expect_valid_plan(w, starts, plan);
  const double bound = 3.0 * (20000.0 - 5.0) / 5.0;
  std::printf("20000 grid targets, 5 UAVs: longest %.1f m, lower bound %.1f m, ratio %.4f\n",
              plan.longest, bound, plan.longest / bound);
  EXPECT_GE(plan.longest, bound);
  EXPECT_LE(plan.longest, 1.05 * bound);
}

// Random targets (seeded) where both planners run: the sparse one forced by dense_max_targets =
// 0. Measured at 26f1d84 over n in {500, 1500, 3000}, N in {3, 5, 8}: sparse / dense longest
// route between 0.985 and 1.032; allowed 1.05.
TEST(SparseTour, RandomTargetsWithinFivePercentOfTheDensePlanner) {
  struct Case {
    std::size_t n, uavs;
    unsigned seed;
  };
  for (const Case c : {Case{500, 3, 7}, Case{500, 8, 7}, Case{1500, 5, 7}, Case{3000, 8, 7}}) {
    const test::TourWorld w(c.n, c.seed);
    const std::vector<Vec3> starts = w.starts(c.uavs);
    const TourPlan dense = plan_centralised_tours(w.graph, starts);
    TourOptions sparse_only;
    sparse_only.dense_max_targets = 0;
    const TourPlan sparse = plan_centralised_tours(w.graph, starts, sparse_only);
    expect_valid_plan(w, starts, sparse);
    std::printf("n %zu, N %zu: sparse %.1f m, dense %.1f m, ratio %.4f\n", c.n, c.uavs,
                sparse.longest, dense.longest, sparse.longest / dense.longest);
    EXPECT_LE(sparse.longest, 1.05 * dense.longest) << c.n << " targets, " << c.uavs << " UAVs";
  }
}

TEST(SparseTour, TheSameInputGivesTheSamePlan) {
  TourOptions sparse_only;
  sparse_only.dense_max_targets = 0;
  const test::TourWorld w(3000, 11), again(3000, 11);
  const TourPlan a = plan_centralised_tours(w.graph, w.starts(5), sparse_only);
  const TourPlan b = plan_centralised_tours(w.graph, w.starts(5), sparse_only);
  const TourPlan c = plan_centralised_tours(again.graph, again.starts(5), sparse_only);
  EXPECT_EQ(a.routes, b.routes);
  EXPECT_EQ(a.lengths, b.lengths);
  EXPECT_EQ(a.routes, c.routes);
  EXPECT_EQ(a.lengths, c.lengths);
}

// Fewer targets than UAVs, and tours too short for 2-opt: every target once, true lengths.
TEST(SparseTour, FewerTargetsThanUavsLeaveRoutesEmpty) {
  TourOptions sparse_only;
  sparse_only.dense_max_targets = 0;
  for (const std::size_t n : {1U, 2U, 3U, 4U, 6U}) {
    const test::TourWorld w(n);
    const std::vector<Vec3> starts = w.starts(5);
    const TourPlan plan = plan_centralised_tours(w.graph, starts, sparse_only);
    expect_valid_plan(w, starts, plan);  // empty routes: length 0
  }
}

}  // namespace
}  // namespace uavinspect
