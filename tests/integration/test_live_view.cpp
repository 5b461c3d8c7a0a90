// `uavinspect run --view` over real DDS (docs/viewer.md, "Live"): watching changes nothing in
// the mission (a lock-step run's results are byte-identical with and without --view, with a
// client reading the whole stream), the server listens on 127.0.0.1 only (/proc/net/tcp and
// tcp6), the page's policy allows no connection but to that address, and the stream carries
// init, the frames of the running mission and the end. Each run in its own DDS domain, every
// wait bounded, every process killed.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "runtime_fixtures.hpp"
// After Eigen (in the fixtures): <resolv.h>, which httplib.h brings, defines `_res`.
#include <httplib.h>

namespace uavinspect::it {
namespace {

using nlohmann::json;

/// The local addresses of the listening TCP sockets on `port` in /proc/net/tcp (hex "0100007F"
/// is 127.0.0.1) and /proc/net/tcp6.
std::vector<std::string> listeners(int port) {
  std::vector<std::string> out;
  char hex[8];
  std::snprintf(hex, sizeof hex, ":%04X", port);
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::istringstream in(slurp(table));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string slot, local, remote, state;
      f >> slot >> local >> remote >> state;
      if (state == "0A" && local.size() > 5 && local.substr(local.size() - 5) == hex) {
        out.push_back(std::string(table) + " " + local.substr(0, local.size() - 5));
      }
    }
  }
  return out;
}

/// What a client read from /events until the end event (or the time ran out).
struct Stream {
  std::string init;
  std::vector<json> frames;
  json end;
  bool ended = false;
};

Stream read_events(int port, double timeout_s) {
  Stream s;
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(static_cast<time_t>(timeout_s), 0);
  std::string buf;
  const auto t0 = Clock::now();
  c.Get("/events", [&](const char* data, std::size_t n) {
    buf.append(data, n);
    for (std::size_t at; (at = buf.find("\n\n")) != std::string::npos; buf.erase(0, at + 2)) {
      const std::string ev = buf.substr(0, at);
      const auto d = ev.find("data: ");
      if (d == std::string::npos) continue;
      const std::string payload = ev.substr(d + 6);
      if (ev.rfind("event: init", 0) == 0) s.init = payload;
      if (ev.rfind("event: frame", 0) == 0) s.frames.push_back(json::parse(payload));
      if (ev.rfind("event: end", 0) == 0) {
        s.end = json::parse(payload);
        s.ended = true;
      }
    }
    return !s.ended && std::chrono::duration<double>(Clock::now() - t0).count() < timeout_s;
  });
  return s;
}

void expect_same_results(const fs::path& a, const fs::path& b) {
  for (const char* f :
       {"timeseries.csv", "targets.csv", "facets.csv", "cells_t0.json", "cells_series.json"}) {
    const std::string x = slurp(a / f), y = slurp(b / f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == y) << f << " differs between " << a << " and " << b;
  }
  json sa = summary(a), sb = summary(b);
  ASSERT_FALSE(sa.is_null());
  ASSERT_FALSE(sb.is_null());
  sa.erase("wall_time_s");
  sb.erase("wall_time_s");
  EXPECT_EQ(sa, sb);
}

TEST(LiveView, WatchingChangesNothingAndTheServerListensOn127001Only) {
  TempDir tmp("live");
  const fs::path cfg = tmp.write("paper.yaml", paper_yaml(6.0));
  Processes procs;
  const auto run = [&](const fs::path& out, bool view, int domain) {
    std::vector<std::string> args = {kLauncher,
                                     "run",
                                     cfg.string(),
                                     "--mode",
                                     "lockstep",
                                     "--out",
                                     out.string(),
                                     "--domain",
                                     std::to_string(domain),
                                     "--progress-interval",
                                     "0.5"};
    if (view) args.push_back("--view");
    return procs.start(args, out.string() + ".log");
  };
  // Without --view.
  const fs::path plain = tmp.path() / "plain";
  const int st0 = procs.wait(run(plain, false, test_domain(20)), 300);
  ASSERT_NE(st0, -1) << slurp(plain.string() + ".log");
  // With --view, and a client reading the whole stream while the mission runs.
  const fs::path viewed = tmp.path() / "viewed";
  const int domain = test_domain(21);
  const pid_t l = run(viewed, true, domain);
  const int port = live_view_port(viewed.string() + ".log", 120);
  ASSERT_GT(port, 0) << slurp(viewed.string() + ".log");
  const std::vector<std::string> bound = listeners(port);
  ASSERT_EQ(bound.size(), 1U) << json(bound).dump();
  EXPECT_EQ(bound[0], "/proc/net/tcp 0100007F");  // 127.0.0.1, no IPv6, no 0.0.0.0
  httplib::Client c("127.0.0.1", port);
  const auto page = c.Get("/");
  ASSERT_TRUE(page);
  const std::string origin = "http://127.0.0.1:" + std::to_string(port);
  EXPECT_NE(page->body.find("connect-src " + origin + "\""), std::string::npos);
  EXPECT_NE(page->body.find("default-src 'none'"), std::string::npos);
  EXPECT_NE(page->body.find("\"events\":\"" + origin + "/events\""), std::string::npos);
  const Stream s = read_events(port, 240);
  const int st1 = procs.wait(l, 300);
  ASSERT_NE(st1, -1) << slurp(viewed.string() + ".log");
  EXPECT_EQ(exit_code(st0), exit_code(st1));
  expect_same_results(plain, viewed);
  for (const fs::path& d : {plain, viewed}) {
    const json rt = json::parse(slurp(d / "runtime.json"));
    EXPECT_TRUE(rt["messages_complete"].get<bool>()) << d << ": " << rt["message_problems"].dump();
  }
  // The stream: init (the scenario, no series), frames of the mission in time order, the end.
  const json init = json::parse(s.init);
  EXPECT_EQ(init["format"], "uavinspect-view/1");
  EXPECT_FALSE(init.contains("series"));
  EXPECT_EQ(init["meta"]["uav_count"], 5);
  ASSERT_GE(s.frames.size(), 3U);
  std::size_t with_cells = 0, inspected = 0;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    const json& f = s.frames[k];
    EXPECT_EQ(f["p"].size(), 5U);
    EXPECT_EQ(f["agents"].size(), 5U);
    if (k > 0) {
      EXPECT_GE(f["t"].get<double>(), s.frames[k - 1]["t"].get<double>());
    }
    with_cells += f.contains("cells") ? 1 : 0;
    inspected += f["inspected"].size();
  }
  EXPECT_GE(with_cells, 2U);
  const json last = s.frames.back();
  const json sum = summary(viewed);
  EXPECT_NEAR(last["t"].get<double>(), sum["end_time_s"].get<double>(), 1e-9);
  EXPECT_DOUBLE_EQ(100.0 * last["completeness"].get<double>(),
                   sum["completeness_percent"].get<double>());
  EXPECT_EQ(last["missed"]["samples"], 0);
  EXPECT_EQ(last["missed"]["inspections"], 0);
  // Every first inspection of targets.csv reached the viewer once.
  std::size_t inspected_csv = 0;
  std::istringstream rows(slurp(viewed / "targets.csv"));
  std::string row;
  std::getline(rows, row);  // header; column 11 is inspected_time
  while (std::getline(rows, row)) {
    std::stringstream cells(row);
    std::string cell;
    for (int c = 0; c <= 11; ++c) std::getline(cells, cell, ',');
    inspected_csv += std::stod(cell) >= 0 ? 1 : 0;
  }
  EXPECT_EQ(inspected, inspected_csv);
  ASSERT_TRUE(s.ended);
  EXPECT_EQ(s.end["completeness_percent"], sum["completeness_percent"]);
  EXPECT_TRUE(runtime_processes_on(domain).empty());
}

}  // namespace
}  // namespace uavinspect::it
