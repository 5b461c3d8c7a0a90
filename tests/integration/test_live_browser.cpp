// The live page (`uavinspect run --view`) in headless Debian chromium against a running
// lock-step mission (docs/viewer.md, "Live"): it loads with no JavaScript error, requests
// nothing but 127.0.0.1, holds the run's N UAVs and targets, its simulated time advances while
// the mission runs, and it shows every agent alive. The frame rate (requestAnimationFrame over
// 3 s) and the renders per second are printed, never asserted. The launcher is stopped with
// SIGTERM at the end and every process of the run is gone. Skips only where chromium is not
// installed.
#include <gtest/gtest.h>

#include <cstdlib>

#include "browser/chromium.hpp"
#include "files.hpp"
#include "runtime_fixtures.hpp"

namespace uavinspect::it {
namespace {

using nlohmann::json;

/// requestAnimationFrame intervals and the page's renders over 3 s of wall time.
json measure(test::Chromium& b) {
  return b.evaluate(R"js((async () => {
    const v = window.uavinspectViewer, r0 = v.stats().renders, t0 = v.stats().time;
    const ts = await new Promise((done) => {
      const ts = [];
      const f = (now) => { ts.push(now); if (now - ts[0] < 3000) requestAnimationFrame(f); else done(ts); };
      requestAnimationFrame(f);
    });
    const seconds = (ts[ts.length - 1] - ts[0]) / 1000, s = v.stats();
    return { fps: (ts.length - 1) / seconds, renders_per_s: (s.renders - r0) / seconds,
             simulated_per_s: (s.time - t0) / seconds, seconds: seconds };
  })())js",
                    60.0);
}

TEST(LiveViewBrowser, ThePageFollowsARunningLockstepMission) {
  const std::string exe = test::chromium_path();
  if (access(exe.c_str(), X_OK) != 0) {
    GTEST_SKIP() << "chromium is not installed (" << exe
                 << "): apt-get install chromium (scripts/setup does), or set UAVINSPECT_CHROMIUM";
  }
  TempDir tmp("live-browser");
  // UAVINSPECT_LIVE_CONFIG=FILE runs that config instead (docs/performance.md measures the
  // whole paper-5 mission so); UAVINSPECT_LIVE_TO_END=1 lets it finish instead of stopping it.
  const char* config_env = std::getenv("UAVINSPECT_LIVE_CONFIG");
  const bool to_end = std::getenv("UAVINSPECT_LIVE_TO_END") != nullptr;
  const fs::path cfg =
      config_env ? fs::path(config_env) : tmp.write("paper.yaml", paper_yaml(120.0));
  const int domain = test_domain(22);
  Processes procs;
  const fs::path out = tmp.path() / "run", log = tmp.path() / "launcher.log";
  const pid_t l = procs.start({kLauncher, "run", cfg.string(), "--mode", "lockstep", "--out",
                               out.string(), "--domain", std::to_string(domain), "--view"},
                              log);
  const int port = live_view_port(log, 120);
  ASSERT_GT(port, 0) << slurp(log);
  const std::string origin = "http://127.0.0.1:" + std::to_string(port);

  test::Chromium b(exe, tmp.path() / "profile", 1280, 800);
  b.navigate(origin + "/");
  const bool ready =
      b.wait_until("window.uavinspectViewer && window.uavinspectViewer.stats().renders > 0", 120.0);
  ASSERT_TRUE(ready) << "the live page did not become ready; errors: " << json(b.errors()).dump()
                     << "\n"
                     << slurp(log);
  const json s0 = b.evaluate("window.uavinspectViewer.stats()");
  EXPECT_TRUE(s0["live"].get<bool>());
  EXPECT_EQ(s0["uavs"], 5);
  EXPECT_EQ(s0["uavMarkers"], 5);
  EXPECT_GT(s0["targets"].get<int>(), 0);
  EXPECT_TRUE(s0["meshInScene"].get<bool>());
  // Simulated time advances while the mission runs, and the page follows it.
  const std::string later =
      "window.uavinspectViewer.stats().time > " + std::to_string(s0["time"].get<double>() + 1.0);
  ASSERT_TRUE(b.wait_until(later, 120.0)) << json(b.errors()).dump() << "\n" << slurp(log);
  const json s1 = b.evaluate("window.uavinspectViewer.stats()");
  EXPECT_TRUE(s1["follow"].get<bool>());
  EXPECT_EQ(s1["agentsAlive"], 5);
  EXPECT_EQ(s1["agentsAliveText"], "5/5");
  EXPECT_EQ(s1["liveState"], "receiving");
  EXPECT_GT(s1["realTimeFactor"].get<double>(), 0.0);
  EXPECT_EQ(s1["messagesLost"], 0);
  const json m = measure(b);
  EXPECT_GT(m["fps"].get<double>(), 0.0);
  const std::string png = b.screenshot_png();
  // Kept for a look (build/test-results/live-browser/live.png), like the viewer test's pictures.
  const fs::path shots = fs::path(UAVINSPECT_BINARY_DIR) / "test-results" / "live-browser";
  fs::create_directories(shots);
  test::write_file(shots / "live.png", png);
  const test::PngContent c = test::png_content(png, 0xf4f5f7, 8, 0, 0, 950, 756);
  EXPECT_GT(c.distinct_colours, 100U);
  EXPECT_TRUE(b.errors().empty()) << json(b.errors()).dump(1);
  for (const std::string& url : b.requests()) EXPECT_EQ(url.rfind(origin + "/", 0), 0U) << url;
  std::printf(
      "live view: %.1f fps (requestAnimationFrame), %.1f renders/s, %.2f simulated s per s "
      "over %.1f s; page at t = %.2f s, real-time factor %.2f\n",
      m["fps"].get<double>(), m["renders_per_s"].get<double>(), m["simulated_per_s"].get<double>(),
      m["seconds"].get<double>(), s1["time"].get<double>(), s1["realTimeFactor"].get<double>());
  if (to_end) {
    // The whole mission with the page open: the real-time factor of the run (runtime.json).
    const int st = procs.wait(l, 1800);
    ASSERT_NE(st, -1) << slurp(log);
    const json rt = json::parse(slurp(out / "runtime.json"));
    std::printf("live view run: %.2f simulated s in %.2f wall s: real-time factor %.3f\n",
                rt["simulated_seconds"].get<double>(), rt["wall_seconds"].get<double>(),
                rt["simulated_seconds"].get<double>() / rt["wall_seconds"].get<double>());
    EXPECT_TRUE(b.errors().empty()) << json(b.errors()).dump(1);
  } else {
    // Stop the run: every process goes.
    ASSERT_EQ(kill(l, SIGTERM), 0);
    const int st = procs.wait(l, 60);
    ASSERT_NE(st, -1) << slurp(log);
    EXPECT_EQ(exit_code(st), 128 + SIGTERM) << slurp(log);
  }
  EXPECT_TRUE(runtime_processes_on(domain).empty());
}

}  // namespace
}  // namespace uavinspect::it
