// The goal policies (goal_policy.hpp), each on a small hand-made case whose answer follows from
// the rule by hand: Q = [0, 100]^3 with a 2 m cube far off in a corner (so the routing graph is
// open space and every viewpoint is its projected point), targets placed by hand, and a cell cut
// from Q by hand.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "../object/mesh_fixtures.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/geometry/polytope.hpp"
#include "uavinspect/planning/goal_policy.hpp"

namespace uavinspect {
namespace {

struct World {
  explicit World(std::vector<Vec3> targets)
      : surface(test::box_mesh(Vec3(90, 90, 0), Vec3(92, 92, 2))),
        projected(std::move(targets)),
        graph(surface, region, projected, RoutingOptions{}),
        bits(projected.size()) {}
  Box region{Vec3(0, 0, 0), Vec3(100, 100, 100)};
  SurfaceDistance surface;
  std::vector<Vec3> projected;
  RoutingGraph graph;
  InspectionBits bits;
  std::map<int, double> blocked;
  ScenarioConfig config = default_scenario();
};

/// The own cell: Q cut to x <= x_max.
ConvexPolytope cell_up_to(double x_max) {
  return make_box_polytope(Box{Vec3(0, 0, 0), Vec3(x_max, 100, 100)});
}

GoalChoice choose(GoalPolicy& policy, World& w, const ConvexPolytope& cell, const Vec3& p,
                  double t = 0.0, std::span<const Vec3> others = {}, int previous = -1) {
  const OpenTargets open(w.graph, w.bits, w.blocked, t);
  return policy.choose(GoalQuery{p, Vec3::Zero(), cell, others, previous, open});
}

/// The choice is `goal` then `next`, and its path ends at the goal's viewpoint node (viewpoint l
/// is node l) or is empty for no goal.
void expect_choice(const GoalChoice& c, int goal, int next) {
  EXPECT_EQ(c.goal, goal);
  EXPECT_EQ(c.next, next);
  if (goal < 0) {
    EXPECT_TRUE(c.path.empty());
  } else {
    ASSERT_FALSE(c.path.empty());
    EXPECT_EQ(c.path.back(), goal);
  }
}

// From p = (10, 10, 10) in the cell x <= 20: target 0 (18, 40, 10) is in the cell at 31.0 m,
// target 1 (25, 10, 10) outside it at 15 m, target 2 (18, 60, 10) in the cell at 50.6 m.
class ThreeTargets : public ::testing::Test {
 protected:
  World w{{Vec3(18, 40, 10), Vec3(25, 10, 10), Vec3(18, 60, 10)}};
  ConvexPolytope cell = cell_up_to(20);
  Vec3 p{10, 10, 10};
};

TEST_F(ThreeTargets, ViewpointsAreTheProjectedPointsAndAllAreReachable) {
  for (std::size_t l = 0; l < w.projected.size(); ++l) {
    EXPECT_TRUE(w.graph.reachable(l)) << l;
    EXPECT_EQ(w.graph.viewpoint(l), w.projected[l]) << l;
  }
}

TEST_F(ThreeTargets, GreedyTakesTheNearestInTheOwnCellFirstThenTheNearestAnywhere) {
  GreedyGoal greedy(w.graph);
  EXPECT_TRUE(greedy.rechoose_outside_cell());
  // Target 0: in the cell, although target 1 is nearer. Next: the nearest other own-cell target
  // to target 0 (target 2 at 20 m; target 1 is out of the cell).
  expect_choice(choose(greedy, w, cell, p), 0, 2);
  w.bits.mark(0);
  expect_choice(choose(greedy, w, cell, p), 2, -1);  // no other open target in the cell
  w.bits.mark(2);
  expect_choice(choose(greedy, w, cell, p), 1, -1);  // none left in the cell: the nearest anywhere
  w.bits.mark(1);
  expect_choice(choose(greedy, w, cell, p), -1, -1);
}

TEST_F(ThreeTargets, GreedyPassesOverABlockedTargetUntilItsTimeIsUp) {
  GreedyGoal greedy(w.graph);
  w.blocked[0] = 5.0;
  EXPECT_EQ(choose(greedy, w, cell, p, 1.0).goal, 2);
  EXPECT_EQ(choose(greedy, w, cell, p, 5.0).goal, 0);
}

TEST_F(ThreeTargets, TourTakesTheNextOpenTargetOfTheRouteAndTheOneAfterIt) {
  TourGoal tour(w.graph, {2, 0, 1});
  EXPECT_FALSE(tour.rechoose_outside_cell());
  expect_choice(choose(tour, w, cell, p), 2, 0);
  w.bits.mark(2);
  expect_choice(choose(tour, w, cell, p), 0, 1);
  // A blocked target is skipped but stays on the route: it comes back once unblocked.
  w.blocked[0] = 5.0;
  expect_choice(choose(tour, w, cell, p, 1.0), 1, -1);
  expect_choice(choose(tour, w, cell, p, 6.0), 0, 1);
  // Outside the cell does not matter to the tour.
  w.bits.mark(0);
  EXPECT_EQ(choose(tour, w, cell, p, 6.0).goal, 1);
  w.bits.mark(1);
  EXPECT_EQ(choose(tour, w, cell, p, 6.0).goal, -1);
}

// Own cell x <= 20 from p = (10, 10, 10) at rest: target 0 (10, 30, 10) at 20 m, target 1
// (10, 31.5, 10) 1.5 m beyond it, target 2 (10, 80, 10) 48.5 m beyond that. The tour is 0, 1, 2.
// With 1 as the previous goal, 1, 0, 2 costs about 2 x 1.5 = 3 m more, less than
// v_max * replan_period = 7.5 m: 1 is kept. With 2 as the previous goal, 2, 0, 1 costs about
// 50 m more: it is not.
TEST(CompleteGoal, OwnCellTargetsInTourOrderWithHysteresisForThePreviousGoal) {
  World w({Vec3(10, 30, 10), Vec3(10, 31.5, 10), Vec3(10, 80, 10)});
  CompleteGoal complete(w.config, w.graph);
  EXPECT_FALSE(complete.rechoose_outside_cell());
  ASSERT_DOUBLE_EQ(w.config.v_max * w.config.replan_period, 7.5);
  const ConvexPolytope cell = cell_up_to(20);
  const Vec3 p(10, 10, 10);
  expect_choice(choose(complete, w, cell, p), 0, 1);
  expect_choice(choose(complete, w, cell, p, 0.0, {}, /*previous=*/1), 1, 0);  // kept
  expect_choice(choose(complete, w, cell, p, 0.0, {}, /*previous=*/2), 0, 1);  // not kept
}

// Nothing open in the own cell x <= 20, from p = (10, 10, 10): target 0 (30, 10, 10) at 20 m,
// target 1 (30, 60, 10) at 53.9 m. Alone, the UAV takes the quicker, target 0. With another UAV
// at (32, 10, 10), 2 m from target 0 (under half of 20 m: left to it) and 50.0 m from target 1
// (over half of 53.9 m), it takes target 1.
TEST(CompleteGoal, EmptyOwnCellClaimsWhereTheOwnerIsNotMuchCloser) {
  World w({Vec3(30, 10, 10), Vec3(30, 60, 10)});
  CompleteGoal complete(w.config, w.graph);
  const ConvexPolytope cell = cell_up_to(20);
  const Vec3 p(10, 10, 10);
  expect_choice(choose(complete, w, cell, p), 0, -1);
  const std::vector<Vec3> others{Vec3(32, 10, 10)};
  expect_choice(choose(complete, w, cell, p, 0.0, others), 1, -1);
  // With target 1 inspected only target 0 is open, and it is left to the other UAV.
  w.bits.mark(1);
  EXPECT_EQ(choose(complete, w, cell, p, 0.0, others).goal, -1);
}

TEST(MakeGoalPolicy, OnePolicyPerGoalSeekingLawAndNoneForThePaperLaws) {
  World w({Vec3(18, 40, 10), Vec3(25, 10, 10)});
  const std::vector<Vec3> starts{Vec3(10, 10, 10)};
  const auto view_for = [&](LawVariant law) {
    w.config.law = law;
    return PlanningView{w.config, w.surface, w.projected, starts, 10.0, &w.graph, nullptr};
  };
  EXPECT_NE(dynamic_cast<CompleteGoal*>(
                make_goal_policy(view_for(LawVariant::kComplete), w.graph, 0).get()),
            nullptr);
  EXPECT_NE(
      dynamic_cast<GreedyGoal*>(make_goal_policy(view_for(LawVariant::kGreedy), w.graph, 0).get()),
      nullptr);
  // Centralised tour without a plan in the view: planned here, one route with both targets.
  const auto tour = make_goal_policy(view_for(LawVariant::kCentralisedTour), w.graph, 0);
  ASSERT_NE(dynamic_cast<TourGoal*>(tour.get()), nullptr);
  const ConvexPolytope cell = cell_up_to(100);
  const GoalChoice c = choose(*tour, w, cell, starts[0]);
  EXPECT_TRUE((c.goal == 0 && c.next == 1) || (c.goal == 1 && c.next == 0));
  EXPECT_THROW(make_goal_policy(view_for(LawVariant::kPaperNormalised), w.graph, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace uavinspect
