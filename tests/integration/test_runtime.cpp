// Integration tests of the distributed runtime: the real processes (launcher, world simulator,
// agents) over Fast DDS on loopback. Each test uses its own DDS domain (derived from the pid and
// the test's index, then probed), waits are bounded, and every process a test starts is killed
// at its end. Configs are written by the tests with only the keys they change (the rest are
// the paper's defaults), so they do not depend on the layout of config/paper-5.yaml.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "runtime_fixtures.hpp"
#include "uavinspect/config/config.hpp"
#include "uavinspect/dds/participant.hpp"
#include "uavinspect/dds/process.hpp"
#include "uavinspect/geometry/voronoi.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/recorder/results.hpp"
#include "uavinspect_msgs.h"

namespace uavinspect {
namespace {

using namespace uavinspect::it;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kRogue = UAVINSPECT_ROGUE_BIN;  // here only a listener on every topic

struct LockstepRun {
  MissionResult ref;
  std::vector<AgentFigures> agents;
  double wall_s = 0.0;
  int n = 0;
  fs::path dist;           // the distributed run's results (removed with the test's directory)
  nlohmann::json runtime;  // its runtime.json
  // Positions received per agent per step (the announcements included).
  [[nodiscard]] double received_per_step() const {
    std::int64_t sum = 0;
    for (const auto& a : agents) sum += a.positions_received;
    return static_cast<double>(sum) / static_cast<double>(n * ref.steps);
  }
};

// A lock-step distributed run of `yaml` for `tag`, compared with the in-process run of the same
// file: byte-identical results, (a) every agent's cell at every step equal to the cell computed
// from all positions, (b) no bitset from a non-neighbour, and no step taken on an unverified box.
void check_lockstep_run(const std::string& tag, const std::string& yaml, int domain_index,
                        LockstepRun& run, const std::vector<std::string>& extra = {}) {
  TempDir tmp(tag);
  const fs::path cfg = tmp.write(tag + ".yaml", yaml);
  const int domain = test_domain(domain_index);
  Processes procs;
  const fs::path dist = tmp.path() / "dist";
  std::vector<std::string> argv = {kLauncher,
                                   "run",
                                   "--progress-interval",
                                   "0.2",
                                   cfg.string(),
                                   "--mode",
                                   "lockstep",
                                   "--out",
                                   dist.string(),
                                   "--domain",
                                   std::to_string(domain),
                                   "--agent-debug",
                                   "--stall-window",
                                   "30"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const pid_t l = procs.start(argv, tmp.path() / "launcher.log");
  run.dist = dist;
  const int st = procs.wait(l, 400);
  ASSERT_NE(st, -1) << "launcher timed out\n" << slurp(tmp.path() / "launcher.log");
  // 5 s do not complete the inspection: exit code 3 (incomplete).
  ASSERT_EQ(exit_code(st), 3) << slurp(tmp.path() / "launcher.log");

  // The in-process reference from the same file.
  const auto world = Scenario::build(load_config(cfg));
  MissionOptions opt;
  opt.stall_window = 30;
  run.ref = run_mission(world, opt);
  const MissionResult& ref = run.ref;
  const fs::path sim = tmp.path() / "sim";
  write_results(sim, *world, ref, RunInfo{});
  for (const char* f : {"timeseries.csv", "targets.csv", "facets.csv", "cells_t0.json",
                        "cells_series.json", "object.off"}) {
    EXPECT_EQ(slurp(dist / f), slurp(sim / f)) << f << " differs";
  }
  nlohmann::json a = summary(dist), b = summary(sim);
  ASSERT_FALSE(a.is_null());
  EXPECT_EQ(a["runner"], "distributed-lockstep");
  for (auto* j : {&a, &b}) {
    j->erase("runner");
    j->erase("wall_time_s");
  }
  EXPECT_EQ(a.dump(2), b.dump(2));

  // (a) every agent's cell at every step equals the cell computed from all positions of the
  // previous step (the world's timeseries: p_j(k-1); the starts at k = 0).
  const auto rows = read_csv(dist / "timeseries.csv");
  const int n = world->config.uav_count;
  auto pos = [&](std::int64_t k, int j) {
    const auto& r = rows.at(static_cast<std::size_t>(std::max<std::int64_t>(k, 0)));
    const std::size_t c = 3 + 9 * static_cast<std::size_t>(j);
    return Vec3(r[c], r[c + 1], r[c + 2]);
  };
  std::map<std::pair<int, std::int64_t>, std::set<int>> neighbours;  // (agent, step) -> N_i
  std::int64_t cells_checked = 0;
  for (int i = 0; i < n; ++i) {
    std::ifstream f(dist / "logs" / ("agent-" + std::to_string(i) + ".debug.csv"));
    ASSERT_TRUE(f) << "no debug log of agent " << i;
    std::string line;
    while (std::getline(f, line)) {
      if (line.rfind("cell,", 0) != 0) continue;
      std::stringstream s(line);
      std::string kind, ks, vol, ns, gx, gy, gz;
      std::getline(s, kind, ',');
      std::getline(s, ks, ',');
      std::getline(s, vol, ',');
      std::getline(s, ns, ',');
      std::getline(s, gx, ',');
      std::getline(s, gy, ',');
      std::getline(s, gz, ',');
      const std::int64_t k = std::stoll(ks);
      std::vector<Generator> others;
      for (int j = 0; j < n; ++j) {
        if (j != i) others.push_back({j, pos(k - 1, j)});
      }
      const Vec3 self = pos(k - 1, i);
      EXPECT_EQ(Vec3(std::stod(gx), std::stod(gy), std::stod(gz)), self)
          << "agent " << i << " step " << k;
      const VoronoiCell truth = voronoi_cell(world->config.region, self, i, others);
      EXPECT_NEAR(std::stod(vol), truth.polytope.volume(), 1e-9 * truth.polytope.volume())
          << "agent " << i << " step " << k;
      std::set<int> got;
      std::stringstream nss(ns);
      std::string id;
      while (std::getline(nss, id, ';')) got.insert(std::stoi(id));
      EXPECT_EQ(got, std::set<int>(truth.neighbours.begin(), truth.neighbours.end()))
          << "agent " << i << " step " << k;
      neighbours[{i, k}] = got;
      ++cells_checked;
    }
  }
  EXPECT_EQ(cells_checked, static_cast<std::int64_t>(n) * ref.steps);

  // (b) no agent received a bitset from a non-neighbour: every received bitset's sender had the
  // receiver in its Voronoi neighbour set of the step it was sent.
  std::int64_t bitsets = 0;
  for (int i = 0; i < n; ++i) {
    std::ifstream f(dist / "logs" / ("agent-" + std::to_string(i) + ".debug.csv"));
    std::string line;
    while (std::getline(f, line)) {
      if (line.rfind("bitset,", 0) != 0) continue;
      int sender = 0, recipient = 0;
      long long at = 0, sent = 0;
      ASSERT_EQ(
          std::sscanf(line.c_str(), "bitset,%lld,%d,%lld,%d", &at, &sender, &sent, &recipient), 4);
      EXPECT_EQ(recipient, i) << line;
      const auto it = neighbours.find({sender, sent});
      ASSERT_NE(it, neighbours.end()) << line;
      EXPECT_TRUE(it->second.count(i)) << "agent " << i << " got a bitset from non-neighbour "
                                       << sender << " sent at step " << sent;
      ++bitsets;
    }
  }
  // Received: every bitset used (run_mission's count) plus those of the last step, never used.
  EXPECT_GE(bitsets, ref.bitsets_delivered);
  EXPECT_GT(ref.bitsets_delivered, 0);

  // No step on a position box that may not have been in force without asking (a query), and
  // every query answered by every live peer.
  run.n = n;
  const nlohmann::json rt = nlohmann::json::parse(slurp(dist / "runtime.json"));
  run.runtime = rt;
  run.wall_s = rt["wall_seconds"].get<double>();
  // The launcher's verdict (launcher/report.hpp) agrees with the counters checked below.
  EXPECT_TRUE(rt["messages_complete"].get<bool>()) << rt["message_problems"].dump();
  ASSERT_EQ(rt["agents"].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(rt["world_lost_writes"], 0);
  for (int i = 0; i < n; ++i) {
    const AgentFigures f =
        agent_figures(dist / "logs" / ("agent-" + std::to_string(i) + ".stats.json"));
    EXPECT_EQ(f.steps, ref.steps) << "agent " << i;
    EXPECT_EQ(f.unverified_steps, 0) << "agent " << i;
    EXPECT_EQ(f.ack_timeouts, 0) << "agent " << i;
    EXPECT_EQ(f.lost_writes, 0) << "agent " << i;
    EXPECT_GE(f.write_refusals, 0) << "agent " << i;
    EXPECT_EQ(f.query_timeouts, 0) << "agent " << i;
    EXPECT_EQ(f.certain_box_misses, 0) << "agent " << i;
    EXPECT_EQ(f.late_samples, 0) << "agent " << i;
    EXPECT_FALSE(f.delivery.empty()) << "agent " << i;
    EXPECT_GE(f.box_changes, 0) << "agent " << i;
    EXPECT_GE(f.queries, 0) << "agent " << i;
    run.agents.push_back(f);
  }
  std::int64_t queries = 0, changes = 0, refusals = 0;
  for (const auto& f : run.agents) {
    queries += f.queries;
    changes += f.box_changes;
    refusals += f.write_refusals;
  }
  std::printf(
      "%s: %d agents, %lld steps, wall %.1f s; positions received per agent per step %.3f "
      "(in process: %.3f delivered), box changes %lld, queries %lld, write refusals %lld\n",
      tag.c_str(), n, static_cast<long long>(ref.steps), run.wall_s, run.received_per_step(),
      static_cast<double>(ref.positions_delivered) / static_cast<double>(n * ref.steps),
      static_cast<long long>(changes), static_cast<long long>(queries),
      static_cast<long long>(refusals));
}

std::int64_t total_box_changes(const LockstepRun& run) {
  std::int64_t c = 0;
  for (const auto& f : run.agents) c += f.box_changes;
  return c;
}

TEST(Runtime, LockstepRunEqualsInProcessRunAndCellsAndBitsetsAreLocal) {
  LockstepRun run;
  check_lockstep_run("lockstep", paper_yaml(5.0), 1, run);
  if (HasFatalFailure()) return;
  for (const auto& a : run.agents) EXPECT_EQ(a.delivery, "acknowledged");  // the default
  // The boxes follow the requests in lock-step too. With five UAVs in the paper's region every
  // request holds every other UAV (run_mission delivers 4 of 4 per step), so the narrowed box
  // still receives about N-1; the corridor test below shows the reduction.
  EXPECT_GT(total_box_changes(run), 0);
  EXPECT_LE(run.received_per_step(), run.n - 1 + 0.01);
}

// Six UAVs 150 m apart in a 1200 m corridor: each agent's adaptive radius reaches only its nearer
// neighbours, and in lock-step the agents receive well below N-1 positions per step while the run
// stays byte-identical to the in-process one.
TEST(Runtime, LockstepCorridorRunNarrowsPositionsAndEqualsInProcessRun) {
  LockstepRun run;
  check_lockstep_run("corridor",
                     "region:\n  min: [0, 0, 0]\n  max: [1200, 80, 40]\nobject:\n  scale: 0.5\n"
                     "  center_in_region: true\nuavs:\n  count: 6\n  start:\n"
                     "    - [100, 40, 20]\n    - [250, 40, 20]\n    - [400, 40, 20]\n"
                     "    - [800, 40, 20]\n    - [950, 40, 20]\n    - [1100, 40, 20]\n"
                     "simulation:\n  time_limit: 5.0\n",
                     11, run, {"--lockstep-delivery", "ordered"});
  if (HasFatalFailure()) return;
  // Without acknowledgement waits, trusting shared memory's order: the same run here, and no
  // sample came late (checked for every agent above).
  for (const auto& a : run.agents) EXPECT_EQ(a.delivery, "ordered");
  EXPECT_GT(total_box_changes(run), 0);
  EXPECT_LT(run.received_per_step(), 0.7 * (run.n - 1));
}

// The camera rule across processes (issue 15): the agents command yaw rates and gimbal pitches,
// the world integrates the headings and sends them back in the state, and the run is still
// byte-identical to the in-process one (timeseries.csv carries every UAV's heading and pitch).
TEST(Runtime, LockstepCameraRuleRunEqualsInProcessRunAndTheCamerasTurn) {
  LockstepRun run;
  check_lockstep_run("camera", paper_yaml(3.0) + "inspection:\n  rule: camera\n", 14, run);
  if (HasFatalFailure()) return;
  // (run.dist is gone with the test's folder; the in-process series is byte for byte the same.)
  ASSERT_FALSE(run.ref.series.empty());
  const StepRecord& last = run.ref.series.back();
  ASSERT_EQ(last.camera.size(), 5u);
  // Every UAV's heading has turned from its start (0) by the end: each aims at a target.
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NE(last.camera[i].yaw, 0.0) << "uav " << i;
}

// Twenty agent processes: the launcher chooses its Discovery Server (--discovery auto from 12
// agents on), and the run is still byte-identical to the in-process one with every cell exact;
// the start-up and the agents' memory are reported (runtime.json "agent_processes"). The agents
// ask for positions by the flower rule (the rule for large teams; the tests above keep the
// default adaptive radius) and filter at the writers with its balls (exchange.filter: balls);
// the balls also cut the query replies inside the agent.
TEST(Runtime, TwentyAgentProcessesThroughTheDiscoveryServerEqualTheInProcessRun) {
  LockstepRun run;
  check_lockstep_run("twenty",
                     "exchange: {positions: flower, filter: balls}\n"
                     "uavs:\n  count: 20\n  random:\n    seed: 1\n    box: {min: [0, 0, 0], "
                     "max: [90, 90, 30]}\n    min_separation: 5.0\n"
                     "simulation:\n  dt: 0.05\n  time_limit: 1.5\n",
                     13, run);
  if (HasFatalFailure()) return;
  const nlohmann::json& rt = run.runtime;
  EXPECT_EQ(rt["discovery"]["mode"], "server") << rt["discovery"].dump();
  EXPECT_EQ(rt["discovery"]["server"].get<std::string>().rfind("127.0.0.1:", 0), 0u);
  const nlohmann::json& ap = rt["agent_processes"];
  EXPECT_EQ(ap["reporting"], 20) << ap.dump();
  ASSERT_TRUE(ap["ready_s_max"].is_number()) << ap.dump();
  EXPECT_GT(ap["ready_s_max"].get<double>(), 0.0);
  ASSERT_TRUE(ap["peak_rss_mib_max"].is_number()) << ap.dump();
  EXPECT_GE(ap["peak_rss_mib_max"].get<double>(), ap["peak_rss_mib_mean"].get<double>());
  EXPECT_GT(ap["peak_rss_mib_mean"].get<double>(), 1.0);
  std::printf("twenty: ready after at most %.1f s, peak RSS per agent %.1f MiB (max %.1f)\n",
              ap["ready_s_max"].get<double>(), ap["peak_rss_mib_mean"].get<double>(),
              ap["peak_rss_mib_max"].get<double>());
}

TEST(Runtime, RealtimeRunCompletesTheInspection) {
  TempDir tmp("realtime");
  const fs::path cfg = tmp.write("small.yaml", small_complete_yaml(150.0));
  const int domain = test_domain(2);
  Processes procs;
  const fs::path out = tmp.path() / "rt";
  const pid_t l =
      procs.start(cat({kLauncher, "run", "--progress-interval", "0.2", cfg.string(), "--mode",
                       "realtime", "--out", out.string(), "--domain", std::to_string(domain)},
                      rate_args(2)),
                  tmp.path() / "launcher.log");
  const int st = procs.wait(l, 300);
  ASSERT_NE(st, -1) << "launcher timed out\n" << slurp(tmp.path() / "launcher.log");
  const nlohmann::json s = summary(out);
  ASSERT_FALSE(s.is_null()) << slurp(tmp.path() / "launcher.log");
  EXPECT_EQ(s["runner"], "distributed-realtime");
  EXPECT_DOUBLE_EQ(s["completeness_percent"].get<double>(), 100.0)
      << slurp(tmp.path() / "launcher.log");
  EXPECT_EQ(exit_code(st), 0) << slurp(tmp.path() / "launcher.log");
}

TEST(Runtime, KillNineOfOneAgentTheOthersFinishAndTheLauncherReportsIt) {
  TempDir tmp("kill");
  const fs::path cfg = tmp.write("small.yaml", small_complete_yaml(150.0));
  const int domain = test_domain(3);
  Processes procs;
  const fs::path out = tmp.path() / "k";
  // A 3 s heartbeat timeout: the launcher's report must come first unless it is seconds late (in
  // one CI run at b94f962 the 1 s default won the race, "no heartbeat for 1.0 s").
  const pid_t l = procs.start(
      cat({kLauncher, "run", "--progress-interval", "0.2", cfg.string(), "--mode", "realtime",
           "--out", out.string(), "--domain", std::to_string(domain), "--heartbeat-timeout", "3"},
          rate_args(1.5)),
      tmp.path() / "launcher.log");
  // Kill agent 2 once the mission runs (the launcher's progress line shows t > 3 s).
  pid_t victim = -1;
  for (int i = 0; i < 1500 && victim < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (progress_time(slurp(tmp.path() / "launcher.log")) >= 3.0) victim = find_agent(domain, 2);
  }
  ASSERT_GT(victim, 0) << "the mission did not start\n" << slurp(tmp.path() / "launcher.log");
  ASSERT_EQ(kill(victim, SIGKILL), 0);
  const int st = procs.wait(l, 300);
  const std::string log = slurp(tmp.path() / "launcher.log");
  ASSERT_NE(st, -1) << "launcher timed out\n" << log;
  EXPECT_EQ(exit_code(st), 0) << log;
  EXPECT_NE(log.find("agent 2 exited: killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(log.find("agent 2 declared dead by the world"), std::string::npos) << log;
  EXPECT_NE(log.find("dead agent: 2"), std::string::npos) << log;
  const nlohmann::json s = summary(out);
  ASSERT_FALSE(s.is_null());
  EXPECT_DOUBLE_EQ(s["completeness_percent"].get<double>(), 100.0);
  const nlohmann::json rt = nlohmann::json::parse(slurp(out / "runtime.json"));
  ASSERT_EQ(rt["dead_agents"].size(), 1u);
  EXPECT_EQ(rt["dead_agents"][0]["uav"], 2);
  // The launcher saw the exit and told the world (--exit-reports), before any heartbeat timeout.
  EXPECT_EQ(rt["dead_agents"][0]["reason"],
            "its process exited (killed by signal 9 (Killed)), as the launcher saw")
      << rt["dead_agents"].dump();
  EXPECT_EQ(rt["alive_at_end"], 4);
  // The killed agent wrote no counters; the launcher says so and keeps the survivors' counters.
  EXPECT_FALSE(rt["messages_complete"].get<bool>());
  ASSERT_EQ(rt["agents"].size(), 5u);
  EXPECT_TRUE(rt["agents"][2].is_null());
  EXPECT_EQ(rt["agents"][0]["id"], 0);
  const std::string problems = rt["message_problems"].dump();
  EXPECT_NE(problems.find("agent 2: wrote no end-of-run counters"), std::string::npos) << problems;
  EXPECT_NE(log.find("warning: messages were lost"), std::string::npos) << log;
}

TEST(Runtime, SigintToTheLauncherLeavesNoChildProcess) {
  TempDir tmp("sigint");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(300.0));
  const int domain = test_domain(4);
  Processes procs;
  const pid_t l = procs.start(
      {kLauncher, "run", "--progress-interval", "0.2", cfg.string(), "--out",
       (tmp.path() / "o").string(), "--domain", std::to_string(domain), "--kill-timeout", "3"},
      tmp.path() / "launcher.log");
  bool running = false;
  for (int i = 0; i < 1200 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    running = progress_time(slurp(tmp.path() / "launcher.log")) > 0.5;
  }
  ASSERT_TRUE(running) << slurp(tmp.path() / "launcher.log");
  EXPECT_EQ(runtime_processes_on(domain).size(), 6u);
  ASSERT_EQ(kill(l, SIGINT), 0);
  const int st = procs.wait(l, 60);
  ASSERT_NE(st, -1) << slurp(tmp.path() / "launcher.log");
  EXPECT_EQ(exit_code(st), 128 + SIGINT);
  EXPECT_TRUE(runtime_processes_on(domain).empty());
}

TEST(Runtime, BadConfigMakesEveryBinaryExitWithTheMessage) {
  TempDir tmp("badcfg");
  const fs::path cfg = tmp.write("bad.yaml", "control:\n  kq: 1\n");
  const std::string want = "control.kq: value '1': expected a known key of control";
  Processes procs;
  const int domain = test_domain(5);
  const std::vector<std::vector<std::string>> cmds = {
      {kLauncher, "run", cfg.string(), "--domain", std::to_string(domain), "--out",
       (tmp.path() / "o").string()},
      {kWorld, "--config", cfg.string(), "--domain", std::to_string(domain)},
      {kAgent, "--config", cfg.string(), "--id", "0", "--domain", std::to_string(domain)}};
  for (std::size_t c = 0; c < cmds.size(); ++c) {
    const fs::path log = tmp.path() / ("out" + std::to_string(c) + ".log");
    const int st = procs.wait(procs.start(cmds[c], log), 60);
    EXPECT_EQ(exit_code(st), 2) << cmds[c][0] << "\n" << slurp(log);
    EXPECT_NE(slurp(log).find(want), std::string::npos) << cmds[c][0] << "\n" << slurp(log);
  }
}

TEST(Runtime, AgentIdOutsideTheTeamIsRefused) {
  TempDir tmp("idrange");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(5.0));
  Processes procs;
  for (const char* id : {"5", "-1"}) {
    const fs::path log = tmp.path() / (std::string("agent") + id + ".log");
    const int st = procs.wait(procs.start({kAgent, "--config", cfg.string(), "--id", id, "--domain",
                                           std::to_string(test_domain(6))},
                                          log),
                              60);
    EXPECT_EQ(exit_code(st), 2) << slurp(log);
    EXPECT_NE(
        slurp(log).find(std::string("--id: value '") + id + "': expected an integer in [0, 4]"),
        std::string::npos)
        << slurp(log);
  }
}

TEST(Runtime, SecondAgentWithALiveIdIsRefused) {
  TempDir tmp("dupid");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(5.0));
  const int domain = test_domain(7);
  Processes procs;
  const std::string d = std::to_string(domain);
  const pid_t first = procs.start(
      {kAgent, "--config", cfg.string(), "--id", "1", "--domain", d, "--startup-timeout", "60"},
      tmp.path() / "first.log");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the first one says hello
  const fs::path log = tmp.path() / "second.log";
  const int st = procs.wait(
      procs.start({kAgent, "--config", cfg.string(), "--id", "1", "--domain", d}, log), 60);
  EXPECT_EQ(exit_code(st), 4) << slurp(log);
  EXPECT_NE(slurp(log).find("agent id 1 is already alive (pid " + std::to_string(first)),
            std::string::npos)
      << slurp(log);
  EXPECT_EQ(kill(first, 0), 0) << "the first agent must still run";
}

TEST(Runtime, AgentThatSeesOnlyPartOfTheWorldWaitsTwiceItsStartUpTimeout) {
  // Alone the agent gives up after --startup-timeout; when something on the world's topics
  // matches it (here a listener's command reader, as a world whose state writer is not matched
  // yet under load) it waits up to twice that before it leaves (docs/runtime.md, "Start-up with a
  // missing agent"). Both exit 5; the messages name the wait.
  TempDir tmp("halfworld");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(5.0));
  const int domain = test_domain(11);
  const std::string d = std::to_string(domain);
  Processes procs;
  const std::vector<std::string> agent = {kAgent,     "--config", cfg.string(),        "--id", "1",
                                          "--domain", d,          "--startup-timeout", "3"};
  const fs::path alone = tmp.path() / "alone.log";
  EXPECT_EQ(exit_code(procs.wait(procs.start(agent, alone), 60)), 5) << slurp(alone);
  EXPECT_NE(slurp(alone).find("no world simulator on domain " + d + " after 3 s"),
            std::string::npos)
      << slurp(alone);
  const pid_t rogue =
      procs.start({kRogue, "--domain", d, "--config", cfg.string(), "--out",
                   (tmp.path() / "listener.json").string(), "--duration", "120", "--listen"},
                  tmp.path() / "listener.log");
  const fs::path waited = tmp.path() / "waited.log";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(exit_code(procs.wait(procs.start(agent, waited), 60)), 5) << slurp(waited);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(slurp(waited).find("the world is there but its state and command endpoints are not "
                               "matched yet"),
            std::string::npos)
      << slurp(waited);
  EXPECT_NE(slurp(waited).find("had not matched this agent's state and command endpoints after "
                               "6 s"),
            std::string::npos)
      << slurp(waited);
  EXPECT_GE(took, 6.0) << slurp(waited);  // the code's bound, not a performance figure
  kill(rogue, SIGTERM);
  EXPECT_NE(procs.wait(rogue, 30), -1) << slurp(tmp.path() / "listener.log");
}

TEST(Runtime, QuadrotorDynamicsRunKeepsTheTiltLimit) {
  TempDir tmp("quad");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(3.0));
  const int domain = test_domain(8);
  Processes procs;
  const fs::path out = tmp.path() / "q";
  const pid_t l = procs.start({kLauncher, "run", "--progress-interval", "0.2", cfg.string(),
                               "--out", out.string(), "--domain", std::to_string(domain),
                               "--dynamics", "quadrotor", "--world-arg=--max-tilt-deg=30"},
                              tmp.path() / "launcher.log");
  const int st = procs.wait(l, 300);
  ASSERT_NE(st, -1) << slurp(tmp.path() / "launcher.log");
  const nlohmann::json rt = nlohmann::json::parse(slurp(out / "runtime.json"));
  EXPECT_EQ(rt["dynamics"], "quadrotor");
  EXPECT_LE(rt["peak_tilt_rad"].get<double>(), 30.0 * M_PI / 180.0 * 1.01);
  EXPECT_GT(rt["peak_tilt_rad"].get<double>(), 0.0);
  EXPECT_EQ(summary(out)["steps"], 300);
}

// The loopback-only default profile: a run inside a fresh network namespace whose only other
// interfaces are a veth pair (broadcast and multicast capable, IPv6 off so the kernel itself
// sends nothing) must not send a single packet on them.
// A write Fast DDS refuses is retried and counted, never silently dropped: a writer that is not
// enabled refuses every write (RETCODE_NOT_ENABLED), so write_sample gives up after its timeout
// with the refusals counted; once enabled, the same call succeeds at once.
TEST(Runtime, RefusedWriteIsRetriedCountedAndReported) {
  runtime::TransportOptions t;
  t.domain = test_domain(12);
  runtime::load_qos(t);
  runtime::Participant p(t, "uavinspect-test-write");
  namespace dds = eprosima::fastdds::dds;
  dds::PublisherQos pq;
  pq.entity_factory().autoenable_created_entities = false;
  dds::Publisher* pub = p.get()->create_publisher(pq);
  ASSERT_NE(pub, nullptr);
  dds::DataWriter* w =
      pub->create_datawriter(p.topic(runtime::topic::kClock), dds::DATAWRITER_QOS_DEFAULT);
  ASSERT_NE(w, nullptr);
  msgs::Clock c;
  c.step(7);
  std::int64_t refused = 0;
  const auto t0 = Clock::now();
  EXPECT_FALSE(runtime::write_sample(w, &c, "clock", std::chrono::duration<double>(0.05), refused));
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(refused, 2);    // retried, not given up at the first refusal
  EXPECT_GE(waited, 0.05);  // for the whole timeout
  EXPECT_LT(waited, 5.0);   // and not much longer (a loose bound: this is no timing test)
  ASSERT_EQ(w->enable(), eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  const std::int64_t before = refused;
  EXPECT_TRUE(runtime::write_sample(w, &c, "clock", std::chrono::duration<double>(1.0), refused));
  EXPECT_EQ(refused, before);
}

TEST(Runtime, RunSendsNothingOnNonLoopbackInterfaces) {
  const bool have_ip = access("/usr/sbin/ip", X_OK) == 0 || access("/sbin/ip", X_OK) == 0 ||
                       access("/usr/bin/ip", X_OK) == 0;
  if (geteuid() != 0 || !have_ip) {
    GTEST_SKIP() << "needs root and iproute2 to create a network namespace";
  }
  TempDir tmp("netns");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(1.0));
  const std::string ns = "uavit" + std::to_string(getpid());
  auto sh = [](const std::string& c) { return std::system(c.c_str()); };
  if (sh("ip netns add " + ns) != 0) GTEST_SKIP() << "cannot create a network namespace here";
  struct Cleanup {
    std::string ns;
    ~Cleanup() { (void)!std::system(("ip netns delete " + ns + " 2>/dev/null").c_str()); }
  } cleanup{ns};
  const std::string in = "ip netns exec " + ns + " ";
  sh(in + "sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1");
  ASSERT_EQ(sh("ip -n " + ns + " link set lo up"), 0);
  if (sh("ip -n " + ns + " link add va type veth peer name vb") != 0) {
    GTEST_SKIP() << "veth interfaces are not available here";
  }
  ASSERT_EQ(sh("ip -n " + ns + " addr add 10.77.0.1/24 dev va"), 0);
  ASSERT_EQ(sh("ip -n " + ns + " addr add 10.77.0.2/24 dev vb"), 0);
  ASSERT_EQ(sh("ip -n " + ns + " link set va multicast on up"), 0);
  ASSERT_EQ(sh("ip -n " + ns + " link set vb multicast on up"), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto tx = [&]() {
    const std::string f = (tmp.path() / "tx").string();
    sh(in +
       "cat /sys/class/net/va/statistics/tx_packets /sys/class/net/vb/statistics/tx_packets > " +
       f);
    std::stringstream s(slurp(f));
    long long a = 0, b = 0;
    s >> a >> b;
    return a + b;
  };
  // Simple discovery, and the launcher's Discovery Server (--discovery server).
  for (const char* discovery : {"simple", "server"}) {
    const long long before = tx();
    Processes procs;
    const fs::path log = tmp.path() / (std::string("launcher-") + discovery + ".log");
    const pid_t l = procs.start(
        {"/usr/bin/env", "ip", "netns", "exec", ns, kLauncher, "run", "--progress-interval", "0.2",
         cfg.string(), "--out", (tmp.path() / discovery).string(), "--domain",
         std::to_string(test_domain(9)), "--discovery", discovery},
        log);
    const int st = procs.wait(l, 300);
    ASSERT_NE(st, -1) << slurp(log);
    EXPECT_EQ(exit_code(st), 3) << slurp(log);  // 1 s: incomplete
    EXPECT_EQ(tx(), before) << discovery << ": packets left on a non-loopback interface";
  }
}

}  // namespace
}  // namespace uavinspect

namespace uavinspect {
namespace {

using namespace uavinspect::it;

// The opt-in multi-host profile, tested only inside network namespaces this test creates: the
// world in one namespace, the agents in another, joined by a veth pair (two "hosts" on
// 10.78.0.0/24 with multicast discovery). The run must start, keep every agent and end at its
// time limit.
TEST(Runtime, MultihostProfileRunsAcrossTwoNetworkNamespaces) {
  const bool have_ip = access("/usr/sbin/ip", X_OK) == 0 || access("/sbin/ip", X_OK) == 0 ||
                       access("/usr/bin/ip", X_OK) == 0;
  if (geteuid() != 0 || !have_ip) GTEST_SKIP() << "needs root and iproute2";
  TempDir tmp("multihost");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(1.0));
  const std::string a = "uavmha" + std::to_string(getpid()),
                    b = "uavmhb" + std::to_string(getpid());
  auto sh = [](const std::string& c) { return std::system(c.c_str()); };
  if (sh("ip netns add " + a) != 0) GTEST_SKIP() << "cannot create a network namespace here";
  struct Cleanup {
    std::vector<std::string> ns;
    ~Cleanup() {
      for (const auto& n : ns)
        (void)!std::system(("ip netns delete " + n + " 2>/dev/null").c_str());
    }
  } cleanup{{a, b}};
  ASSERT_EQ(sh("ip netns add " + b), 0);
  for (const auto& n : {a, b}) {
    sh("ip netns exec " + n + " sysctl -q -w net.ipv6.conf.all.disable_ipv6=1");
    ASSERT_EQ(sh("ip -n " + n + " link set lo up"), 0);
  }
  if (sh("ip -n " + a + " link add va type veth peer name vb netns " + b) != 0) {
    GTEST_SKIP() << "veth interfaces are not available here";
  }
  ASSERT_EQ(sh("ip -n " + a + " addr add 10.78.0.1/24 dev va"), 0);
  ASSERT_EQ(sh("ip -n " + b + " addr add 10.78.0.2/24 dev vb"), 0);
  ASSERT_EQ(sh("ip -n " + a + " link set va multicast on up"), 0);
  ASSERT_EQ(sh("ip -n " + b + " link set vb multicast on up"), 0);
  ASSERT_EQ(sh("ip -n " + a + " route add 224.0.0.0/4 dev va"), 0);
  ASSERT_EQ(sh("ip -n " + b + " route add 224.0.0.0/4 dev vb"), 0);
  const std::string d = std::to_string(test_domain(10));
  Processes procs;
  const fs::path out = tmp.path() / "o";
  const pid_t w = procs.start(
      {"/usr/bin/env", "ip", "netns", "exec", a, kWorld, "--config", cfg.string(), "--domain", d,
       "--profile", "uavinspect_multihost", "--out", out.string(), "--startup-timeout", "60"},
      tmp.path() / "world.log");
  std::vector<pid_t> agents;
  for (int i = 0; i < 5; ++i) {
    agents.push_back(procs.start(
        {"/usr/bin/env", "ip", "netns", "exec", b, kAgent, "--config", cfg.string(), "--domain", d,
         "--profile", "uavinspect_multihost", "--id", std::to_string(i), "--startup-timeout", "60"},
        tmp.path() / ("agent" + std::to_string(i) + ".log")));
  }
  const int st = procs.wait(w, 200);
  ASSERT_NE(st, -1) << slurp(tmp.path() / "world.log");
  EXPECT_EQ(exit_code(st), 3) << slurp(tmp.path() / "world.log");  // 1 s: the time limit
  for (int i = 0; i < 5; ++i) {
    const fs::path log = tmp.path() / ("agent" + std::to_string(i) + ".log");
    EXPECT_EQ(exit_code(procs.wait(agents[static_cast<std::size_t>(i)], 30)), 0) << slurp(log);
  }
  const nlohmann::json rt = nlohmann::json::parse(slurp(out / "runtime.json"));
  EXPECT_EQ(rt["alive_at_end"], 5);
  EXPECT_EQ(summary(out)["steps"], 100);
}

}  // namespace
}  // namespace uavinspect
