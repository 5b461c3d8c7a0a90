// The launcher's DDS-free pieces: the mission watch (dead agents, progress line), the children's
// command lines, the live feed's frames (docs/viewer.md, "Live frames") and the live server:
// bound to 127.0.0.1 only, the page at /, the Server-Sent-Events stream at /events (init, every
// frame so far, then new ones, end), resumption after Last-Event-ID, and no answer for another
// Host.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "uavinspect/launcher/live_feed.hpp"
#include "uavinspect/launcher/live_server.hpp"
#include "uavinspect/launcher/run_options.hpp"
#include "uavinspect/launcher/watch.hpp"
#include "uavinspect/process/log.hpp"
// After Eigen (in the headers above): <resolv.h>, which httplib.h brings, defines `_res`.
#include <httplib.h>

namespace uavinspect::launcher {
namespace {

using nlohmann::json;

TEST(MissionWatch, ReportsEachDeathOnceAndIgnoresTheMaskWhileWaiting) {
  MissionWatch w(3);
  runtime::StatusMsg s;
  s.phase = runtime::Phase::kWaiting;
  s.alive = {0, 0, 0};
  EXPECT_TRUE(w.on_status(s).empty());
  EXPECT_EQ(w.alive_count(), 3);
  s.phase = runtime::Phase::kRunning;
  s.alive = {1, 0, 1};
  s.t = 4.2;
  s.wall_elapsed = 2.1;
  s.completeness = 0.5;
  const auto lines = w.on_status(s);
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0], "agent 1 declared dead by the world at t = 4.20 s");
  EXPECT_TRUE(w.on_status(s).empty());
  EXPECT_EQ(w.alive_count(), 2);
  EXPECT_DOUBLE_EQ(w.real_time_factor(), 2.0);
  EXPECT_EQ(w.progress_line(),
            "[launcher] t = 4.20 s | 50.0 % inspected | agents alive 2/3 | real-time factor 2.00x");
}

// Every level --log-level offers (log::kLevels) is accepted: "warn" used to be refused (spdlog
// spells it "warning"), which aborted a launcher started with --log-level warn.
TEST(Log, EveryLevelOfTheOptionIsAccepted) {
  for (const char* level : {"trace", "debug", "info", "warn", "error", "off"}) {
    EXPECT_NO_THROW(log::init("test", level)) << level;
    spdlog::drop("uavinspect");
  }
  EXPECT_THROW(log::init("test", "loud"), InputError);
}

TEST(RunOptions, ChildrenGetTheSameConfigDomainAndProfile) {
  RunOptions o;
  o.config = "c.yaml";
  o.out = "/tmp/r";
  o.world_bin = "/bin/w";
  o.agent_bin = "/bin/a";
  o.agents = 3;
  o.rate = 0.5;
  const auto w = world_command(o, 7);
  const auto a = agent_command(o, 7, 2);
  const auto has = [](const std::vector<std::string>& v, const std::string& k,
                      const std::string& x) {
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      if (v[i] == k && v[i + 1] == x) return true;
    }
    return false;
  };
  EXPECT_EQ(w.front(), "/bin/w");
  EXPECT_EQ(a.front(), "/bin/a");
  for (const auto* v : {&w, &a}) {
    EXPECT_TRUE(has(*v, "--config", "c.yaml"));
    EXPECT_TRUE(has(*v, "--domain", "7"));
    EXPECT_TRUE(has(*v, "--agents", "3"));
    EXPECT_TRUE(has(*v, "--profile", "uavinspect_loopback"));
  }
  EXPECT_TRUE(has(w, "--rate", "0.5"));
  EXPECT_TRUE(has(w, "--out", "/tmp/r"));
  EXPECT_TRUE(has(a, "--id", "2"));
  EXPECT_TRUE(has(a, "--stats", "/tmp/r/logs/agent-2.stats.json"));
}

runtime::TruthMsg truth(std::uint64_t seq, double t, std::uint32_t first,
                        std::vector<runtime::InspectionEvent> events) {
  runtime::TruthMsg m;
  m.seq = seq;
  m.t = t;
  m.step = static_cast<std::int64_t>(t * 100);
  m.completeness = 0.25;
  m.cost = seq == 0 ? std::nan("") : 12.5;
  m.p = {Vec3(10, 10, 10), Vec3(30, 10, 10)};
  m.alive = {1, 0};
  m.problems = {0, 3};
  m.first_event = first;
  m.events = std::move(events);
  m.wall_elapsed = t / 2;
  return m;
}

TEST(LiveFeed, FramesCarryTheTruthCellsPerSlotAndCountWhatWasMissed) {
  const Box q{Vec3(0, 0, 0), Vec3(40, 20, 20)};
  LiveFeed feed(q, 2);
  const json f0 = json::parse(feed.frame(truth(0, 0.0, 0, {{5, 1, 0.0}})));
  EXPECT_TRUE(f0["H"].is_null());
  EXPECT_EQ(f0["p"], json::parse("[[10,10,10],[30,10,10]]"));
  EXPECT_EQ(f0["inspected"], json::parse("[[5,1,0.0]]"));
  EXPECT_EQ(f0["agents"], json::parse(R"([{"alive":true,"lost":0},{"alive":false,"lost":3}])"));
  ASSERT_TRUE(f0.contains("cells"));
  // The two cells split Q at x = 20: each is a box of 20 x 20 x 20 (8 vertices).
  ASSERT_EQ(f0["cells"].size(), 2U);
  EXPECT_EQ(f0["cells"][0]["v"].size(), 24U);
  for (std::size_t k = 0; k < 24; k += 3) EXPECT_LE(f0["cells"][0]["v"][k].get<double>(), 20.0);
  // Same slot (0.4 s < 0.5 s): no cells; a sample and two inspections were missed before seq 2.
  const json f1 = json::parse(feed.frame(truth(2, 0.4, 3, {})));
  EXPECT_FALSE(f1.contains("cells"));
  EXPECT_DOUBLE_EQ(f1["H"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(f1["rtf"].get<double>(), 2.0);
  EXPECT_EQ(f1["missed"]["samples"], 1);
  EXPECT_EQ(f1["missed"]["inspections"], 2);
  const json f2 = json::parse(feed.frame(truth(3, 0.5, 3, {})));
  EXPECT_TRUE(f2.contains("cells"));
}

/// Reads `path` of the server until `until` is in what arrived (bounded by 10 s).
std::string read_stream(int port, const std::string& until, const httplib::Headers& headers = {}) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(10, 0);
  std::string got;
  c.Get("/events", headers, [&](const char* data, std::size_t n) {
    got.append(data, n);
    return got.find(until) == std::string::npos;
  });
  return got;
}

TEST(LiveServer, ServesThePageAndTheStreamOn127001Only) {
  LiveServer s(0);
  ASSERT_GT(s.port(), 0);
  EXPECT_EQ(s.origin(), "http://127.0.0.1:" + std::to_string(s.port()));
  s.start("<html>page</html>", R"({"format":"uavinspect-view/1"})");
  s.push(R"({"t":0})");
  s.push(R"({"t":0.1})");
  httplib::Client c("127.0.0.1", s.port());
  const auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, "<html>page</html>");
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  // Another Host (a name that resolves to 127.0.0.1) is refused.
  const auto other = c.Get("/", {{"Host", "evil.example:80"}});
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 403);
  // From the start: init, the frames so far with their ids.
  const std::string all = read_stream(s.port(), "id: 1\n");
  EXPECT_EQ(all.rfind("event: init\ndata: {\"format\":\"uavinspect-view/1\"}\n\n", 0), 0U) << all;
  EXPECT_NE(all.find("event: frame\nid: 0\ndata: {\"t\":0}\n\n"), std::string::npos) << all;
  EXPECT_NE(all.find("event: frame\nid: 1\ndata: {\"t\":0.1}\n\n"), std::string::npos) << all;
  // A reconnecting page (Last-Event-ID 0) gets no init and only the frames after it, then the
  // end; a new frame pushed while it waits reaches it.
  std::thread later([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    s.push(R"({"t":0.2})");
    s.end(R"({"complete":true})");
  });
  const std::string resumed = read_stream(s.port(), "event: end", {{"Last-Event-ID", "0"}});
  later.join();
  EXPECT_EQ(resumed.find("event: init"), std::string::npos) << resumed;
  EXPECT_EQ(resumed.find("id: 0\n"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("id: 1\n"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("id: 2\ndata: {\"t\":0.2}"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("event: end\ndata: {\"complete\":true}\n\n"), std::string::npos)
      << resumed;
  s.stop(std::chrono::seconds(2));
}

TEST(LiveServer, APortInUseIsAnInputErrorNamingTheOption) {
  LiveServer first(0);
  try {
    LiveServer second(first.port());
    FAIL() << "bound twice";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--view: value '" + std::to_string(first.port()) + "'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace uavinspect::launcher
