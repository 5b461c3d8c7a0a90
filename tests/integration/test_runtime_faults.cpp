// One bounded integration test per fault class (docs/reliability.md) over real Fast DDS on
// loopback: a crashed agent (kill -9), a hung control loop (the test hook), a stopped and continued
// agent (SIGSTOP / SIGCONT), an agent killed and restarted with its id by the launcher's --restart
// (and no shared memory of the domain left), a forged command, and lost datagrams (Fast DDS's
// test UDP transport). Each test uses its own DDS domain, waits are bounded, and every process
// it started is killed at its end. The figures each test prints (detection times, counters) are
// for the report; the assertions are on behaviour: completion of the reachable targets, no
// violation of any kind by any UAV (the dead ones included), how the death was detected, rejoin.
// UAVINSPECT_IT_DEBUG=1 in the environment gives the agents --log-level debug.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

#include "runtime_fixtures.hpp"
#include "uavinspect/dds/security.hpp"
#include "uavinspect_msgs.h"

namespace uavinspect {
namespace {

using namespace uavinspect::it;

// Every violation count of summary.json is zero (dead UAVs are in the ground truth too).
void expect_no_violation(const nlohmann::json& s, const std::string& log) {
  ASSERT_FALSE(s.is_null()) << log;
  for (const auto& [kind, n] : s["violations"].items()) {
    if (n.is_number()) {
      EXPECT_EQ(n.get<long long>(), 0) << kind << " violations\n" << log;
    }
  }
  EXPECT_FALSE(s.value("diverged", false)) << log;
}

void expect_reachable_done(const nlohmann::json& s, const std::string& log) {
  ASSERT_FALSE(s.is_null()) << log;
  EXPECT_DOUBLE_EQ(s["reachable_completeness_percent"].get<double>(), 100.0) << log;
}

// A world and N agents started by hand, so that one agent can get its own environment.
struct Team {
  Processes procs;
  pid_t world = -1;
  std::vector<pid_t> agents;
  std::string domain;
  fs::path dir;
  std::vector<std::string> world_extra, agent_extra;
  std::string world_startup = "120";  ///< the world's --startup-timeout [s]
  std::function<std::vector<std::string>(int)> agent_extra_for;  ///< more arguments for agent I
  std::string world_env;  ///< NAME=VALUE for the world's environment ("" for none)

  void start_world(const fs::path& cfg, const std::string& mode) {
    std::vector<std::string> a = {kWorld,
                                  "--config",
                                  cfg.string(),
                                  "--domain",
                                  domain,
                                  "--mode",
                                  mode,
                                  "--out",
                                  (dir / "out").string(),
                                  "--startup-timeout",
                                  world_startup,
                                  "--stall-window",
                                  "20"};
    if (mode == "realtime") a = cat(a, rate_args(1.0));
    a.insert(a.end(), world_extra.begin(), world_extra.end());
    if (!world_env.empty()) a.insert(a.begin(), {"/usr/bin/env", world_env});
    world = procs.start(a, dir / "world.log");
  }
  pid_t start_agent(const fs::path& cfg, int id, const std::string& env = "") {
    std::vector<std::string> a = {"/usr/bin/env"};
    if (!env.empty()) a.push_back(env);
    for (const std::string& s :
         {kAgent, std::string("--config"), cfg.string(), std::string("--domain"), domain,
          std::string("--id"), std::to_string(id), std::string("--startup-timeout"),
          std::string("120"), std::string("--stats"),
          (dir / ("agent-" + std::to_string(id) + ".stats.json")).string()}) {
      a.push_back(s);
    }
    a.insert(a.end(), agent_extra.begin(), agent_extra.end());
    if (agent_extra_for) {
      const std::vector<std::string> more = agent_extra_for(id);
      a.insert(a.end(), more.begin(), more.end());
    }
    if (std::getenv("UAVINSPECT_IT_DEBUG") != nullptr) {  // to see what an agent did
      a.push_back("--log-level");
      a.push_back("debug");
    }
    const std::string log = "agent-" + std::to_string(id) + (env.empty() ? "" : "-env") + ".log";
    return procs.start(a, dir / log);
  }
  std::string logs() const {
    std::string all = "--- world\n" + slurp(dir / "world.log");
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".log" && e.path().filename() != "world.log") {
        all += "--- " + e.path().filename().string() + "\n" + slurp(e.path());
      }
    }
    return all;
  }
  int wait_world(double timeout_s) { return procs.wait(world, timeout_s); }
  // The world in `mode` and five agents (agent i with the environment env(i), "" for none) on
  // test domain `index`, the half-size stand-in with `time_limit`, in `tmp`.
  void start(const TempDir& tmp, int index, const std::string& mode, double time_limit,
             const std::function<std::string(int)>& env = {}) {
    dir = tmp.path();
    domain = std::to_string(test_domain(index));
    const fs::path cfg = tmp.write("small.yaml", small_complete_yaml(time_limit));
    start_world(cfg, mode);
    for (int i = 0; i < 5; ++i) agents.push_back(start_agent(cfg, i, env ? env(i) : ""));
  }
  // Waits (bounded) for the world; its runtime.json and summary.json (both asserted present).
  void finish(double timeout_s, nlohmann::json& runtime, nlohmann::json& summary_json) {
    ASSERT_NE(wait_world(timeout_s), -1) << logs();
    std::ifstream f(dir / "out" / "runtime.json");
    ASSERT_TRUE(f.good()) << logs();
    runtime = nlohmann::json::parse(f);
    summary_json = summary(dir / "out");
    ASSERT_FALSE(summary_json.is_null()) << logs();
  }
};

// The simulated time of the newest mission status, observed with a DDS reader of our own.
class StatusWatch {
 public:
  explicit StatusWatch(int domain) {
    runtime::TransportOptions t;
    t.domain = domain;
    t.identity = runtime::kLauncherIdentity;  // an observer: reads the world's partition
    runtime::load_qos(t);
    p_ = std::make_unique<runtime::Participant>(t, "uavinspect-test-watch");
    r_ = p_->reader(p_->topic(runtime::topic::kStatus), "uavinspect_mission_status_reader");
  }
  // Waits (bounded) until the mission's simulated time reaches t; false on timeout.
  bool wait_until(double t, double timeout_s) {
    const auto t0 = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s) {
      poll();
      if (t_ >= t) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  void poll() {
    msgs::MissionStatus s;
    eprosima::fastdds::dds::SampleInfo info;
    while (r_->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && s.phase() == 1) t_ = s.t();
    }
  }
  [[nodiscard]] double t() const { return t_; }

 private:
  std::unique_ptr<runtime::Participant> p_;
  eprosima::fastdds::dds::DataReader* r_ = nullptr;
  double t_ = -1.0;
};

nlohmann::json runtime_json(const fs::path& out) {
  std::ifstream f(out / "runtime.json");
  if (!f) return nullptr;
  return nlohmann::json::parse(f);
}

// Seconds from `since_ns` (runtime::wall_ns()) to when the world declared the death in entry
// `d` of runtime.json's dead_agents; -1 without its wall_ns.
double detection_s(const nlohmann::json& d, std::int64_t since_ns) {
  if (!d.contains("wall_ns")) return -1.0;
  return 1e-9 * static_cast<double>(d["wall_ns"].get<std::int64_t>() - since_ns);
}

// An agent's --stats file; discarded (no exception: the test's files must survive a failure)
// when it is missing or not JSON.
nlohmann::json stats_json(const fs::path& file) {
  return nlohmann::json::parse(slurp(file), nullptr, false);
}

bool by_heartbeat(const nlohmann::json& d) {
  return d["reason"].get<std::string>().rfind("no heartbeat for 1.0 s", 0) == 0;
}

// kill -9 of 4 of the 5 agents at t = 2, 4, 6, 8 s, real time: the world sees each heartbeat
// stop (not the participant's 3 s lease), each dead UAV brakes to a hover and holds, the
// survivor inspects every reachable target, and no UAV, dead or alive, violates anything. The
// detection times (kill to declaration, wall) are printed for the report (docs/reliability.md):
// timings are not asserted.
TEST(RuntimeFaults, KillNineOfFourOfFiveAgentsTheSurvivorFinishesAndNobodyViolatesAnything) {
  TempDir tmp("ft-kill");
  Team team;
  team.start(tmp, 21, "realtime", 300.0);
  StatusWatch watch(std::stoi(team.domain));
  std::vector<std::int64_t> killed_ns(5, 0);
  for (int i = 1; i <= 4; ++i) {
    ASSERT_TRUE(watch.wait_until(2.0 * i, 200)) << team.logs();
    killed_ns[static_cast<std::size_t>(i)] = runtime::wall_ns();
    ASSERT_EQ(kill(team.agents[static_cast<std::size_t>(i)], SIGKILL), 0);
  }
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(600, rt, s));
  ASSERT_EQ(rt["dead_agents"].size(), 4u) << team.logs();
  for (const auto& d : rt["dead_agents"]) {
    const int uav = d["uav"].get<int>();
    ASSERT_GE(uav, 1);
    EXPECT_TRUE(by_heartbeat(d)) << d.dump() << "\n" << team.logs();
    std::printf("kill -9 of agent %d: declared dead %.2f s (wall) after the kill, at t = %.2f s\n",
                uav, detection_s(d, killed_ns[static_cast<std::size_t>(uav)]),
                d["t_s"].get<double>());
  }
  EXPECT_EQ(rt["alive_at_end"], 1);
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// An agent that crashes while the team starts (kill -9 one second after its start: before or
// after its first hello), lock-step: at its start-up timeout the world gives up on it, tells the
// waiting agents, and the other four start and inspect; its UAV is held where it stands.
TEST(RuntimeFaults, AgentCrashedAtStartUpIsGivenUpOnAndTheOthersInspect) {
  TempDir tmp("ft-startup");
  Team team;
  team.world_startup = "8";
  const auto t0 = Clock::now();
  team.start(tmp, 27, "lockstep", 200.0);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(kill(team.agents[4], SIGKILL), 0);
  StatusWatch watch(std::stoi(team.domain));
  // The agents' own start-up timeout is 120 s: the start must come from the world's 8 s.
  ASSERT_TRUE(watch.wait_until(0.5, 60)) << team.logs();
  const double started_after = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("the mission ran %.1f s (wall) after the team was started\n", started_after);
  EXPECT_LT(started_after, 60.0);
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(400, rt, s));
  ASSERT_EQ(rt["dead_agents"].size(), 1u) << team.logs();
  EXPECT_EQ(rt["dead_agents"][0]["uav"], 4) << team.logs();
  EXPECT_EQ(rt["dead_agents"][0]["step"], 0) << rt["dead_agents"].dump();
  EXPECT_EQ(rt["alive_at_end"], 4) << team.logs();
  EXPECT_NE(slurp(tmp.path() / "world.log").find("agent 4: no hello after 8 s"), std::string::npos)
      << team.logs();
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// A control loop that hangs for 4 s while its Fast DDS threads run (the test hook), lock-step:
// the world sees its heartbeat stop, holds its UAV, goes on without it; when the loop runs again
// the agent asks to rejoin, is readmitted and inspects again.
TEST(RuntimeFaults, HungControlLoopIsDetectedByItsHeartbeatAndRejoinsWhenItRunsAgain) {
  TempDir tmp("ft-hang");
  Team team;
  team.start(tmp, 22, "lockstep", 200.0,
             [](int i) { return i == 1 ? "UAVINSPECT_TEST_HANG=300:4" : ""; });
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(600, rt, s));
  // The first death is the heartbeat's. A loop stopped past 2.5 s also rejoins with a new
  // participant; when its old one's hello was readmitted first, the old writers leaving make a
  // second, short death and a second rejoin (seen at 3d03b81): at most two of each, all agent 1's.
  ASSERT_GE(rt["dead_agents"].size(), 1u) << team.logs();
  ASSERT_LE(rt["dead_agents"].size(), 2u) << team.logs();
  EXPECT_TRUE(by_heartbeat(rt["dead_agents"][0])) << team.logs();
  ASSERT_EQ(rt["rejoined_agents"].size(), rt["dead_agents"].size()) << team.logs();
  for (const auto& d : rt["dead_agents"]) EXPECT_EQ(d["uav"], 1);
  for (const auto& r : rt["rejoined_agents"]) EXPECT_EQ(r["uav"], 1);
  EXPECT_EQ(rt["alive_at_end"], 5);
  // The heartbeat rule's view, reported: agent 1 was silent at least the 1 s timeout; the others,
  // never declared dead, less than that.
  const nlohmann::json& hb = rt["heartbeat_links"]["agents"];
  for (int i = 0; i < 5; ++i) {
    const double longest = hb[std::to_string(i)]["longest_silence_s"].get<double>();
    if (i == 1) {
      EXPECT_GE(longest, 1.0) << hb;
    } else {
      EXPECT_LT(longest, 1.0) << hb;
    }
  }
  EXPECT_DOUBLE_EQ(rt["heartbeat_links"]["longest_silence_s"].get<double>(),
                   hb["1"]["longest_silence_s"].get<double>());
  ASSERT_TRUE(team.procs.wait(team.agents[1], 60) != -1);
  const nlohmann::json a1 = stats_json(tmp.path() / "agent-1.stats.json");
  ASSERT_FALSE(a1.is_discarded()) << team.logs();
  EXPECT_GE(a1["rejoin_requests"], 1);           // it asks until the world's status shows it alive
  EXPECT_GT(a1["steps"].get<long long>(), 301);  // it stepped again after the hang
  if (a1.contains("test_hang_wall_ns")) {
    std::printf("hung control loop: declared dead %.2f s (wall) after the hang began\n",
                detection_s(rt["dead_agents"][0], a1["test_hang_wall_ns"].get<std::int64_t>()));
  }
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// Every agent's control loop stops for 1.5 s at the same step, real time: what the world sees
// when something they all share stalls (a shared-memory port whose lock a killed process held:
// docs/runtime.md, "Detection"). The world calls it a shared stall and declares nobody dead; the
// UAVs hold in their failsafe and the mission completes.
TEST(RuntimeFaults, EveryAgentSilentAtOnceIsASharedStallAndNobodyIsDeclaredDead) {
  TempDir tmp("ft-stall");
  Team team;
  team.start(tmp, 28, "realtime", 200.0, [](int) { return "UAVINSPECT_TEST_HANG=300:1.5"; });
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(400, rt, s));
  EXPECT_TRUE(rt["dead_agents"].empty()) << team.logs();
  EXPECT_NE(slurp(tmp.path() / "world.log").find("a shared stall"), std::string::npos)
      << team.logs();
  EXPECT_EQ(rt["alive_at_end"], 5);
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// From step 300 on the world's states no longer reach agent 2 (a test hook in the world), while
// both stay matched and its heartbeat goes on, real time: what a live agent met after a process
// died holding a shared-memory port's lock (docs/reliability.md). After 2.5 s without a state the
// agent rejoins with a new participant; the world takes the old one as gone and readmits it.
TEST(RuntimeFaults, AgentThatHearsNoStateWhileMatchedRejoinsWithANewParticipant) {
  TempDir tmp("ft-mute");
  Team team;
  team.world_env = "UAVINSPECT_TEST_MUTE=300:2";
  team.start(tmp, 29, "realtime", 200.0);
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(400, rt, s));
  ASSERT_GE(rt["dead_agents"].size(), 1u) << team.logs();
  EXPECT_EQ(rt["dead_agents"][0]["uav"], 2) << team.logs();
  ASSERT_GE(rt["rejoined_agents"].size(), 1u) << team.logs();
  EXPECT_EQ(rt["rejoined_agents"][0]["uav"], 2);
  EXPECT_EQ(rt["alive_at_end"], 5) << team.logs();
  EXPECT_NE(slurp(tmp.path() / "agent-2.log").find("no state from the world for 2.5 s"),
            std::string::npos)
      << team.logs();
  const nlohmann::json stats = nlohmann::json::parse(slurp(tmp.path() / "agent-2.stats.json"));
  EXPECT_GE(stats["reconnects"].get<int>(), 1);
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// SIGSTOP for 10 s, then SIGCONT, real time: dead by its heartbeat while stopped (its UAV braked
// to a hover and held, its peers kept it as an obstacle), back after the continue.
TEST(RuntimeFaults, StoppedForTenSecondsAndContinuedAgentIsHeldThenRejoins) {
  TempDir tmp("ft-stop");
  Team team;
  team.start(tmp, 23, "realtime", 200.0);
  StatusWatch watch(std::stoi(team.domain));
  ASSERT_TRUE(watch.wait_until(3.0, 200)) << team.logs();
  const std::int64_t stopped_ns = runtime::wall_ns();
  ASSERT_EQ(kill(team.agents[3], SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::seconds(10));
  ASSERT_EQ(kill(team.agents[3], SIGCONT), 0);
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(400, rt, s));
  ASSERT_GE(rt["dead_agents"].size(), 1u) << team.logs();
  EXPECT_EQ(rt["dead_agents"][0]["uav"], 3);
  EXPECT_TRUE(by_heartbeat(rt["dead_agents"][0])) << team.logs();
  std::printf("SIGSTOP: declared dead %.2f s (wall) after the stop\n",
              detection_s(rt["dead_agents"][0], stopped_ns));
  ASSERT_GE(rt["rejoined_agents"].size(), 1u) << team.logs();
  EXPECT_EQ(rt["rejoined_agents"][0]["uav"], 3);
  EXPECT_EQ(rt["alive_at_end"], 5) << team.logs();
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// The launcher with --restart on-failure, real time: agent 4 killed with SIGKILL is started
// again with its id, claims it once the old participant's lease expired, asks to rejoin, is
// readmitted, and the mission completes. Afterwards no shared-memory file of the run's domain is
// left in /dev/shm (the launcher removes its own domain's stale files).
TEST(RuntimeFaults, LauncherRestartsAKilledAgentWhichRejoinsAndLeavesNoSharedMemory) {
  TempDir tmp("ft-restart");
  const fs::path cfg = tmp.write("small.yaml", small_complete_yaml(200.0));
  const int domain = test_domain(24);
  const fs::path out = tmp.path() / "o";
  Processes procs;
  const pid_t l = procs.start(
      cat({kLauncher, "run", "--progress-interval", "0.5", cfg.string(), "--mode", "realtime",
           "--out", out.string(), "--domain", std::to_string(domain), "--restart", "on-failure"},
          rate_args(1.0)),
      tmp.path() / "launcher.log");
  const auto log = [&] { return slurp(tmp.path() / "launcher.log"); };
  {
    StatusWatch watch(domain);
    ASSERT_TRUE(watch.wait_until(3.0, 200)) << log();
    const pid_t a4 = find_agent(domain, 4);
    ASSERT_GT(a4, 0) << log();
    ASSERT_EQ(kill(a4, SIGKILL), 0);
  }  // the test's own participant is gone before the launcher cleans up
  const int st = procs.wait(l, 400);
  ASSERT_NE(st, -1) << log();
  EXPECT_EQ(exit_code(st), 0) << log();
  EXPECT_NE(log().find("agent 4 restarts with the same id"), std::string::npos) << log();
  const nlohmann::json rt = runtime_json(out);
  ASSERT_FALSE(rt.is_null()) << log();
  ASSERT_EQ(rt["dead_agents"].size(), 1u) << log();
  ASSERT_EQ(rt["rejoined_agents"].size(), 1u) << log();
  EXPECT_EQ(rt["rejoined_agents"][0]["uav"], 4);
  EXPECT_EQ(rt["launcher_restarts"], 1);
  EXPECT_EQ(rt["alive_at_end"], 5) << log();
  const nlohmann::json s = summary(out);
  expect_reachable_done(s, log());
  expect_no_violation(s, log());
  EXPECT_TRUE(runtime_processes_on(domain).empty());
  const std::vector<std::string> left = runtime::shared_memory_files(domain);
  EXPECT_TRUE(left.empty()) << left.size() << " files left, e.g. " << (left.empty() ? "" : left[0]);
}

// A forged command of 1000 m/s^2 (the test hook makes agent 0 send it at step 200, lock-step):
// the world's autopilot clamps it to a_max, keeps the speed within v_max, and counts it; no
// violation of any kind follows.
TEST(RuntimeFaults, ForgedCommandOf1000IsClampedToAMaxAndCounted) {
  TempDir tmp("ft-forge");
  Team team;
  team.start(tmp, 26, "lockstep", 200.0,
             [](int i) { return i == 0 ? "UAVINSPECT_TEST_FORGE=200:1000" : ""; });
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(600, rt, s));
  const nlohmann::json& ap = rt["autopilot"];
  EXPECT_TRUE(ap["clamp"].get<bool>());
  EXPECT_GE(ap["uavs"][0]["clamped"].get<long long>(), 1) << ap.dump();
  const double a_max = s["limits"]["a_max_mps2"].get<double>();
  EXPECT_LE(s["peak_u_mps2"].get<double>(), a_max * (1 + 1e-9)) << s.dump();
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

// 20 % of every datagram dropped by Fast DDS's test UDP transport in every process, real time:
// reliable delivery repairs it; the mission completes without a violation, and the injected
// drops are reported.
TEST(RuntimeFaults, TwentyPercentDatagramLossIsSurvivedAndReported) {
  TempDir tmp("ft-loss");
  Team team;
  team.world_extra = {"--inject-loss", "0.2", "--inject-seed", "7"};
  team.agent_extra_for = [](int i) {  // a seed of its own for each agent
    return std::vector<std::string>{"--inject-loss", "0.2", "--inject-seed",
                                    std::to_string(11 + i)};
  };
  team.start(tmp, 25, "realtime", 200.0);
  nlohmann::json rt, s;
  ASSERT_NO_FATAL_FAILURE(team.finish(500, rt, s));
  const double sent = rt["injected_loss"]["datagrams"].get<double>();
  const double dropped = rt["injected_loss"]["dropped"].get<double>();
  ASSERT_GT(sent, 1000);
  EXPECT_NEAR(dropped / sent, 0.2, 0.03);  // the seeded hash drops what it was asked to
  // The world measures the loss itself from the gaps in the agents' best-effort heartbeats
  // (one datagram each): 20 % of the agents' datagrams are dropped, so 20 % of those.
  const nlohmann::json& hb = rt["heartbeat_links"];
  ASSERT_GT(hb["expected"].get<double>(), 500) << hb;
  EXPECT_NEAR(hb["loss_percent"].get<double>(), 20.0, 5.0) << hb;
  std::printf("heartbeats: %lld of %lld received, loss %.2f %%\n", hb["received"].get<long long>(),
              hb["expected"].get<long long>(), hb["loss_percent"].get<double>());
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(team.procs.wait(team.agents[static_cast<std::size_t>(i)], 60) != -1);
    const nlohmann::json a =
        stats_json(tmp.path() / ("agent-" + std::to_string(i) + ".stats.json"));
    ASSERT_FALSE(a.is_discarded()) << "agent " << i << "'s stats\n" << team.logs();
    std::printf(
        "agent %d: injected %lld of %lld datagrams dropped; positions received %lld, "
        "gaps %lld, late %lld\n",
        i, a["injected_loss"]["dropped"].get<long long>(),
        a["injected_loss"]["datagrams"].get<long long>(),
        a["links"]["positions_total"]["received"].get<long long>(),
        a["links"]["positions_total"]["gaps"].get<long long>(),
        a["links"]["positions_total"]["late"].get<long long>());
  }
  expect_reachable_done(s, team.logs());
  expect_no_violation(s, team.logs());
}

}  // namespace
}  // namespace uavinspect
