// The agent and world logic without DDS: N AgentNodes and a WorldCore exchanging messages
// through an in-memory bus that delivers what the DDS readers would (positions inside each
// reader's box, bitsets to their recipient), in lock-step. The result must be bit-identical to
// run_mission(): this is what makes the distributed lock-step run reproduce the in-process one.
#include <gtest/gtest.h>

#include "agent_node.hpp"
#include "uavinspect/config.hpp"
#include "world_core.hpp"

namespace uavinspect {
namespace {

std::shared_ptr<const World> paper_world(double time_limit) {
  ScenarioConfig c = parse_config("simulation:\n  time_limit: " + std::to_string(time_limit) + "\n",
                                  "test.yaml");
  return World::build(c);
}

TEST(AgentNode, LockstepBusRunIsBitIdenticalToRunMission) {
  const auto world = paper_world(3.0);
  const int n = world->config.uav_count;
  worldsim::WorldCore wc(world, worldsim::WorldOptions{});
  std::vector<agent::AgentNode> nodes;
  for (int i = 0; i < n; ++i) nodes.emplace_back(world, i);
  // The bus: every position goes to every node whose box contains it (the writer-side filter).
  auto deliver_position = [&](const PositionMsg& m, const std::vector<Box>& boxes) {
    for (int j = 0; j < n; ++j) {
      if (boxes[static_cast<std::size_t>(j)].contains(m.position)) nodes[static_cast<std::size_t>(j)].on_position(m);
    }
  };
  std::vector<Box> boxes(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    nodes[static_cast<std::size_t>(i)].announce();
    boxes[static_cast<std::size_t>(i)] = nodes[static_cast<std::size_t>(i)].box();
  }
  for (int i = 0; i < n; ++i) {
    PositionMsg a;
    a.sender = i;
    a.step = -1;
    a.position = world->starts[static_cast<std::size_t>(i)];
    deliver_position(a, boxes);
  }
  std::int64_t steps = 0;
  while (!wc.begin_step()) {
    const auto states = wc.states();
    std::vector<agent::StepResult> out;
    for (int i = 0; i < n; ++i) {
      auto r = nodes[static_cast<std::size_t>(i)].step(states[static_cast<std::size_t>(i)]);
      ASSERT_TRUE(r.has_value());
      out.push_back(*r);
    }
    // Boxes in force while the step's samples are written: the ones set at the previous step.
    for (int i = 0; i < n; ++i) {
      const agent::StepResult& r = out[static_cast<std::size_t>(i)];
      deliver_position(r.out.position, boxes);
      if (r.out.bitset) {
        for (int rec : r.out.bitset->recipients) {
          BitsetMsg b = *r.out.bitset;
          b.recipients = {rec};
          nodes[static_cast<std::size_t>(rec)].on_bitset(b, rec);
        }
      }
      wc.on_command(r.command);
    }
    for (int i = 0; i < n; ++i) boxes[static_cast<std::size_t>(i)] = nodes[static_cast<std::size_t>(i)].box();
    ASSERT_TRUE(wc.all_answered());
    ++steps;
    if (wc.end_step()) break;
  }
  const MissionResult d = wc.finish();
  const MissionResult r = run_mission(world, MissionOptions{});
  ASSERT_EQ(d.steps, r.steps);
  ASSERT_EQ(d.series.size(), r.series.size());
  for (std::size_t s = 0; s < r.series.size(); ++s) {
    ASSERT_EQ(d.series[s].cost, r.series[s].cost) << "step " << s;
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
  for (const auto& a : nodes) EXPECT_EQ(a.counters().box_uncovered, 0) << "agent " << a.id();
}

TEST(AgentNode, BoxCoversTheRequestWithHysteresis) {
  const auto world = paper_world(1.0);
  agent::AgentNode a(world, 0);
  a.announce();
  const Box b0 = a.box();
  // The first request is all of Q (nothing known yet); the box holds it with a margin.
  EXPECT_TRUE(agent::box_contains(b0, world->config.region));
  PositionFilter f;
  f.centre = Vec3(50, 50, 20);
  f.half_width = 30;
  EXPECT_TRUE(agent::box_contains(b0, agent::filter_box(f)));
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
  ASSERT_TRUE(a.step(s).has_value());
  EXPECT_EQ(a.dropped(), std::set<int>{3});
  // A stale state is not stepped again.
  EXPECT_FALSE(a.step(s).has_value());
  EXPECT_EQ(a.counters().stale_states, 1);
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
