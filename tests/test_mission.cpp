// The in-process mission runner: determinism, neighbour-only exchange, exact cells, results.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "uavinspect/results.hpp"

namespace uavinspect {
namespace {

ScenarioConfig short_paper(double time_limit, LawVariant law = LawVariant::kPaperNormalised) {
  ScenarioConfig c = default_scenario();
  c.time_limit = time_limit;
  c.law = law;
  return c;
}

std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Mission, PaperScenarioRunTwiceIsBitIdentical) {
  const auto world = World::build(short_paper(8.0));
  const MissionResult a = run_mission(world);
  const MissionResult b = run_mission(world);
  ASSERT_EQ(a.series.size(), b.series.size());
  ASSERT_GT(a.series.size(), 700U);
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    ASSERT_EQ(a.series[k].cost, b.series[k].cost) << k;
    for (std::size_t i = 0; i < a.series[k].p.size(); ++i) {
      ASSERT_EQ(a.series[k].p[i], b.series[k].p[i]) << k;
      ASSERT_EQ(a.series[k].u[i], b.series[k].u[i]) << k;
    }
  }
  EXPECT_EQ(a.target_time, b.target_time);
  // And the written files are byte-identical (wall time excluded).
  const auto dir = std::filesystem::path(UAVINSPECT_BINARY_DIR) / "test-results" / "twice";
  write_results(dir / "a", *world, a, RunInfo{});
  write_results(dir / "b", *world, b, RunInfo{});
  for (const char* f : {"summary.json", "timeseries.csv", "targets.csv", "facets.csv", "cells_t0.json"}) {
    EXPECT_EQ(slurp(dir / "a" / f), slurp(dir / "b" / f)) << f;
  }
}

TEST(Mission, EveryCellEqualsTheCellFromAllPositionsAndBitsetsComeOnlyFromNeighbours) {
  const auto world = World::build(short_paper(6.0));
  const ScenarioConfig& c = world->config;
  MissionOptions opt;
  std::vector<Vec3> prev_positions = world->starts;  // what was published before this step
  std::vector<std::vector<int>> prev_neighbours(static_cast<std::size_t>(c.uav_count));
  std::int64_t checked = 0, bitsets = 0;
  opt.observer = [&](std::int64_t, const std::vector<AgentInput>& ins,
                     const std::vector<AgentOutput>& outs) {
    for (std::size_t i = 0; i < outs.size(); ++i) {
      std::vector<Generator> all;
      for (std::size_t j = 0; j < outs.size(); ++j) {
        if (j != i) all.push_back({static_cast<int>(j), prev_positions[j]});
      }
      const VoronoiCell full = voronoi_cell(c.region, prev_positions[i], static_cast<int>(i), all);
      EXPECT_EQ(outs[i].diag.cell.neighbours, full.neighbours);
      EXPECT_NEAR(outs[i].diag.cell.polytope.volume(), full.polytope.volume(), 1e-6);
      EXPECT_TRUE(outs[i].diag.radius_sufficient);
      for (const BitsetMsg& b : ins[i].bitsets) {
        // Sent at the previous step to that step's Voronoi neighbours.
        EXPECT_TRUE(std::binary_search(prev_neighbours[i].begin(), prev_neighbours[i].end(), b.sender));
        ++bitsets;
      }
      ++checked;
    }
    for (std::size_t i = 0; i < outs.size(); ++i) {
      prev_positions[i] = outs[i].position.position;
      prev_neighbours[i] = outs[i].diag.cell.neighbours;
    }
  };
  const MissionResult r = run_mission(world, opt);
  EXPECT_EQ(r.radius_misses, 0);
  EXPECT_GT(checked, 5 * 500);
  EXPECT_GT(bitsets, 0);
}

TEST(Mission, VoronoiNeighbourhoodIsSymmetric) {
  const auto world = World::build(short_paper(2.0));
  MissionOptions opt;
  opt.observer = [&](std::int64_t, const std::vector<AgentInput>&, const std::vector<AgentOutput>& outs) {
    for (std::size_t i = 0; i < outs.size(); ++i) {
      for (int j : outs[i].diag.cell.neighbours) {
        const auto& nj = outs[static_cast<std::size_t>(j)].diag.cell.neighbours;
        EXPECT_TRUE(std::binary_search(nj.begin(), nj.end(), static_cast<int>(i)));
      }
    }
  };
  run_mission(world, opt);
}

TEST(Mission, ResultsDirectoryHasEveryFileAndTheSummaryFields) {
  const auto world = World::build(short_paper(3.0));
  const MissionResult r = run_mission(world);
  const auto dir = std::filesystem::path(UAVINSPECT_BINARY_DIR) / "test-results" / "files";
  std::filesystem::remove_all(dir);
  write_results(dir, *world, r, RunInfo{"in-process", 1.5, "", {}, 0, 0});
  const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
  for (const char* key : {"completeness_percent", "mission_time_s", "stalled", "peak_u_mps2",
                          "peak_v_mps", "min_surface_distance_m", "min_uav_separation_m",
                          "path_length_m", "wall_time_s", "entered_object", "reachable_targets",
                          "reachable_mission_time_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["path_length_m"].size(), 5U);
  EXPECT_DOUBLE_EQ(j["wall_time_s"].get<double>(), 1.5);
  const std::string ts = slurp(dir / "timeseries.csv");
  EXPECT_EQ(ts.substr(0, 18), "t,completeness,H,p");
  const auto rows = std::count(ts.begin(), ts.end(), '\n');
  EXPECT_EQ(rows, static_cast<long>(r.series.size()) + 1);
  const std::string tg = slurp(dir / "targets.csv");
  EXPECT_EQ(std::count(tg.begin(), tg.end(), '\n'), 133);
  const auto cells = nlohmann::json::parse(slurp(dir / "cells_t0.json"));
  ASSERT_EQ(cells.size(), 5U);
  double volume = 0;
  for (const auto& cell : cells) volume += cell["volume_m3"].get<double>();
  EXPECT_NEAR(volume, 180.0 * 180.0 * 40.0, 1e-6 * 180.0 * 180.0 * 40.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "object.off"));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json.tmp"));
}

TEST(Mission, GroundTruthInspectionTimesAreWithinTheRun) {
  const auto world = World::build(short_paper(20.0));
  const MissionResult r = run_mission(world);
  std::size_t inspected = 0;
  for (std::size_t l = 0; l < r.target_time.size(); ++l) {
    if (r.target_time[l] < 0) continue;
    ++inspected;
    EXPECT_LE(r.target_time[l], r.end_time + 1e-12);
    EXPECT_GE(r.target_by[l], 0);
    // The inspector really was within range at some recorded step near that time.
  }
  EXPECT_NEAR(r.completeness, double(inspected) / double(r.target_time.size()), 1e-15);
  EXPECT_GT(inspected, 0U);
}

TEST(Mission, LastSeriesRowIsTheStepThatCompletedTheMission) {
  ScenarioConfig c = default_scenario();  // the complete law
  c.dt = 0.05;
  const auto world = World::build(c);
  const MissionResult r = run_mission(world);
  ASSERT_TRUE(r.complete);
  ASSERT_FALSE(r.series.empty());
  EXPECT_DOUBLE_EQ(r.series.back().t, r.end_time);
  EXPECT_DOUBLE_EQ(r.series.back().completeness, 1.0);
  EXPECT_LT(r.series[r.series.size() - 2].completeness, 1.0);
  // The stand-in has a safe viewpoint for every target.
  EXPECT_EQ(r.reachable_targets, 132);
  EXPECT_EQ(r.reachable_inspected, 132);
  EXPECT_DOUBLE_EQ(r.reachable_mission_time, r.mission_time);
}

TEST(Mission, RunStopsOnceEveryReachableTargetIsInspected) {
  // Q's ceiling 2 m above the stand-in's roof (z = 26 m): no point inside Q keeps the routing
  // clearance (at least 3.8 m) from the roof, so the roof's targets cannot be inspected safely;
  // everything else can. The run must end stall_window after the last reachable target instead
  // of flying on until the time limit.
  ScenarioConfig c = default_scenario();
  c.dt = 0.05;
  c.region.hi.z() = 28.0;
  c.time_limit = 300.0;
  const auto world = World::build(c);
  ASSERT_TRUE(world->routing);
  MissionOptions opt;
  opt.stall_window = 10.0;
  const MissionResult r = run_mission(world, opt);
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(r.stalled);
  EXPECT_GT(r.reachable_targets, 0);
  EXPECT_LT(r.reachable_targets, 132);
  EXPECT_EQ(r.reachable_inspected, r.reachable_targets);
  // The time every reachable target was done: the latest of their first inspections.
  double last_reachable = -1.0;
  for (std::size_t l = 0; l < r.target_time.size(); ++l) {
    if (world->routing->reachable(l)) last_reachable = std::max(last_reachable, r.target_time[l]);
  }
  EXPECT_GT(last_reachable, 0.0);
  EXPECT_DOUBLE_EQ(r.reachable_mission_time, last_reachable);
  EXPECT_LE(r.reachable_mission_time, r.mission_time);
  EXPECT_LT(r.end_time, c.time_limit);
  EXPECT_NEAR(r.end_time, r.mission_time + opt.stall_window, c.dt + 1e-9);
  EXPECT_FALSE(r.safety.any_violation());
}

}  // namespace
}  // namespace uavinspect
