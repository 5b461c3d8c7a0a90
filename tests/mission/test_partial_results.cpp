// Partial results: a run stopped from outside ends as the time limit would
// end it, summary.json says how a run ended, and the results directory is complete while the
// run goes. The real binaries, signalled, are tested in tests/integration/test_signalled_runs.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <nlohmann/json.hpp>

#include "results_check.hpp"
#include "test_support.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/recorder/partial_results.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

// A stop at step 200 (dt 0.01 s) gives exactly the run whose time limit is 2 s: the same files.
TEST(PartialResults, StopFlagEndsTheRunAtItsStepAsTheTimeLimitWould) {
  const auto world = Scenario::build(test::paper_scenario(300.0, LawVariant::kPaperNormalised));
  std::atomic<int> stop{0};
  RunControl control;
  control.stop = &stop;
  control.after_step = [&stop](const worldsim::WorldCore& core) {
    if (core.step() == 200) stop.store(SIGINT);  // steps 0..199 done
  };
  const InProcessRun run = run_in_process(world, {}, {}, {}, control);
  EXPECT_EQ(run.stopped, SIGINT);
  EXPECT_EQ(run.result.steps, 200);
  EXPECT_DOUBLE_EQ(run.result.end_time, 2.0);

  const auto limited = Scenario::build(test::paper_scenario(2.0, LawVariant::kPaperNormalised));
  const MissionResult ref = run_mission(limited);
  const fs::path dir = test::scratch_dir("test-results", "partial-stop");
  RunInfo info;
  info.ended = "interrupted";
  write_results(dir / "stopped", *world, run.result, info);
  write_results(dir / "limited", *limited, ref, RunInfo{});
  for (const char* f : {"timeseries.csv", "targets.csv", "facets.csv", "cells_t0.json",
                        "cells_series.json", "object.off"}) {
    EXPECT_EQ(test::read_file(dir / "stopped" / f), test::read_file(dir / "limited" / f)) << f;
  }
  const nlohmann::json s = test::check_results_dir(dir / "stopped");
  EXPECT_EQ(s.value("ended", ""), "interrupted");
  EXPECT_EQ(test::check_results_dir(dir / "limited").value("ended", ""), "time_limit");
}

TEST(PartialResults, EndedIsLeftOutWhenCompleteStalledOrDivergedSaysIt) {
  MissionResult r;
  const RunInfo none;
  EXPECT_EQ(ended_by(r, none), "time_limit");
  r.aborted = true;
  EXPECT_EQ(ended_by(r, none), "agents_dead");
  for (bool MissionResult::*flag :
       {&MissionResult::complete, &MissionResult::stalled, &MissionResult::diverged}) {
    MissionResult x;
    x.*flag = true;
    EXPECT_EQ(ended_by(x, none), "");
    RunInfo stopped;
    stopped.ended = "terminated";
    EXPECT_EQ(ended_by(x, stopped), "terminated");
  }
}

// The clock here is the step count: a snapshot every 100 steps, each a complete directory
// whose summary says "running" (the last step it has: the one before the clock's count), and the
// final write replaces it.
TEST(PartialResults, SnapshotsWhileRunningAreCompleteDirectories) {
  const auto world = Scenario::build(test::paper_scenario(2.5, LawVariant::kPaperNormalised));
  const fs::path dir = test::scratch_dir("test-results", "partial-snapshots");
  double clock = 0.0;
  PartialResults partial(dir, 100.0, [&clock] { return clock; });
  std::vector<nlohmann::json> seen;
  RunControl control;
  control.after_step = [&](const worldsim::WorldCore& core) {
    clock = static_cast<double>(core.step());
    if (partial.maybe_write(
            *world, [&core] { return core.snapshot(); }, RunInfo{})) {
      seen.push_back(test::check_results_dir(dir));
    }
  };
  const InProcessRun run = run_in_process(world, {}, {}, {}, control);
  ASSERT_EQ(seen.size(), 2u);  // after steps 99 and 199 (the run ends at step 250)
  EXPECT_EQ(seen[0]["ended"], "running");
  EXPECT_EQ(seen[0]["steps"], 99);
  EXPECT_EQ(seen[1]["steps"], 199);
  write_results(dir, *world, run.result, RunInfo{});
  const nlohmann::json s = test::check_results_dir(dir);
  EXPECT_EQ(s["steps"], 250);
  EXPECT_EQ(s.value("ended", ""), "time_limit");
}

// Writing a snapshot that takes 0.5 s (by the injected clock) puts the next one at least
// kCostFactor * 0.5 s later, even with a 1 s period.
TEST(PartialResults, SlowWritesMakeSnapshotsRarer) {
  const auto world = Scenario::build(test::paper_scenario(0.05, LawVariant::kPaperNormalised));
  const MissionResult r = run_mission(world);
  const fs::path dir = test::scratch_dir("test-results", "partial-backoff");
  double clock = 0.0;
  PartialResults partial(dir, 1.0, [&clock] { return clock; });
  const auto slow = [&] {
    clock += 0.5;
    return r;
  };
  clock = 0.9;
  EXPECT_FALSE(partial.maybe_write(*world, slow, RunInfo{}));
  clock = 1.0;
  EXPECT_TRUE(partial.maybe_write(*world, slow, RunInfo{}));  // ends at 1.5: next at 6.5
  clock = 6.4;
  EXPECT_FALSE(partial.maybe_write(*world, slow, RunInfo{}));
  clock = 6.5;
  EXPECT_TRUE(partial.maybe_write(*world, slow, RunInfo{}));
  EXPECT_EQ(partial.written(), 2);
  PartialResults never(dir, 0.0, [&clock] { return clock; });
  clock = 1e9;
  EXPECT_FALSE(never.maybe_write(*world, slow, RunInfo{}));
}

}  // namespace
}  // namespace uavinspect
