// uavinspect-plot: turns results directories (docs/architecture.md "Results directory", written by
// common/src/results.cpp) into PNG figures like the paper's Figs. 3-6 (Section VI), drawn by
// gnuplot. For every figure it writes NAME.gp and the NAME*.dat files it reads next to NAME.png,
// so a user can restyle a figure and redraw it with `gnuplot NAME.gp` in that folder.
// docs/figures.md describes every figure.
//
// A missing or malformed results file is an InputError naming the file, the line or key, the
// value and what was expected (exit 2); a gnuplot failure exits 1 with gnuplot's message.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "uavinspect/base/types.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using uavinspect::InputError;
using P3 = std::array<double, 3>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Reading the results directory
// ---------------------------------------------------------------------------------------------

struct Summary {
  int uav_count = 0;
  std::string law, runner;
  std::size_t targets = 0;
  double dt = 0.0, end_time = 0.0, completeness_percent = 0.0;
  std::optional<double> mission_time;  ///< null in summary.json when nothing was inspected
  bool complete = false;
  bool stalled = false;                ///< optional key; false when absent
};

struct Series {                       // timeseries.csv
  std::vector<double> t, completeness, cost;
  std::vector<std::vector<P3>> p, v, u;  // [uav][row]
};

struct Target {                       // targets.csv
  bool centre = false;
  P3 q{}, n{}, qbar{};
  double time = -1.0;                 // [s], -1 never inspected
  int by = -1;
  int reachable = -1;                 // 1 / 0: a safe viewpoint exists or not; -1 not known
};

struct Facet {                        // facets.csv
  std::array<std::size_t, 4> ids{};   // v0, v1, v2, centre (target ids)
  double time = -1.0;
};

struct Cell {                         // cells_t0.json
  P3 generator{};
  std::vector<P3> vertices;
  std::vector<std::vector<std::size_t>> faces;
};

struct Mesh {                         // object.off
  std::vector<P3> vertices;
  std::vector<std::vector<std::size_t>> faces;
};

struct Run {
  fs::path dir;
  std::string label, name;  // legend text; folder name for its figures when several runs
  Summary summary;
  Series series;
  std::vector<Target> targets;
  std::vector<Facet> facets;
  std::vector<Cell> cells;
  Mesh mesh;
  P3 lo{}, hi{};            // region Q (the cells at t = 0 tile it)
};

std::string shorten(const std::string& s, std::size_t n = 60) {
  std::string out = s.size() > n ? s.substr(0, n) + "..." : s;
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

std::string read_text(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw InputError(file.string() + ": missing: expected " + what);
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot be read: expected " + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Lines of `text`, the content of `file` written by write_results, as views into it (CR of CRLF
/// dropped). The file must end with a newline: a file cut short usually does not, and its last
/// number could otherwise be silently shortened.
std::vector<std::string_view> split_lines(const std::string& text, const fs::path& file,
                                          const std::string& what) {
  if (text.empty()) throw InputError(file.string() + ": empty file: expected " + what);
  if (text.back() != '\n') {
    throw InputError(file.string() + ": last line '" + shorten(text.substr(text.rfind('\n') + 1)) +
                     "' has no end of line: expected a complete file that ends with a newline "
                     "(truncated?)");
  }
  std::vector<std::string_view> lines;
  const std::string_view all(text);
  std::size_t start = 0;
  while (start < all.size()) {
    const std::size_t end = all.find('\n', start);
    std::string_view line = all.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(sep, start);
    out.push_back(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
}

/// A CSV file of write_results: an exact header, then rows with as many fields. The fields are
/// views into `text` (held by pointer, so that moving a Csv keeps them valid).
struct Csv {
  fs::path file;
  std::shared_ptr<const std::string> text;
  std::vector<std::string> header;
  std::vector<std::vector<std::string_view>> rows;  // data rows; rows[k] is line k + 2

  [[nodiscard]] std::string field(std::size_t row, std::size_t col) const {
    return std::string(rows[row][col]);
  }
  [[nodiscard]] std::string where(std::size_t row, std::size_t col) const {
    return file.string() + ": line " + std::to_string(row + 2) + ", column " + header[col];
  }
  [[nodiscard]] double number(std::size_t row, std::size_t col) const {
    const std::string_view s = rows[row][col];
    double x = 0.0;
    const char* b = s.data();
    const char* e = b + s.size();
    const auto [ptr, ec] = std::from_chars(b, e, x);
    if (s.empty() || ec != std::errc() || ptr != e) {
      throw InputError(where(row, col) + ": value '" + shorten(field(row, col)) + "': expected a number");
    }
    return x;
  }
  long integer(std::size_t row, std::size_t col, long lo, long hi, const std::string& range) const {
    const std::string_view s = rows[row][col];
    long x = 0;
    const char* b = s.data();
    const char* e = b + s.size();
    const auto [ptr, ec] = std::from_chars(b, e, x);
    if (s.empty() || ec != std::errc() || ptr != e || x < lo || x > hi) {
      throw InputError(where(row, col) + ": value '" + shorten(field(row, col)) + "': expected " + range);
    }
    return x;
  }
};

Csv read_csv(const fs::path& file, const std::vector<std::string>& header, const std::string& what) {
  const std::string expect = what + " with the header '" + shorten(join(header, ","), 120) + "'";
  Csv csv{file, std::make_shared<const std::string>(read_text(file, expect)), {}, {}};
  const std::vector<std::string_view> lines = split_lines(*csv.text, file, expect);
  for (std::string_view h : split(lines[0], ',')) csv.header.emplace_back(h);
  for (std::size_t c = 0; c < std::max(csv.header.size(), header.size()); ++c) {
    const std::string got = c < csv.header.size() ? csv.header[c] : "(nothing)";
    const std::string want = c < header.size() ? header[c] : "(end of line)";
    if (got != want) {
      throw InputError(file.string() + ": line 1 (header), column " + std::to_string(c + 1) +
                       ": value '" + shorten(got) + "': expected '" + want + "' (" + expect + ")");
    }
  }
  csv.rows.reserve(lines.size() - 1);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<std::string_view> fields = split(lines[k], ',');
    if (fields.size() != header.size()) {
      throw InputError(file.string() + ": line " + std::to_string(k + 1) + ": value '" +
                       shorten(std::string(lines[k])) + "': expected " + std::to_string(header.size()) +
                       " comma-separated fields, got " + std::to_string(fields.size()) +
                       " (truncated or corrupt file?)");
    }
    csv.rows.push_back(std::move(fields));
  }
  return csv;
}

json read_json(const fs::path& file, const std::string& what) {
  const std::string text = read_text(file, what);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file.string() + ": value '" + shorten(text, 40) + "': expected " + what +
                     " as valid JSON (" + e.what() + ")");
  }
}

/// A key of a JSON object with its type checked; `path` names it in messages.
const json& key(const json& obj, const fs::path& file, const std::string& path, const char* k,
                const std::string& expected) {
  if (!obj.is_object() || !obj.contains(k)) {
    throw InputError(file.string() + ": key '" + path + k + "': missing: expected " + expected);
  }
  return obj.at(k);
}

/// `key_path` empty: the whole document.
[[noreturn]] void bad_value(const fs::path& file, const std::string& key_path, const json& v,
                            const std::string& expected) {
  throw InputError(file.string() + (key_path.empty() ? "" : ": key '" + key_path + "'") +
                   ": value '" + shorten(v.dump()) + "': expected " + expected);
}

double json_number(const json& obj, const fs::path& file, const std::string& path, const char* k,
                   const std::string& expected) {
  const json& v = key(obj, file, path, k, expected);
  if (!v.is_number()) bad_value(file, path + k, v, expected);
  return v.get<double>();
}

long json_integer(const json& v, const fs::path& file, const std::string& key_path, long lo,
                  long hi) {
  const std::string expected =
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v.is_number_integer() || v.get<long>() < lo || v.get<long>() > hi) {
    bad_value(file, key_path, v, expected);
  }
  return v.get<long>();
}

P3 json_point(const json& v, const fs::path& file, const std::string& key_path) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    bad_value(file, key_path, v, "a list of 3 numbers [x, y, z]");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

Summary read_summary(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  const json j = read_json(file, "the run summary (a JSON object)");
  if (!j.is_object()) bad_value(file, "", j, "a JSON object");
  Summary s;
  s.uav_count = static_cast<int>(json_integer(key(j, file, "", "uav_count", "the number of UAVs"),
                                              file, "uav_count", 1, 256));
  const json& law = key(j, file, "", "law", "the control law's name");
  if (!law.is_string()) bad_value(file, "law", law, "a string (the control law's name)");
  s.law = law.get<std::string>();
  if (j.contains("runner") && j["runner"].is_string()) s.runner = j["runner"].get<std::string>();
  s.targets = static_cast<std::size_t>(
      json_integer(key(j, file, "", "targets", "the number of targets"), file, "targets", 1,
                   std::numeric_limits<int>::max()));
  s.dt = json_number(j, file, "", "dt_s", "the time step [s], a number > 0");
  if (!(s.dt > 0)) bad_value(file, "dt_s", j["dt_s"], "a time step [s] > 0");
  s.end_time = json_number(j, file, "", "end_time_s", "the simulated end time [s], a number >= 0");
  if (!(s.end_time >= 0)) bad_value(file, "end_time_s", j["end_time_s"], "a time [s] >= 0");
  s.completeness_percent =
      json_number(j, file, "", "completeness_percent", "the final completeness [%], a number");
  const json& tf = key(j, file, "", "mission_time_s", "the mission time [s] or null");
  if (!tf.is_null() && !tf.is_number()) bad_value(file, "mission_time_s", tf, "a number [s] or null");
  if (tf.is_number()) s.mission_time = tf.get<double>();
  const json& complete = key(j, file, "", "complete", "true or false");
  if (!complete.is_boolean()) bad_value(file, "complete", complete, "true or false");
  s.complete = complete.get<bool>();
  if (j.contains("stalled")) {
    if (!j["stalled"].is_boolean()) bad_value(file, "stalled", j["stalled"], "true or false");
    s.stalled = j["stalled"].get<bool>();
  }
  return s;
}

Series read_series(const fs::path& dir, int n) {
  std::vector<std::string> header{"t", "completeness", "H"};
  for (int i = 0; i < n; ++i) {
    for (const char* q : {"p", "v", "u"}) {
      for (const char* a : {"x", "y", "z"}) header.push_back(std::string(q) + a + std::to_string(i));
    }
  }
  const Csv csv = read_csv(dir / "timeseries.csv", header,
                           "one row per step for " + std::to_string(n) + " UAVs (summary.json uav_count)");
  if (csv.rows.empty()) {
    throw InputError(csv.file.string() + ": no data rows: expected at least one step after the "
                     "header (did the run record its series?)");
  }
  Series s;
  const auto un = static_cast<std::size_t>(n);
  s.p.assign(un, {});
  s.v.assign(un, {});
  s.u.assign(un, {});
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const double t = csv.number(k, 0);
    if (!std::isfinite(t) || (!s.t.empty() && !(t > s.t.back()))) {
      throw InputError(csv.where(k, 0) + ": value '" + csv.field(k, 0) +
                       "': expected a finite time greater than the previous row's");
    }
    s.t.push_back(t);
    s.completeness.push_back(csv.number(k, 1));
    s.cost.push_back(csv.number(k, 2));
    for (std::size_t i = 0; i < un; ++i) {
      const std::size_t c = 3 + 9 * i;
      s.p[i].push_back({csv.number(k, c), csv.number(k, c + 1), csv.number(k, c + 2)});
      s.v[i].push_back({csv.number(k, c + 3), csv.number(k, c + 4), csv.number(k, c + 5)});
      s.u[i].push_back({csv.number(k, c + 6), csv.number(k, c + 7), csv.number(k, c + 8)});
    }
  }
  return s;
}

std::vector<Target> read_targets(const fs::path& dir, const Summary& sum) {
  const Csv csv = read_csv(dir / "targets.csv",
                           {"id", "kind", "x", "y", "z", "nx", "ny", "nz", "px", "py", "pz",
                            "inspected_time", "inspected_by", "reachable"},
                           "one row per target");
  if (csv.rows.size() != sum.targets) {
    throw InputError(csv.file.string() + ": " + std::to_string(csv.rows.size()) +
                     " target rows: expected " + std::to_string(sum.targets) +
                     " (summary.json targets)");
  }
  std::vector<Target> out;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    csv.integer(k, 0, static_cast<long>(k), static_cast<long>(k),
                "the row number " + std::to_string(k) + " (ids in order from 0)");
    Target t;
    const std::string kind = csv.field(k, 1);
    if (kind != "vertex" && kind != "centre") {
      throw InputError(csv.where(k, 1) + ": value '" + shorten(kind) + "': expected vertex or centre");
    }
    t.centre = kind == "centre";
    t.q = {csv.number(k, 2), csv.number(k, 3), csv.number(k, 4)};
    t.n = {csv.number(k, 5), csv.number(k, 6), csv.number(k, 7)};
    t.qbar = {csv.number(k, 8), csv.number(k, 9), csv.number(k, 10)};
    t.time = csv.number(k, 11);
    t.by = static_cast<int>(csv.integer(k, 12, -1, sum.uav_count - 1,
                                        "-1 (never) or a UAV id in [0, " +
                                            std::to_string(sum.uav_count - 1) + "]"));
    t.reachable = static_cast<int>(csv.integer(k, 13, -1, 1, "1 (reachable), 0 (not) or -1 (not known)"));
    if (!std::isfinite(t.time) || (t.time < 0) != (t.by < 0)) {
      throw InputError(csv.where(k, 11) + ": value '" + csv.field(k, 11) +
                       "': expected a time >= 0 with an inspector, or -1 with inspected_by -1");
    }
    out.push_back(t);
  }
  return out;
}

std::vector<Facet> read_facets(const fs::path& dir, std::size_t target_count) {
  const Csv csv = read_csv(dir / "facets.csv", {"facet", "v0", "v1", "v2", "centre", "inspected_time"},
                           "one row per facet");
  const long hi = static_cast<long>(target_count) - 1;
  const std::string range = "a target id in [0, " + std::to_string(hi) + "]";
  std::vector<Facet> out;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    csv.integer(k, 0, static_cast<long>(k), static_cast<long>(k),
                "the row number " + std::to_string(k) + " (ids in order from 0)");
    Facet f;
    for (std::size_t c = 0; c < 4; ++c) f.ids[c] = static_cast<std::size_t>(csv.integer(k, c + 1, 0, hi, range));
    f.time = csv.number(k, 5);
    if (!std::isfinite(f.time) || (f.time < 0 && f.time != -1.0)) {
      throw InputError(csv.where(k, 5) + ": value '" + csv.field(k, 5) +
                       "': expected a time >= 0 or -1 (not inspected)");
    }
    out.push_back(f);
  }
  return out;
}

std::vector<Cell> read_cells(const fs::path& dir, int n) {
  const fs::path file = dir / "cells_t0.json";
  const std::string what = "the " + std::to_string(n) + " Voronoi cells at t = 0 (a JSON array)";
  const json j = read_json(file, what);
  if (!j.is_array() || j.size() != static_cast<std::size_t>(n)) {
    bad_value(file, "", j, what + " (summary.json uav_count " + std::to_string(n) + ")");
  }
  std::vector<Cell> cells;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "].";
    const json& c = j[i];
    Cell cell;
    json_integer(key(c, file, at, "uav", "the UAV id"), file, at + "uav", static_cast<long>(i),
                 static_cast<long>(i));
    cell.generator = json_point(key(c, file, at, "generator", "the generator [x, y, z]"), file,
                                at + "generator");
    const json& vs = key(c, file, at, "vertices", "a list of points");
    if (!vs.is_array()) bad_value(file, at + "vertices", vs, "a list of points [x, y, z]");
    for (std::size_t k = 0; k < vs.size(); ++k) {
      cell.vertices.push_back(json_point(vs[k], file, at + "vertices[" + std::to_string(k) + "]"));
    }
    const json& fs_ = key(c, file, at, "faces", "a list of faces");
    if (!fs_.is_array()) bad_value(file, at + "faces", fs_, "a list of faces {vertices, source}");
    for (std::size_t f = 0; f < fs_.size(); ++f) {
      const std::string fat = at + "faces[" + std::to_string(f) + "].";
      const json& ids = key(fs_[f], file, fat, "vertices", "a list of vertex indices");
      if (!ids.is_array() || ids.size() < 3) {
        bad_value(file, fat + "vertices", ids, "a list of at least 3 vertex indices");
      }
      std::vector<std::size_t> face;
      for (std::size_t k = 0; k < ids.size(); ++k) {
        face.push_back(static_cast<std::size_t>(
            json_integer(ids[k], file, fat + "vertices[" + std::to_string(k) + "]", 0,
                         static_cast<long>(cell.vertices.size()) - 1)));
      }
      cell.faces.push_back(std::move(face));
    }
    cells.push_back(std::move(cell));
  }
  return cells;
}

Mesh read_off(const fs::path& dir) {
  const fs::path file = dir / "object.off";
  const std::string what = "the object's mesh in OFF format";
  std::istringstream in(read_text(file, what));
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic;
  if (magic != "OFF") {
    throw InputError(file.string() + ": first word '" + shorten(magic) + "': expected 'OFF' (" + what + ")");
  }
  if (!(in >> nv >> nf >> ne)) {
    throw InputError(file.string() + ": counts line: expected 'VERTICES FACES EDGES' (" + what + ")");
  }
  Mesh m;
  for (std::size_t k = 0; k < nv; ++k) {
    P3 p{};
    if (!(in >> p[0] >> p[1] >> p[2])) {
      throw InputError(file.string() + ": vertex " + std::to_string(k) + ": expected 3 numbers (" +
                       std::to_string(nv) + " vertices announced; truncated?)");
    }
    m.vertices.push_back(p);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    std::size_t count = 0;
    if (!(in >> count) || count < 3) {
      throw InputError(file.string() + ": face " + std::to_string(f) +
                       ": expected a vertex count >= 3 (" + std::to_string(nf) +
                       " faces announced; truncated?)");
    }
    std::vector<std::size_t> face(count);
    for (std::size_t& id : face) {
      if (!(in >> id) || id >= nv) {
        throw InputError(file.string() + ": face " + std::to_string(f) +
                         ": expected vertex indices in [0, " + std::to_string(nv) + ")");
      }
    }
    m.faces.push_back(std::move(face));
  }
  return m;
}

Run read_run(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir.string() + ": " + (fs::exists(dir, ec) ? "not a directory" : "does not exist") +
                     ": expected a results directory (summary.json, timeseries.csv, targets.csv, "
                     "facets.csv, cells_t0.json, object.off) as written by uavinspect-sim");
  }
  Run r;
  r.dir = dir;
  r.summary = read_summary(dir);
  const int n = r.summary.uav_count;
  r.series = read_series(dir, n);
  r.targets = read_targets(dir, r.summary);
  r.facets = read_facets(dir, r.targets.size());
  r.cells = read_cells(dir, n);
  r.mesh = read_off(dir);
  // Q is the union of the cells at t = 0; fall back to the data's bounds if a cell is empty.
  r.lo = {1e300, 1e300, 1e300};
  r.hi = {-1e300, -1e300, -1e300};
  auto grow = [&](const P3& p) {
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p[a])) continue;
      r.lo[a] = std::min(r.lo[a], p[a]);
      r.hi[a] = std::max(r.hi[a], p[a]);
    }
  };
  for (const Cell& c : r.cells) {
    for (const P3& v : c.vertices) grow(v);
  }
  if (r.lo[0] > r.hi[0]) {
    for (const P3& v : r.mesh.vertices) grow(v);
    for (const auto& traj : r.series.p) {
      for (const P3& p : traj) grow(p);
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (!(r.hi[a] > r.lo[a])) r.hi[a] = r.lo[a] + 1.0;
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// Writing data files and gnuplot scripts
// ---------------------------------------------------------------------------------------------

/// UAV and run colours (a colour-blind-friendlier cycle; purple is kept for targets and grey for
/// uninspected facets, as in the paper's figures).
const std::vector<std::string> kColours{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#8c564b",
                                        "#e377c2", "#17becf", "#bcbd22", "#393b79", "#637939",
                                        "#8c6d31", "#843c39", "#5254a3", "#ad494a"};
const char* kTargetColour = "#7b2fbe";
const char* kProjectionColour = "#e6550d";
const char* kUnreachableColour = "#111111";
const char* kInspectedColour = "#74c476";
const char* kUninspectedColour = "#fb6a4a";
const char* kNeverColour = "#bdbdbd";

std::string colour(std::size_t i) { return kColours[i % kColours.size()]; }

std::string num(double x) {
  if (!std::isfinite(x)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string pt(const P3& p) { return num(p[0]) + ' ' + num(p[1]) + ' ' + num(p[2]); }

/// Text inside a gnuplot double-quoted string.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw InputError(file.string() + ": cannot write: expected a writable output folder");
}

/// A figure being generated: its script text and the folder it goes to.
class Figure {
 public:
  Figure(fs::path dir, std::string name, int width, int height, const std::string& source)
      : dir_(std::move(dir)), name_(std::move(name)) {
    gp_ << "# " << name_ << ".png, generated by uavinspect-plot from " << source << "\n"
        << "# Redraw after restyling with: gnuplot " << name_ << ".gp   (in this folder)\n"
        << "set terminal pngcairo size " << width << "," << height
        << " noenhanced font \"DejaVu Sans,12\" linewidth 1.2\n"
        << "set encoding utf8\n"
        << "set output '" << name_ << ".png'\n";
  }
  std::ostringstream& gp() { return gp_; }
  /// Writes NAME_SUFFIX.dat and returns its file name (for the script).
  std::string data(const std::string& suffix, const std::string& text) {
    const std::string file = name_ + "_" + suffix + ".dat";
    write_file(dir_ / file, text);
    return "'" + file + "'";
  }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const fs::path& dir() const { return dir_; }
  [[nodiscard]] std::string script() const { return gp_.str() + "unset output\n"; }

 private:
  fs::path dir_;
  std::string name_;
  std::ostringstream gp_;
};

/// Runs `gnuplot NAME.gp` in the figure's folder; throws std::runtime_error with gnuplot's
/// messages when it fails or leaves no PNG. Warnings of a successful run are passed on.
void render(Figure& fig, const std::string& gnuplot) {
  write_file(fig.dir() / (fig.name() + ".gp"), fig.script());
  const fs::path png = fig.dir() / (fig.name() + ".png");
  std::error_code ec;
  fs::remove(png, ec);
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const std::string dir = fig.dir().string();
  const std::string script = fig.name() + ".gp";
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    dup2(pipefd[1], STDERR_FILENO);
    dup2(pipefd[1], STDOUT_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    if (chdir(dir.c_str()) != 0) _exit(126);
    execlp(gnuplot.c_str(), gnuplot.c_str(), script.c_str(), static_cast<char*>(nullptr));
    const char msg[] = "cannot execute gnuplot (install gnuplot-nox: scripts/setup)\n";
    [[maybe_unused]] const auto w = write(STDERR_FILENO, msg, sizeof msg - 1);
    _exit(127);
  }
  close(pipefd[1]);
  std::string messages;
  char buf[4096];
  ssize_t got = 0;
  while ((got = read(pipefd[0], buf, sizeof buf)) != 0) {
    if (got < 0) {
      if (errno == EINTR) continue;
      break;
    }
    messages.append(buf, static_cast<std::size_t>(got));
  }
  close(pipefd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    const std::string how = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    throw std::runtime_error("gnuplot '" + gnuplot + "' failed on " + (fig.dir() / script).string() +
                             " (" + how + "): " + messages);
  }
  if (!fs::is_regular_file(png, ec) || fs::file_size(png, ec) == 0) {
    throw std::runtime_error("gnuplot ran " + (fig.dir() / script).string() + " but wrote no " +
                             png.string() + ": " + messages);
  }
  if (!messages.empty()) {
    std::cerr << "uavinspect-plot: gnuplot said, for " << png.string() << ":\n" << messages;
  }
  std::cout << png.string() << "\n";
}

// --- data helpers ---------------------------------------------------------------------------

/// Polygons for `with polygons`: vertices one per line, a blank line after each polygon.
std::string polygons(const std::vector<P3>& vertices, const std::vector<std::vector<std::size_t>>& faces) {
  std::string out;
  for (const auto& f : faces) {
    for (std::size_t id : f) out += pt(vertices[id]) + '\n';
    out += '\n';
  }
  return out;
}

P3 target_point(const Run& r, std::size_t id) { return r.targets[id].q; }

/// A facet's triangle (its three vertex targets).
std::string facet_polygon(const Run& r, const Facet& f) {
  return pt(target_point(r, f.ids[0])) + '\n' + pt(target_point(r, f.ids[1])) + '\n' +
         pt(target_point(r, f.ids[2])) + "\n\n";
}

/// Index of the last row with t <= T (0 if T precedes the first row).
std::size_t row_at(const Series& s, double T) {
  const auto it = std::upper_bound(s.t.begin(), s.t.end(), T);
  return it == s.t.begin() ? 0 : static_cast<std::size_t>(it - s.t.begin()) - 1;
}

/// Row nearest to T.
std::size_t row_nearest(const Series& s, double T) {
  std::size_t k = row_at(s, T);
  if (k + 1 < s.t.size() && std::abs(s.t[k + 1] - T) < std::abs(s.t[k] - T)) ++k;
  return k;
}

/// Trajectories: one data block (gnuplot `index i`) per UAV: t x y z, rows up to `last`.
std::string trajectories(const Run& r, std::size_t last) {
  std::string out;
  const std::size_t n = r.series.p.size();
  // Long runs: keep at most ~4000 points per UAV (and always the last one), enough for a line.
  const std::size_t stride = std::max<std::size_t>(1, (last + 1) / 4000);
  for (std::size_t i = 0; i < n; ++i) {
    out += "# UAV " + std::to_string(i) + ": t x y z\n";
    for (std::size_t k = 0; k <= last; k += stride) {
      out += num(r.series.t[k]) + ' ' + pt(r.series.p[i][k]) + '\n';
    }
    if (last % stride != 0) out += num(r.series.t[last]) + ' ' + pt(r.series.p[i][last]) + '\n';
    out += "\n\n";
  }
  return out;
}

struct Style3D {
  int rot_x = 60, rot_z = 30;  ///< gnuplot's `set view` angles [deg]
  double scale = 1.65;         ///< zoom: Q is flat (180 x 180 x 40 m), so zoom in on it
};

/// 3D axes over Q. gnuplot 5.4 draws polygon edges for every polygon of a plot or none
/// (`set pm3d border`), so `edges` decides it for the whole figure.
void setup_3d(std::ostringstream& gp, const Run& r, const Style3D& v, bool edges) {
  gp << "set view " << v.rot_x << ", " << v.rot_z << ", " << num(v.scale) << ", 1\n"
     << "set view equal xyz\n"
     << "set xyplane at " << num(r.lo[2]) << "\n"
     << "set xrange [" << num(r.lo[0]) << ":" << num(r.hi[0]) << "]\n"
     << "set yrange [" << num(r.lo[1]) << ":" << num(r.hi[1]) << "]\n"
     << "set zrange [" << num(r.lo[2]) << ":" << num(r.hi[2]) << "]\n"
     << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]' rotate parallel\n"
     << "set ztics " << num(std::max(5.0, std::round((r.hi[2] - r.lo[2]) / 20) * 10)) << "\n"
     << "set grid x y z lc rgb '#dddddd'\n"
     << (edges ? "set pm3d depthorder border lc rgb '#6e6e6e' lw 0.5\n" : "set pm3d depthorder noborder\n")
     << "unset colorbox\n"
     << "unset key\n";
}

/// Polygon edges are drawn only for meshes small enough for them to be read.
bool mesh_edges(const Run& r) { return r.mesh.faces.size() <= 3000; }

/// A key entry with a filled box (gnuplot draws no key sample for polygons).
std::string box_key(const std::string& title, const std::string& rgb, double alpha) {
  return "keyentry with boxes fs transparent solid " + num(alpha) + " lc rgb '" + rgb + "' title " +
         quoted(title);
}

/// The object as light translucent polygons (its key entry: object_key).
std::string object_clause(Figure& fig, const Run& r, double alpha = 0.25) {
  const std::string file = fig.data("object", polygons(r.mesh.vertices, r.mesh.faces));
  return file + " with polygons fs transparent solid " + num(alpha) + " fc rgb '#bfbfbf' notitle";
}
std::string object_key() { return box_key("object W", "#bfbfbf", 0.5); }

/// A 3D figure is a multiplot: the plot in the left 84 %, its key on its own on the right (a
/// key inside the plot hides the structure, one outside shrinks the plot unevenly).
void begin_panels(std::ostringstream& gp, const std::string& title) {
  gp << "set multiplot title " << quoted(title) << "\nset origin 0,0\nset size 0.84,0.95\n";
}

/// A key of its own in the right 15 % of a multiplot: `entries` are keyentry clauses.
void key_panel(std::ostringstream& gp, const std::string& entries) {
  gp << "set origin 0.84,0\nset size 0.16,0.95\n"
     << "unset border\nunset tics\nunset grid\nunset xlabel\nunset ylabel\nunset title\n"
     << "set xrange [0:1]\nset yrange [0:1]\n"
     << "set key inside left center vertical Left reverse samplen 2\n"
     << "plot 2 lc rgb 'white' notitle, \\\n  " << entries << "\n";  // y = 2: outside, draws nothing
}

std::string run_title(const Run& r) {
  return std::to_string(r.summary.uav_count) + " UAVs, law " + r.summary.law;
}

// --- the figures ----------------------------------------------------------------------------

// Fig. 3: the Voronoi tessellation of Q at t = 0 (eq. (8)), generators at the start positions.
void fig3(const Run& r, const fs::path& out, const std::string& gnuplot) {
  Figure fig(out, "fig3_voronoi_t0", 1400, 900, r.dir.string());
  auto& gp = fig.gp();
  begin_panels(gp, "Voronoi tessellation of Q at t = 0 (" + run_title(r) + ")");
  setup_3d(gp, r, {62, 30}, mesh_edges(r));
  std::string cells, edges, uavs;
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    const Cell& c = r.cells[i];
    cells += "# faces of the cell of UAV " + std::to_string(i) + "\n" + polygons(c.vertices, c.faces) + "\n";
    edges += "# edges of the cell of UAV " + std::to_string(i) + " (closed loops)\n";
    for (const auto& f : c.faces) {
      for (std::size_t id : f) edges += pt(c.vertices[id]) + '\n';
      edges += pt(c.vertices[f.front()]) + "\n\n";
    }
    edges += "\n";
    uavs += pt(c.generator) + ' ' + std::to_string(i) + "\n";
  }
  std::string targets;
  for (const Target& t : r.targets) targets += pt(t.q) + '\n';
  const std::string fc = fig.data("cells", cells), fe = fig.data("edges", edges),
                    fu = fig.data("uavs", uavs), ft = fig.data("targets", targets);
  gp << "splot " << object_clause(fig, r, 0.3);
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    gp << ", \\\n  " << fc << " index " << i << " with polygons fs transparent solid 0.07 fc rgb '"
       << colour(i) << "' notitle";
    gp << ", \\\n  " << fe << " index " << i << " with lines lw 1.3 lc rgb '" << colour(i) << "' notitle";
  }
  gp << ", \\\n  " << ft << " with points pt 6 ps 0.9 lw 1.2 lc rgb '" << kTargetColour << "' notitle";
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    gp << ", \\\n  " << fu << " every ::" << i << "::" << i << " with points pt 7 ps 2.2 lc rgb '"
       << colour(i) << "' notitle";
  }
  gp << ", \\\n  " << fu << " using 1:2:3:(sprintf('%d', $4)) with labels offset 1.6,1.0 font ',11' "
     << "notitle\n";
  std::string keys = object_key();
  for (std::size_t i = 0; i < r.cells.size() && r.cells.size() <= 10; ++i) {
    keys += ", \\\n  keyentry with lines lw 1.3 lc rgb '" + colour(i) + "' title 'cell of UAV " +
            std::to_string(i) + "'";
  }
  keys += ", \\\n  keyentry with points pt 7 ps 1.6 lc rgb 'black' title 'UAV (generator)'";
  keys += ", \\\n  keyentry with points pt 6 ps 0.9 lw 1.2 lc rgb '" + std::string(kTargetColour) +
          "' title 'targets (" + std::to_string(r.targets.size()) + ")'";
  key_panel(gp, keys);
  gp << "unset multiplot\n";
  render(fig, gnuplot);
}

// Fig. 4a: the targets q on the surface and their projections qbar = q + d n (Section V-B).
void fig4a(const Run& r, const fs::path& out, const std::string& gnuplot) {
  Figure fig(out, "fig4a_targets_projections", 1400, 900, r.dir.string());
  auto& gp = fig.gp();
  begin_panels(gp, "Targets q and their projections q̄ = q + d·n (" + std::to_string(r.targets.size()) +
                       " targets)");
  setup_3d(gp, r, {62, 30}, mesh_edges(r));
  std::string t;
  std::size_t unreachable = 0;
  for (const Target& x : r.targets) {
    t += pt(x.q) + ' ' + pt(x.qbar) + ' ' + (x.centre ? "1" : "0") + ' ' +
         (x.reachable == 0 ? "0" : "1") + '\n';
    if (x.reachable == 0) ++unreachable;
  }
  const std::string f =
      fig.data("targets", "# x y z px py pz is_facet_centre reachable_or_not_known\n" + t);
  gp << "splot " << object_clause(fig, r, 0.3) << ", \\\n  " << f
     << " using 1:2:3:($4-$1):($5-$2):($6-$3) with vectors nohead lc rgb '#9e9e9e' lw 0.7 notitle, \\\n  "
     << f << " using 1:2:3 with points pt 6 ps 0.9 lw 1.2 lc rgb '" << kTargetColour << "' notitle, \\\n  "
     << f << " using 4:5:($8 > 0 ? $6 : NaN) with points pt 7 ps 0.6 lc rgb '" << kProjectionColour
     << "' notitle";
  if (unreachable > 0) {
    gp << ", \\\n  " << f << " using 4:5:($8 > 0 ? NaN : $6) with points pt 2 ps 0.9 lw 1.5 lc rgb '"
       << kUnreachableColour << "' notitle";
  }
  gp << '\n';
  std::string keys = object_key() + ", \\\n  keyentry with points pt 6 ps 0.9 lw 1.2 lc rgb '" +
                     kTargetColour + "' title 'targets q', \\\n  keyentry with points pt 7 ps 0.6 lc rgb '" +
                     kProjectionColour + "' title 'projections q̄', \\\n  "
                     "keyentry with lines lc rgb '#9e9e9e' lw 0.7 title 'q to q̄'";
  if (unreachable > 0) {
    keys += ", \\\n  keyentry with points pt 2 ps 0.9 lw 1.5 lc rgb '" + std::string(kUnreachableColour) +
            "' title " + quoted("unreachable: " + std::to_string(unreachable));
  }
  key_panel(gp, keys);
  gp << "unset multiplot\n";
  render(fig, gnuplot);
}

std::string marker_blocks(const Run& r, std::size_t last) {
  // Per UAV: its start row and its row at `last`.
  std::string out;
  for (std::size_t i = 0; i < r.series.p.size(); ++i) {
    out += "# UAV " + std::to_string(i) + ": start, end\n" + pt(r.series.p[i][0]) + '\n' +
           pt(r.series.p[i][last]) + "\n\n\n";
  }
  return out;
}

/// Key entries for the UAVs' lines (up to 10 UAVs) and the start and end markers.
std::string uav_keys(std::size_t n, const std::string& end_name) {
  std::string keys;
  for (std::size_t i = 0; i < n && n <= 10; ++i) {
    keys += "keyentry with lines lw 2 lc rgb '" + colour(i) + "' title 'UAV " + std::to_string(i) + "', \\\n  ";
  }
  return keys + "keyentry with points pt 7 ps 1.6 lc rgb 'black' title 'start', \\\n  "
                "keyentry with points pt 9 ps 1.9 lc rgb 'black' title " + quoted(end_name);
}

/// Each UAV's trajectory (traj: `index i`, columns `cols`), a ● at its first row and a ▲ at its
/// second (marks: `index i`, columns `mcols`). Key entries: uav_keys.
void trajectory_clauses(std::ostringstream& gp, const Run& r, const std::string& traj,
                        const std::string& marks, const std::string& cols = "2:3:4",
                        const std::string& mcols = "1:2:3") {
  for (std::size_t i = 0; i < r.series.p.size(); ++i) {
    gp << ", \\\n  " << traj << " index " << i << " using " << cols << " with lines lw 2 lc rgb '"
       << colour(i) << "' notitle";
    gp << ", \\\n  " << marks << " index " << i << " every ::0::0 using " << mcols
       << " with points pt 7 ps 1.6 lc rgb '" << colour(i) << "' notitle";
    gp << ", \\\n  " << marks << " index " << i << " every ::1::1 using " << mcols
       << " with points pt 9 ps 1.9 lc rgb '" << colour(i) << "' notitle";
  }
}

// Fig. 4b: the 3D trajectories around the structure; dashed lines show where each UAV's camera
// pointed when it inspected a target (from the UAV at the inspection time to the target).
void fig4b(const Run& r, const fs::path& out, const std::string& gnuplot) {
  Figure fig(out, "fig4b_trajectories", 1400, 900, r.dir.string());
  auto& gp = fig.gp();
  const std::size_t last = r.series.t.size() - 1;
  begin_panels(gp, "UAV trajectories, 0 to " + num(std::round(r.series.t[last] * 10) / 10) + " s (" +
                       run_title(r) + ")");
  setup_3d(gp, r, {62, 30}, mesh_edges(r));
  const std::string traj = fig.data("traj", trajectories(r, last));
  const std::string marks = fig.data("markers", marker_blocks(r, last));
  // Lines of sight, at most ~600 so that large meshes stay readable.
  std::size_t inspected = 0;
  for (const Target& t : r.targets) inspected += t.by >= 0;
  const std::size_t stride = std::max<std::size_t>(1, inspected / 600);
  std::vector<std::string> sight(r.series.p.size());
  std::size_t seen = 0;
  for (const Target& t : r.targets) {
    if (t.by < 0 || (seen++ % stride) != 0) continue;
    const auto by = static_cast<std::size_t>(t.by);
    sight[by] += pt(r.series.p[by][row_nearest(r.series, t.time)]) + '\n' + pt(t.q) + "\n\n";
  }
  std::string s;
  for (std::size_t i = 0; i < sight.size(); ++i) {
    s += "# UAV " + std::to_string(i) + ": segments from the UAV to the target it inspected\n" +
         (sight[i].empty() ? std::string("NaN NaN NaN\n") : sight[i]) + "\n\n";
  }
  const std::string fs_ = fig.data("sight", s);
  gp << "splot " << object_clause(fig, r, 0.25);
  for (std::size_t i = 0; i < sight.size(); ++i) {
    gp << ", \\\n  " << fs_ << " index " << i << " with lines lw 1 dt 2 lc rgb '" << colour(i)
       << "' notitle";
  }
  trajectory_clauses(gp, r, traj, marks);
  gp << "\n";
  key_panel(gp, object_key() + ", \\\n  " + uav_keys(r.series.p.size(), "end") +
                    ", \\\n  keyentry with lines lw 1 dt 2 lc rgb 'black' title 'line of sight'");
  gp << "unset multiplot\n";
  render(fig, gnuplot);
}

// Fig. 4d: the complete trajectories seen from above (x-y) and from the front (x-z).
void fig4d(const Run& r, const fs::path& out, const std::string& gnuplot) {
  const double wx = r.hi[0] - r.lo[0], wy = r.hi[1] - r.lo[1], wz = r.hi[2] - r.lo[2];
  // Pixel layout: both panels share x and have equal scales on both axes (metres look the same
  // everywhere); the top view above the front view, placed with margins at screen positions.
  const double left = 90, right = 40, title = 50, below = 70, gap = 20;
  const double pw = std::min(1070.0, 1300.0 * wx / wy);
  const double top_h = pw * wy / wx, front_h = std::max(100.0, pw * wz / wx);
  const int width = static_cast<int>(left + pw + right);
  const int height = static_cast<int>(title + top_h + below + gap + front_h + below);
  auto sx = [&](double px) { return num(px / width); };
  auto sy = [&](double px_from_bottom) { return num(px_from_bottom / height); };
  Figure fig(out, "fig4d_trajectories_views", width, height, r.dir.string());
  auto& gp = fig.gp();
  const std::size_t last = r.series.t.size() - 1;
  const std::string traj = fig.data("traj", trajectories(r, last));
  const std::string marks = fig.data("markers", marker_blocks(r, last));
  const std::string obj = fig.data("object", polygons(r.mesh.vertices, r.mesh.faces));
  gp << "set multiplot title " << quoted("Complete trajectories (" + run_title(r) + "): top and front views") << "\n"
     << "set grid lc rgb '#dddddd'\n"
     << "set key inside right top samplen 2 opaque box\n"
     << "set lmargin at screen " << sx(left) << "\nset rmargin at screen " << sx(left + pw) << "\n"
     << "set xrange [" << num(r.lo[0]) << ":" << num(r.hi[0]) << "]\nset xlabel 'x [m]'\n";
  // Top view.
  const double top_b = below + front_h + gap + below;
  gp << "set bmargin at screen " << sy(top_b) << "\nset tmargin at screen " << sy(top_b + top_h) << "\n"
     << "set yrange [" << num(r.lo[1]) << ":" << num(r.hi[1]) << "]\nset ylabel 'y [m]'\n"
     << "plot " << obj << " using 1:2 with polygons fs transparent solid 0.15 noborder fc rgb '#9e9e9e' notitle";
  trajectory_clauses(gp, r, traj, marks, "2:3", "1:2");
  gp << ", \\\n  " << box_key("object W", "#9e9e9e", 0.3) << ", \\\n  " << uav_keys(r.series.p.size(), "end") << "\n";
  // Front view.
  gp << "unset key\nset bmargin at screen " << sy(below) << "\nset tmargin at screen " << sy(below + front_h) << "\n"
     << "set yrange [" << num(r.lo[2]) << ":" << num(r.hi[2]) << "]\nset ylabel 'z [m]'\n"
     << "plot " << obj << " using 1:3 with polygons fs transparent solid 0.15 noborder fc rgb '#9e9e9e' notitle";
  trajectory_clauses(gp, r, traj, marks, "2:4", "1:3");
  gp << "\nunset multiplot\n";
  render(fig, gnuplot);
}

/// Two 3D views (front-left, back-right) side by side, so that every facet is seen; each panel
/// takes 41.5 % of the width, the right 16 % holds the key (Fig. 4c) or the colour box (Fig. 4e).
const std::array<Style3D, 2> kTwoViews{{{60, 30, 1.3}, {60, 210, 1.3}}};

void panel(std::ostringstream& gp, std::size_t v) {
  gp << "set origin " << (v == 0 ? "0.01" : "0.425") << ",0\nset size 0.415,0.95\n";
}


// Fig. 4c: inspected and uninspected facets at time T, with the trajectories up to T.
void fig4c(const Run& r, const fs::path& out, double T, const std::string& gnuplot) {
  Figure fig(out, "fig4c_facets_at_T", 1800, 640, r.dir.string());
  auto& gp = fig.gp();
  const std::size_t last = row_at(r.series, T);
  std::string done, todo;
  std::size_t count = 0;
  for (const Facet& f : r.facets) {
    if (f.time >= 0 && f.time <= T) {
      done += facet_polygon(r, f);
      ++count;
    } else {
      todo += facet_polygon(r, f);
    }
  }
  if (done.empty()) done = "NaN NaN NaN\n";
  if (todo.empty()) todo = "NaN NaN NaN\n";
  const std::string fd = fig.data("inspected", "# facets inspected by t = " + num(T) + " s\n" + done);
  const std::string fu = fig.data("uninspected", "# facets not inspected by t = " + num(T) + " s\n" + todo);
  const std::string traj = fig.data("traj", trajectories(r, last));
  const std::string marks = fig.data("markers", marker_blocks(r, last));
  const double pct = r.facets.empty() ? 0.0 : 100.0 * static_cast<double>(count) / static_cast<double>(r.facets.size());
  char head[256];
  std::snprintf(head, sizeof head, "t = %.1f s: %zu of %zu facets inspected (%.0f %%), trajectories up to t",
                r.series.t[last], count, r.facets.size(), pct);
  gp << "set multiplot title " << quoted(head) << "\n";
  for (std::size_t v = 0; v < kTwoViews.size(); ++v) {
    panel(gp, v);
    setup_3d(gp, r, kTwoViews[v], mesh_edges(r));
    gp << "unset key\n";
    gp << "splot " << fd << " with polygons fs transparent solid 0.8 fc rgb '" << kInspectedColour
       << "' notitle, \\\n  " << fu << " with polygons fs transparent solid 0.8 fc rgb '"
       << kUninspectedColour << "' notitle";
    trajectory_clauses(gp, r, traj, marks);
    gp << "\n";
  }
  key_panel(gp, box_key("inspected", kInspectedColour, 0.8) + ", \\\n  " +
                    box_key("not inspected", kUninspectedColour, 0.8) + ", \\\n  " +
                    uav_keys(r.series.p.size(), "position at t"));
  gp << "unset multiplot\n";
  render(fig, gnuplot);
}

// Fig. 4e: every facet coloured by the time it was inspected; grey: never inspected.
void fig4e(const Run& r, const fs::path& out, const std::string& gnuplot) {
  Figure fig(out, "fig4e_facet_times", 1800, 640, r.dir.string());
  auto& gp = fig.gp();
  // pm3d gives one palette colour per facet when each triangle is a 2x2 grid (v0 v1 / v2 v2).
  std::string timed, never;
  double tmax = 0.0;
  std::size_t done = 0;
  for (const Facet& f : r.facets) {
    if (f.time >= 0) {
      const std::string t = ' ' + num(f.time) + '\n';
      timed += pt(target_point(r, f.ids[0])) + t + pt(target_point(r, f.ids[1])) + t + '\n' +
               pt(target_point(r, f.ids[2])) + t + pt(target_point(r, f.ids[2])) + t + "\n\n";
      tmax = std::max(tmax, f.time);
      ++done;
    } else {
      never += facet_polygon(r, f);
    }
  }
  if (timed.empty()) timed = "NaN NaN NaN NaN\nNaN NaN NaN NaN\n\nNaN NaN NaN NaN\nNaN NaN NaN NaN\n";
  if (never.empty()) never = "NaN NaN NaN\n";
  const std::string ft = fig.data("timed", "# x y z inspection_time; one 2x2 pm3d grid per facet\n" + timed);
  const std::string fn = fig.data("never", "# facets never inspected\n" + never);
  char head[200];
  std::snprintf(head, sizeof head, "Facet inspection times (%zu of %zu facets inspected; grey: never)", done, r.facets.size());
  gp << "set multiplot title " << quoted(head) << "\n"
     << "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n"
     << "set cbrange [0:" << num(tmax > 0 ? tmax : 1.0) << "]\n"
     << "set pm3d corners2color c1\n";
  for (std::size_t v = 0; v < kTwoViews.size(); ++v) {
    panel(gp, v);
    setup_3d(gp, r, kTwoViews[v], mesh_edges(r));
    if (v == 1) gp << "set colorbox vertical user origin 0.9,0.25 size 0.012,0.5\nset cblabel 'inspection time [s]'\n";
    gp << "unset key\n"
       << "splot " << ft << " using 1:2:3:4 with pm3d notitle, \\\n  " << fn
       << " with polygons fs solid 1 fc rgb '" << kNeverColour << "' notitle\n";
  }
  gp << "unset multiplot\n";
  render(fig, gnuplot);
}

// Fig. 4f: the control inputs u_i (eq. (15)) over time: components and magnitude.
void fig4f(const Run& r, const fs::path& out, const std::string& gnuplot) {
  Figure fig(out, "fig4f_inputs", 1200, 1200, r.dir.string());
  auto& gp = fig.gp();
  const std::size_t n = r.series.u.size();
  const std::size_t rows = r.series.t.size();
  const std::size_t stride = std::max<std::size_t>(1, rows / 20000);
  std::string d = "# t then per UAV i: ux uy uz |u| [m/s^2]\n";
  for (std::size_t k = 0; k < rows; k += stride) {
    d += num(r.series.t[k]);
    for (std::size_t i = 0; i < n; ++i) {
      const P3& u = r.series.u[i][k];
      d += ' ' + pt(u) + ' ' + num(std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
    }
    d += '\n';
  }
  const std::string f = fig.data("inputs", d);
  gp << "set multiplot layout 4,1 title " << quoted("Control inputs (" + run_title(r) + ")") << "\n"
     << "set grid lc rgb '#dddddd'\nset lmargin 12\nset rmargin 16\n"
     << "set key outside right top samplen 2\n";
  const char* names[] = {"u_x [m/s²]", "u_y [m/s²]", "u_z [m/s²]", "|u| [m/s²]"};
  for (int c = 0; c < 4; ++c) {
    gp << "set ylabel '" << names[c] << "'\n" << (c == 3 ? "set xlabel 't [s]'\n" : "unset xlabel\n");
    if (c == 1) gp << "unset key\n";
    gp << "plot ";
    for (std::size_t i = 0; i < n; ++i) {
      gp << (i ? ", \\\n  " : "") << f << " using 1:" << 2 + 4 * i + static_cast<std::size_t>(c)
         << " with lines lw 1.2 lc rgb '" << colour(i) << "' "
         << (c == 0 && n <= 10 ? "title 'UAV " + std::to_string(i) + "'" : std::string("notitle"));
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  render(fig, gnuplot);
}

std::string tf_text(const Run& r) {
  char buf[160];
  if (r.summary.complete && r.summary.mission_time) {
    std::snprintf(buf, sizeof buf, "t_f = %.1f s, 100 %%", *r.summary.mission_time);
  } else if (r.summary.mission_time) {
    std::snprintf(buf, sizeof buf, "%.1f %% (last inspection at %.1f s%s)", r.summary.completeness_percent,
                  *r.summary.mission_time, r.summary.stalled ? ", stalled" : "");
  } else {
    std::snprintf(buf, sizeof buf, "%.1f %%%s", r.summary.completeness_percent, r.summary.stalled ? ", stalled" : "");
  }
  return buf;
}

// Figs. 5 and 6: cost H (eq. (9)) and completeness over time, one line per run.
void comparisons(const std::vector<Run>& runs, const fs::path& out, const std::string& gnuplot) {
  std::vector<std::string> files;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Series& s = runs[k].series;
    const std::size_t stride = std::max<std::size_t>(1, s.t.size() / 20000);
    std::string d = "# " + runs[k].label + " (" + runs[k].dir.string() + "): t completeness[%] H\n";
    for (std::size_t j = 0; j < s.t.size(); j += stride) {
      d += num(s.t[j]) + ' ' + num(100.0 * s.completeness[j]) + ' ' + num(s.cost[j]) + '\n';
    }
    // The run stops at the step whose inspection completes it, before that step is recorded:
    // close the completeness line with summary.json's final value at end_time_s (H unknown).
    const Summary& sum = runs[k].summary;
    if (sum.end_time >= s.t.back() && std::abs(sum.completeness_percent - 100.0 * s.completeness.back()) > 1e-9) {
      d += "# final state (summary.json end_time_s, completeness_percent)\n" + num(sum.end_time) + ' ' +
           num(sum.completeness_percent) + " NaN\n";
    }
    const std::string file = "series_run" + std::to_string(k) + ".dat";
    write_file(out / file, d);
    files.push_back("'" + file + "'");
  }
  // The numbers behind the legends, as a Markdown table (docs/figures.md, docs/results.md).
  std::string table =
      "| run | label | UAVs | law | complete | completeness [%] | t_f [s] | end [s] | stalled |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const Run& r : runs) {
    char row[512];
    std::snprintf(row, sizeof row, "| %s | %s | %d | %s | %s | %.1f | %s | %.2f | %s |\n", r.dir.string().c_str(),
                  r.label.c_str(), r.summary.uav_count, r.summary.law.c_str(), r.summary.complete ? "yes" : "no",
                  r.summary.completeness_percent,
                  r.summary.mission_time ? num(std::round(*r.summary.mission_time * 100) / 100).c_str() : "-",
                  r.summary.end_time, r.summary.stalled ? "yes" : "no");
    table += row;
  }
  write_file(out / "runs.md", table);
  std::cout << (out / "runs.md").string() << "\n";
  std::string sources;
  for (const Run& r : runs) sources += (sources.empty() ? "" : " ") + r.dir.string();
  for (int which = 0; which < 2; ++which) {
    Figure fig(out, which == 0 ? "fig5_cost" : "fig6_completeness", 1200, 800, sources);
    auto& gp = fig.gp();
    gp << "set title " << quoted(which == 0 ? "Inspection cost H (eq. 9) over time" : "Inspection completeness over time") << "\n"
       << "set xlabel 't [s]'\nset ylabel " << quoted(which == 0 ? "H" : "completeness [%]") << "\n"
       << "set grid lc rgb '#dddddd'\nset key top right Left reverse samplen 2 opaque box\n";
    if (which == 1) gp << "set yrange [0:105]\nset key bottom right\n";
    double tmax = 0;
    for (const Run& r : runs) tmax = std::max({tmax, r.series.t.back(), r.summary.end_time});
    gp << "set xrange [0:" << num(1.02 * tmax) << "]\n";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].summary.complete && runs[k].summary.mission_time) {
        gp << "set arrow from " << num(*runs[k].summary.mission_time) << ", graph 0 to "
           << num(*runs[k].summary.mission_time) << ", graph 1 nohead dt 2 lw 1 lc rgb '" << colour(k) << "'\n";
      }
    }
    gp << "plot ";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      gp << (k ? ", \\\n  " : "") << files[k] << " using 1:" << (which == 0 ? 3 : 2)
         << " with lines lw 2 lc rgb '" << colour(k) << "' title "
         << quoted(runs[k].label + ": " + tf_text(runs[k]));
    }
    gp << "\n";
    render(fig, gnuplot);
  }
}

std::string folder_name(const fs::path& dir) {
  std::string base = fs::path(dir).lexically_normal().filename().string();
  if (base.empty() || base == "." || base == "..") base = fs::absolute(dir).lexically_normal().filename().string();
  std::string out;
  for (char c : base) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out.empty() ? "run" : out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "uavinspect-plot: draws the paper's Figs. 3-6 from results directories (PNG, gnuplot).\n"
      "One directory: every figure into --out. Several: Figs. 5 and 6 overlay them in --out,\n"
      "and each run's Figs. 3-4 go to --out/<run directory name>/."};
  std::vector<std::string> dirs, labels;
  std::string out_dir, gnuplot = "gnuplot";
  std::optional<double> time;
  app.add_option("run_dirs", dirs, "results directories (uavinspect-sim --out)")->required();
  app.add_option("-o,--out", out_dir,
                 "output folder (default: RUN_DIR/figures for one run, ./figures for several)");
  app.add_option("-t,--time", time, "time T of Fig. 4c [s] (default: half the mission time of each run)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-l,--label", labels, "legend text per run, in order (default: 'N UAVs, LAW')");
  app.add_option("--gnuplot", gnuplot, "gnuplot executable")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    if (!labels.empty() && labels.size() != dirs.size()) {
      throw InputError("--label: value '" + join(labels, "' '") + "': expected one label per results directory (" +
                       std::to_string(dirs.size()) + " given, " + std::to_string(labels.size()) + " labels)");
    }
    std::vector<Run> runs;
    for (const std::string& d : dirs) runs.push_back(read_run(d));
    // Legends and folders.
    std::map<std::string, int> seen_labels, seen_names;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      Run& r = runs[k];
      r.label = labels.empty() ? std::to_string(r.summary.uav_count) + " UAVs, " + r.summary.law : labels[k];
      if (labels.empty() && seen_labels[r.label]++ > 0) r.label += " (" + r.dir.string() + ")";
      r.name = folder_name(r.dir);
      if (seen_names[r.name]++ > 0) r.name += "-" + std::to_string(k);
    }
    const fs::path out = out_dir.empty() ? (runs.size() == 1 ? fs::path(dirs[0]) / "figures" : fs::path("figures"))
                                         : fs::path(out_dir);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw InputError(out.string() + ": cannot create the output folder: " + ec.message());
    for (const Run& r : runs) {
      const fs::path dir = runs.size() == 1 ? out : out / r.name;
      fs::create_directories(dir, ec);
      if (ec) throw InputError(dir.string() + ": cannot create the output folder: " + ec.message());
      const double T = time ? *time : 0.5 * r.summary.mission_time.value_or(r.summary.end_time);
      if (T > r.series.t.back()) {
        std::cerr << "uavinspect-plot: " << r.dir.string() << ": --time " << T
                  << " s is after the run's last step (" << r.series.t.back()
                  << " s): Fig. 4c shows the end of the run\n";
      }
      fig3(r, dir, gnuplot);
      fig4a(r, dir, gnuplot);
      fig4b(r, dir, gnuplot);
      fig4c(r, dir, T, gnuplot);
      fig4d(r, dir, gnuplot);
      fig4e(r, dir, gnuplot);
      fig4f(r, dir, gnuplot);
    }
    comparisons(runs, out, gnuplot);
    return 0;
  } catch (const InputError& e) {
    std::cerr << "uavinspect-plot: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavinspect-plot: error: " << e.what() << "\n";
    return 1;
  }
}
