// uavinspect-view (tools/viewer/): the page it writes is self-contained and carries the run's
// data exactly (decoded here independently of the page's JavaScript), and a missing or corrupt
// input fails with one line naming the file and exit code 2. The page in a real browser:
// test_viewer_browser.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

#include "browser/chromium.hpp"
#include "files.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::q;
using test::run_command;

const fs::path kRoot = fs::path(UAVINSPECT_BINARY_DIR) / "test-results" / "viewer";

struct ShortRun {
  std::shared_ptr<const Scenario> world;
  MissionResult result;
  fs::path dir;
};

/// The paper scenario for 3 s at dt 0.05 s, written to a fresh results directory of this test's
/// own (CTest runs the tests of this file in parallel processes: a shared folder was removed by
/// one while the other read it).
const ShortRun& short_run() {
  static const ShortRun run = [] {
    ScenarioConfig c = default_scenario();
    c.dt = 0.05;
    c.time_limit = 3.0;
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ShortRun r{Scenario::build(c), {}, kRoot / ("short-" + test)};
    r.result = run_mission(r.world);
    fs::remove_all(r.dir);
    write_results(r.dir, *r.world, r.result, RunInfo{});
    return r;
  }();
  return run;
}

test::Outcome view(const std::string& args) {
  return run_command(std::string("'") + UAVINSPECT_VIEW_EXE + "' " + args);
}

/// The values of a typed array of the page's data ({dtype, length, b64}).
template <class T>
std::vector<T> values(const json& a) {
  const std::string bytes = test::base64_decode(a.at("b64").get<std::string>());
  EXPECT_EQ(bytes.size(), a.at("length").get<std::size_t>() * sizeof(T));
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

TEST(Viewer, PageIsSelfContainedAndCarriesTheRunsDataExactly) {
  const ShortRun& run = short_run();
  const fs::path page = kRoot / "short.html";
  const test::Outcome o = view(test::q(run.dir) + " --out " + test::q(page));
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(o.output, page.string() + "\n");
  const std::string html = test::read_file(page);
  // Nothing is loaded from anywhere: no external script, style or frame, and the page's policy
  // forbids every connection.
  for (const char* banned :
       {"<script src", "<link", "<iframe", "@THREE@", "@DATA@", "@VIEWER_JS@"}) {
    EXPECT_EQ(html.find(banned), std::string::npos) << banned;
  }
  EXPECT_NE(html.find("connect-src 'none'"), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"uavinspect-data\">";
  const std::size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  const json d = json::parse(html.substr(a + open.size(), b - a - open.size()));
  EXPECT_EQ(d["format"], "uavinspect-view/1");
  EXPECT_EQ(d["meta"]["uav_count"], 5);
  const MissionResult& r = run.result;
  const auto t = values<double>(d["series"]["t"]);
  const auto p = values<float>(d["series"]["p"]);
  const auto completeness = values<double>(d["series"]["completeness"]);
  ASSERT_EQ(t.size(), r.series.size());
  ASSERT_EQ(p.size(), 3 * 5 * r.series.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    ASSERT_EQ(t[k], r.series[k].t) << k;
    ASSERT_EQ(completeness[k], r.series[k].completeness) << k;
    for (std::size_t i = 0; i < 5; ++i) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(p[3 * (5 * k + i) + static_cast<std::size_t>(c)],
                  static_cast<float>(r.series[k].p[i][c]));
      }
    }
  }
  EXPECT_EQ(values<double>(d["targets"]["time"]), r.target_time);
  const auto by = values<std::int32_t>(d["targets"]["by"]);
  EXPECT_EQ(std::vector<int>(by.begin(), by.end()), r.target_by);
  EXPECT_EQ(d["targets"]["count"], run.world->targets.size());
  EXPECT_EQ(values<std::uint32_t>(d["mesh"]["triangles"]).size(), 3 * run.world->mesh.faces.size());
  EXPECT_EQ(values<float>(d["mesh"]["vertices"]).size(), 3 * run.world->mesh.vertices.size());
  const json cells = json::parse(test::read_file(run.dir / "cells_series.json"));
  EXPECT_EQ(d["cells"]["frames"], cells["frames"]);
  EXPECT_EQ(d["cells"]["stride_s"], kCellsSeriesStride);
}

/// A copy of the short run with `file` replaced by `text` (or removed when text is empty).
fs::path broken(const std::string& name, const std::string& file, const std::string& text) {
  const fs::path dir = kRoot / name;
  fs::remove_all(dir);
  fs::copy(short_run().dir, dir);
  if (text.empty()) {
    fs::remove(dir / file);
  } else {
    test::write_file(dir / file, text);
  }
  return dir;
}

/// One line on stderr that holds every part of `parts`, exit code 2, no page.
void expect_error(const std::string& args, const std::vector<std::string>& parts) {
  const test::Outcome o = view(args);
  EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.output;
  EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
  EXPECT_EQ(o.output.rfind("uavinspect-view: error: ", 0), 0U) << o.output;
  for (const std::string& part : parts)
    EXPECT_NE(o.output.find(part), std::string::npos) << part << "\n" << o.output;
}

TEST(Viewer, BadInputIsOneLineNamingTheFileAndExitCode2) {
  const fs::path none = kRoot / "does-not-exist";
  expect_error(test::q(none), {none.string() + ": does not exist: expected a results directory"});
  const fs::path no_cells = broken("no-cells", "cells_series.json", "");
  expect_error(test::q(no_cells),
               {(no_cells / "cells_series.json").string() + ": missing", "run the mission again"});
  json cells = json::parse(test::read_file(short_run().dir / "cells_series.json"));
  cells["frames"][2]["cells"][1]["f"][0][1] = 999;
  const fs::path bad_face = broken("bad-face", "cells_series.json", cells.dump());
  expect_error(test::q(bad_face),
               {"cells_series.json: key 'frames[2].cells[1].f[0][1]': value '999': "
                "expected an integer in [0, "});
  cells = json::parse(test::read_file(short_run().dir / "cells_series.json"));
  cells["frames"][0]["cells"].erase(4);
  const fs::path four = broken("four-cells", "cells_series.json", cells.dump());
  expect_error(test::q(four),
               {"key 'frames[0].cells'", "expected 5 cells (summary.json uav_count)"});
  const fs::path bad_ts = broken("bad-ts", "timeseries.csv", "t,completeness\n");
  expect_error(test::q(bad_ts), {"timeseries.csv: line 1 (header)"});
  expect_error(
      test::q(short_run().dir) + " --three " + test::q(kRoot / "no-three"),
      {(kRoot / "no-three" / "build" / "three.min.js").string() + ": missing", "libjs-three"});
  const fs::path unwritable = kRoot / "no-such-folder" / "view.html";
  expect_error(test::q(short_run().dir) + " --out " + test::q(unwritable),
               {unwritable.string() + ": cannot write"});
}

}  // namespace
}  // namespace uavinspect
