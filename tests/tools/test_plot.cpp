// uavinspect-plot (tools/uavinspect_plot.cpp): every figure is a valid, non-empty PNG for a small
// run, the facets it draws as inspected at T are the ones the results say, and a missing or
// corrupt results directory fails with a message naming the file and what was expected.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = fs::path(UAVINSPECT_BINARY_DIR) / "test-results" / "plot";

/// Runs the paper scenario (or its first `uavs` UAVs) for `time_limit` s at dt 0.05 s and writes
/// its results directory (a fresh one: the directory is removed first).
fs::path make_run(const std::string& name, double time_limit, int uavs = 5,
                  InspectionRule rule = InspectionRule::kRadius) {
  ScenarioConfig c = test::paper_scenario(time_limit, default_scenario().law, 0.05);
  c.inspection_rule = rule;
  c.uav_count = uavs;
  c.start.positions.resize(static_cast<std::size_t>(uavs));
  const auto world = Scenario::build(c);
  const MissionResult r = run_mission(world);
  const fs::path dir = kRoot / name;
  fs::remove_all(dir);
  write_results(dir, *world, r, RunInfo{});
  return dir;
}

using test::Outcome;

Outcome plot(const std::string& args) {
  return test::run_command(std::string("'") + UAVINSPECT_PLOT_EXE + "' " + args);
}

struct PngInfo {
  std::string error;  // empty when valid
  std::uint32_t width = 0, height = 0;
};

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}

/// Checks the PNG signature, that the first chunk is IHDR (13 bytes) and the last is IEND.
PngInfo read_png(const fs::path& f) {
  PngInfo info;
  const std::string s = test::read_file(f);
  static const std::string kSignature{'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  static const std::string kIend{'\0', '\0', '\0',   '\0', 'I', 'E',
                                 'N',  'D',  '\xae', 'B',  '`', '\x82'};
  if (s.size() < 8 + 25 + 12) {
    info.error = "only " + std::to_string(s.size()) + " bytes";
  } else if (s.compare(0, 8, kSignature) != 0) {
    info.error = "no PNG signature";
  } else if (be32(s, 8) != 13 || s.compare(12, 4, "IHDR") != 0) {
    info.error = "first chunk is not a 13-byte IHDR";
  } else if (s.compare(s.size() - 12, 12, kIend) != 0) {
    info.error = "does not end with an IEND chunk (truncated)";
  } else {
    info.width = be32(s, 16);
    info.height = be32(s, 20);
  }
  return info;
}

/// Data lines (not blank, not comments) of a data file the plot command kept.
std::size_t data_lines(const fs::path& f) {
  std::istringstream in(test::read_file(f));
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
  return n;
}

const std::vector<std::string> kFigures{"fig3_voronoi_t0",
                                        "fig4a_targets_projections",
                                        "fig4b_trajectories",
                                        "fig4c_facets_at_T",
                                        "fig4d_trajectories_views",
                                        "fig4e_facet_times",
                                        "fig4f_inputs",
                                        "fig5_cost",
                                        "fig6_completeness"};

TEST(Plot, WritesEveryFigureAsAValidPngWithItsScriptAndOverlaysSeveralRuns) {
  const fs::path five = make_run("five", 4.0);
  const fs::path three = make_run("three", 4.0, 3);
  const fs::path out = kRoot / "figures-single";
  fs::remove_all(out);
  const Outcome one = plot(test::q(five) + " --out " + test::q(out));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  for (const std::string& f : kFigures) {
    const PngInfo png = read_png(out / (f + ".png"));
    EXPECT_EQ(png.error, "") << f;
    EXPECT_GT(png.width, 0U) << f;
    EXPECT_GT(png.height, 0U) << f;
    // The script is kept next to the PNG and redraws it.
    EXPECT_TRUE(fs::is_regular_file(out / (f + ".gp"))) << f;
    EXPECT_NE(one.output.find((out / (f + ".png")).string()), std::string::npos) << f;
  }
  // Fig. 3 draws the five cells at t = 0 and the 132 targets of the stand-in.
  EXPECT_EQ(data_lines(out / "fig3_voronoi_t0_uavs.dat"), 5U);
  EXPECT_EQ(data_lines(out / "fig3_voronoi_t0_targets.dat"), 132U);

  // Several runs: Figs. 5 and 6 overlay them; each run's Figs. 3-4 go to its own folder.
  const fs::path cmp = kRoot / "figures-compare";
  fs::remove_all(cmp);
  const Outcome two = plot(test::q(three) + " " + test::q(five) + " --out " + test::q(cmp) +
                           " --label '3 UAVs' '5 UAVs'");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  for (const char* f : {"fig5_cost", "fig6_completeness"}) {
    EXPECT_EQ(read_png(cmp / (std::string(f) + ".png")).error, "") << f;
    const std::string gp = test::read_file(cmp / (std::string(f) + ".gp"));
    const std::string data = std::string(f) == "fig5_cost" ? "cost_run" : "series_run";
    EXPECT_NE(gp.find(data + "0.dat"), std::string::npos) << f;
    EXPECT_NE(gp.find(data + "1.dat"), std::string::npos) << f;
    EXPECT_NE(gp.find("3 UAVs"), std::string::npos);
  }
  // The complete law integrates H every simulation.cost_period = 0.5 s = 10 steps of 0.05 s
  // (nan between): Fig. 5 draws one line through those samples, at t = 0, 0.5, 1, ...
  std::istringstream ts(test::read_file(five / "timeseries.csv"));
  std::size_t rows = 0, sampled = 0;
  std::string line;
  std::getline(ts, line);  // header
  for (; std::getline(ts, line); ++rows) {
    const double t = std::stod(line.substr(0, line.find(',')));
    const std::string h = line.substr(line.find(',', line.find(',') + 1) + 1).substr(0, 3);
    if (h == "nan") continue;
    ++sampled;
    EXPECT_NEAR(2.0 * t, std::round(2.0 * t), 1e-9) << line.substr(0, 40);
  }
  EXPECT_GE(sampled, 8U);  // t = 0 ... 3.5 of the 4 s run
  EXPECT_EQ(data_lines(cmp / "cost_run1.dat"), sampled);
  EXPECT_EQ(data_lines(cmp / "series_run1.dat"), rows);
  for (const char* run : {"three", "five"}) {
    EXPECT_EQ(read_png(cmp / run / "fig3_voronoi_t0.png").error, "") << run;
    EXPECT_EQ(read_png(cmp / run / "fig4f_inputs.png").error, "") << run;
  }
  EXPECT_EQ(data_lines(cmp / "three" / "fig3_voronoi_t0_uavs.dat"), 3U);
  // The legends' numbers as a table: one row per run, in order.
  const std::string table = test::read_file(cmp / "runs.md");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4);
  const std::size_t row3 = table.find("| 3 UAVs | 3 | complete |");
  const std::size_t row5 = table.find("| 5 UAVs | 5 | complete |");
  ASSERT_NE(row3, std::string::npos) << table;
  ASSERT_NE(row5, std::string::npos) << table;
  EXPECT_LT(row3, row5);
  // One row per step in each overlaid series (4 s at 0.05 s: 80 or 81 rows).
  EXPECT_EQ(data_lines(cmp / "series_run0.dat"), data_lines(three / "timeseries.csv") - 1);
}

TEST(Plot, FacetsAtTimeTAndFacetTimesFollowFacetsCsv) {
  // Rewrite the facet times: facet k inspected at 0.1 k s when k is even, never when odd. At
  // T = 3.05 s the inspected ones are k = 0, 2, ..., 30: 16 facets; 80 - 16 = 64 are not.
  const fs::path dir = make_run("facets", 0.5);
  std::istringstream in(test::read_file(dir / "facets.csv"));
  std::string line, text;
  std::getline(in, line);
  text = line + "\n";
  std::size_t k = 0;
  for (; std::getline(in, line); ++k) {
    const std::string head = line.substr(0, line.rfind(',') + 1);
    char t[32];
    std::snprintf(t, sizeof t, "%.17g", k % 2 == 0 ? 0.1 * static_cast<double>(k) : -1.0);
    text += head + t + "\n";
  }
  ASSERT_EQ(k, 80U);
  test::write_file(dir / "facets.csv", text);
  const fs::path out = kRoot / "figures-facets";
  fs::remove_all(out);
  const Outcome o = plot(test::q(dir) + " --out " + test::q(out) + " --time 3.05");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(data_lines(out / "fig4c_facets_at_T_inspected.dat"), 16U * 3);  // 3 vertices each
  EXPECT_EQ(data_lines(out / "fig4c_facets_at_T_uninspected.dat"), 64U * 3);
  EXPECT_EQ(data_lines(out / "fig4e_facet_times_timed.dat"), 40U * 4);  // 2x2 pm3d grid each
  EXPECT_EQ(data_lines(out / "fig4e_facet_times_never.dat"), 40U * 3);
  // The colour scale runs to the last inspection, facet 78 at 7.8 s.
  EXPECT_NE(test::read_file(out / "fig4e_facet_times.gp").find("set cbrange [0:7.8]"),
            std::string::npos);
  EXPECT_EQ(read_png(out / "fig4e_facet_times.png").error, "");
}

/// Expects a failure with exit code 2 whose message contains every one of `parts`.
void expect_error(const std::string& args, const std::vector<std::string>& parts) {
  const Outcome o = plot(args);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  for (const std::string& p : parts)
    EXPECT_NE(o.output.find(p), std::string::npos) << "'" << p << "' not in: " << o.output;
}

TEST(Plot, MissingDirectoryOrFileIsAClearError) {
  const fs::path none = kRoot / "no-such-run";
  fs::remove_all(none);
  expect_error(test::q(none), {none.string() + ": does not exist: expected a results directory"});
  const fs::path dir = make_run("missing-file", 0.5);
  fs::remove(dir / "facets.csv");
  expect_error(test::q(dir) + " --out " + test::q(kRoot / "out-missing"),
               {(dir / "facets.csv").string() + ": missing: expected one row per facet"});
  EXPECT_FALSE(fs::exists(kRoot / "out-missing" / "fig3_voronoi_t0.png"));
}

TEST(Plot, CorruptResultsAreClearErrorsNamingTheFile) {
  const fs::path good = make_run("corrupt-source", 0.5);
  int case_no = 0;
  // Each case: a copy of the good run with one file changed, and what the message must say.
  auto corrupt = [&](const std::string& file, const std::string& text,
                     const std::vector<std::string>& parts) {
    const fs::path dir = kRoot / ("corrupt-" + std::to_string(++case_no));
    fs::remove_all(dir);
    fs::copy(good, dir, fs::copy_options::recursive);
    test::write_file(dir / file, text);
    std::vector<std::string> expected{(dir / file).string()};
    expected.insert(expected.end(), parts.begin(), parts.end());
    expect_error(test::q(dir) + " --out " + test::q(dir / "figures"), expected);
  };
  const std::string ts = test::read_file(good / "timeseries.csv");
  const std::string header = ts.substr(0, ts.find('\n') + 1);
  const std::size_t row2 = ts.find('\n', header.size()) + 1;
  // Cut in the middle of a line.
  corrupt("timeseries.csv", ts.substr(0, ts.size() / 2), {"has no end of line", "truncated?"});
  // Cut, then a newline: the last row is short.
  corrupt("timeseries.csv", ts.substr(0, row2 + 40) + "\n",
          {"line 3", "expected 48 comma-separated fields"});
  corrupt("timeseries.csv", header, {"no data rows"});
  std::string renamed = ts;
  renamed.replace(renamed.find("px0"), 3, "qx0");
  corrupt("timeseries.csv", renamed, {"line 1 (header), column 4: value 'qx0': expected 'px0'"});
  std::string text_in_number = ts;
  text_in_number.replace(row2, 1, "x");
  corrupt("timeseries.csv", text_in_number, {"line 3, column t: value 'x", "expected a number"});
  corrupt("summary.json", "{ this is not json",
          {"expected the run summary (a JSON object) as valid JSON"});
  corrupt("summary.json", "{\"law\": \"complete\"}\n", {"key 'uav_count': missing"});
  std::string summary = test::read_file(good / "summary.json");
  summary.replace(summary.find("\"uav_count\": 5"), 14, "\"uav_count\": 0");
  corrupt("summary.json", summary, {"key 'uav_count': value '0': expected an integer in [1, 256]"});
  const std::string targets = test::read_file(good / "targets.csv");
  corrupt("targets.csv", targets.substr(0, targets.rfind('\n', targets.size() - 2) + 1),
          {"131 target rows: expected 132"});
  // The second-last field of the first row (the reachable flag) made 2.
  std::string bad_flag = targets;
  const std::size_t row1_end = bad_flag.find('\n', bad_flag.find('\n') + 1);
  const std::size_t before_reason = bad_flag.rfind(',', row1_end);
  const std::size_t before_flag = bad_flag.rfind(',', before_reason - 1);
  bad_flag.replace(before_flag + 1, before_reason - before_flag - 1, "2");
  corrupt("targets.csv", bad_flag,
          {"line 2, column reachable: value '2'", "1 (reachable), 0 (not) or -1 (not known)"});
  // A reason given for a reachable target.
  std::string bad_reason = targets;
  bad_reason.insert(row1_end, "patchy");
  corrupt("targets.csv", bad_reason,
          {"line 2, column unreachable: value 'patchy'", "for an unreachable target only"});
  corrupt("cells_t0.json", "[]\n", {"expected the 5 Voronoi cells at t = 0"});
  corrupt("object.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", {"vertex 2: expected 3 numbers"});
}

TEST(Plot, ReadsACameraRuleRunWithItsPosesAndAnOccludedTarget) {
  // A camera-rule run has yaw<i>, pitch<i> columns after the p, v, u ones, and targets.csv may
  // give `occluded` as a reason (no such target on the stand-in: the first row is made one).
  const fs::path dir = make_run("camera-rule", 0.5, 5, InspectionRule::kCamera);
  const std::string ts = test::read_file(dir / "timeseries.csv");
  EXPECT_NE(ts.substr(0, ts.find('\n')).find(",uz4,yaw0,pitch0,"), std::string::npos);
  std::string targets = test::read_file(dir / "targets.csv");
  const std::size_t row1_end = targets.find('\n', targets.find('\n') + 1);
  const std::size_t before_reason = targets.rfind(',', row1_end);
  ASSERT_EQ(targets.substr(before_reason - 1, 2), "1,");
  targets.replace(before_reason - 1, row1_end - before_reason + 1, "0,occluded");
  test::write_file(dir / "targets.csv", targets);
  const Outcome o = plot(test::q(dir) + " --out " + test::q(dir / "figures"));
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::exists(dir / "figures" / "fig4b_trajectories.png")) << o.output;
}

TEST(Plot, BadCommandLineIsAClearError) {
  const fs::path dir = make_run("cli", 0.5);
  expect_error(test::q(dir) + " " + test::q(dir) + " --label only-one",
               {"--label", "expected one label per results directory (2 given, 1 labels)"});
  // A gnuplot that cannot run is reported (exit code 1), not silently skipped.
  const Outcome o = plot(test::q(dir) + " --out " + test::q(kRoot / "out-nognuplot") +
                         " --gnuplot /nonexistent/gnuplot");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("cannot execute gnuplot"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace uavinspect
