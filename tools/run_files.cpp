#include "run_files.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string_view>

#include "uavinspect/base/types.hpp"
#include "uavinspect/planning/routing.hpp"

namespace uavinspect::runfiles {

using nlohmann::json;

namespace {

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
    out.push_back(
        line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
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
      throw InputError(where(row, col) + ": value '" + shorten(field(row, col)) +
                       "': expected a number");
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
      throw InputError(where(row, col) + ": value '" + shorten(field(row, col)) + "': expected " +
                       range);
    }
    return x;
  }
};

Csv read_csv(const fs::path& file, const std::vector<std::string>& header,
             const std::string& what) {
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
                       shorten(std::string(lines[k])) + "': expected " +
                       std::to_string(header.size()) + " comma-separated fields, got " +
                       std::to_string(fields.size()) + " (truncated or corrupt file?)");
    }
    csv.rows.push_back(std::move(fields));
  }
  return csv;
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
  s.uav_count = static_cast<int>(
      json_integer(key(j, file, "", "uav_count", "the number of UAVs"), file, "uav_count", 1, 256));
  const json& law = key(j, file, "", "law", "the control law's name");
  if (!law.is_string()) bad_value(file, "law", law, "a string (the control law's name)");
  s.law = law.get<std::string>();
  if (j.contains("runner") && j["runner"].is_string()) s.runner = j["runner"].get<std::string>();
  s.targets =
      static_cast<std::size_t>(json_integer(key(j, file, "", "targets", "the number of targets"),
                                            file, "targets", 1, std::numeric_limits<int>::max()));
  s.dt = json_number(j, file, "", "dt_s", "the time step [s], a number > 0");
  if (!(s.dt > 0)) bad_value(file, "dt_s", j["dt_s"], "a time step [s] > 0");
  s.end_time = json_number(j, file, "", "end_time_s", "the simulated end time [s], a number >= 0");
  if (!(s.end_time >= 0)) bad_value(file, "end_time_s", j["end_time_s"], "a time [s] >= 0");
  s.completeness_percent =
      json_number(j, file, "", "completeness_percent", "the final completeness [%], a number");
  const json& tf = key(j, file, "", "mission_time_s", "the mission time [s] or null");
  if (!tf.is_null() && !tf.is_number())
    bad_value(file, "mission_time_s", tf, "a number [s] or null");
  if (tf.is_number()) s.mission_time = tf.get<double>();
  const json& complete = key(j, file, "", "complete", "true or false");
  if (!complete.is_boolean()) bad_value(file, "complete", complete, "true or false");
  s.complete = complete.get<bool>();
  if (j.contains("stalled")) {
    if (!j["stalled"].is_boolean()) bad_value(file, "stalled", j["stalled"], "true or false");
    s.stalled = j["stalled"].get<bool>();
  }
  s.inspection_rule = "radius";
  if (j.contains("inspection_rule")) {
    if (!j["inspection_rule"].is_string()) {
      bad_value(file, "inspection_rule", j["inspection_rule"], "a string (the rule's name)");
    }
    s.inspection_rule = j["inspection_rule"].get<std::string>();
  }
  return s;
}

Series read_series(const fs::path& dir, int n, bool camera) {
  std::vector<std::string> header{"t", "completeness", "H"};
  for (int i = 0; i < n; ++i) {
    for (const char* q : {"p", "v", "u"}) {
      for (const char* a : {"x", "y", "z"})
        header.push_back(std::string(q) + a + std::to_string(i));
    }
  }
  for (int i = 0; camera && i < n; ++i) {
    header.push_back("yaw" + std::to_string(i));
    header.push_back("pitch" + std::to_string(i));
  }
  const Csv csv =
      read_csv(dir / "timeseries.csv", header,
               "one row per step for " + std::to_string(n) + " UAVs (summary.json uav_count)");
  if (csv.rows.empty()) {
    throw InputError(csv.file.string() +
                     ": no data rows: expected at least one step after the "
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
    for (std::size_t i = 0; camera && i < un; ++i) {
      if (s.yaw.empty()) {
        s.yaw.assign(un, {});
        s.pitch.assign(un, {});
      }
      const std::size_t c = 3 + 9 * un + 2 * i;
      s.yaw[i].push_back(csv.number(k, c));
      s.pitch[i].push_back(csv.number(k, c + 1));
    }
  }
  return s;
}

std::vector<Target> read_targets(const fs::path& dir, const Summary& sum) {
  const Csv csv = read_csv(dir / "targets.csv",
                           {"id", "kind", "x", "y", "z", "nx", "ny", "nz", "px", "py", "pz",
                            "inspected_time", "inspected_by", "reachable", "unreachable"},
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
      throw InputError(csv.where(k, 1) + ": value '" + shorten(kind) +
                       "': expected vertex or centre");
    }
    t.centre = kind == "centre";
    t.q = {csv.number(k, 2), csv.number(k, 3), csv.number(k, 4)};
    t.n = {csv.number(k, 5), csv.number(k, 6), csv.number(k, 7)};
    t.qbar = {csv.number(k, 8), csv.number(k, 9), csv.number(k, 10)};
    t.time = csv.number(k, 11);
    t.by = static_cast<int>(
        csv.integer(k, 12, -1, sum.uav_count - 1,
                    "-1 (never) or a UAV id in [0, " + std::to_string(sum.uav_count - 1) + "]"));
    t.reachable =
        static_cast<int>(csv.integer(k, 13, -1, 1, "1 (reachable), 0 (not) or -1 (not known)"));
    t.unreachable = csv.field(k, 14);
    // The reasons RoutingGraph gives (routing.hpp), spelled as targets.csv spells them.
    std::string reasons;
    bool known = false;
    for (const Unreachable u :
         {Unreachable::kProjectionOutsideQ, Unreachable::kNoClearance, Unreachable::kPatchy,
          Unreachable::kEnclosed, Unreachable::kOccluded}) {
      known = known || t.unreachable == to_string(u);
      reasons += (reasons.empty() ? "" : ", ") + std::string(to_string(u));
    }
    if ((t.reachable == 0) != known || (!known && !t.unreachable.empty())) {
      throw InputError(csv.where(k, 14) + ": value '" + shorten(t.unreachable) +
                       "': expected, for an unreachable target only, one of " + reasons);
    }
    if (!std::isfinite(t.time) || (t.time < 0) != (t.by < 0)) {
      throw InputError(csv.where(k, 11) + ": value '" + csv.field(k, 11) +
                       "': expected a time >= 0 with an inspector, or -1 with inspected_by -1");
    }
    out.push_back(t);
  }
  return out;
}

std::vector<Facet> read_facets(const fs::path& dir, std::size_t target_count) {
  const Csv csv =
      read_csv(dir / "facets.csv", {"facet", "v0", "v1", "v2", "centre", "inspected_time"},
               "one row per facet");
  const long hi = static_cast<long>(target_count) - 1;
  const std::string range = "a target id in [0, " + std::to_string(hi) + "]";
  std::vector<Facet> out;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    csv.integer(k, 0, static_cast<long>(k), static_cast<long>(k),
                "the row number " + std::to_string(k) + " (ids in order from 0)");
    Facet f;
    for (std::size_t c = 0; c < 4; ++c)
      f.ids[c] = static_cast<std::size_t>(csv.integer(k, c + 1, 0, hi, range));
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
    throw InputError(file.string() + ": first word '" + shorten(magic) + "': expected 'OFF' (" +
                     what + ")");
  }
  if (!(in >> nv >> nf >> ne)) {
    throw InputError(file.string() + ": counts line: expected 'VERTICES FACES EDGES' (" + what +
                     ")");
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

}  // namespace

std::string shorten(const std::string& s, std::size_t n) {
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

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? sep : "") + v[i];
  return out;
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

RunFiles read_run(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(dir.string() + ": " +
                     (fs::exists(dir, ec) ? "not a directory" : "does not exist") +
                     ": expected a results directory (summary.json, timeseries.csv, targets.csv, "
                     "facets.csv, cells_t0.json, object.off) as written by uavinspect-sim");
  }
  RunFiles r;
  r.dir = dir;
  r.summary = read_summary(dir);
  const int n = r.summary.uav_count;
  r.series = read_series(dir, n, r.summary.inspection_rule == "camera");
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

}  // namespace uavinspect::runfiles
