// Partial results of the real binaries: a run signalled half way leaves a
// complete, readable results directory whose summary.json says how it ended. uavinspect-sim
// needs no DDS; it is here because it shares these tests' process fixtures.
#include <gtest/gtest.h>

#include <csignal>

#include "results_check.hpp"
#include "runtime_fixtures.hpp"

namespace uavinspect::it {
namespace {

inline const std::string kSim = UAVINSPECT_SIM_BIN;

// The paper's scenario and law for 300 s: with --stall-window 0 it never ends early.
const std::string kLongRun = "control:\n  law: paper-normalised\nsimulation:\n  time_limit: 300\n";

// Waits (at most `timeout_s`) until `dir` holds a snapshot of a running run that has passed
// `min_steps`: the sign that the run is half way.
bool wait_for_snapshot(const fs::path& dir, std::int64_t min_steps, double timeout_s) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s) {
    const auto s = nlohmann::json::parse(slurp(dir / "summary.json"), nullptr, false);
    if (!s.is_discarded() && s.value("ended", "") == "running" &&
        s.value("steps", std::int64_t{0}) >= min_steps) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

void signal_sim_half_way(int sig, const std::string& ended) {
  TempDir tmp("sim-" + ended);
  const fs::path cfg = tmp.write("paper.yaml", kLongRun);
  const fs::path out = tmp.path() / "o";
  Processes procs;
  const pid_t p = procs.start(
      {kSim, cfg.string(), "--out", out.string(), "--flush-period", "0.2", "--stall-window", "0"},
      tmp.path() / "sim.log");
  // 300 s simulated take about a minute of wall time; 10 s in, the run is well under way.
  ASSERT_TRUE(wait_for_snapshot(out, 1000, 180)) << slurp(tmp.path() / "sim.log");
  ASSERT_EQ(kill(p, sig), 0);
  const int st = procs.wait(p, 60);
  ASSERT_NE(st, -1) << slurp(tmp.path() / "sim.log");
  EXPECT_EQ(exit_code(st), 128 + sig) << slurp(tmp.path() / "sim.log");
  const nlohmann::json s = test::check_results_dir(out);
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s.value("ended", ""), ended);
  EXPECT_EQ(s["runner"], "in-process");
  EXPECT_GE(s["steps"].get<std::int64_t>(), 1000);
  EXPECT_LT(s["end_time_s"].get<double>(), 300.0);
  EXPECT_NE(slurp(tmp.path() / "sim.log").find("(" + ended + ")"), std::string::npos)
      << slurp(tmp.path() / "sim.log");
}

TEST(SignalledRuns, SigintToUavinspectSimHalfWayLeavesACompleteDirectory) {
  signal_sim_half_way(SIGINT, "interrupted");
}

TEST(SignalledRuns, SigtermToUavinspectSimHalfWayLeavesACompleteDirectory) {
  signal_sim_half_way(SIGTERM, "terminated");
}

// The distributed run: `target` (the launcher, or the world it started) gets `sig` half way.
void signal_distributed_half_way(bool to_world, int domain_index, const std::string& ended) {
  TempDir tmp(std::string("dist-") + (to_world ? "world" : "launcher"));
  const fs::path cfg = tmp.write("paper.yaml", kLongRun);
  const fs::path out = tmp.path() / "o";
  const int domain = test_domain(domain_index);
  Processes procs;
  const pid_t l = procs.start(
      {kLauncher, "run", cfg.string(), "--out", out.string(), "--domain", std::to_string(domain),
       "--stall-window", "0", "--kill-timeout", "10", "--world-arg=--flush-period=0.5"},
      tmp.path() / "launcher.log");
  ASSERT_TRUE(wait_for_snapshot(out, 300, 300)) << slurp(tmp.path() / "launcher.log");
  pid_t target = l;
  if (to_world) {
    target = -1;
    for (pid_t p : runtime_processes_on(domain)) {
      if (slurp("/proc/" + std::to_string(p) + "/cmdline").find("uavinspect-world") !=
          std::string::npos) {
        target = p;
      }
    }
    ASSERT_GT(target, 0) << "no world process on domain " << domain;
  }
  ASSERT_EQ(kill(target, SIGINT), 0);
  const int st = procs.wait(l, 90);
  ASSERT_NE(st, -1) << slurp(tmp.path() / "launcher.log");
  EXPECT_EQ(exit_code(st), 128 + SIGINT) << slurp(tmp.path() / "launcher.log");
  EXPECT_TRUE(runtime_processes_on(domain).empty());
  const nlohmann::json s = test::check_results_dir(out);
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["runner"], "distributed-lockstep");
  EXPECT_EQ(s.value("ended", ""), ended);
  EXPECT_EQ(s.value("error", "").rfind("stopped by a signal", 0), 0u) << s.dump(2);
  EXPECT_GE(s["steps"].get<std::int64_t>(), 300);
  EXPECT_LT(s["end_time_s"].get<double>(), 300.0);
  EXPECT_TRUE(fs::is_regular_file(out / "runtime.json"));
}

// Ctrl-C to the world itself: it ends the run, writes it and exits 130; the launcher stops the
// agents and exits with the world's code.
TEST(SignalledRuns, SigintToTheWorldHalfWayLeavesACompleteDirectory) {
  signal_distributed_half_way(true, 40, "interrupted");
}

// Ctrl-C to the launcher: it sends SIGTERM to every child, so the world's summary says
// "terminated".
TEST(SignalledRuns, SigintToTheLauncherHalfWayLeavesACompleteDirectory) {
  signal_distributed_half_way(false, 41, "terminated");
}

}  // namespace
}  // namespace uavinspect::it
