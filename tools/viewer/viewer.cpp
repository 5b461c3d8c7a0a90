#include "viewer.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <map>
#include <string_view>

#include "embedded_web.hpp"
#include "uavinspect/base/types.hpp"

namespace uavinspect::viewer {
namespace {

using nlohmann::json;
using runfiles::P3;

static_assert(std::endian::native == std::endian::little,
              "the page decodes its typed arrays as little-endian");

/// A typed array of the page's data: {"dtype", "length", "b64"}: the values' bytes
/// (little-endian), base64-encoded (docs/viewer.md).
template <class T>
json typed(const std::vector<T>& v, const char* dtype) {
  const std::size_t bytes = v.size() * sizeof(T);
  std::string b64(4 * ((bytes + 2) / 3) + 1, '\0');
  const int n = bytes == 0 ? 0
                           : EVP_EncodeBlock(reinterpret_cast<unsigned char*>(b64.data()),
                                             reinterpret_cast<const unsigned char*>(v.data()),
                                             static_cast<int>(bytes));
  b64.resize(static_cast<std::size_t>(n));
  return {{"dtype", dtype}, {"length", v.size()}, {"b64", b64}};
}

void push3(std::vector<float>& out, const P3& p) {
  for (double x : p) out.push_back(static_cast<float>(x));
}

json series_json(const runfiles::Series& s) {
  std::vector<float> p;
  p.reserve(s.t.size() * s.p.size() * 3);
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    for (const auto& uav : s.p) push3(p, uav[k]);
  }
  return {{"rows", s.t.size()},
          {"t", typed(s.t, "f64")},
          {"completeness", typed(s.completeness, "f64")},
          {"H", typed(s.cost, "f64")},
          {"p", typed(p, "f32")}};
}

json targets_json(const std::vector<runfiles::Target>& targets) {
  std::vector<float> q;
  std::vector<double> time;
  std::vector<std::int32_t> by;
  std::vector<std::int8_t> reachable, centre;
  for (const runfiles::Target& t : targets) {
    push3(q, t.q);
    time.push_back(t.time);
    by.push_back(t.by);
    reachable.push_back(static_cast<std::int8_t>(t.reachable));
    centre.push_back(t.centre ? 1 : 0);
  }
  return {{"count", targets.size()},
          {"q", typed(q, "f32")},
          {"time", typed(time, "f64")},
          {"by", typed(by, "i32")},
          {"reachable", typed(reachable, "i8")},
          {"centre", typed(centre, "i8")}};
}

json mesh_json(const runfiles::Mesh& m) {
  std::vector<float> v;
  for (const P3& p : m.vertices) push3(v, p);
  std::vector<std::uint32_t> tri;  // polygons as triangle fans
  for (const auto& f : m.faces) {
    for (std::size_t k = 1; k + 1 < f.size(); ++k) {
      for (std::size_t id : {f[0], f[k], f[k + 1]}) tri.push_back(static_cast<std::uint32_t>(id));
    }
  }
  return {{"vertices", typed(v, "f32")}, {"triangles", typed(tri, "u32")}};
}

std::string optional_string(const json& j, const char* k) {
  return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string();
}

std::string html_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// `text` with every @NAME@ slot of `slots` replaced, in one pass (a slot's value is not scanned
/// again). An unknown @NAME@ is left as it is.
std::string fill(std::string_view text, const std::map<std::string, std::string>& slots) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t a = text.find('@', at);
    const std::size_t b = a == std::string_view::npos ? a : text.find('@', a + 1);
    if (b == std::string_view::npos) break;
    const auto it = slots.find(std::string(text.substr(a + 1, b - a - 1)));
    if (it == slots.end()) {
      out += text.substr(at, a + 1 - at);
      at = a + 1;
      continue;
    }
    out += text.substr(at, a - at);
    out += it->second;
    at = b + 1;
  }
  out += text.substr(at);
  return out;
}

/// A JavaScript file to inline in a <script> element: it must not close the element.
std::string read_script(const fs::path& file, const std::string& what) {
  std::string text = runfiles::read_text(file, what);
  std::string lower(text.size(), ' ');
  std::transform(text.begin(), text.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.find("</script") != std::string::npos) {
    throw InputError(file.string() + ": contains '</script': expected " + what +
                     " that can be inlined in a page");
  }
  return text;
}

/// Checks one cell of cells_series.json ({"v": [x, y, z, ...], "f": [[i, j, k, ...], ...]}).
void check_cell(const json& c, const fs::path& file, const std::string& at) {
  const json& v = runfiles::key(c, file, at, "v", "the cell's vertices [x, y, z, ...]");
  if (!v.is_array() || v.size() % 3 != 0 ||
      !std::all_of(v.begin(), v.end(), [](const json& x) { return x.is_number(); })) {
    runfiles::bad_value(file, at + "v", v, "a flat list of numbers x, y, z, ... (3 per vertex)");
  }
  const long nv = static_cast<long>(v.size() / 3);
  const json& f = runfiles::key(c, file, at, "f", "the cell's faces [[vertex ids], ...]");
  if (!f.is_array()) runfiles::bad_value(file, at + "f", f, "a list of faces [[vertex ids], ...]");
  for (std::size_t k = 0; k < f.size(); ++k) {
    const std::string fat = at + "f[" + std::to_string(k) + "]";
    if (!f[k].is_array() || f[k].size() < 3) {
      runfiles::bad_value(file, fat, f[k], "a list of at least 3 vertex indices");
    }
    for (std::size_t m = 0; m < f[k].size(); ++m) {
      runfiles::json_integer(f[k][m], file, fat + "[" + std::to_string(m) + "]", 0, nv - 1);
    }
  }
}

/// A JSON document as text to put inside a <script> element: '<' can only be inside a JSON
/// string, and escaping it keeps "</script>" out of the page.
std::string script_safe(const json& data) {
  const std::string text = data.dump();
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

/// The page: the template with three.js from `three_dir`, `data` in the data element, and
/// `connect` as the policy's connect-src.
std::string page(const std::string& title, const std::string& data, const std::string& connect,
                 const fs::path& three_dir) {
  const std::string three_what =
      "three.js r111 (Debian package libjs-three, installed by scripts/setup; or --three DIR)";
  const std::string three = read_script(three_dir / "build" / "three.min.js", three_what);
  const std::string orbit =
      read_script(three_dir / "examples" / "js" / "controls" / "OrbitControls.js", three_what);
  return fill(web_html(), {{"TITLE", html_escaped(title)},
                           {"CSS", web_css()},
                           {"CONNECT", connect},
                           {"THREE", three},
                           {"ORBIT_CONTROLS", orbit},
                           {"DATA", data},
                           {"VIEWER_JS", web_js()}});
}

}  // namespace

json read_cells_series(const fs::path& dir, int uav_count, std::size_t rows) {
  const fs::path file = dir / "cells_series.json";
  const std::string what =
      "the Voronoi cells over time (a JSON object; results directories written before "
      "uavinspect-view existed lack it: run the mission again)";
  json j = runfiles::read_json(file, what);
  const json& format = runfiles::key(j, file, "", "format", "'uavinspect-cells-series/1'");
  if (format != "uavinspect-cells-series/1") {
    runfiles::bad_value(file, "format", format, "'uavinspect-cells-series/1'");
  }
  const json& frames = runfiles::key(j, file, "", "frames", "a list of frames");
  if (!frames.is_array()) runfiles::bad_value(file, "frames", frames, "a list of frames");
  const auto n = static_cast<std::size_t>(uav_count);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::string at = "frames[" + std::to_string(k) + "].";
    runfiles::json_number(frames[k], file, at, "t", "the frame's time [s]");
    runfiles::json_integer(runfiles::key(frames[k], file, at, "row", "a timeseries.csv row"), file,
                           at + "row", 0, static_cast<long>(rows) - 1);
    const json& cells = runfiles::key(frames[k], file, at, "cells", "one cell per UAV");
    if (!cells.is_array() || cells.size() != n) {
      runfiles::bad_value(file, at + "cells", cells,
                          std::to_string(n) + " cells (summary.json uav_count)");
    }
    for (std::size_t i = 0; i < n; ++i) {
      check_cell(cells[i], file, at + "cells[" + std::to_string(i) + "].");
    }
  }
  return j;
}

std::string page_data_json(const runfiles::RunFiles& run, const json& summary,
                           const json& cells_series) {
  const fs::path sfile = run.dir / "summary.json";
  const runfiles::Summary& s = run.summary;
  json meta = {
      {"run", fs::path(run.dir).lexically_normal().filename().string()},
      {"runner", s.runner},
      {"law", s.law},
      {"config", optional_string(summary, "config")},
      {"inspection_rule", optional_string(summary, "inspection_rule")},
      {"inspection_distance_m", runfiles::json_number(summary, sfile, "", "inspection_distance_m",
                                                      "the inspection distance [m], a number")},
      {"uav_count", s.uav_count},
      {"dt_s", s.dt},
      {"end_time_s", s.end_time},
      {"completeness_percent", s.completeness_percent},
      {"complete", s.complete},
      {"mission_time_s", s.mission_time ? json(*s.mission_time) : json(nullptr)},
      {"stalled", s.stalled},
      {"region", {{"lo", run.lo}, {"hi", run.hi}}}};
  const json data = {
      {"format", "uavinspect-view/1"},
      {"meta", meta},
      {"mesh", mesh_json(run.mesh)},
      {"targets", targets_json(run.targets)},
      {"series", series_json(run.series)},
      {"cells",
       {{"stride_s", cells_series.value("stride_s", 0.0)}, {"frames", cells_series.at("frames")}}}};
  return script_safe(data);
}

std::string viewer_html(const ViewOptions& o) {
  const runfiles::RunFiles run = runfiles::read_run(o.run_dir);
  const json summary = runfiles::read_json(o.run_dir / "summary.json", "the run summary");
  const json cells = read_cells_series(o.run_dir, run.summary.uav_count, run.series.t.size());
  const std::string title = fs::path(o.run_dir).lexically_normal().filename().string() + " (" +
                            std::to_string(run.summary.uav_count) + " UAVs, law " +
                            run.summary.law + ")";
  return page(title, page_data_json(run, summary, cells), "'none'", o.three_dir);
}

fs::path write_viewer(const ViewOptions& o) {
  fs::path out = o.out.empty() ? o.run_dir / "view.html" : o.out;
  const std::string html = viewer_html(o);
  std::ofstream f(out, std::ios::binary);
  if (!f)
    throw InputError(out.string() + ": cannot write: expected a writable file path for the page");
  f << html;
  f.close();
  if (!f) throw InputError(out.string() + ": write failed (disk full?)");
  return out;
}

std::string live_viewer_html(const std::string& title, const std::string& origin,
                             const fs::path& three_dir) {
  const json data = {{"format", "uavinspect-live/1"}, {"events", origin + "/events"}};
  return page(title, script_safe(data), origin, three_dir);
}

std::string live_init_json(const json& meta, const runfiles::Mesh& mesh,
                           const std::vector<runfiles::Target>& targets) {
  const json data = {{"format", "uavinspect-view/1"},
                     {"meta", meta},
                     {"mesh", mesh_json(mesh)},
                     {"targets", targets_json(targets)}};
  return data.dump();
}

}  // namespace uavinspect::viewer
