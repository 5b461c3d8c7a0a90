#pragma once
/// @file run_files.hpp Reading a results directory (docs/results-format.md, written by
/// common/src/results.cpp) for the tools that draw it: uavinspect-plot and uavinspect-view.
/// Every file is checked (exact CSV headers for the UAV count of summary.json, field counts,
/// number syntax, increasing times, ids, face indices, OFF counts); a missing or malformed file
/// is an InputError naming the file, the line or key, the value and what was expected.
#include <array>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace uavinspect::runfiles {

namespace fs = std::filesystem;
using P3 = std::array<double, 3>;

struct Summary {
  int uav_count = 0;
  std::string law, runner;
  std::size_t targets = 0;
  double dt = 0.0, end_time = 0.0, completeness_percent = 0.0;
  std::optional<double> mission_time;  ///< null in summary.json when nothing was inspected
  bool complete = false;
  bool stalled = false;         ///< optional key; false when absent
  std::string inspection_rule;  ///< optional key ("radius" when absent)
};

struct Series {  // timeseries.csv
  std::vector<double> t, completeness, cost;
  std::vector<std::vector<P3>> p, v, u;  // [uav][row]
  /// Under the camera rule: each UAV's heading and gimbal pitch [rad] ([uav][row]); else empty.
  std::vector<std::vector<double>> yaw, pitch;
};

struct Target {  // targets.csv
  bool centre = false;
  P3 q{}, n{}, qbar{};
  double time = -1.0;  // [s], -1 never inspected
  int by = -1;
  int reachable = -1;       // 1 / 0: a safe viewpoint exists or not; -1 not known
  std::string unreachable;  // why not (RoutingGraph::unreachable_reason), when reachable == 0
};

struct Facet {                       // facets.csv
  std::array<std::size_t, 4> ids{};  // v0, v1, v2, centre (target ids)
  double time = -1.0;
};

struct Cell {  // cells_t0.json
  P3 generator{};
  std::vector<P3> vertices;
  std::vector<std::vector<std::size_t>> faces;
};

struct Mesh {  // object.off
  std::vector<P3> vertices;
  std::vector<std::vector<std::size_t>> faces;
};

/// Everything a results directory holds (but cells_series.json, which only the viewer reads).
struct RunFiles {
  fs::path dir;
  Summary summary;
  Series series;
  std::vector<Target> targets;
  std::vector<Facet> facets;
  std::vector<Cell> cells;
  Mesh mesh;
  P3 lo{}, hi{};  // region Q (the cells at t = 0 tile it)
};

/// Reads and checks every file of the results directory `dir`.
RunFiles read_run(const fs::path& dir);

// Helpers for other readers of results files, with the same messages.

/// `s` cut to n characters (with "...") and on one line, for quoting a value in a message.
std::string shorten(const std::string& s, std::size_t n = 60);
std::string join(const std::vector<std::string>& v, const std::string& sep);
/// The content of `file`; `what` (what the file should hold) goes into the message if missing.
std::string read_text(const fs::path& file, const std::string& what);
nlohmann::json read_json(const fs::path& file, const std::string& what);
/// A key of a JSON object; `path` (e.g. "[3].") names it in messages.
const nlohmann::json& key(const nlohmann::json& obj, const fs::path& file, const std::string& path,
                          const char* k, const std::string& expected);
/// `key_path` empty: the whole document.
[[noreturn]] void bad_value(const fs::path& file, const std::string& key_path,
                            const nlohmann::json& v, const std::string& expected);
double json_number(const nlohmann::json& obj, const fs::path& file, const std::string& path,
                   const char* k, const std::string& expected);
long json_integer(const nlohmann::json& v, const fs::path& file, const std::string& key_path,
                  long lo, long hi);

}  // namespace uavinspect::runfiles
