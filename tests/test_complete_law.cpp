// The complete law (docs/algorithm.md, "The complete law"), its safety filter, the routing graph
// and the baselines' tour planner. Missions run at dt = 0.05 s to keep the suite short; the law
// itself is written for any dt (the safety terms scale with it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>

#include "uavinspect/complete_law.hpp"
#include "uavinspect/control.hpp"
#include "uavinspect/mission.hpp"
#include "uavinspect/tour.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

ScenarioConfig standin(LawVariant law, double time_limit) {
  ScenarioConfig c = default_scenario();
  c.law = law;
  c.dt = 0.05;
  c.time_limit = time_limit;
  return c;
}

MissionOptions quiet() {
  MissionOptions o;
  o.record_series = true;
  o.series_stride = 1;
  return o;
}

/// Independent check of every recorded step against the configured limits (not the runner's
/// SafetyReport): clearance to the real surface (signed), separation, |v|, |u|, inside Q.
struct Worst {
  double clearance = 1e300, separation = 1e300, speed = 0.0, accel = 0.0;
  bool outside_q = false;
};
Worst worst_over(const World& w, const MissionResult& r) {
  Worst x;
  for (const StepRecord& s : r.series) {
    for (std::size_t i = 0; i < s.p.size(); ++i) {
      const double d = w.surface->distance(s.p[i]);
      x.clearance = std::min(x.clearance, w.surface->inside(s.p[i]) ? -d : d);
      x.speed = std::max(x.speed, s.v[i].norm());
      x.accel = std::max(x.accel, s.u[i].norm());
      x.outside_q = x.outside_q || !w.config.region.contains(s.p[i]);
      for (std::size_t j = i + 1; j < s.p.size(); ++j)
        x.separation = std::min(x.separation, (s.p[i] - s.p[j]).norm());
    }
  }
  return x;
}

// --- safety filter, exact small QP --------------------------------------------------------------

TEST(ProjectVelocity, OneConstraintIsTheOrthogonalProjection) {
  // v . e_x >= 2 from desired (-1, 3, 0): the nearest point is (2, 3, 0).
  const std::vector<VelocityConstraint> cs{{Vec3::UnitX(), 2.0, true, 1.0}};
  bool ok = false;
  const Vec3 v = project_velocity(Vec3(-1, 3, 0), cs, 100.0, &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR((v - Vec3(2, 3, 0)).norm(), 0.0, 1e-12);
  // A satisfied constraint leaves the desired velocity alone.
  EXPECT_NEAR((project_velocity(Vec3(5, 1, 1), cs, 100.0) - Vec3(5, 1, 1)).norm(), 0.0, 1e-15);
}

TEST(ProjectVelocity, TwoConstraintsMeetAtTheirEdge) {
  // x >= 1 and y >= 1 from (0, 0, 4): the nearest feasible point is (1, 1, 4).
  const std::vector<VelocityConstraint> cs{{Vec3::UnitX(), 1.0, true, 1.0},
                                           {Vec3::UnitY(), 1.0, true, 1.0}};
  const Vec3 v = project_velocity(Vec3(0, 0, 4), cs, 100.0);
  EXPECT_NEAR((v - Vec3(1, 1, 4)).norm(), 0.0, 1e-12);
  // An oblique pair: x + y >= sqrt(2) (unit normal (1,1,0)/sqrt 2, bound 1) and x >= 0 from
  // (-2, 0, 0): the projection onto the first plane, (-0.29, 1.71, 0) violates x >= 0, so both
  // bind: x = 0, y = sqrt(2).
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const std::vector<VelocityConstraint> cs2{{n, 1.0, true, 1.0}, {Vec3::UnitX(), 0.0, true, 1.0}};
  const Vec3 v2 = project_velocity(Vec3(-2, 0, 0), cs2, 100.0);
  EXPECT_NEAR((v2 - Vec3(0, std::sqrt(2.0), 0)).norm(), 0.0, 1e-12);
}

TEST(ProjectVelocity, ConflictingSoftConstraintIsGivenUpSmallestShareFirst) {
  // Hard x >= 1; soft x <= -1 (share 0.2) conflicts; soft y >= 2 (share 0.9) is kept.
  const std::vector<VelocityConstraint> cs{{Vec3::UnitX(), 1.0, true, 1.0},
                                           {-Vec3::UnitX(), 1.0, false, 0.2},
                                           {Vec3::UnitY(), 2.0, false, 0.9}};
  bool ok = true;
  const Vec3 v = project_velocity(Vec3::Zero(), cs, 100.0, &ok);
  EXPECT_FALSE(ok);
  EXPECT_NEAR((v - Vec3(1, 2, 0)).norm(), 0.0, 1e-12);
}

TEST(ProjectVelocity, SpeedIsCappedAfterwards) {
  const Vec3 v = project_velocity(Vec3(30, 40, 0), {}, 15.0);
  EXPECT_NEAR(v.norm(), 15.0, 1e-12);
  EXPECT_NEAR(v.x() / v.y(), 0.75, 1e-12);
}

TEST(ApproachLimit, BrakingEnvelope) {
  // sqrt(2 a s): from 10 m/s at 5 m/s^2 a UAV stops in exactly 10 m.
  EXPECT_NEAR(approach_limit(10.0, 5.0), 10.0, 1e-12);
  EXPECT_EQ(approach_limit(0.0, 5.0), 0.0);
  // Inside the buffer: an escape speed, 2 |room|, at most 2 m/s.
  EXPECT_NEAR(approach_limit(-0.25, 5.0), -0.5, 1e-12);
  EXPECT_NEAR(approach_limit(-3.0, 5.0), -2.0, 1e-12);
}

TEST(LimitCommand, NeverExceedsAccelerationOrSpeed) {
  const Vec3 u = limit_command(Vec3(100, 0, 0), Vec3(14.9, 0, 0), 15.0, 10.0, 0.05);
  EXPECT_LE(u.norm(), 10.0 + 1e-12);
  EXPECT_LE((Vec3(14.9, 0, 0) + 0.05 * u).norm(), 15.0 + 1e-12);
  const Vec3 u2 = limit_command(Vec3(0, 300, 0), Vec3(0, 0, 0), 15.0, 10.0, 0.05);
  EXPECT_NEAR(u2.norm(), 10.0, 1e-12);
}

// --- routing graph ------------------------------------------------------------------------------

TEST(RoutingGraph, EveryEdgeKeepsItsClearanceAndViewpointsAreWithinReach) {
  const auto world = World::build(standin(LawVariant::kComplete, 1.0));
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
      for (int k = 0; k <= n; ++k) worst = std::min(worst, world->surface->distance(a + (b - a) * (double(k) / n)));
      // Narrow edges keep min_clearance, the others the node clearance.
      EXPECT_GE(worst, std::min(need, g.options().min_clearance) - 0.06) << v << "-" << w;
    }
  }
  EXPECT_EQ(edges, g.edge_count());
  for (std::size_t l = 0; l < g.target_count(); ++l) {
    EXPECT_LE((g.viewpoint(l) - world->projected[l]).norm(), g.options().viewpoint_reach_max + 1e-9);
    EXPECT_GE(world->surface->distance(g.viewpoint(l)), g.node_clearance(static_cast<int>(l)) - 1e-9);
  }
}

TEST(RoutingGraph, ShortestPathGoesAroundTheStandinNotThroughIt) {
  const auto world = World::build(standin(LawVariant::kComplete, 1.0));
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
  const auto world = World::build(standin(LawVariant::kCentralisedTour, 1.0));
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

TEST(CompleteLaw, FinishesTheStandinFromThePapersFiveStartsWithinBoundAndWithoutViolation) {
  const auto world = World::build(standin(LawVariant::kComplete, 80.0));
  const MissionResult r = run_mission(world, quiet());
  EXPECT_TRUE(r.complete);
  // The paper reports 38.6 s for this scenario; measured here 40.0 s (dt 0.05 s). Bound: 48 s.
  EXPECT_GT(r.mission_time, 0.0);
  EXPECT_LE(r.mission_time, 48.0);
  EXPECT_FALSE(r.safety.any_violation());
  const Worst w = worst_over(*world, r);
  EXPECT_GE(w.clearance, world->config.clearance_margin);
  EXPECT_GE(w.separation, world->config.separation);
  EXPECT_LE(w.speed, world->config.v_max * (1 + 1e-9));
  EXPECT_LE(w.accel, world->config.a_max * (1 + 1e-9));
  EXPECT_FALSE(w.outside_q);
}

/// A file in this suite's scratch directory (created when first needed).
fs::path scratch_file(const char* name) {
  const fs::path dir = fs::path(UAVINSPECT_BINARY_DIR) / "test-complete-law";
  fs::create_directories(dir);
  return dir / name;
}

/// A tiny world: a 20 m cube standing on the ground (no bottom face, like the stand-in) in a
/// 60 x 60 x 30 m region, one UAV in a corner.
ScenarioConfig tiny_cube(LawVariant law) {
  const fs::path off = scratch_file("cube.off");
  {
    std::ofstream o(off);
    o << "OFF\n8 10 0\n";
    for (int k = 0; k < 8; ++k)
      o << 20 + 20 * (k & 1) << ' ' << 20 + 20 * ((k >> 1) & 1) << ' ' << 20 * ((k >> 2) & 1) << '\n';
    // Outward (counter-clockwise seen from outside) faces of the cube with vertex k = (x, y, z)
    // bits (1, 2, 4).
    const int f[10][3] = {{4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4}, {2, 6, 3},
                          {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : f) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  ScenarioConfig c = default_scenario();
  c.region = Box{{0, 0, 0}, {60, 60, 30}};
  c.object.kind = ObjectKind::kMesh;
  c.object.file = off;
  c.projection_offset = 8.0;
  c.inspection_r = 6.0;
  c.uav_count = 1;
  c.start.positions = {Vec3(5, 5, 5)};
  c.law = law;
  c.dt = 0.05;
  c.time_limit = 120.0;
  return c;
}

TEST(CompleteLaw, PaperLawSettlesInACentroidalConfigurationWithTargetsLeftCompleteLawFinishes) {
  MissionOptions opt = quiet();
  opt.stall_window = 20.0;
  const auto paper = World::build(tiny_cube(LawVariant::kPaperNormalised));
  const MissionResult rp = run_mission(paper, opt);
  // The stall: nothing new for 20 s, the UAV at rest near its cell's centroid, targets left.
  ASSERT_FALSE(rp.complete);
  EXPECT_TRUE(rp.stalled);
  EXPECT_LT(rp.completeness, 0.9);

  const auto complete = World::build(tiny_cube(LawVariant::kComplete));
  const MissionResult rc = run_mission(complete, opt);
  EXPECT_TRUE(rc.complete);
  EXPECT_FALSE(rc.safety.any_violation());
  EXPECT_GE(worst_over(*complete, rc).clearance, complete->config.clearance_margin);
}

// Two 20 x 10 x 20 m blocks with a 9 m slot between them: a point in the slot is at most 4.5 m
// from the surface, below the routing graph's 5 m planning clearance, so the targets on the
// slot's walls have fallback viewpoints (RoutingOptions::min_clearance) whose edges keep only
// that lower clearance.
ScenarioConfig slot_world(LawVariant law) {
  const fs::path off = scratch_file("slot.off");
  {
    std::ofstream o(off);
    o << "OFF\n16 24 0\n";
    for (const double y0 : {20.0, 39.0})
      for (int k = 0; k < 8; ++k)
        o << 20 + 20 * (k & 1) << ' ' << y0 + 10 * ((k >> 1) & 1) << ' ' << 20 * ((k >> 2) & 1) << '\n';
    const int f[12][3] = {{4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                          {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}, {0, 2, 1}, {1, 2, 3}};
    for (const int b : {0, 8})
      for (const auto& t : f) o << "3 " << b + t[0] << ' ' << b + t[1] << ' ' << b + t[2] << '\n';
  }
  ScenarioConfig c = tiny_cube(law);
  c.region = Box{{0, 0, 0}, {60, 70, 30}};
  c.object.file = off;
  c.start.positions = {Vec3(5, 5, 25)};
  c.time_limit = 200.0;
  return c;
}

TEST(CompleteLaw, TargetsWhoseViewpointsKeepOnlyTheFallbackClearanceAreReached) {
  // The tracker's line of sight must ask for the clearance the graph's edges keep. When it asked
  // for the planning clearance everywhere, a UAV circled the lattice node before such a
  // viewpoint until the stall rule gave the target up (building scan, target 190).
  for (const LawVariant law : {LawVariant::kComplete, LawVariant::kGreedy}) {
    const auto world = World::build(slot_world(law));
    const RoutingGraph& g = *world->routing;
    std::size_t in_slot = 0;
    for (std::size_t l = 0; l < g.target_count(); ++l) {
      const Vec3& x = g.viewpoint(l);
      if (g.reachable(l) && g.node_clearance(static_cast<int>(l)) < g.options().clearance &&
          x.y() > 30 && x.y() < 39 && x.x() > 20 && x.x() < 40 && x.z() < 20) {
        ++in_slot;
      }
    }
    ASSERT_GE(in_slot, 4u) << "the world must have fallback viewpoints inside the slot";
    MissionOptions opt = quiet();
    opt.stall_window = 20.0;
    const MissionResult r = run_mission(world, opt);
    std::size_t reachable = 0, done = 0;
    for (std::size_t l = 0; l < g.target_count(); ++l) {
      if (!g.reachable(l)) continue;
      ++reachable;
      if (r.target_time[l] >= 0) ++done;
    }
    EXPECT_EQ(done, reachable) << to_string(law);
    // Without waiting on the stall rule: the tracker that asked for the planning clearance took
    // 86 s (complete) and 159 s (greedy) of simulated time here, the fixed one 46 s and 47 s.
    EXPECT_LT(r.mission_time, 60.0) << to_string(law);
    EXPECT_EQ(r.reachable_inspected, r.reachable_targets) << to_string(law);
    EXPECT_FALSE(r.safety.any_violation()) << to_string(law);
    EXPECT_GE(worst_over(*world, r).clearance, world->config.clearance_margin) << to_string(law);
  }
}

TEST(CompleteLaw, LimitsAreNeverExceededWithTightLimitsAndSevenUavs) {
  ScenarioConfig c = standin(LawVariant::kComplete, 25.0);
  c.uav_count = 7;
  c.start.positions.clear();
  c.start.random = true;
  c.start.seed = 11;
  c.start.random_box = c.region;
  c.start.min_separation = 5.0;
  c.v_max = 8.0;
  c.a_max = 4.0;
  c.separation = 6.0;
  c.clearance_margin = 4.0;
  const auto world = World::build(c);
  const MissionResult r = run_mission(world, quiet());
  const Worst w = worst_over(*world, r);
  EXPECT_GE(w.clearance, 4.0);
  EXPECT_GE(w.separation, 6.0);
  EXPECT_LE(w.speed, 8.0 * (1 + 1e-9));
  EXPECT_LE(w.accel, 4.0 * (1 + 1e-9));
  EXPECT_FALSE(w.outside_q);
  EXPECT_FALSE(r.safety.any_violation());
  EXPECT_GT(r.completeness, 0.3);  // it was working, not hovering
}

TEST(CompleteLaw, UavStartedNextToTheSurfaceAndDriftingAtItMovesAwayWithoutContact) {
  // One UAV 3.2 m from the stand-in's south wall (y = 51), drifting at it at 1 m/s (it can stop
  // in 5 cm at a_max): the filter must hold it outside the 3 m margin and the law take it away;
  // driven step by step through AgentCore, integrated here with eq. (6).
  ScenarioConfig c = standin(LawVariant::kComplete, 10.0);
  c.uav_count = 1;
  c.start.positions = {Vec3(90, 47.8, 10)};
  const auto world = World::build(c);
  AgentCore agent(world, 0);
  KinematicState s{Vec3(90, 47.8, 10), Vec3(0, 1, 0)};
  agent.announce(s);
  double closest = 1e300, last = 0.0;
  for (std::int64_t k = 0; k < 200; ++k) {  // 10 s
    AgentInput in;
    in.step = k;
    in.t = static_cast<double>(k) * c.dt;
    in.measured = s;
    const AgentOutput out = agent.step(in);
    EXPECT_LE(out.u.norm(), c.a_max * (1 + 1e-9));
    s = step_double_integrator(s, out.u, c.dt);
    last = world->surface->distance(s.p);
    closest = std::min(closest, last);
    ASSERT_FALSE(world->surface->inside(s.p)) << k;
  }
  EXPECT_GE(closest, c.clearance_margin);
  // It left the wall: after 10 s it is well away from where it started (3.2 m).
  EXPECT_GT(last, 5.0);
}

TEST(CompleteLaw, UavPushedTowardsQsFaceByAFollowerBrakesForTheFaceFirst) {
  // Ten UAVs from seeded random starts (the experiment matrix's stand-in, N = 10, seed 1): at
  // 16 s UAV 4 runs along the stand-in's x = 168 m face towards Q's x = 180 m face at 12 m/s with
  // a follower behind it. When the step spent its a_max budget on the follower's constraint,
  // the UAV left Q by 0.21 m (and by 1.4 m in the greedy run with 16 UAVs).
  ScenarioConfig c = default_scenario();
  c.dt = 0.01;
  c.time_limit = 20.0;
  c.uav_count = 10;
  c.start.positions.clear();
  c.start.random = true;
  c.start.seed = 1;
  c.start.min_separation = 5.0;
  const auto world = World::build(c);
  const MissionResult r = run_mission(world, quiet());
  const Worst w = worst_over(*world, r);
  EXPECT_FALSE(w.outside_q);
  EXPECT_EQ(r.safety.region_violations, 0);
  EXPECT_FALSE(r.safety.any_violation());
  EXPECT_GE(w.clearance, c.clearance_margin);
  EXPECT_GE(w.separation, c.separation);
}

TEST(Baselines, GreedyAndCentralisedTourFinishTheStandinWithoutViolation) {
  for (const LawVariant law : {LawVariant::kGreedy, LawVariant::kCentralisedTour}) {
    const auto world = World::build(standin(law, 100.0));
    const MissionResult r = run_mission(world, quiet());
    EXPECT_TRUE(r.complete) << to_string(law);
    EXPECT_FALSE(r.safety.any_violation()) << to_string(law);
  }
}

}  // namespace
}  // namespace uavinspect
