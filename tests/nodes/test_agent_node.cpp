// The agent and world logic without DDS: N agent drivers and a WorldCore exchanging messages
// through the in-memory bus, whose position boxes reach the writers late as Fast DDS's do. The
// result must be bit-identical to the ideal run_mission(): the certain-box and query logic of
// AgentNode is what makes the distributed lock-step run reproduce the in-process one.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>

#include "test_support.hpp"
#include "uavinspect/agent_node/agent_node.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect {
namespace {

std::shared_ptr<const Scenario> paper_world(double time_limit) {
  return Scenario::build(test::paper_scenario(time_limit, LawVariant::kComplete));
}

// A lock-step run of the agent drivers and the world core over the in-memory bus, whose position
// boxes reach the writers `lag` steps late (0: the box set during the step of the sample, as if
// parameters travelled at once; 1: the box set one step before, which is what a writer still
// holds when every agent steps at once); step k's call gets the wall time k * wall_per_step.
// The nodes keep the default box policy (a box is trusted after settle_steps and settle_wall_s).
InProcessRun run_bus(const std::shared_ptr<const Scenario>& world, int lag, double wall_per_step) {
  InProcessNetwork net;
  net.faults.box_lag_steps = lag;
  net.box_policy = agent::BoxPolicy{};
  net.wall_per_step = wall_per_step;
  return run_in_process(world, MissionOptions{}, net);
}

void expect_identical(const MissionResult& d, const MissionResult& r, int n) {
  ASSERT_EQ(d.steps, r.steps);
  ASSERT_EQ(d.series.size(), r.series.size());
  for (std::size_t s = 0; s < r.series.size(); ++s) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(d.series[s].cost),
              std::bit_cast<std::uint64_t>(r.series[s].cost))
        << "step " << s;  // H: NaN between samples
    ASSERT_EQ(d.series[s].completeness, r.series[s].completeness) << "step " << s;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      ASSERT_EQ(d.series[s].p[ui], r.series[s].p[ui]) << "step " << s << " uav " << i;
      ASSERT_EQ(d.series[s].v[ui], r.series[s].v[ui]) << "step " << s << " uav " << i;
      ASSERT_EQ(d.series[s].u[ui], r.series[s].u[ui]) << "step " << s << " uav " << i;
    }
  }
  EXPECT_EQ(d.target_time, r.target_time);
  EXPECT_EQ(d.positions_delivered, r.positions_delivered);
  EXPECT_EQ(d.bitsets_delivered, r.bitsets_delivered);
  EXPECT_EQ(d.bitset_words_delivered, r.bitset_words_delivered);
  EXPECT_EQ(d.radius_misses, r.radius_misses);
}

// Positions received per agent per step, box changes, and checks that hold for every run.
struct BusFigures {
  double received_per_step = 0.0;
  std::int64_t box_changes = 0, queries = 0;
};

BusFigures check_bus_run(const std::shared_ptr<const Scenario>& world, int lag,
                         double wall_per_step) {
  const int n = world->config.uav_count;
  const MissionResult r = run_mission(world, MissionOptions{});
  const InProcessRun run = run_bus(world, lag, wall_per_step);
  expect_identical(run.result, r, n);
  BusFigures f;
  std::int64_t received = 0;
  for (const auto& c : run.agents) {
    EXPECT_EQ(c.unverified_steps, 0);
    EXPECT_EQ(c.query_timeouts, 0);
    EXPECT_EQ(c.certain_box_misses, 0);
    EXPECT_EQ(c.box_uncovered, c.queries);
    received += c.positions_received;
    f.box_changes += c.box_changes;
    f.queries += c.queries;
  }
  f.received_per_step = static_cast<double>(received) / static_cast<double>(n * run.result.steps);
  return f;
}

// A corridor 1200 m long with six UAVs 150 m apart: cells are slabs, so each agent's adaptive
// radius reaches only its nearer neighbours (run_mission delivers about 2 of 5 per step).
std::string corridor_yaml(double time_limit) {
  return "region:\n  min: [0, 0, 0]\n  max: [1200, 80, 40]\nobject:\n  scale: 0.5\n"
         "  center_in_region: true\nuavs:\n  count: 6\n  start:\n    - [100, 40, 20]\n"
         "    - [250, 40, 20]\n    - [400, 40, 20]\n    - [800, 40, 20]\n    - [950, 40, 20]\n"
         "    - [1100, 40, 20]\nsimulation:\n  time_limit: " +
         std::to_string(time_limit) + "\n";
}

TEST(AgentNode, LockstepBusRunIsBitIdenticalToRunMission) {
  // The paper scenario, boxes in force one step after they were set and four steps late (the
  // node trusts a box only after settle_steps and settle_wall_s = 2 s, 4 steps of 0.5 s here).
  for (int lag : {1, 4}) {
    SCOPED_TRACE("paper, lag " + std::to_string(lag));
    const BusFigures f = check_bus_run(paper_world(3.0), lag, 0.5);
    EXPECT_GT(f.box_changes, 0);
  }
  // Ten UAVs across Q at 12 ms of wall per step (2 s is 167 steps): boxes that grew are not
  // trusted for a long time, so requests leave the certain box and the queries answer them.
  {
    SCOPED_TRACE("ten UAVs, lag 4");
    const auto world = Scenario::build(parse_config(
        "uavs:\n  count: 10\n  random: {seed: 1, box: {min: [0, 0, 0], max: [180, 180, 40]}, "
        "min_separation: 2.0}\nsimulation:\n  time_limit: 3.0\n",
        "ten.yaml"));
    const BusFigures f = check_bus_run(world, 4, 0.012);
    EXPECT_GT(f.queries, 0);
  }
  // Twenty UAVs under the flower rule (regions of balls): regions four steps late, trusted after
  // 2 s at 0.1 s of wall per step; still bit-identical, and the readers receive fewer positions
  // than the team has.
  {
    SCOPED_TRACE("twenty UAVs, flower, lag 4");
    const auto world = Scenario::build(parse_config(
        "exchange: {positions: flower, filter: balls}\nuavs:\n  count: 20\n  random: {seed: 1, "
        "box: {min: [0, "
        "0, 0], max: [180, 180, 40]}, min_separation: 5.0}\nsimulation:\n  dt: 0.05\n  "
        "time_limit: 6.0\n",
        "twenty.yaml"));
    const BusFigures f = check_bus_run(world, 4, 0.1);
    EXPECT_GT(f.box_changes, 0);
    EXPECT_LT(f.received_per_step, 0.8 * (world->config.uav_count - 1));
    std::printf(
        "twenty UAVs, flower, lag 4: %.2f positions received per step, %lld region "
        "changes, %lld queries\n",
        f.received_per_step, static_cast<long long>(f.box_changes),
        static_cast<long long>(f.queries));
  }
  // The corridor: the boxes narrow to the nearer neighbours.
  {
    SCOPED_TRACE("corridor, lag 4");
    const auto world = Scenario::build(parse_config(corridor_yaml(5.0), "corridor.yaml"));
    const BusFigures f = check_bus_run(world, 4, 0.012);
    EXPECT_GT(f.box_changes, 0);
    EXPECT_LT(f.received_per_step, 0.7 * (world->config.uav_count - 1));
  }
}

// Seven UAVs: UAV 0 in a cross of six at +-8 m (beside the stand-in, whose footprint is
// y in [51, 129]), so its cell is an 8 m cube and its request a box of about 20 m half-width.
std::shared_ptr<const Scenario> cross_world() {
  ScenarioConfig c = parse_config(
      "uavs:\n  count: 7\n  start:\n    - [90, 150, 20]\n    - [82, 150, 20]\n"
      "    - [98, 150, 20]\n    - [90, 142, 20]\n    - [90, 158, 20]\n    - [90, 150, 12]\n"
      "    - [90, 150, 28]\nsimulation:\n  time_limit: 1.0\n",
      "cross.yaml");
  return Scenario::build(c);
}

runtime::StateMsg lockstep_state(const Scenario& w, std::int64_t k, const Vec3& p) {
  runtime::StateMsg s;
  s.uav = 0;
  s.step = k;
  s.t = static_cast<double>(k) * w.config.dt;
  s.s.p = p;
  s.alive.assign(static_cast<std::size_t>(w.config.uav_count), 1);
  return s;
}

// What run_mission() gives the core: every peer position passing the core's filter, by sender.
AgentInput reference_input(const AgentCore& core, const runtime::StateMsg& s,
                           const std::vector<PositionMsg>& peers) {
  AgentInput in;
  in.step = s.step;
  in.t = s.t;
  in.measured = s.s;
  for (const PositionMsg& m : peers) {
    if (core.filter().passes(m.position)) in.positions.push_back(m);
  }
  return in;
}

// The decision logic of the lock-step position exchange: with no box margins, a move of the own
// UAV takes its request out of the box set one step before (which a writer may still apply), so
// the node asks instead of stepping, and then steps with exactly the positions inside the request
// (as run_mission() delivers them), whatever the reader holds.
TEST(AgentNode, LockstepQueriesWhenTheRequestLeavesTheCertainBoxAndStepsOnTheReplies) {
  const auto world = cross_world();
  const int n = world->config.uav_count;
  agent::BoxPolicy tight;
  tight.grow_min = 0.0;
  tight.grow_fraction = 0.0;
  tight.keep_fraction = 0.0;
  tight.shrink_ratio = 1.0;
  // The peers are placed around the boxes by hand, farther in one step than a UAV can fly: the
  // plausibility checks (tested in test_plausibility.cpp) would drop them.
  agent::PlausibilityLimits anywhere;
  anywhere.speed_factor = 1e9;
  agent::AgentNode a(world, 0, tight, anywhere);
  AgentCore ref(world, 0);
  a.announce();
  KinematicState s0;
  s0.p = world->starts[0];
  ref.announce(s0);
  const Box creation = a.region().box;

  std::vector<PositionMsg> peers;
  for (int j = 1; j < n; ++j)
    peers.push_back({j, -1, 0.0, world->starts[static_cast<std::size_t>(j)]});
  for (const auto& m : peers) a.on_position(m);

  // Step 0: the request is all of Q, inside the creation box: no query.
  auto st = lockstep_state(*world, 0, world->starts[0]);
  auto r0 = a.step(st, 0.0);
  ASSERT_TRUE(r0.has_value());
  EXPECT_EQ(a.pending_query(), nullptr);
  AgentOutput o0 = ref.step(reference_input(ref, st, peers));
  EXPECT_EQ(r0->out.u, o0.u);
  EXPECT_EQ(r0->command.positions_used, 6u);
  const Box b0 = a.region().box;
  ASSERT_TRUE(r0->new_region.has_value());
  EXPECT_LT(b0.volume(), 0.01 * creation.volume());
  // The narrowed box: a writer still on the creation box or already on b0 delivers everything
  // inside b0, so b0 is certain for the next step.
  EXPECT_TRUE(agent::box_contains(a.certain_box(1), b0));
  EXPECT_TRUE(agent::box_contains(b0, a.certain_box(1)));

  // Step 1: the peers stay; the own UAV has moved 2 m along x. Still inside b0: no query.
  for (auto& m : peers) m.step = 0;
  for (const auto& m : peers) a.on_position(m);
  st = lockstep_state(*world, 1, world->starts[0] + Vec3(2, 0, 0));
  auto r1 = a.step(st, 10.0);
  ASSERT_TRUE(r1.has_value());
  AgentOutput o1 = ref.step(reference_input(ref, st, peers));
  EXPECT_EQ(r1->out.u, o1.u);
  const PositionFilter want = ref.filter();  // the request for step 2
  const Box req = agent::filter_box(want);
  ASSERT_GT(req.hi.x(), b0.hi.x());
  ASSERT_GT(req.lo.x(), b0.lo.x());

  // The step 1 positions: peer 1 inside b0 but outside the request (a writer still on b0 sends
  // it), peer 2 outside b0 but inside the request (a writer still on b0 withholds it).
  for (auto& m : peers) {
    m.step = 1;
    m.t = world->config.dt;  // the time of its step (the plausibility checks reject any other)
  }
  peers[0].position.x() = 0.5 * (b0.lo.x() + req.lo.x());
  peers[1].position.x() = 0.5 * (b0.hi.x() + req.hi.x());
  for (const auto& m : peers) {
    if (b0.contains(m.position)) a.on_position(m);
  }
  st = lockstep_state(*world, 2, world->starts[0] + Vec3(3, 0, 0));
  EXPECT_FALSE(a.step(st, 20.0).has_value());
  const runtime::PositionQueryMsg* q = a.pending_query();
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->sender, 0);
  EXPECT_EQ(q->step, 1);
  EXPECT_EQ(q->filter.centre, want.centre);
  EXPECT_EQ(q->filter.half_width, want.half_width);
  EXPECT_EQ(a.awaited(), (std::vector<int>{1, 2, 3, 4, 5, 6}));

  // Replies as every peer gives them: the position only when it passes the query's filter.
  auto reply = [&](const PositionMsg& m) {
    runtime::PositionReplyMsg r;
    r.sender = m.sender;
    r.recipient = 0;
    r.step = 1;
    r.inside = want.passes(m.position);
    r.position = m;
    return r;
  };
  for (std::size_t j = 0; j + 1 < peers.size(); ++j) a.on_reply(reply(peers[j]));
  EXPECT_FALSE(a.replies_complete());
  EXPECT_EQ(a.awaited(), std::vector<int>{6});
  EXPECT_FALSE(a.step(st, 20.1).has_value());  // still waiting for UAV 6
  a.on_reply(reply(peers.back()));
  ASSERT_TRUE(a.replies_complete());
  auto r2 = a.step(st, 20.2);
  ASSERT_TRUE(r2.has_value());
  EXPECT_EQ(a.pending_query(), nullptr);
  const AgentInput in2 = reference_input(ref, st, peers);
  ASSERT_EQ(in2.positions.size(), 5u);  // every peer but peer 1
  AgentOutput o2 = ref.step(in2);
  EXPECT_EQ(r2->command.positions_used, 5u);
  EXPECT_EQ(r2->out.u, o2.u);
  EXPECT_EQ(r2->out.diag.cell.neighbours, o2.diag.cell.neighbours);
  EXPECT_EQ(r2->command.cell_volume, o2.diag.cell.polytope.volume());

  const agent::NodeCounters& c = a.counters();
  EXPECT_EQ(c.queries, 1);
  EXPECT_EQ(c.box_uncovered, 1);
  EXPECT_EQ(c.replies_received, 6);
  EXPECT_EQ(c.reply_positions, 5);
  EXPECT_EQ(c.query_timeouts, 0);
  EXPECT_EQ(c.unverified_steps, 0);
  EXPECT_EQ(c.certain_box_misses, 0);  // peer 2 lay outside b0: its absence was expected

  // Answers from the node's own record: its step 1 position was st(1).p = start + (2, 0, 0).
  runtime::PositionQueryMsg ask;
  ask.sender = 4;
  ask.step = 1;
  ask.filter.centre = world->starts[0];
  ask.filter.half_width = 2.5;
  auto ans = a.answer(ask);
  ASSERT_TRUE(ans.has_value());
  EXPECT_EQ(ans->sender, 0);
  EXPECT_EQ(ans->recipient, 4);
  EXPECT_TRUE(ans->inside);
  EXPECT_EQ(ans->position.position, world->starts[0] + Vec3(2, 0, 0));
  ask.filter.half_width = 1.5;  // the position is 2 m away along x: outside
  ans = a.answer(ask);
  ASSERT_TRUE(ans.has_value());
  EXPECT_FALSE(ans->inside);
  EXPECT_FALSE(ans->position.position.allFinite());  // nothing of it travels
  ask.step = 40;  // not published (this node was not stepping then, e.g. dead and back later):
  ans = a.answer(ask);  // "not inside", which is true
  ASSERT_TRUE(ans.has_value());
  EXPECT_FALSE(ans->inside);
  ask.step = -5;  // older than its record: no answer
  EXPECT_FALSE(a.answer(ask).has_value());
  ask.step = 1;
  ask.sender = 0;  // its own query
  EXPECT_FALSE(a.answer(ask).has_value());
  EXPECT_EQ(a.counters().replies_sent, 3);
}

// A query some peer never answers (it died after the world's last alive mask): the node steps
// after the adapter gives up, and counts the step as unverified.
TEST(AgentNode, AbandonedQueryStepsAndCountsAnUnverifiedStep) {
  const auto world = cross_world();
  const int n = world->config.uav_count;
  agent::BoxPolicy tight;
  tight.grow_min = 0.0;
  tight.grow_fraction = 0.0;
  tight.keep_fraction = 0.0;
  tight.shrink_ratio = 1.0;
  agent::AgentNode a(world, 0, tight);
  a.announce();
  for (std::int64_t k = 0; k < 3; ++k) {
    // Each sample carries its step's time (the plausibility checks reject any other).
    const double t_prev = static_cast<double>(std::max<std::int64_t>(k - 1, 0)) * world->config.dt;
    for (int j = 1; j < n; ++j) {
      a.on_position({j, k - 1, t_prev, world->starts[static_cast<std::size_t>(j)]});
    }
    const auto st =
        lockstep_state(*world, k, world->starts[0] + Vec3(static_cast<double>(k), 0, 0));
    auto r = a.step(st, 10.0 * static_cast<double>(k));
    if (k < 2) {
      ASSERT_TRUE(r.has_value()) << k;
      continue;
    }
    ASSERT_FALSE(r.has_value());
    ASSERT_NE(a.pending_query(), nullptr);
    a.abandon_query();
    r = a.step(st, 25.0);
    ASSERT_TRUE(r.has_value());
    // Without replies it uses what the reader holds, cut to the request: all six here.
    EXPECT_EQ(r->command.positions_used, 6u);
  }
  EXPECT_EQ(a.counters().queries, 1);
  EXPECT_EQ(a.counters().query_timeouts, 1);
  EXPECT_EQ(a.counters().unverified_steps, 1);
}

// Ordered delivery does not wait for acknowledgements (docs/runtime.md, "Lock-step"): a sample
// that still arrives after the step that needed it is counted, once; one the step would not have
// used (outside its request), a repeat, or one on time, is not.
TEST(AgentNode, LockstepCountsASampleThatArrivesAfterTheStepThatNeededIt) {
  const auto world = cross_world();
  const int n = world->config.uav_count;
  agent::PlausibilityLimits anywhere;
  anywhere.speed_factor = 1e9;
  agent::AgentNode a(world, 0, agent::BoxPolicy{}, anywhere);
  a.announce();
  const auto at = [&](int j) { return world->starts[static_cast<std::size_t>(j)]; };
  for (int j = 1; j < n; ++j) a.on_position({j, -1, 0.0, at(j)});
  ASSERT_TRUE(a.step(lockstep_state(*world, 0, at(0)), 0.0).has_value());
  // Step 1 on the cache, peer 6's step-0 position missing.
  for (int j = 1; j < n - 1; ++j) a.on_position({j, 0, 0.0, at(j)});
  const auto r1 = a.step(lockstep_state(*world, 1, at(0)), 1.0);
  ASSERT_TRUE(r1.has_value());
  ASSERT_EQ(a.pending_query(), nullptr);
  EXPECT_EQ(r1->command.positions_used, static_cast<std::uint32_t>(n - 2));
  EXPECT_EQ(a.counters().late_samples, 0);
  a.on_position({1, 0, 0.0, at(1)});  // a repeat of one it used
  EXPECT_EQ(a.counters().late_samples, 0);
  a.on_position({n - 1, 0, 0.0, at(n - 1)});  // inside the request: step 1 missed it
  EXPECT_EQ(a.counters().late_samples, 1);
  ASSERT_TRUE(r1->input.positions.size() < static_cast<std::size_t>(n - 1));
  const Vec3 far = at(0) + Vec3(0, 0, 5.0 * world->config.region.diameter());
  a.on_position({n - 1, 0, 0.0, far});  // outside it: step 1 would not have used it
  EXPECT_EQ(a.counters().late_samples, 1);
  // Bitsets: one of step 0 after step 1 is late; one of step 1 is on time for step 2.
  BitsetMsg b;
  b.sender = 1;
  b.recipients = {0};
  b.step = 0;
  b.words.assign((world->targets.size() + 63) / 64, 0);
  a.on_bitset(b, 0);
  EXPECT_EQ(a.counters().late_samples, 2);
  b.step = 1;
  a.on_bitset(b, 0);
  EXPECT_EQ(a.counters().late_samples, 2);
}

TEST(AgentNode, BoxCoversTheRequestWithHysteresis) {
  const auto world = paper_world(1.0);
  agent::AgentNode a(world, 0);
  a.announce();
  const Box b0 = a.region().box;
  // The first request is all of Q (nothing known yet); the box holds it with a margin.
  EXPECT_TRUE(agent::box_contains(b0, world->config.region));
  PositionFilter f;
  f.centre = Vec3(50, 50, 20);
  f.half_width = 30;
  EXPECT_TRUE(agent::box_contains(b0, agent::filter_box(f)));
}

TEST(PositionFilter, BallsCutTheBoxAndShrinkAndBound) {
  PositionFilter f;
  f.centre = Vec3(0, 0, 0);
  f.half_width = 10;
  EXPECT_TRUE(f.passes(Vec3(9, -9, 9)));
  EXPECT_FALSE(f.passes(Vec3(10.5, 0, 0)));
  f.flower = true;  // no balls: nothing passes
  EXPECT_FALSE(f.passes(Vec3(0, 0, 0)));
  f.balls = {{Vec3(5, 0, 0), 2.0}, {Vec3(-5, 0, 0), 1.0}};
  EXPECT_TRUE(f.passes(Vec3(6.9, 0, 0)));
  EXPECT_TRUE(f.passes(Vec3(-5, 0.99, 0)));
  EXPECT_FALSE(f.passes(Vec3(0, 0, 0)));     // inside the box, in no ball
  EXPECT_FALSE(f.passes(Vec3(5, 2.01, 0)));  // just outside the first ball
  const Box b = f.bounds();
  EXPECT_EQ(b.lo, Vec3(-6, -2, -2));
  EXPECT_EQ(b.hi, Vec3(7, 2, 2));
  const PositionFilter s = f.shrunk(1.5);
  EXPECT_DOUBLE_EQ(s.half_width, 8.5);
  ASSERT_EQ(s.balls.size(), 1u);  // the 1 m ball vanished
  EXPECT_DOUBLE_EQ(s.balls[0].radius, 0.5);
  EXPECT_FALSE(s.passes(Vec3(-5, 0, 0)));
}

// Three UAVs on a line: UAV 2, 140 m behind UAV 1, cannot cut UAV 0's cell {x <= 20} (every ball
// of its flower, centred at a vertex at x = 0 or 20 and through p_0, has a radius of at most
// |(20, 0, 0) - p_0| = 97.1 m and lies at least 150 m from p_2), so the flower rule does not ask
// for it; Cortes et al.'s radius (2 x 97.1 m) does.
TEST(PositionFilter, FlowerRuleLeavesOutAGeneratorThatCannotCutTheCell) {
  for (const PositionExchange rule :
       {PositionExchange::kAdaptiveRadius, PositionExchange::kFlower}) {
    ScenarioConfig c = test::paper_scenario(1.0, LawVariant::kPaperNormalised);
    c.position_exchange = rule;
    c.uav_count = 3;
    c.start.positions = {Vec3(10, 90, 35), Vec3(30, 90, 35), Vec3(170, 90, 35)};
    const auto world = Scenario::build(c);
    AgentCore core(world, 0);
    KinematicState s;
    s.p = c.start.positions[0];
    core.announce(s);
    AgentInput in;
    in.step = 0;
    in.measured = s;
    in.positions = {PositionMsg{1, -1, 0.0, c.start.positions[1]},
                    PositionMsg{2, -1, 0.0, c.start.positions[2]}};
    const AgentOutput out = core.step(in);
    EXPECT_TRUE(out.diag.radius_sufficient);
    EXPECT_EQ(out.diag.cell.neighbours, std::vector<int>{1});
    EXPECT_TRUE(out.filter.passes(c.start.positions[1])) << to_string(rule);
    EXPECT_EQ(out.filter.passes(c.start.positions[2]), rule == PositionExchange::kAdaptiveRadius)
        << to_string(rule);
    EXPECT_EQ(out.filter.flower, rule == PositionExchange::kFlower);
  }
}

TEST(AgentNode, LockstepDropsADeadPeerOnlyFromTheWorldsMask) {
  const auto world = paper_world(1.0);
  agent::AgentNode a(world, 0);
  a.announce();
  a.on_peer_lost(3);
  EXPECT_TRUE(a.dropped().empty());  // lock-step: wait for the world's decision
  runtime::StateMsg s;
  s.uav = 0;
  s.step = 0;
  s.s.p = world->starts[0];
  s.alive = {1, 1, 1, 0, 1};
  ASSERT_TRUE(a.step(s, 0.0).has_value());
  EXPECT_EQ(a.dropped(), std::set<int>{3});
  // A stale state is not stepped again.
  EXPECT_FALSE(a.step(s, 0.0).has_value());
  EXPECT_EQ(a.counters().stale_states, 1);
}

TEST(AgentNode, OnlyAnAnnouncementThatPassesTheChecksCountsAPeerAsAnnounced) {
  const auto world = paper_world(1.0);
  agent::AgentNode a(world, 0);
  a.announce();
  // A forger speaking for UAV 2 (unsecured) announces it far from its start: not counted, so
  // the agent does not report ready before the real announcement is in.
  a.on_position(PositionMsg{2, -1, 0.0, world->starts[2] + Vec3(10.0, 0.0, 0.0)});
  EXPECT_EQ(a.peers_announced(), 0u);
  a.on_position(PositionMsg{2, -1, 0.0, world->starts[2]});
  a.on_position(PositionMsg{3, -1, 0.0, world->starts[3]});
  a.on_position(PositionMsg{3, -1, 0.0, world->starts[3]});  // a duplicate counts once
  EXPECT_EQ(a.peers_announced(), 2u);
}

TEST(WorldCore, LockstepWaitsForEveryLiveAgentAndDeadOnesBrake) {
  const auto world = paper_world(1.0);
  worldsim::WorldCore wc(world, worldsim::WorldOptions{});
  ASSERT_FALSE(wc.begin_step());
  EXPECT_EQ(wc.unanswered().size(), 5u);
  runtime::CommandMsg c;
  c.step = 0;
  for (int i = 0; i < 4; ++i) {
    c.sender = i;
    c.u = Vec3(1, 0, 0);
    wc.on_command(c);
  }
  EXPECT_EQ(wc.unanswered(), std::vector<int>{4});
  c.sender = 4;
  c.step = 7;  // an answer to another step does not count
  wc.on_command(c);
  EXPECT_FALSE(wc.all_answered());
  wc.declare_dead(4, "test");
  EXPECT_TRUE(wc.all_answered());
  EXPECT_EQ(wc.alive_count(), 4);
  ASSERT_FALSE(wc.end_step());
  ASSERT_FALSE(wc.begin_step());
  const auto states = wc.states();
  ASSERT_EQ(states.size(), 4u);  // the dead UAV gets no state
  EXPECT_EQ(states[0].alive[4], 0);
  // eq. (6) with u = (1, 0, 0) over dt from rest.
  const double dt = world->config.dt;
  EXPECT_DOUBLE_EQ(states[0].s.v.x(), dt);
  EXPECT_DOUBLE_EQ(states[0].s.p.x(), world->starts[0].x() + 0.5 * dt * dt);
}

}  // namespace
}  // namespace uavinspect
