// What real fleets meet, in process (docs/runtime.md, "Failure handling"): the world's autopilot
// (clamp, rejection, the offboard-loss hold), the proximity sensor, lost peers kept as obstacles,
// and whole missions with crashed, hung, restarted agents, loss, delay and partitions over the
// in-memory bus, each checked for completeness and for every kind of violation, the dead UAVs'
// included.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "test_support.hpp"
#include "uavinspect/agent_node/peer_watch.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/world_core/world_core.hpp"

namespace uavinspect {
namespace {

using runtime::ClockMode;

std::shared_ptr<const Scenario> paper_world(double time_limit, LawVariant law) {
  return Scenario::build(test::paper_scenario(time_limit, law));
}

// The half-size stand-in of the runtime tests (78 x 39 x 13 m, centred) under the complete law:
// five UAVs finish it in about 30 s.
std::shared_ptr<const Scenario> small_world(double time_limit) {
  return Scenario::build(
      parse_config("object:\n  scale: 0.5\n  center_in_region: true\n"
                   "control:\n  law: complete\nsimulation:\n  time_limit: " +
                       std::to_string(time_limit) + "\n",
                   "small.yaml"));
}

void expect_no_violation(const MissionResult& r, const std::string& what) {
  const SafetyReport& s = r.safety;
  EXPECT_EQ(s.clearance_violations, 0) << what << ": min clearance " << s.min_clearance;
  EXPECT_EQ(s.separation_violations, 0) << what << ": min separation " << s.min_separation;
  EXPECT_EQ(s.speed_violations, 0) << what << ": peak speed " << s.peak_speed;
  EXPECT_EQ(s.accel_violations, 0) << what << ": peak |u| " << s.peak_accel;
  EXPECT_EQ(s.region_violations, 0) << what;
  EXPECT_FALSE(r.diverged) << what;
}

void expect_reachable_done(const MissionResult& r, const std::string& what) {
  ASSERT_GT(r.reachable_targets, 0) << what;
  EXPECT_EQ(r.reachable_inspected, r.reachable_targets) << what << " at t = " << r.end_time;
}

runtime::CommandMsg command(int uav, std::int64_t step, const Vec3& u) {
  runtime::CommandMsg c;
  c.sender = uav;
  c.step = step;
  c.u = u;
  return c;
}

// One lock-step step of `wc` with `u` for every UAV.
void step_all(worldsim::WorldCore& wc, const Vec3& u) {
  ASSERT_FALSE(wc.begin_step());
  (void)wc.states();
  for (int i = 0; i < wc.world().config.uav_count; ++i) wc.on_command(command(i, wc.step(), u));
  ASSERT_FALSE(wc.end_step());
}

TEST(Autopilot, ForgedCommandOf1000IsClampedToAMaxAndCounted) {
  const auto world = paper_world(1.0, LawVariant::kComplete);
  worldsim::WorldCore wc(world, worldsim::WorldOptions{});
  ASSERT_TRUE(wc.clamps());
  ASSERT_FALSE(wc.begin_step());
  (void)wc.states();
  for (int i = 0; i < 5; ++i)
    wc.on_command(command(i, 0, i == 2 ? Vec3(0, 1000, 0) : Vec3::Zero()));
  ASSERT_FALSE(wc.end_step());
  ASSERT_FALSE(wc.begin_step());
  const auto states = wc.states();
  // eq. (6) over dt from rest with |u| = a_max along y.
  const double dt = world->config.dt, a = world->config.a_max;
  EXPECT_DOUBLE_EQ(states[2].s.v.y(), a * dt);
  EXPECT_DOUBLE_EQ(states[2].s.p.y(), world->starts[2].y() + 0.5 * a * dt * dt);
  EXPECT_EQ(wc.autopilot()[2].clamped, 1);
  EXPECT_EQ(wc.autopilot()[0].clamped, 0);
  EXPECT_EQ(wc.finish().safety.accel_violations, 0);
}

TEST(Autopilot, ForgedCommandAtFullSpeedIsClampedAndKeepsTheSpeedLimit) {
  const auto world = paper_world(5.0, LawVariant::kComplete);
  worldsim::WorldCore wc(world, worldsim::WorldOptions{});
  const double dt = world->config.dt, a = world->config.a_max, v_max = world->config.v_max;
  // Accelerate every UAV along +x at a_max until UAV 2 flies at v_max (eq. 6: v = k a dt).
  const int k_full = static_cast<int>(std::ceil(v_max / (a * dt)));
  for (int k = 0; k < k_full; ++k) step_all(wc, Vec3(v_max / (k_full * dt), 0, 0));
  ASSERT_FALSE(wc.begin_step());
  ASSERT_NEAR(wc.states()[2].s.v.x(), v_max, 1e-9);
  // Then a forged 1000 m/s^2 along +x, further out of the envelope.
  for (int i = 0; i < 5; ++i) {
    wc.on_command(command(i, wc.step(), i == 2 ? Vec3(1000, 0, 0) : Vec3::Zero()));
  }
  ASSERT_FALSE(wc.end_step());
  ASSERT_FALSE(wc.begin_step());
  EXPECT_LE(wc.states()[2].s.v.norm(), v_max * (1 + 1e-12));
  EXPECT_EQ(wc.autopilot()[2].clamped, 1);
  const MissionResult r = wc.finish();
  EXPECT_EQ(r.safety.accel_violations, 0);
  EXPECT_EQ(r.safety.speed_violations, 0);
}

TEST(Autopilot, ThePapersLawsFlyEquation18UnclampedUnlessAsked) {
  const auto world = paper_world(1.0, LawVariant::kPaperNormalised);
  EXPECT_FALSE(worldsim::WorldCore(world, worldsim::WorldOptions{}).clamps());
  worldsim::WorldOptions on;
  on.autopilot.clamp = worldsim::AutopilotOptions::Clamp::kOn;
  EXPECT_TRUE(worldsim::WorldCore(world, on).clamps());
}

TEST(Autopilot, NonFiniteCommandIsRejectedCountedAndTheUavHoldsWhileTheClockGoesOn) {
  const auto world = paper_world(1.0, LawVariant::kComplete);
  worldsim::WorldCore wc(world, worldsim::WorldOptions{});
  step_all(wc, Vec3(1, 0, 0));  // every UAV moves at dt m/s along x
  ASSERT_FALSE(wc.begin_step());
  (void)wc.states();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 5; ++i)
    wc.on_command(command(i, 1, i == 1 ? Vec3(nan, 0, 0) : Vec3(1, 0, 0)));
  EXPECT_TRUE(wc.all_answered());  // the bad answer still answers the step
  ASSERT_FALSE(wc.end_step());
  EXPECT_EQ(wc.autopilot()[1].rejected, 1);
  EXPECT_EQ(wc.autopilot()[1].failsafe_steps, 1);
  ASSERT_FALSE(wc.begin_step());
  const auto states = wc.states();
  EXPECT_LT(states[1].s.v.norm(), 1e-15);  // braked from dt m/s to rest in one step
  EXPECT_DOUBLE_EQ(states[0].s.v.x(), 2 * world->config.dt);
  EXPECT_TRUE(states[1].s.p.allFinite());
}

TEST(Autopilot, RealtimeCommandOlderThanItsValidityBrakesToAHoverAndHolds) {
  const auto world = paper_world(10.0, LawVariant::kComplete);
  worldsim::WorldOptions o;
  o.mode = ClockMode::kRealtime;
  o.autopilot.command_validity_steps = 5;
  worldsim::WorldCore wc(world, o);
  const double dt = world->config.dt, a = world->config.a_max;
  // One command at step 0 (full a_max along x), then silence.
  ASSERT_FALSE(wc.begin_step());
  (void)wc.states();
  wc.on_command(command(0, 0, Vec3(a, 0, 0)));
  ASSERT_FALSE(wc.end_step());
  double peak = 0.0;
  for (int k = 1; k < 40; ++k) {
    ASSERT_FALSE(wc.begin_step());
    const auto s = wc.states();
    peak = std::max(peak, s[0].s.v.x());
    ASSERT_FALSE(wc.end_step());
  }
  // Held for steps 1..5 (6 steps of a_max in all), then braked at a_max: 6 steps to rest.
  EXPECT_NEAR(peak, 6 * a * dt, 1e-12);
  EXPECT_EQ(wc.autopilot()[0].held_steps, 5);
  EXPECT_EQ(wc.autopilot()[0].stale_steps, 39 - 5);
  ASSERT_FALSE(wc.begin_step());
  const auto s = wc.states();
  EXPECT_LT(s[0].s.v.norm(), 1e-12);
  const Vec3 rest = s[0].s.p;
  for (int k = 0; k < 10; ++k) {
    ASSERT_FALSE(wc.end_step());
    ASSERT_FALSE(wc.begin_step());
  }
  EXPECT_LT((wc.states()[0].s.p - rest).norm(), 1e-12);  // it holds there
  // The others never had a command: they never moved.
  EXPECT_EQ(wc.states()[1].s.p, world->starts[1]);
}

TEST(Autopilot, ProximitySensorSeesTheUavsWithinItsRadiusTheDeadOnesToo) {
  const auto world = paper_world(1.0, LawVariant::kComplete);
  worldsim::WorldOptions o;
  o.sensing_radius = 15.5;
  worldsim::WorldCore wc(world, o);
  wc.declare_dead(4, "test");
  ASSERT_FALSE(wc.begin_step());
  const auto states = wc.states();
  ASSERT_EQ(states.size(), 4u);
  // Starts: 0 (10, 20, 15), 1 (30, 9, 14), 2 (40, 17, 10), 3 (15, 30, 5), 4 (25, 20, 10).
  for (const auto& s : states) {
    std::set<int> want;
    for (int j = 0; j < 5; ++j) {
      if (j != s.uav && (world->starts[static_cast<std::size_t>(j)] - s.s.p).norm() <= 15.5) {
        want.insert(j);
      }
    }
    std::set<int> got;
    for (const SensedPeer& p : s.nearby) {
      got.insert(p.id);
      EXPECT_EQ(p.p, world->starts[static_cast<std::size_t>(p.id)]);
      EXPECT_EQ(p.cooperates, p.id != 4);
    }
    EXPECT_EQ(got, want) << "uav " << s.uav;
  }
  EXPECT_EQ(states[3].nearby.size(), 2u);  // 3 sees 0 and 4, 15 m away each
}

TEST(Autopilot, ReadmittedUavIsAliveFromTheNextStepOnAndStartsFromTheHold) {
  const auto world = paper_world(1.0, LawVariant::kComplete);
  worldsim::WorldCore wc(world, worldsim::WorldOptions{});
  wc.declare_dead(3, "test");
  step_all(wc, Vec3::Zero());
  wc.readmit(3);
  EXPECT_FALSE(wc.alive(3));  // not within the step
  ASSERT_FALSE(wc.begin_step());
  EXPECT_TRUE(wc.alive(3));
  EXPECT_EQ(wc.states().size(), 5u);
  ASSERT_EQ(wc.rejoins().size(), 1u);
  EXPECT_EQ(wc.rejoins()[0].uav, 3);
  EXPECT_EQ(wc.rejoins()[0].step, 1);
  EXPECT_EQ(wc.unanswered().size(), 5u);  // lock-step waits for it again
}

// ---- lost peers and the proximity sensor on the agent's side ----------------------------------

runtime::StateMsg state_at(std::int64_t k, const Vec3& p, std::vector<SensedPeer> nearby,
                           ClockMode mode = ClockMode::kLockstep) {
  runtime::StateMsg s;
  s.step = k;
  s.t = 0.01 * static_cast<double>(k);
  s.s.p = p;
  s.alive = {1, 1, 1, 1, 1};
  s.nearby = std::move(nearby);
  s.mode = mode;
  return s;
}

// The world's judgement of heartbeat silence (worldsim::silent_agents): the kill matrix's real
// time seed 1 at 3e4f650 had agents 0 and 4 declared dead with the killed agent 3, all three
// silent from the same instant (a shared-memory port mutex held by the killed process).
constexpr double kNever = std::numeric_limits<double>::infinity();

std::vector<int> dead_of(const std::map<int, double>& age, const worldsim::SilenceRule& r) {
  return worldsim::silent_agents(age, r).dead;
}

TEST(Silence, AgentSilentForTheTimeoutIsDeadWhileOthersAreHeard) {
  const worldsim::SilenceRule rule;  // 1 s, 0.3 s, 3 s
  EXPECT_EQ(dead_of({{0, 0.02}, {3, 1.05}, {4, 0.01}}, rule), std::vector<int>{3});
  EXPECT_TRUE(dead_of({{0, 0.02}, {3, 0.95}}, rule).empty());
  // One agent alone: the timeout alone (nobody else can tell a stall apart).
  EXPECT_EQ(dead_of({{2, 1.01}}, rule), std::vector<int>{2});
  EXPECT_TRUE(dead_of({}, rule).empty());
}

TEST(Silence, TheDefaultTimeoutIsOneSecondUpToTwentyAgentsAndFiftyMillisecondsEachBeyond) {
  // The agents' loops share the host's cores (docs/runtime.md, "Detection").
  EXPECT_EQ(worldsim::default_heartbeat_timeout(1), 1.0);
  EXPECT_EQ(worldsim::default_heartbeat_timeout(5), 1.0);
  EXPECT_EQ(worldsim::default_heartbeat_timeout(20), 1.0);
  EXPECT_DOUBLE_EQ(worldsim::default_heartbeat_timeout(21), 1.05);
  EXPECT_DOUBLE_EQ(worldsim::default_heartbeat_timeout(50), 2.5);
  EXPECT_DOUBLE_EQ(worldsim::default_heartbeat_timeout(100), 5.0);
}

TEST(Silence, EveryAgentSilentAtOnceIsAStallAndOnlyTheLongTimeoutCounts) {
  const worldsim::SilenceRule rule;
  // The seed-1 pattern: silent from within 20 ms of each other, 1.0x s ago.
  EXPECT_TRUE(worldsim::silent_agents({{0, 1.02}, {3, 1.0}, {4, 1.03}}, rule).stalled);
  EXPECT_FALSE(worldsim::silent_agents({{0, 0.2}, {3, 1.0}}, rule).stalled);
  EXPECT_FALSE(worldsim::silent_agents({{3, 1.0}}, rule).stalled);
  EXPECT_TRUE(dead_of({{0, 1.02}, {3, 1.0}, {4, 1.03}}, rule).empty());
  EXPECT_TRUE(dead_of({{0, 0.31}, {3, 2.9}}, rule).empty());
  EXPECT_EQ(dead_of({{0, 0.31}, {3, 3.2}}, rule), std::vector<int>{3});
  // The stall ended (agent 0 heard again) 0.1 s ago: the others it held get stall_window to be
  // heard (every agent hung together for 1.5 s was declared dead the instant the first one was
  // heard again); after it the killed agent is judged by the timeout.
  EXPECT_TRUE(worldsim::silent_agents({{0, 0.0}, {3, 1.3}, {4, 1.2}}, rule, 0.1).dead.empty());
  EXPECT_EQ(worldsim::silent_agents({{0, 0.0}, {3, 1.34}, {4, 0.01}}, rule, 0.31).dead,
            std::vector<int>{3});
  // Just inside the window the ordinary rule holds.
  EXPECT_EQ(dead_of({{0, 0.29}, {3, 1.2}}, rule), std::vector<int>{3});
}

TEST(Silence, AgentsSilentTogetherWhileOthersAreHeardShareACauseAndGetTheLongTimeout) {
  // The pattern of an agent killed while it held a shared-memory port's mutex (reproduced with
  // an LD_PRELOAD hook, docs/reliability.md): the writers into that port (agents 0, 1, 3) block
  // from the same instant as the killed agent 4 falls silent; agent 2, who owns the port, is heard.
  const worldsim::SilenceRule rule;  // 1 s, 0.3 s, 3 s, together 0.15 s
  const std::map<int, double> age{{0, 1.04}, {1, 1.01}, {2, 0.02}, {3, 1.06}, {4, 1.08}};
  const worldsim::SilenceVerdict v = worldsim::silent_agents(age, rule);
  EXPECT_FALSE(v.stalled);  // agent 2 is heard: not every agent
  EXPECT_EQ(v.together, (std::vector<int>{0, 1, 3, 4}));
  EXPECT_TRUE(v.dead.empty());
  // After the long timeout they are judged, each with the limit that counted.
  const worldsim::SilenceVerdict late =
      worldsim::silent_agents({{0, 3.04}, {1, 0.01}, {2, 0.02}, {3, 3.06}, {4, 3.08}}, rule);
  EXPECT_EQ(late.dead, (std::vector<int>{0, 3, 4}));
  EXPECT_EQ(late.dead_limit, (std::vector<double>{3.0, 3.0, 3.0}));
  // Silences that began 0.2 s apart are separate causes: each agent by the ordinary timeout.
  const worldsim::SilenceVerdict apart =
      worldsim::silent_agents({{0, 0.01}, {3, 1.05}, {4, 1.25}}, rule);
  EXPECT_TRUE(apart.together.empty());
  EXPECT_EQ(apart.dead, (std::vector<int>{3, 4}));
  EXPECT_EQ(apart.dead_limit, (std::vector<double>{1.0, 1.0}));
  // A chain of close silences is one group (0.1 s steps, 0.2 s end to end).
  EXPECT_EQ(worldsim::silent_agents({{0, 0.5}, {1, 0.6}, {2, 0.7}, {3, 0.0}}, rule).together,
            (std::vector<int>{0, 1, 2}));
  // A member of a group that dissolved (the others heard again) 0.1 s ago keeps the long
  // timeout for stall_window; after that the ordinary one.
  EXPECT_TRUE(worldsim::silent_agents({{0, 0.0}, {4, 1.3}}, rule, kNever, {{4, 0.1}}).dead.empty());
  EXPECT_EQ(worldsim::silent_agents({{0, 0.0}, {4, 1.3}}, rule, kNever, {{4, 0.31}}).dead,
            std::vector<int>{4});
  // Not yet silent for stall_window: not grouped, whatever the ages.
  EXPECT_TRUE(worldsim::silent_agents({{0, 0.25}, {1, 0.26}, {2, 0.0}}, rule).together.empty());
}

TEST(ExitReport, TheLaunchersLineNamesTheAgentAndHowItsProcessEnded) {
  std::string error;
  const auto r = worldsim::parse_exit_report("exited 3 killed by signal 9 (Killed)", &error);
  ASSERT_TRUE(r.has_value()) << error;
  EXPECT_EQ(r->uav, 3);
  EXPECT_EQ(r->how, "killed by signal 9 (Killed)");
  EXPECT_EQ(worldsim::parse_exit_report("exited 255 exit code 1", &error)->uav, 255);
  // Anything else is refused with what was expected; nothing is declared dead for it.
  for (const char* bad : {"", "exited", "exited 3", "exited 3 ", "exited x killed",
                          "exited -1 killed", "exited 256 exit code 0", "exited 99999 killed",
                          "died 3 killed", " exited 3 killed", "exited 3killed"}) {
    error.clear();
    EXPECT_FALSE(worldsim::parse_exit_report(bad, &error).has_value()) << bad;
    EXPECT_NE(error.find("expected \"exited <agent id 0..255> <how it exited>\""),
              std::string::npos)
        << bad << ": " << error;
  }
}

TEST(PeerWatch, LockstepSensesAPeerOnlyWhenItsPositionShouldHaveArrivedAndDidNot) {
  const ScenarioConfig c = test::paper_scenario(1.0, LawVariant::kComplete);
  agent::PeerWatch w(c, 0);
  PositionFilter all;
  all.centre = Vec3(90, 90, 20);
  all.half_width = 200;
  const Vec3 me(10, 10, 10), peer(20, 10, 10);
  w.sensed(state_at(4, me, {{1, 0.04, peer, Vec3::Zero(), true}}));
  // Step 5: peer 1's step-4 position arrived: nothing sensed is used.
  AgentInput heard;
  heard.positions.push_back(PositionMsg{1, 4, 0.04, peer});
  const auto s5 = state_at(5, me, {{1, 0.05, peer, Vec3::Zero(), true}});
  w.sensed(s5);
  w.inputs(s5, ClockMode::kLockstep, all, {}, heard);
  EXPECT_TRUE(heard.sensed.empty());
  EXPECT_TRUE(heard.lost.empty());
  // It did not arrive although it lay inside the filter: the sensor's reading stands in.
  AgentInput missing;
  w.inputs(s5, ClockMode::kLockstep, all, {}, missing);
  ASSERT_EQ(missing.sensed.size(), 1u);
  EXPECT_EQ(missing.sensed[0].id, 1);
  EXPECT_TRUE(missing.sensed[0].cooperates);
  // Outside the filter it was not expected: nothing (the same as when every peer is heard).
  PositionFilter small = all;
  small.centre = me;
  small.half_width = 5;
  AgentInput outside;
  w.inputs(s5, ClockMode::kLockstep, small, {}, outside);
  EXPECT_TRUE(outside.sensed.empty());
  // A dropped peer is sensed whatever the filter, and does not cooperate.
  AgentInput dropped;
  w.inputs(s5, ClockMode::kLockstep, small, {1}, dropped);
  ASSERT_EQ(dropped.sensed.size(), 1u);
  EXPECT_FALSE(dropped.sensed[0].cooperates);
}

// Real time: a peer silent for more than hold_steps (SIGSTOPped, hung) brakes on its own; where
// the sensor sees it, its sensed state is a separation constraint of a peer that does not yield
// (the SIGSTOP CTest at 83def86 came within 1.45 m following a stopped peer's 1 s old position).
TEST(PeerWatch, RealtimePeerLateByMoreThanItsHoldIsTheSensorsNonCooperatingReading) {
  const ScenarioConfig c = test::paper_scenario(1.0, LawVariant::kComplete);
  agent::PeerWatch w(c, 0);  // hold_steps 4
  PositionFilter all;
  all.centre = Vec3(90, 90, 20);
  all.half_width = 200;
  const Vec3 me(10, 10, 10), old_fix(20, 10, 10), now(24, 10, 10);
  w.heard(PositionMsg{1, 10, 0.10, old_fix});
  // Step 14: its step-10 position is 4 steps old: still the peer's own word.
  const auto s14 = state_at(14, me, {{1, 0.14, now, Vec3(2, 0, 0), true}});
  w.sensed(s14);
  AgentInput fresh;
  fresh.positions.push_back(PositionMsg{1, 10, 0.10, old_fix});
  w.inputs(s14, ClockMode::kRealtime, all, {}, fresh);
  ASSERT_EQ(fresh.positions.size(), 1u);
  EXPECT_TRUE(fresh.sensed.empty());
  // Step 16: 6 steps old: the sensed state replaces it, and the peer does not yield.
  const auto s16 = state_at(16, me, {{1, 0.16, now, Vec3(2, 0, 0), true}});
  w.sensed(s16);
  AgentInput late;
  late.positions.push_back(PositionMsg{1, 10, 0.10, old_fix});
  w.inputs(s16, ClockMode::kRealtime, all, {}, late);
  EXPECT_EQ(late.positions.size(), 1u);  // still its generator (cells), not its separation alone
  ASSERT_EQ(late.sensed.size(), 1u);
  EXPECT_EQ(late.sensed[0].p, now);
  EXPECT_FALSE(late.sensed[0].cooperates);
}

TEST(PeerWatch, DeadPeerOutOfSensingRangeIsItsBrakingRegion) {
  const ScenarioConfig c = test::paper_scenario(1.0, LawVariant::kComplete);
  agent::LossPolicy policy;
  policy.hold_steps = 6;
  agent::PeerWatch w(c, 0, policy);
  // Peer 2 flies at 10 m/s along x: fixes at steps 10 and 11.
  w.heard(PositionMsg{2, 10, 0.10, Vec3(50, 50, 20)});
  w.heard(PositionMsg{2, 11, 0.11, Vec3(50.1, 50, 20)});
  const auto s = state_at(12, Vec3(10, 10, 10), {});
  w.sensed(s);
  AgentInput in;
  PositionFilter f;
  f.centre = Vec3(10, 10, 10);
  f.half_width = 300;
  w.inputs(s, ClockMode::kLockstep, f, {2}, in);
  ASSERT_EQ(in.lost.size(), 1u);
  const LostPeer& l = in.lost[0];
  EXPECT_TRUE(l.hard);
  EXPECT_EQ(l.from, Vec3(50.1, 50, 20));
  // Flies on 0.06 s at 10 m/s (0.6 m), then brakes at a_max = 10: 5 m more.
  EXPECT_NEAR(l.to.x(), 50.1 + 0.6 + 5.0, 1e-9);
  // 1/2 a tau^2 + (|v| + a tau) tau = 0.018 + 10.6 * 0.06.
  EXPECT_NEAR(l.radius, 0.018 + 10.6 * 0.06, 1e-9);
  // Alive and heard: no region.
  AgentInput alive;
  w.inputs(s, ClockMode::kLockstep, f, {}, alive);
  EXPECT_TRUE(alive.lost.empty());
}

// ---- whole missions in process -----------------------------------------------------------------

InProcessRun faulty_run(const std::shared_ptr<const Scenario>& world, ClockMode mode,
                        const std::string& faults) {
  InProcessNetwork net;
  net.mode = mode;
  net.faults = runtime::parse_fault_model(faults, "test");
  MissionOptions opt;
  opt.stall_window = 20.0;
  return run_in_process(world, opt, net);
}

TEST(FaultyMission, FourOfFiveAgentsCrashTheSurvivorFinishesAndNobodyViolatesAnything) {
  const auto world = small_world(400.0);
  for (const ClockMode mode : {ClockMode::kLockstep, ClockMode::kRealtime}) {
    const std::string what = mode == ClockMode::kLockstep ? "lock-step" : "real time";
    const InProcessRun r =
        faulty_run(world, mode, "crash=1@200,crash=2@400,crash=3@600,crash=4@800");
    ASSERT_EQ(r.deaths.size(), 4u) << what;
    for (const auto& d : r.deaths) EXPECT_LE(d.step, 200 * d.uav + 1) << what;  // at once
    expect_reachable_done(r.result, what);
    expect_no_violation(r.result, what);
    EXPECT_GT(r.agents[0].sensed_used + r.agents[0].lost_used, 0) << what;
  }
}

TEST(FaultyMission, HungAgentIsDeclaredDeadHeldInHoverAndRejoinsWhenItRunsAgain) {
  const auto world = small_world(400.0);
  for (const ClockMode mode : {ClockMode::kLockstep, ClockMode::kRealtime}) {
    const std::string what = mode == ClockMode::kLockstep ? "lock-step" : "real time";
    const InProcessRun r = faulty_run(world, mode, "hang=2@300:1300");
    ASSERT_EQ(r.deaths.size(), 1u) << what;
    EXPECT_EQ(r.deaths[0].uav, 2);
    // Lock-step: at the step it hung; real time: after the 100-step liveliness lease.
    EXPECT_LE(r.deaths[0].step, mode == ClockMode::kLockstep ? 300 : 402) << what;
    ASSERT_EQ(r.rejoins.size(), 1u) << what;
    EXPECT_GE(r.rejoins[0].step, 1300) << what;
    EXPECT_LE(r.rejoins[0].step, 1320) << what;
    EXPECT_GT(r.agents[2].steps, 0) << what;
    EXPECT_EQ(r.drivers[2].rejoin_requests, 1) << what;
    expect_reachable_done(r.result, what);
    expect_no_violation(r.result, what);
  }
}

TEST(FaultyMission, AgentKilledAndRestartedWithItsIdRejoinsAndTheMissionCompletes) {
  const auto world = small_world(400.0);
  const InProcessRun r = faulty_run(world, ClockMode::kRealtime, "crash=1@300:800");
  ASSERT_EQ(r.deaths.size(), 1u);
  ASSERT_EQ(r.rejoins.size(), 1u);
  EXPECT_EQ(r.rejoins[0].uav, 1);
  EXPECT_LE(r.rejoins[0].step, 802);
  EXPECT_GT(r.agents[1].steps, 100);  // the new process stepped
  EXPECT_TRUE(r.result.complete || r.result.reachable_inspected == r.result.reachable_targets);
  expect_no_violation(r.result, "restart");
}

TEST(FaultyMission, PartitionOfTwentySecondsThenHealedCompletesWithoutASeparationViolation) {
  const auto world = small_world(400.0);
  const InProcessRun r = faulty_run(world, ClockMode::kRealtime, "partition=100:2100:0+1");
  EXPECT_GT(r.bus.partitioned, 0);
  EXPECT_TRUE(r.deaths.empty());
  expect_reachable_done(r.result, "partition");
  expect_no_violation(r.result, "partition");
}

TEST(FaultyMission, LossAndDelayAreCountedSurvivedAndTheSameSeedGivesTheSameRun) {
  const auto world = small_world(400.0);
  // 20 % loss and 100 ms +- 50 ms of delay (5 + U{0..10} steps at dt = 0.01 s).
  const std::string f = "drop=0.2,delay=5,jitter=10,seed=3";
  const InProcessRun a = faulty_run(world, ClockMode::kRealtime, f);
  const InProcessRun b = faulty_run(world, ClockMode::kRealtime, f);
  expect_reachable_done(a.result, "loss");
  expect_no_violation(a.result, "loss");
  ASSERT_EQ(a.result.series.size(), b.result.series.size());
  for (std::size_t s = 0; s < a.result.series.size(); ++s) {
    ASSERT_EQ(a.result.series[s].p, b.result.series[s].p) << "row " << s;
  }
  // The readers saw the loss: the gaps in the sequence numbers are the drops, minus what the
  // positions' box filter skipped anyway.
  runtime::LinkCounters links;
  for (const auto& d : a.drivers) {
    links += runtime::total(d.bitsets);
    links += runtime::total(d.positions);
  }
  EXPECT_GT(links.gaps, 0);
  EXPECT_GT(links.late, 0);  // the jitter reorders
  EXPECT_LE(links.gaps, a.bus.dropped);
  EXPECT_GE(static_cast<double>(links.gaps), 0.8 * static_cast<double>(a.bus.dropped));
}

}  // namespace
}  // namespace uavinspect
