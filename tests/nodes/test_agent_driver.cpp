// The agent driver's rejoin path against a scripted link: what it sends for the states and the
// status the world would have sent an agent that was stopped, declared dead and woken again.
#include <gtest/gtest.h>

#include <deque>

#include "test_support.hpp"
#include "uavinspect/agent_node/agent_driver.hpp"

namespace uavinspect {
namespace {

// Hands the driver one scripted inbox per receive() and records what it sends.
class ScriptedLink : public runtime::AgentLink {
 public:
  std::deque<runtime::AgentInbox> script;
  std::vector<runtime::CommandMsg> commands;
  std::vector<runtime::AgentHello> hellos;
  std::vector<runtime::PositionQueryMsg> queries;

  void send(const PositionMsg&) override {}
  void send(const BitsetMsg&) override {}
  void send(const runtime::PositionQueryMsg& m) override { queries.push_back(m); }
  void send(const runtime::PositionReplyMsg&) override {}
  void send(const runtime::CommandMsg& m) override { commands.push_back(m); }
  void send(const runtime::AgentHello& m) override { hellos.push_back(m); }
  void set_position_region(const runtime::PositionRegion&) override {}
  void flush() override {}
  void receive(runtime::AgentInbox& inbox) override {
    if (script.empty()) return;
    inbox = std::move(script.front());
    script.pop_front();
  }
};

// UAV 0's lock-step state of `step`, its peers dead in the world's view (so that the step needs
// no peer position and is taken at once).
runtime::StateMsg state(const Scenario& s, std::int64_t step) {
  runtime::StateMsg m;
  m.uav = 0;
  m.step = step;
  m.t = static_cast<double>(step) * s.config.dt;
  m.s.p = s.starts[0];
  m.alive.assign(static_cast<std::size_t>(s.config.uav_count), 0);
  m.alive[0] = 1;
  m.mode = runtime::ClockMode::kLockstep;
  m.seq = static_cast<std::uint32_t>(step + 1);
  return m;
}

runtime::StatusMsg running_with_self_dead(const Scenario& s, std::int64_t step) {
  runtime::StatusMsg m;
  m.phase = runtime::Phase::kRunning;
  m.step = step;
  m.uav_count = static_cast<std::uint32_t>(s.config.uav_count);
  m.alive.assign(m.uav_count, 0);
  return m;
}

TEST(AgentDriver, StatesFromBeforeTheDeathAreSkippedAfterTheRejoinRequest) {
  const auto world = Scenario::build(test::paper_scenario(5.0, LawVariant::kComplete));
  ScriptedLink link;
  agent::AgentDriver driver(world, 0, link);
  driver.start();
  // Steps 0-2 arrive and are answered.
  for (std::int64_t k = 0; k <= 2; ++k) {
    runtime::AgentInbox in;
    in.states.push_back(state(*world, k));
    link.script.push_back(std::move(in));
    driver.pump();
  }
  ASSERT_EQ(link.commands.size(), 3u);
  // Stopped after step 2: the world declared it dead at step 40 (no state since step 5); woken,
  // the agent reads states 3 and 4 with that status, then states 5 of its backlog.
  runtime::AgentInbox woken;
  woken.states = {state(*world, 3), state(*world, 4)};
  woken.status.push_back(running_with_self_dead(*world, 40));
  link.script.push_back(std::move(woken));
  driver.pump();
  EXPECT_EQ(link.hellos.size(), 1u) << "one rejoin request";
  runtime::AgentInbox backlog;
  backlog.states = {state(*world, 5)};
  link.script.push_back(std::move(backlog));
  driver.pump();
  EXPECT_EQ(link.commands.size(), 3u) << "no command for a state of before the death";
  EXPECT_TRUE(link.queries.empty());
  EXPECT_EQ(driver.counters().states_before_death, 1);
  // Readmitted at step 43: that state is stepped on at once.
  runtime::AgentInbox readmitted;
  readmitted.states = {state(*world, 43)};
  link.script.push_back(std::move(readmitted));
  EXPECT_EQ(driver.pump(), 1);
  ASSERT_EQ(link.commands.size(), 4u);
  EXPECT_EQ(link.commands.back().step, 43);
}

TEST(AgentDriver, TheWorldsRejoinStatusArrivingWithTheFirstNewStateDoesNotDropIt) {
  const auto world = Scenario::build(test::paper_scenario(5.0, LawVariant::kComplete));
  ScriptedLink link;
  agent::AgentDriver driver(world, 0, link);
  driver.start();
  runtime::AgentInbox first;
  first.states.push_back(state(*world, 0));
  link.script.push_back(std::move(first));
  driver.pump();
  ASSERT_EQ(link.commands.size(), 1u);
  // Declared dead at step 10; the agent asks to rejoin.
  runtime::AgentInbox dead;
  dead.status.push_back(running_with_self_dead(*world, 10));
  link.script.push_back(std::move(dead));
  driver.pump();
  ASSERT_EQ(link.hellos.size(), 1u);
  // The world readmits it from step 13 and says so in a status of step 12, in which it is still
  // dead; that status comes in one read with state 13 (states are taken first).
  runtime::AgentInbox readmitted;
  readmitted.states = {state(*world, 13)};
  readmitted.status.push_back(running_with_self_dead(*world, 12));
  link.script.push_back(std::move(readmitted));
  EXPECT_EQ(driver.pump(), 1) << "state 13 is stepped on";
  ASSERT_EQ(link.commands.size(), 2u);
  EXPECT_EQ(link.commands.back().step, 13);
  EXPECT_EQ(link.hellos.size(), 1u) << "no second rejoin request for a stale status";
  // A real death later (a status at or after the newest state) is still acted on.
  runtime::AgentInbox again;
  again.status.push_back(running_with_self_dead(*world, 20));
  link.script.push_back(std::move(again));
  driver.pump();
  EXPECT_EQ(link.hellos.size(), 2u);
}

}  // namespace
}  // namespace uavinspect
