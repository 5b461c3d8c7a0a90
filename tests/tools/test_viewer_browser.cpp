// uavinspect-view's page in a real browser (headless Debian chromium over the DevTools protocol,
// tests/browser/chromium.hpp): a short run made by uavinspect-sim is turned into a page, which
// loads with no JavaScript error and no request but itself, holds the run's UAVs, targets and
// mesh, shows summary.json's final completeness with the slider at the end, and draws a
// non-blank picture. Load time and frame rate while playing are printed, never asserted.
// Skips only when chromium is not installed.
//
// The same code makes the screenshots and figures of docs/viewer.md (scripts/viewer-shots):
//   UAVINSPECT_VIEWER_RUN=DIR        use this results directory instead of a short run
//   UAVINSPECT_VIEWER_SHOTS=DIR      keep the screenshots there as NAME-mid.png and NAME-end.png
//   UAVINSPECT_VIEWER_SHOT_TIME=T    the "mid" instant [s] (default: half the mission time)
//   UAVINSPECT_VIEWER_METRICS=FILE   append the measured figures there as one JSON line
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "browser/chromium.hpp"
#include "files.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::Chromium;
using test::q;

const fs::path kRoot = fs::path(UAVINSPECT_BINARY_DIR) / "test-results" / "viewer-browser";
constexpr unsigned kBackground = 0xf4f5f7;  // the page's 3D background (viewer.js BACKGROUND)
constexpr int kWidth = 1280, kHeight = 800;

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

/// The paper scenario (embedded default) for 6 s at dt 0.05 s, by uavinspect-sim.
fs::path make_short_run() {
  const fs::path dir = kRoot / "paper-5-short";
  fs::remove_all(dir);
  fs::create_directories(kRoot);
  const fs::path config = kRoot / "paper-5-short.yaml";
  test::write_file(config, "simulation: {dt: 0.05, time_limit: 6.0}\n");
  const test::Outcome o = test::run_command(std::string("'") + UAVINSPECT_SIM_EXE + "' " +
                                            test::q(config) + " --out " + test::q(dir));
  // 3: the run ended incomplete, as a 6 s run does.
  EXPECT_TRUE(o.exit_code == 0 || o.exit_code == 3) << o.output;
  return dir;
}

struct TargetRow {
  double time = -1.0;  // inspected_time
  int by = -1;         // inspected_by
  int reachable = -1;
};

std::vector<TargetRow> target_rows(const fs::path& dir) {
  std::vector<TargetRow> out;
  std::istringstream in(test::read_file(dir / "targets.csv"));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    out.push_back({std::stod(f.at(11)), std::stoi(f.at(12)), std::stoi(f.at(13))});
  }
  return out;
}

std::size_t off_count(const fs::path& file, int which) {
  std::istringstream in(test::read_file(file));
  std::string magic;
  std::size_t nv = 0, nf = 0;
  in >> magic >> nv >> nf;
  return which == 0 ? nv : nf;
}

/// Checks the picture of the 3D view and keeps it as `name` in kRoot (and in the shots folder).
void check_and_keep_screenshot(Chromium& b, const std::string& name, json& metrics) {
  const json rect = b.evaluate(
      "(() => { const r = document.getElementById('view').getBoundingClientRect();"
      " return [r.left, r.top, r.width, r.height].map(Math.round); })()");
  const std::string png = b.screenshot_png();
  test::write_file(kRoot / name, png);
  const test::PngContent c =
      test::png_content(png, kBackground, 8, rect[0], rect[1], rect[2], rect[3]);
  EXPECT_EQ(c.width, kWidth);
  EXPECT_EQ(c.height, kHeight);
  // Non-blank: the object, targets, trajectories and cells cover a good part of the view, in many
  // shades (a blank or failed WebGL canvas is one colour).
  EXPECT_GT(c.distinct_colours, 200U) << name;
  EXPECT_GT(static_cast<double>(c.non_background), 0.03 * static_cast<double>(c.pixels)) << name;
  metrics[name] = {{"distinct_colours", c.distinct_colours},
                   {"non_background_fraction",
                    static_cast<double>(c.non_background) / static_cast<double>(c.pixels)}};
  if (const std::string shots = env("UAVINSPECT_VIEWER_SHOTS"); !shots.empty()) {
    fs::create_directories(shots);
    fs::copy_file(kRoot / name, fs::path(shots) / name, fs::copy_options::overwrite_existing);
  }
}

/// Hovering over an inspected target shows its inspection time and inspector (targets.csv), and
/// a click keeps them in the side panel.
void check_hover_and_click(Chromium& b, const std::vector<TargetRow>& targets) {
  const json rect = b.evaluate(
      "(() => { const r = document.getElementById('view').getBoundingClientRect();"
      " return [r.left, r.top, r.right, r.bottom]; })()");
  json at;
  for (std::size_t l = 0; l < targets.size() && at.is_null(); ++l) {
    if (targets[l].time < 0) continue;
    const json p = b.evaluate("window.uavinspectViewer.targetOnPage(" + std::to_string(l) + ")");
    if (p.is_array() && p[0] > rect[0].get<double>() + 60 && p[0] < rect[2].get<double>() - 60 &&
        p[1] > rect[1].get<double>() + 60 && p[1] < rect[3].get<double>() - 60) {
      at = p;
    }
  }
  ASSERT_FALSE(at.is_null()) << "no inspected target inside the view";
  b.call("Input.dispatchMouseEvent", {{"type", "mouseMoved"}, {"x", at[0]}, {"y", at[1]}});
  ASSERT_TRUE(b.wait_until("!document.getElementById('tooltip').hidden", 10.0));
  const std::string tip = b.evaluate("document.getElementById('tooltip').textContent");
  // The nearest target on screen: the one named, whose time and inspector must be targets.csv's.
  const std::size_t id = std::stoul(tip.substr(tip.find("target ") + 7));
  ASSERT_LT(id, targets.size()) << tip;
  char expected[96];
  std::snprintf(expected, sizeof expected, "inspected at %.2f s by UAV %d", targets[id].time,
                targets[id].by);
  EXPECT_NE(tip.find(expected), std::string::npos) << tip << " / expected: " << expected;
  for (const char* type : {"mousePressed", "mouseReleased"}) {
    b.call("Input.dispatchMouseEvent",
           {{"type", type}, {"x", at[0]}, {"y", at[1]}, {"button", "left"}, {"clickCount", 1}});
  }
  ASSERT_TRUE(b.wait_until("document.getElementById('picked').textContent.includes('target " +
                               std::to_string(id) + " ')",
                           10.0));
}

/// Plays from t = 0 for 3 s of wall time and returns the requestAnimationFrame intervals' figures.
json measure_playing(Chromium& b) {
  return b.evaluate(R"js((async () => {
    const v = window.uavinspectViewer;
    v.setTime(0);
    v.play();
    const r0 = v.stats().renders;
    const ts = await new Promise((done) => {
      const ts = [];
      const f = (now) => { ts.push(now); if (now - ts[0] < 3000) requestAnimationFrame(f); else done(ts); };
      requestAnimationFrame(f);
    });
    const renders = v.stats().renders - r0;
    const simulated = v.stats().time;
    v.pause();
    const d = ts.slice(1).map((x, k) => x - ts[k]).sort((a, b) => a - b);
    const seconds = (ts[ts.length - 1] - ts[0]) / 1000;
    return { frames: d.length, seconds: seconds, fps: d.length / seconds, median_ms: d[d.length >> 1],
             p95_ms: d[Math.floor(0.95 * (d.length - 1))], max_ms: d[d.length - 1], renders: renders,
             simulated_s: simulated };
  })())js",
                    60.0);
}

/// What the test knows of the run from its files (independently of the page).
struct RunFacts {
  fs::path dir;
  std::string name;
  json summary, cells;
  std::vector<TargetRow> targets;
  int n = 0;
};

std::size_t inspected_by(const RunFacts& r, double t) {
  return static_cast<std::size_t>(std::count_if(
      r.targets.begin(), r.targets.end(), [&](auto& x) { return x.time >= 0 && x.time <= t; }));
}

/// The scene holds the run: its UAVs, targets (the unreachable ones marked), mesh, cell frames.
void check_scene(const json& s, const RunFacts& r) {
  EXPECT_EQ(s["uavs"], r.n);
  EXPECT_EQ(s["uavMarkers"], r.n);
  EXPECT_EQ(s["targets"], r.targets.size());
  EXPECT_EQ(s["unreachable"], std::count_if(r.targets.begin(), r.targets.end(),
                                            [](auto& t) { return t.reachable == 0; }));
  EXPECT_TRUE(s["meshInScene"].get<bool>());
  EXPECT_EQ(s["meshVertices"], off_count(r.dir / "object.off", 0));
  EXPECT_EQ(s["meshTriangles"], off_count(r.dir / "object.off", 1));
  EXPECT_EQ(s["cellFrames"], r.cells["frames"].size());
}

/// Mid-mission (cells and inspection radii shown): the targets inspected by then, the cells of
/// the last frame at or before it; and its screenshot.
void check_mid_mission(Chromium& b, const RunFacts& r, double end, json& metrics) {
  const json& tf = r.summary["mission_time_s"];
  const double mid = env("UAVINSPECT_VIEWER_SHOT_TIME").empty()
                         ? 0.5 * (tf.is_number() ? tf.get<double>() : end)
                         : std::stod(env("UAVINSPECT_VIEWER_SHOT_TIME"));
  b.evaluate("window.uavinspectViewer.show('radius', true); window.uavinspectViewer.setTime(" +
             std::to_string(mid) + ")");
  const json s = b.evaluate("window.uavinspectViewer.stats()");
  const double t = s["time"].get<double>();
  EXPECT_EQ(s["inspected"], inspected_by(r, t));
  EXPECT_EQ(s["cellsShown"], r.n);
  const json& frames = r.cells["frames"];
  std::size_t frame = 0;
  while (frame + 1 < frames.size() && frames[frame + 1]["t"].get<double>() <= t) ++frame;
  EXPECT_EQ(s["cellFrame"], frame);
  b.wait_until("window.uavinspectViewer.stats().renders > " + s["renders"].dump(), 10.0);
  check_and_keep_screenshot(b, r.name + "-mid.png", metrics);
}

/// The slider at its end (set and an input event sent, as a user drags it) shows summary.json's
/// final completeness; and its screenshot.
void check_end(Chromium& b, const RunFacts& r, double end, json& metrics) {
  b.evaluate(
      "(() => { const s = document.getElementById('slider'); s.value = s.max;"
      " s.dispatchEvent(new Event('input')); window.uavinspectViewer.show('radius', false); })()");
  const json s = b.evaluate("window.uavinspectViewer.stats()");
  EXPECT_DOUBLE_EQ(s["time"].get<double>(), end);
  const double final_percent = r.summary["completeness_percent"].get<double>();
  EXPECT_NEAR(s["completenessPercent"].get<double>(), final_percent, 1e-9);
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", final_percent);
  EXPECT_EQ(s["completenessText"], text);
  EXPECT_EQ(s["inspected"], inspected_by(r, 1e300));
  b.wait_until("window.uavinspectViewer.stats().renders > " + s["renders"].dump(), 10.0);
  check_and_keep_screenshot(b, r.name + "-end.png", metrics);
}

void report(const RunFacts& r, const json& metrics) {
  const json& p = metrics["playing"];
  std::printf(
      "viewer %s: %d UAVs, %zu targets; page %.2f MB; load %.0f ms (page ready at %.0f ms); "
      "playing: %.1f fps (median %.1f ms, p95 %.1f ms, max %.1f ms per frame) over %.1f s\n",
      r.name.c_str(), r.n, r.targets.size(),
      static_cast<double>(metrics["html_bytes"].get<std::size_t>()) / 1e6,
      metrics["load_ms"].get<double>(), metrics["page_ready_ms"].get<double>(),
      p["fps"].get<double>(), p["median_ms"].get<double>(), p["p95_ms"].get<double>(),
      p["max_ms"].get<double>(), p["seconds"].get<double>());
  if (const std::string file = env("UAVINSPECT_VIEWER_METRICS"); !file.empty()) {
    std::ofstream(file, std::ios::app) << metrics.dump() << "\n";
  }
}

TEST(ViewerBrowser, ShortRunLoadsWithoutErrorsShowsTheRunAndPlays) {
  const std::string exe = test::chromium_path();
  if (access(exe.c_str(), X_OK) != 0) {
    GTEST_SKIP() << "chromium is not installed (" << exe
                 << "): apt-get install chromium (scripts/setup does), or set UAVINSPECT_CHROMIUM";
  }
  RunFacts r;
  r.dir = env("UAVINSPECT_VIEWER_RUN").empty() ? make_short_run()
                                               : fs::path(env("UAVINSPECT_VIEWER_RUN"));
  r.name = fs::path(r.dir).lexically_normal().filename().string();
  const fs::path page = kRoot / (r.name + ".html");
  fs::create_directories(kRoot);
  const test::Outcome made = test::run_command(std::string("'") + UAVINSPECT_VIEW_EXE + "' " +
                                               test::q(r.dir) + " --out " + test::q(page));
  ASSERT_EQ(made.exit_code, 0) << made.output;
  r.summary = json::parse(test::read_file(r.dir / "summary.json"));
  r.cells = json::parse(test::read_file(r.dir / "cells_series.json"));
  r.targets = target_rows(r.dir);
  r.n = r.summary["uav_count"].get<int>();
  json metrics = {{"run", r.name},
                  {"html_bytes", fs::file_size(page)},
                  {"uavs", r.n},
                  {"targets", r.targets.size()}};

  Chromium b(exe, kRoot / ("profile-" + r.name), kWidth, kHeight);
  const auto t0 = std::chrono::steady_clock::now();
  b.navigate("file://" + fs::absolute(page).string());
  const bool ready =
      b.wait_until("window.uavinspectViewer && window.uavinspectViewer.stats().renders > 0", 120.0);
  metrics["load_ms"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(ready) << "the page did not become ready; errors: " << json(b.errors()).dump();
  const json s = b.evaluate("window.uavinspectViewer.stats()");
  metrics["page_ready_ms"] = s["loadMs"];
  check_scene(s, r);
  check_mid_mission(b, r, s["endTime"].get<double>(), metrics);
  check_end(b, r, s["endTime"].get<double>(), metrics);
  check_hover_and_click(b, r.targets);
  b.call("Input.dispatchMouseEvent", {{"type", "mouseMoved"}, {"x", 0}, {"y", 0}});
  metrics["playing"] = measure_playing(b);
  EXPECT_GT(metrics["playing"]["frames"].get<int>(), 0);
  EXPECT_TRUE(b.errors().empty()) << json(b.errors()).dump(1);
  // Nothing but the page itself was requested (textures are drawn, data is inline).
  for (const std::string& url : b.requests()) EXPECT_EQ(url.rfind("file://", 0), 0U) << url;
  EXPECT_LE(b.requests().size(), 1U) << json(b.requests()).dump();
  report(r, metrics);
}

}  // namespace
}  // namespace uavinspect
