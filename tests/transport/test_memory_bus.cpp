// The in-memory bus (transport/memory_bus.hpp): the delivery contract of the transport seam, and
// the seeded fault model, against counts worked out by hand or binomial bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "test_support.hpp"
#include "uavinspect/transport/memory_bus.hpp"
#include "uavinspect/transport/sequence.hpp"

namespace uavinspect::runtime {
namespace {

PositionMsg position(int sender, std::int64_t step, const Vec3& p) {
  return PositionMsg{sender, step, 0.01 * static_cast<double>(step), p};
}

AgentInbox receive(MemoryBus& bus, int id) {
  AgentInbox in;
  bus.agent(id).receive(in);
  return in;
}

TEST(MemoryBus, PositionsArriveOneStepLaterOnlyInsideTheReadersBox) {
  MemoryBus bus(3);
  bus.set_step(0);
  bus.agent(1).set_position_region(Box{{0, 0, 0}, {10, 10, 10}});
  bus.agent(0).send(position(0, 0, {5, 5, 5}));
  bus.agent(2).send(position(2, 0, {50, 5, 5}));
  EXPECT_TRUE(receive(bus, 1).positions.empty());  // the step it was sent in: not yet
  bus.set_step(1);
  const AgentInbox a1 = receive(bus, 1);
  ASSERT_EQ(a1.positions.size(), 1U);  // agent 2's is outside agent 1's box
  EXPECT_EQ(a1.positions[0].sender, 0);
  const AgentInbox a0 = receive(bus, 0);  // no box set: everything but its own
  ASSERT_EQ(a0.positions.size(), 1U);
  EXPECT_EQ(a0.positions[0].sender, 2);
  EXPECT_EQ(bus.counters().filtered, 1);
  EXPECT_TRUE(receive(bus, 1).empty());  // taken once
}

TEST(MemoryBus, BitsetsRepliesAndStatesReachOnlyTheirAddressee) {
  MemoryBus bus(4);
  bus.set_step(3);
  BitsetMsg b;
  b.sender = 0;
  b.step = 3;
  b.words = {0b101};
  b.recipients = {1, 3};
  bus.agent(0).send(b);
  PositionQueryMsg q;
  q.sender = 2;
  q.step = 2;
  bus.agent(2).send(q);
  PositionReplyMsg r;
  r.sender = 1;
  r.recipient = 2;
  r.step = 2;
  bus.agent(1).send(r);
  StateMsg s;
  s.uav = 3;
  s.step = 3;
  bus.world().send(s);
  // Queries, replies and states belong to the step they are sent in; bitsets come a step later.
  const AgentInbox now2 = receive(bus, 2), now3 = receive(bus, 3), now0 = receive(bus, 0);
  EXPECT_EQ(now2.replies.size(), 1U);
  EXPECT_TRUE(now2.queries.empty());  // its own query is not sent back
  EXPECT_EQ(now3.states.size(), 1U);
  EXPECT_EQ(now3.queries.size(), 1U);
  EXPECT_EQ(now0.queries.size(), 1U);
  EXPECT_TRUE(now3.bitsets.empty());
  bus.set_step(4);
  for (int id : {1, 3}) {
    const AgentInbox in = receive(bus, id);
    ASSERT_EQ(in.bitsets.size(), 1U) << id;
    EXPECT_EQ(in.bitsets[0].recipients, std::vector<int>{id});
    EXPECT_EQ(in.bitsets[0].words, b.words);
  }
  EXPECT_TRUE(receive(bus, 2).bitsets.empty());
  CommandMsg c;
  c.sender = 3;
  c.step = 4;
  bus.agent(3).send(c);
  WorldInbox w;
  bus.world().receive(w);
  ASSERT_EQ(w.commands.size(), 1U);  // commands too belong to their step
  EXPECT_EQ(w.commands[0].sender, 3);
}

TEST(MemoryBus, ABoxReachesTheWritersBoxLagStepsLate) {
  FaultModel f;
  f.box_lag_steps = 2;
  MemoryBus bus(2, f);
  bus.set_step(0);
  bus.agent(1).set_position_region(Box{{0, 0, 0}, {10, 10, 10}});
  bus.set_step(5);
  bus.agent(1).set_position_region(Box{{100, 0, 0}, {110, 10, 10}});
  // Sent at steps 5, 6, 7 from inside the old box: the new one applies from step 5 + 2 on.
  for (std::int64_t s = 5; s <= 7; ++s) {
    bus.set_step(s);
    bus.agent(0).send(position(0, s, {5, 5, 5}));
  }
  bus.set_step(20);
  const AgentInbox in = receive(bus, 1);
  ASSERT_EQ(in.positions.size(), 2U);
  EXPECT_EQ(in.positions[0].step, 5);
  EXPECT_EQ(in.positions[1].step, 6);
}

/// Sends `n` positions from agent 0 at step 0 and counts what agent 1 receives by step 1000.
std::vector<PositionMsg> burst(const FaultModel& f, int n, std::map<std::int64_t, int>* arrival) {
  MemoryBus bus(2, f);
  bus.set_step(0);
  for (int i = 0; i < n; ++i) bus.agent(0).send(position(0, i, {1, 1, 1}));
  std::vector<PositionMsg> got;
  for (std::int64_t s = 1; s <= 1000; ++s) {
    bus.set_step(s);
    const AgentInbox in = receive(bus, 1);
    for (const PositionMsg& m : in.positions) {
      got.push_back(m);
      if (arrival) ++(*arrival)[s];
    }
  }
  return got;
}

TEST(MemoryBus, DropsAtTheConfiguredRateWithinABinomialBound) {
  FaultModel f;
  f.drop = 0.2;
  f.seed = 11;
  const int n = 20000;
  const double got = static_cast<double>(burst(f, n, nullptr).size()) / n;
  // 4 standard deviations of a binomial proportion: 4 sqrt(0.2 * 0.8 / n) = 0.0113.
  EXPECT_NEAR(got, 0.8, 4.0 * std::sqrt(0.2 * 0.8 / n));
}

TEST(MemoryBus, DelayAndJitterSpreadArrivalsUniformlyAndReorder) {
  FaultModel f;
  f.delay_steps = 3;
  f.jitter_steps = 4;
  f.seed = 5;
  const int n = 5000;
  std::map<std::int64_t, int> arrival;
  const std::vector<PositionMsg> got = burst(f, n, &arrival);
  ASSERT_EQ(static_cast<int>(got.size()), n);
  // Sent at step 0: due at 0 + 1 + 3 + U{0..4}, i.e. steps 4..8, each with probability 1/5.
  ASSERT_EQ(arrival.size(), 5U);
  EXPECT_EQ(arrival.begin()->first, 4);
  EXPECT_EQ(arrival.rbegin()->first, 8);
  for (const auto& [step, count] : arrival) {
    EXPECT_NEAR(static_cast<double>(count) / n, 0.2, 4.0 * std::sqrt(0.2 * 0.8 / n)) << step;
  }
  bool reordered = false;
  for (std::size_t i = 1; i < got.size(); ++i) reordered |= got[i].step < got[i - 1].step;
  EXPECT_TRUE(reordered);
}

TEST(MemoryBus, DuplicatesArriveTwice) {
  FaultModel f;
  f.duplicate = 0.25;
  f.seed = 3;
  const int n = 8000;
  const std::vector<PositionMsg> got = burst(f, n, nullptr);
  std::map<std::int64_t, int> copies;
  for (const PositionMsg& m : got) ++copies[m.step];
  ASSERT_EQ(static_cast<int>(copies.size()), n);  // every sample at least once
  int twice = 0;
  for (const auto& [step, c] : copies) {
    EXPECT_LE(c, 2);
    twice += c == 2;
  }
  EXPECT_NEAR(static_cast<double>(twice) / n, 0.25, 4.0 * std::sqrt(0.25 * 0.75 / n));
}

TEST(MemoryBus, APartitionCutsOnlyTheLinksAcrossItAndOnlyWhileItLasts) {
  FaultModel f;
  f.partitions.push_back({10, 20, {0, 1}});
  MemoryBus bus(3, f);
  std::map<int, std::set<std::int64_t>> seen;  // receiver -> steps of agent 0's positions
  for (std::int64_t s = 0; s < 30; ++s) {
    bus.set_step(s);
    bus.agent(0).send(position(0, s, {1, 1, 1}));
    for (int id : {1, 2}) {
      for (const PositionMsg& m : receive(bus, id).positions) seen[id].insert(m.step);
    }
  }
  EXPECT_EQ(seen[1].size(), 29U);  // same side: everything sent before step 29
  EXPECT_EQ(seen[2].size(), 19U);  // across: the 10 sent in [10, 20) are lost
  for (std::int64_t s = 10; s < 20; ++s) EXPECT_FALSE(seen[2].count(s)) << s;
  EXPECT_EQ(bus.counters().partitioned, 10);
}

TEST(MemoryBus, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  FaultModel f;
  f.drop = 0.3;
  f.jitter_steps = 3;
  f.duplicate = 0.1;
  const auto steps = [](const std::vector<PositionMsg>& v) {
    std::vector<std::int64_t> s;
    for (const PositionMsg& m : v) s.push_back(m.step);
    return s;
  };
  f.seed = 7;
  const auto a = steps(burst(f, 500, nullptr)), b = steps(burst(f, 500, nullptr));
  f.seed = 8;
  const auto c = steps(burst(f, 500, nullptr));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(MemoryBus, ADisconnectedAgentIsReportedToItsPeersAndTheWorld) {
  MemoryBus bus(3);
  bus.set_step(4);
  bus.disconnect(1);
  bus.agent(1).send(position(1, 4, {1, 1, 1}));  // discarded
  bus.set_step(5);
  EXPECT_EQ(receive(bus, 0).peers_lost, std::vector<int>{1});
  const AgentInbox a2 = receive(bus, 2);
  EXPECT_EQ(a2.peers_lost, std::vector<int>{1});
  EXPECT_TRUE(a2.positions.empty());
  WorldInbox w;
  bus.world().receive(w);
  ASSERT_EQ(w.agents_lost.size(), 1U);
  EXPECT_EQ(w.agents_lost[0].id, 1);
}

TEST(FaultModelText, ParsesEveryKeyAndWritesItBack) {
  const FaultModel f = parse_fault_model(
      "drop=0.2,delay=10,jitter=5,duplicate=0.01,seed=42,box_lag=1,world,partition=200:2200:0+1+2",
      "--faults");
  EXPECT_EQ(f.drop, 0.2);
  EXPECT_EQ(f.delay_steps, 10);
  EXPECT_EQ(f.jitter_steps, 5);
  EXPECT_EQ(f.duplicate, 0.01);
  EXPECT_EQ(f.seed, 42U);
  EXPECT_EQ(f.box_lag_steps, 1);
  EXPECT_TRUE(f.world_links);
  ASSERT_EQ(f.partitions.size(), 1U);
  EXPECT_EQ(f.partitions[0].from_step, 200);
  EXPECT_EQ(f.partitions[0].to_step, 2200);
  EXPECT_EQ(f.partitions[0].group, (std::vector<int>{0, 1, 2}));
  const FaultModel g = parse_fault_model(to_string(f), "--faults");
  EXPECT_EQ(to_string(g), to_string(f));
  EXPECT_FALSE(f.ideal());
  EXPECT_TRUE(parse_fault_model("seed=3", "--faults").ideal());
}

TEST(FaultModelText, BadTextIsAnErrorNamingTheOptionAndTheValue) {
  for (const char* bad : {"drop=1.5", "drop=x", "delay=-1", "speed=3", "partition=5:5:1",
                          "partition=1:9:", "jitter"}) {
    const std::string msg = test::error_of([&] { parse_fault_model(bad, "--faults"); });
    EXPECT_EQ(msg.rfind(std::string("--faults: value '") + bad + "': expected ", 0), 0U) << msg;
  }
}

// Sequence numbers as a reader sees them: in order, a gap, a late sample filling it, a
// duplicate, samples from before the first one seen, and gaps the box filter explains.
TEST(SequenceTracker, CountsGapsLateSamplesAndDuplicatesExactly) {
  runtime::SequenceTracker t;
  runtime::LinkCounters c;
  for (std::uint32_t s : {5u, 6u, 9u}) t.on(s, c);  // starts at 5; 7 and 8 missing
  EXPECT_EQ(c.received, 3);
  EXPECT_EQ(c.gaps, 2);
  t.on(7, c);  // late, fills a gap
  EXPECT_EQ(c.gaps, 1);
  EXPECT_EQ(c.late, 1);
  t.on(7, c);  // seen already
  EXPECT_EQ(c.duplicates, 1);
  t.on(3, c);  // written before the first one seen
  t.on(4, c);
  EXPECT_EQ(c.late, 3);
  EXPECT_EQ(c.gaps, 1);
  EXPECT_EQ(t.on(12, c), 2u);  // 10 and 11 skipped ...
  t.filtered(2, c);            // ... by the writer's filter: not lost
  EXPECT_EQ(c.gaps, 1);
  EXPECT_EQ(c.filtered, 2);
  EXPECT_EQ(c.received, 8);
}

}  // namespace
}  // namespace uavinspect::runtime
