// Scenario configuration: strict YAML parsing (yaml-cpp), the paper's defaults (Section VI),
// building the object W and placing the UAVs. Schema reference: docs/config.md.
#include "uavinspect/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxUavs = 256;
constexpr std::size_t kMinMaxPoints = 4;
constexpr std::size_t kMaxMaxPoints = 100'000'000;
constexpr int kRandomAttemptsPerUav = 10'000;

/// The start positions of Section VI-B [m].
const std::array<Vec3, 5> kPaperStarts = {Vec3{10, 20, 15}, Vec3{30, 9, 14}, Vec3{40, 17, 10},
                                          Vec3{15, 30, 5}, Vec3{25, 20, 10}};

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& value,
                       const std::string& expected) {
  throw InputError(source + ": " + key + ": value '" + value + "': expected " + expected);
}

/// Shortest decimal text that reads back to exactly `v`.
std::string fmt(double v) {
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

/// As fmt(), but integral values keep a ".0" so that the YAML reads as a real number.
std::string fmt_real(double v) {
  std::string s = fmt(v);
  if (s.find_first_not_of("-0123456789") == std::string::npos) s += ".0";
  return s;
}

std::string fmt(const Vec3& v) {
  return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]";
}

std::string fmt(const Box& b) { return "{min: " + fmt(b.lo) + ", max: " + fmt(b.hi) + "}"; }

/// YAML text of a node, flow style, for messages (long values are shortened).
std::string render(const YAML::Node& n) {
  std::string s;
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      s = n.Scalar();
      break;
    case YAML::NodeType::Sequence: {
      s = "[";
      bool first = true;
      for (const auto& child : n) {
        if (!first) s += ", ";
        s += render(child);
        first = false;
      }
      s += "]";
      break;
    }
    case YAML::NodeType::Map: {
      s = "{";
      bool first = true;
      for (const auto& kv : n) {
        if (!first) s += ", ";
        s += render(kv.first) + ": " + render(kv.second);
        first = false;
      }
      s += "}";
      break;
    }
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      s = "null";
      break;
  }
  constexpr std::size_t kMaxLen = 100;
  if (s.size() > kMaxLen) s = s.substr(0, kMaxLen - 3) + "...";
  return s;
}

std::string join_key(const std::string& parent, std::string_view name) {
  return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

std::string index_key(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// A closed interval with optionally open ends, and its wording for messages.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  [[nodiscard]] bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  [[nodiscard]] std::string describe() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi) {
      return std::string("a number in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) +
             (hi_open ? ")" : "]");
    }
    if (has_lo) return std::string("a number ") + (lo_open ? "> " : ">= ") + fmt(lo);
    if (has_hi) return std::string("a number ") + (hi_open ? "< " : "<= ") + fmt(hi);
    return "a finite number";
  }
};
constexpr Range kAny{};
constexpr Range kPositive{0.0, std::numeric_limits<double>::infinity(), true, false};
constexpr Range kNonNegative{0.0, std::numeric_limits<double>::infinity(), false, false};

/// The entries of one YAML map, checked against the keys it may have.
class Section {
 public:
  Section(const std::string& source, const YAML::Node& node, std::string key,
          std::initializer_list<std::string_view> allowed)
      : key_(std::move(key)) {
    std::string allowed_list;
    for (const auto a : allowed)
      allowed_list += (allowed_list.empty() ? "" : ", ") + std::string(a);
    if (!node.IsMap()) {
      fail(source, key_.empty() ? "(top level)" : key_, render(node),
           "a map with the keys " + allowed_list);
    }
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        fail(source, key_.empty() ? "(top level)" : key_, render(kv.first),
             "a plain key (one of " + allowed_list + ")");
      }
      const std::string name = kv.first.Scalar();
      const std::string path = join_key(key_, name);
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        fail(source, path, render(kv.second),
             "a known key" + std::string(key_.empty() ? "" : " of " + key_) + " (one of " +
                 allowed_list + ")");
      }
      if (find(name) != nullptr) fail(source, path, render(kv.second), "the key only once");
      entries_.emplace_back(name, kv.second);
    }
  }

  [[nodiscard]] const YAML::Node* find(std::string_view name) const {
    for (const auto& e : entries_) {
      if (e.first == name) return &e.second;
    }
    return nullptr;
  }
  [[nodiscard]] std::string path(std::string_view name) const { return join_key(key_, name); }

 private:
  std::string key_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

/// Strict YAML-to-ScenarioConfig conversion; every message names `source_`.
class Parser {
 public:
  Parser(std::string source, fs::path base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  ScenarioConfig parse(const YAML::Node& root) {
    ScenarioConfig c = default_scenario();
    c.source = source_;
    const Section top(source_, root, "",
                      {"region", "object", "targets", "density", "inspection", "control", "limits",
                       "complete", "uavs", "simulation"});
    // Q first: later checks (starts, random box) need it, whatever the order in the file.
    if (const auto* n = top.find("region")) c.region = box(*n, "region", "region Q", c.region);
    if (const auto* n = top.find("object")) parse_object(*n, c.object);
    if (const auto* n = top.find("targets")) {
      const Section s(source_, *n, "targets", {"projection_offset"});
      real(s, "projection_offset", kNonNegative, c.projection_offset);
    }
    if (const auto* n = top.find("density")) {
      const Section s(source_, *n, "density", {"alpha", "beta", "exclude_object"});
      real(s, "alpha", kPositive, c.alpha);  // eq. (12): alpha, beta > 0
      real(s, "beta", kPositive, c.beta);
      boolean(s, "exclude_object", c.exclude_object_from_density);
    }
    if (const auto* n = top.find("inspection")) {
      const Section s(source_, *n, "inspection", {"rule", "r"});
      if (const auto* v = s.find("rule")) {
        const std::string name = text(*v, s.path("rule"));
        if (name == to_string(InspectionRule::kRadius)) {
          c.inspection_rule = InspectionRule::kRadius;
        } else if (name == to_string(InspectionRule::kPaperHalfSquare)) {
          c.inspection_rule = InspectionRule::kPaperHalfSquare;
        } else {
          fail(source_, s.path("rule"), name, "one of radius, paper-half-square");
        }
      }
      real(s, "r", kPositive, c.inspection_r);  // eq. (13)
    }
    if (const auto* n = top.find("control")) {
      const Section s(source_, *n, "control", {"law", "kp", "kd", "mu_o", "d_o"});
      if (const auto* v = s.find("law")) {
        const std::string name = text(*v, s.path("law"));
        bool known = false;
        for (const LawVariant law :
             {LawVariant::kPaperLiteral, LawVariant::kPaperNormalised, LawVariant::kComplete,
              LawVariant::kGreedy, LawVariant::kCentralisedTour}) {
          if (name == to_string(law)) {
            c.law = law;
            known = true;
          }
        }
        if (!known)
          fail(source_, s.path("law"), name,
               "one of paper-literal, paper-normalised, complete, greedy, centralised-tour");
      }
      real(s, "kp", kPositive, c.kp);  // eq. (15): k_p, k_d > 0
      real(s, "kd", kPositive, c.kd);
      real(s, "mu_o", kNonNegative, c.mu_o);  // eq. (19); 0 switches avoidance off
      real(s, "d_o", kPositive, c.d_o);
    }
    if (const auto* n = top.find("limits")) {
      const Section s(source_, *n, "limits", {"v_max", "a_max", "clearance_margin", "separation"});
      real(s, "v_max", kPositive, c.v_max);
      real(s, "a_max", kPositive, c.a_max);
      real(s, "clearance_margin", kNonNegative, c.clearance_margin);
      real(s, "separation", kNonNegative, c.separation);
    }
    if (const auto* n = top.find("complete")) {
      const Section s(source_, *n, "complete",
                      {"stall_speed", "stall_time", "plan_buffer", "guard_buffer",
                       "brake_fraction", "claim_weight", "replan_period"});
      real(s, "stall_speed", kPositive, c.stall_speed);
      real(s, "stall_time", kPositive, c.stall_time);
      real(s, "plan_buffer", kNonNegative, c.plan_buffer);
      real(s, "guard_buffer", kNonNegative, c.guard_buffer);
      real(s, "brake_fraction", Range{0.0, 1.0, true, false}, c.brake_fraction);
      real(s, "claim_weight", Range{0.0, 10.0, false, false}, c.claim_weight);
      real(s, "replan_period", kPositive, c.replan_period);
    }
    if (const auto* n = top.find("simulation")) {
      const Section s(source_, *n, "simulation", {"dt", "time_limit"});
      real(s, "dt", Range{0.0, 1.0, true, false}, c.dt);
      real(s, "time_limit", kPositive, c.time_limit);
      if (c.time_limit < c.dt) {
        fail(source_, s.path("time_limit"), fmt(c.time_limit),
             "a number >= simulation.dt (" + fmt(c.dt) + ")");
      }
    }
    parse_uavs(top.find("uavs"), c);
    return c;
  }

 private:
  // --- scalars -------------------------------------------------------------------------------

  /// A plain (unquoted) scalar; quoted text is a string, not a number or a boolean.
  [[nodiscard]] bool plain_scalar(const YAML::Node& n) const {
    return n.IsScalar() && n.Tag() != "!";
  }

  double number(const YAML::Node& n, const std::string& key, const Range& range) const {
    if (n.IsScalar() && !plain_scalar(n))
      fail(source_, key, n.Scalar(), range.describe() + ", not a quoted string");
    if (!n.IsScalar()) fail(source_, key, render(n), range.describe());
    std::string_view s = n.Scalar();
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0.0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v) ||
        !range.contains(v)) {
      fail(source_, key, render(n), range.describe());
    }
    return v;
  }

  void real(const Section& s, std::string_view name, const Range& range, double& out) const {
    if (const auto* n = s.find(name)) out = number(*n, s.path(name), range);
  }

  template <typename Int>
  Int integer(const YAML::Node& n, const std::string& key, Int lo, Int hi) const {
    const std::string expected =
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (n.IsScalar() && !plain_scalar(n))
      fail(source_, key, n.Scalar(), expected + ", not a quoted string");
    if (!n.IsScalar()) fail(source_, key, render(n), expected);
    std::string_view s = n.Scalar();
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    Int v{};
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size() || v < lo || v > hi) {
      fail(source_, key, render(n), expected);
    }
    return v;
  }

  void boolean(const Section& s, std::string_view name, bool& out) const {
    const auto* n = s.find(name);
    if (n == nullptr) return;
    if (plain_scalar(*n) && n->Scalar() == "true") {
      out = true;
    } else if (plain_scalar(*n) && n->Scalar() == "false") {
      out = false;
    } else {
      fail(source_, s.path(name), render(*n),
           n->IsScalar() && !plain_scalar(*n) ? "true or false, not a quoted string"
                                              : "true or false");
    }
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(source_, key, render(n), "a non-empty string");
    return n.Scalar();
  }

  // --- composite values ----------------------------------------------------------------------

  Vec3 vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3)
      fail(source_, key, render(n), "a list of 3 numbers [x, y, z]");
    Vec3 v;
    for (std::size_t i = 0; i < 3; ++i) {
      v[static_cast<Eigen::Index>(i)] = number(n[i], index_key(key, i), kAny);
    }
    return v;
  }

  Box box(const YAML::Node& n, const std::string& key, const std::string& what, Box b) const {
    const Section s(source_, n, key, {"min", "max"});
    if (const auto* v = s.find("min")) b.lo = vec3(*v, s.path("min"));
    if (const auto* v = s.find("max")) b.hi = vec3(*v, s.path("max"));
    if (!(b.lo.array() < b.hi.array()).all()) {
      fail(source_, key, fmt(b), what + " with min < max in every coordinate");
    }
    return b;
  }

  fs::path existing_file(const YAML::Node& n, const std::string& key, const std::string& kind,
                         std::initializer_list<std::string_view> extensions) const {
    const std::string value = text(n, key);
    fs::path file(value);
    if (file.is_relative() && !base_dir_.empty()) file = base_dir_ / file;
    std::string ext_list;
    bool ext_ok = false;
    const std::string ext = lower(file.extension().string());
    for (const auto e : extensions) {
      ext_list += (ext_list.empty() ? "" : ", ") + std::string(e);
      ext_ok = ext_ok || ext == e;
    }
    if (!ext_ok) fail(source_, key, value, "a " + kind + " file name ending in " + ext_list);
    std::error_code ec;
    const bool regular = fs::is_regular_file(file, ec);
    if (!regular || !std::ifstream(file).good()) {
      fail(source_, key, value,
           "an existing, readable " + kind + " file (looked for '" + file.string() + "')");
    }
    return file;
  }

  // --- sections ------------------------------------------------------------------------------

  void parse_object(const YAML::Node& n, ObjectConfig& o) const {
    const Section s(
        source_, n, "object",
        {"builtin", "mesh", "point_cloud", "scale", "offset", "center_in_region", "max_points"});
    std::vector<std::string> given;
    for (const char* k : {"builtin", "mesh", "point_cloud"}) {
      if (s.find(k) != nullptr) given.emplace_back(k);
    }
    if (given.size() > 1) {
      std::string list;
      for (const auto& g : given) list += (list.empty() ? "" : " and ") + s.path(g);
      fail(source_, "object", render(n),
           "exactly one of object.builtin, object.mesh, object.point_cloud (got " + list + ")");
    }
    if (const auto* v = s.find("builtin")) {
      const std::string name = text(*v, s.path("builtin"));
      if (name != "paper-standin") fail(source_, s.path("builtin"), name, "paper-standin");
      o.kind = ObjectKind::kBuiltin;
      o.builtin = name;
    }
    if (const auto* v = s.find("mesh")) {
      o.kind = ObjectKind::kMesh;
      o.file = existing_file(*v, s.path("mesh"), "mesh", {".off", ".obj", ".ply", ".stl"});
    }
    if (const auto* v = s.find("point_cloud")) {
      o.kind = ObjectKind::kPointCloud;
      o.file = existing_file(*v, s.path("point_cloud"), "point cloud", {".xyz", ".ply"});
    }
    real(s, "scale", kPositive, o.scale);
    if (const auto* v = s.find("offset")) o.offset = vec3(*v, s.path("offset"));
    boolean(s, "center_in_region", o.center_in_region);
    if (const auto* v = s.find("max_points")) {
      o.max_points = integer<std::size_t>(*v, s.path("max_points"), kMinMaxPoints, kMaxMaxPoints);
    }
  }

  void parse_uavs(const YAML::Node* n, ScenarioConfig& c) const {
    const YAML::Node* count = nullptr;
    const YAML::Node* start = nullptr;
    const YAML::Node* random = nullptr;
    std::optional<Section> s;
    if (n != nullptr) {
      s.emplace(source_, *n, "uavs",
                std::initializer_list<std::string_view>{"count", "start", "random"});
      count = s->find("count");
      start = s->find("start");
      random = s->find("random");
    }
    if (start != nullptr && random != nullptr) {
      fail(source_, "uavs", render(*n), "either uavs.start or uavs.random, not both");
    }
    if (start != nullptr) {
      if (!start->IsSequence() || start->size() < 1 || start->size() > kMaxUavs) {
        fail(source_, "uavs.start", render(*start),
             "a list of 1 to " + std::to_string(kMaxUavs) + " points [x, y, z]");
      }
      c.start.positions.clear();
      for (std::size_t i = 0; i < start->size(); ++i) {
        c.start.positions.push_back(vec3((*start)[i], index_key("uavs.start", i)));
      }
      c.uav_count = static_cast<int>(c.start.positions.size());
    }
    if (random != nullptr) {
      const Section r(source_, *random, "uavs.random", {"seed", "box", "min_separation"});
      c.start.random = true;
      c.start.positions.clear();
      if (const auto* v = r.find("seed")) {
        c.start.seed = integer<std::uint64_t>(*v, r.path("seed"), 0,
                                              std::numeric_limits<std::uint64_t>::max());
      }
      if (const auto* v = r.find("box"))
        c.start.random_box = box(*v, r.path("box"), "a box", c.start.random_box);
      real(r, "min_separation", kNonNegative, c.start.min_separation);
      if (!c.region.contains(c.start.random_box.lo) || !c.region.contains(c.start.random_box.hi)) {
        fail(source_, r.path("box"), fmt(c.start.random_box),
             "a box inside region Q " + fmt(c.region));
      }
    }
    if (count != nullptr) {
      const int v = integer<int>(*count, "uavs.count", 1, kMaxUavs);
      if (start != nullptr && v != c.uav_count) {
        fail(source_, "uavs.count", count->Scalar(),
             std::to_string(c.uav_count) + " (the number of points in uavs.start)");
      }
      if (start == nullptr && random == nullptr && v != c.uav_count) {
        fail(source_, "uavs.count", count->Scalar(),
             std::to_string(c.uav_count) +
                 " (the number of default start positions); for another count give uavs.start "
                 "or uavs.random");
      }
      c.uav_count = v;
    }
    if (!c.start.random) {
      for (std::size_t i = 0; i < c.start.positions.size(); ++i) {
        if (!c.region.contains(c.start.positions[i])) {
          fail(source_, index_key("uavs.start", i), fmt(c.start.positions[i]),
               "a point inside region Q " + fmt(c.region));
        }
      }
    }
  }

  std::string source_;
  fs::path base_dir_;
};

/// Quoted YAML string (double quotes, backslash escapes).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

/// One "key: value   # comment" line, comments aligned.
void line(std::ostringstream& os, const std::string& text, const std::string& comment = {}) {
  os << text;
  if (!comment.empty()) {
    constexpr std::size_t kColumn = 40;
    os << std::string(text.size() < kColumn ? kColumn - text.size() : 1, ' ') << "# " << comment;
  }
  os << '\n';
}

std::string yes_no(bool b) { return b ? "true" : "false"; }

}  // namespace

const char* to_string(LawVariant v) {
  switch (v) {
    case LawVariant::kPaperLiteral:
      return "paper-literal";
    case LawVariant::kPaperNormalised:
      return "paper-normalised";
    case LawVariant::kComplete:
      return "complete";
    case LawVariant::kGreedy:
      return "greedy";
    case LawVariant::kCentralisedTour:
      return "centralised-tour";
  }
  return "unknown";
}

const char* to_string(InspectionRule r) {
  switch (r) {
    case InspectionRule::kPaperHalfSquare:
      return "paper-half-square";
    case InspectionRule::kRadius:
      return "radius";
  }
  return "unknown";
}

ScenarioConfig default_scenario() {
  ScenarioConfig c;
  c.start.positions.assign(kPaperStarts.begin(), kPaperStarts.end());
  c.uav_count = static_cast<int>(c.start.positions.size());
  return c;
}

std::string to_yaml(const ScenarioConfig& c) {
  std::ostringstream os;
  line(os, "# uavinspect scenario. Schema: docs/config.md. Units: metres, seconds.");
  line(os, "region:", "Q, an axis-aligned box [m] (Section VI-A)");
  line(os, "  min: " + fmt(c.region.lo));
  line(os, "  max: " + fmt(c.region.hi));
  line(os, "object:", "exactly one of builtin / mesh / point_cloud");
  switch (c.object.kind) {
    case ObjectKind::kBuiltin:
      line(os, "  builtin: " + c.object.builtin, "156 x 78 x 26 m box, 132 targets");
      line(os, "  # mesh: path/to/file.obj", "OFF/OBJ/PLY/STL, relative to this file");
      line(os, "  # point_cloud: path/to/file.xyz", "XYZ or PLY");
      break;
    case ObjectKind::kMesh:
      line(os, "  mesh: " + quoted(c.object.file.string()),
           "OFF/OBJ/PLY/STL, relative to this file");
      break;
    case ObjectKind::kPointCloud:
      line(os, "  point_cloud: " + quoted(c.object.file.string()),
           "XYZ or PLY, relative to this file");
      break;
  }
  line(os, "  scale: " + fmt_real(c.object.scale), "> 0, about the origin");
  line(os, "  offset: " + fmt(c.object.offset), "[m], added after scale and centring");
  line(os, "  center_in_region: " + yes_no(c.object.center_in_region),
       "x-y centre to Q's centre, base on Q's floor");
  line(os, "  max_points: " + std::to_string(c.object.max_points),
       "point clouds: subsample beyond this");
  line(os, "targets:");
  line(os, "  projection_offset: " + fmt_real(c.projection_offset),
       "[m] qbar = q + offset n (Sec. V-B)");
  line(os, "density:", "eq. (12)");
  line(os, "  alpha: " + fmt_real(c.alpha), "> 0");
  line(os, "  beta: " + fmt_real(c.beta), "> 0 [1/m^2]");
  line(os, "  exclude_object: " + yes_no(c.exclude_object_from_density),
       "integrate over Q - W (7c)");
  line(os, "inspection:", "eq. (13)");
  line(os, std::string("  rule: ") + to_string(c.inspection_rule), "radius | paper-half-square");
  line(os, "  r: " + fmt_real(c.inspection_r), "> 0 [m] (radius) or [m^2] (paper-half-square)");
  line(os, "control:", "eqs. (15), (18)-(20)");
  line(os, std::string("  law: ") + to_string(c.law),
       "paper-literal | paper-normalised | complete | greedy | centralised-tour");
  line(os, "  kp: " + fmt_real(c.kp), "> 0");
  line(os, "  kd: " + fmt_real(c.kd), "> 0");
  line(os, "  mu_o: " + fmt_real(c.mu_o), ">= 0, eq. (19)");
  line(os, "  d_o: " + fmt_real(c.d_o), "> 0 [m], eqs. (19)-(20)");
  line(os, "limits:");
  line(os, "  v_max: " + fmt_real(c.v_max), "> 0 [m/s]");
  line(os, "  a_max: " + fmt_real(c.a_max), "> 0 [m/s^2]");
  line(os, "  clearance_margin: " + fmt_real(c.clearance_margin),
       ">= 0 [m] to the object's surface");
  line(os, "  separation: " + fmt_real(c.separation), ">= 0 [m] between two UAVs");
  line(os, "complete:", "complete law and its baselines");
  line(os, "  stall_speed: " + fmt_real(c.stall_speed), "> 0 [m/s] stuck: slower than this");
  line(os, "  stall_time: " + fmt_real(c.stall_time), "> 0 [s] ... without progress this long");
  line(os, "  plan_buffer: " + fmt_real(c.plan_buffer), ">= 0 [m] paths: margin + this");
  line(os, "  guard_buffer: " + fmt_real(c.guard_buffer), ">= 0 [m] safety filter floor");
  line(os, "  brake_fraction: " + fmt_real(c.brake_fraction), "(0, 1] of a_max for braking");
  line(os, "  claim_weight: " + fmt_real(c.claim_weight), "[0, 10] empty-cell goal choice");
  line(os, "  replan_period: " + fmt_real(c.replan_period), "> 0 [s]");
  line(os, "uavs:");
  line(os, "  count: " + std::to_string(c.uav_count), "1 to 256");
  if (c.start.random) {
    line(os, "  random:");
    line(os, "    seed: " + std::to_string(c.start.seed), "std::mt19937_64 seed");
    line(os, "    box: " + fmt(c.start.random_box), "[m], inside Q");
    line(os, "    min_separation: " + fmt_real(c.start.min_separation), ">= 0 [m]");
  } else {
    line(os, "  start:", "[m] inside Q, outside W (Section VI-B)");
    for (const Vec3& p : c.start.positions) line(os, "    - " + fmt(p));
    line(os,
         "  # random: {seed: 1, box: {min: [0, 0, 0], max: [50, 40, 20]}, min_separation: 2.0}");
  }
  line(os, "simulation:");
  line(os, "  dt: " + fmt_real(c.dt), "(0, 1] [s]");
  line(os, "  time_limit: " + fmt_real(c.time_limit), "> 0 [s] simulated");
  return os.str();
}

std::string default_config_yaml() { return to_yaml(default_scenario()); }

ScenarioConfig parse_config(const std::string& yaml_text, const std::string& source,
                            const std::filesystem::path& base_dir) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(yaml_text);
  } catch (const YAML::ParserException& e) {
    // Quote the offending line so the user sees what the parser saw.
    std::istringstream lines(yaml_text);
    std::string text;
    for (int i = 0; i <= e.mark.line && std::getline(lines, text); ++i) {
    }
    throw InputError(source + ": line " + std::to_string(e.mark.line + 1) + ", column " +
                     std::to_string(e.mark.column + 1) + ": value '" + text +
                     "': expected valid YAML (" + e.msg + ")");
  } catch (const YAML::Exception& e) {
    throw InputError(source + ": value '': expected valid YAML (" + e.what() + ")");
  }
  if (docs.size() != 1) {
    fail(source, "(top level)", std::to_string(docs.size()) + " YAML documents",
         "exactly one YAML document");
  }
  return Parser(source, base_dir).parse(docs.front());
}

ScenarioConfig load_config(const std::filesystem::path& file) {
  std::error_code ec;
  std::ifstream in(file);
  if (!fs::is_regular_file(file, ec) || !in) {
    throw InputError(file.string() + ": value '" + file.string() +
                     "': expected an existing, readable YAML config file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), file.string(), file.parent_path());
}

SurfaceMesh load_object(const ScenarioConfig& config, MeshReport* report) {
  const ObjectConfig& o = config.object;
  SurfaceMesh mesh;
  std::string key;
  switch (o.kind) {
    case ObjectKind::kBuiltin:
      key = "object.builtin";
      if (o.builtin != "paper-standin") fail(config.source, key, o.builtin, "paper-standin");
      try {
        mesh = make_paper_standin(config.region);
      } catch (const InputError& e) {
        fail(config.source, key, o.builtin,
             std::string("a region that can hold the built-in object: ") + e.what());
      }
      if (report != nullptr) {
        *report = MeshReport{};
        report->source = "builtin: " + o.builtin;
        report->input_vertices = mesh.vertices.size();
        report->input_faces = mesh.faces.size();
        report->closed = mesh.is_closed();
      }
      break;
    case ObjectKind::kMesh:
      key = "object.mesh";
      try {
        mesh = load_mesh(o.file, report);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a readable triangle mesh: ") + e.what());
      }
      break;
    case ObjectKind::kPointCloud: {
      key = "object.point_cloud";
      std::vector<Vec3> points;
      try {
        points = load_point_cloud(o.file);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a readable point cloud: ") + e.what());
      }
      ReconstructionOptions options;
      options.max_points = o.max_points;
      try {
        mesh = reconstruct_surface(points, options, report);
      } catch (const InputError& e) {
        fail(config.source, key, o.file.string(),
             std::string("a point cloud that can be reconstructed into a surface: ") + e.what());
      }
      break;
    }
  }
  const std::string value = o.kind == ObjectKind::kBuiltin ? o.builtin : o.file.string();
  if (mesh.vertices.empty() || mesh.faces.empty()) {
    fail(config.source, key, value, "an object with at least one triangle");
  }
  for (Vec3& v : mesh.vertices) v *= o.scale;
  if (o.center_in_region) {
    const Box bb = mesh.bounding_box();
    const Vec3 shift{config.region.center().x() - bb.center().x(),
                     config.region.center().y() - bb.center().y(),
                     config.region.lo.z() - bb.lo.z()};
    for (Vec3& v : mesh.vertices) v += shift;
  }
  for (Vec3& v : mesh.vertices) v += o.offset;
  const Box bb = mesh.bounding_box();
  const double tol = 1e-9 * (1.0 + config.region.diameter());
  if (!config.region.contains(bb.lo, tol) || !config.region.contains(bb.hi, tol)) {
    fail(config.source, "object.scale/object.offset",
         "scale " + fmt(o.scale) + ", offset " + fmt(o.offset) + ", center_in_region " +
             yes_no(o.center_in_region),
         "the object's bounding box " + fmt(bb) + " to lie inside region Q " + fmt(config.region));
  }
  return mesh;
}

std::vector<Vec3> resolve_start_positions(const ScenarioConfig& config,
                                          const SurfaceDistance& surface) {
  const StartConfig& st = config.start;
  const std::string& src = config.source;
  if (config.uav_count < 1 || config.uav_count > kMaxUavs) {
    fail(src, "uavs.count", std::to_string(config.uav_count),
         "an integer in [1, " + std::to_string(kMaxUavs) + "]");
  }
  const auto n = static_cast<std::size_t>(config.uav_count);
  if (!st.random) {
    if (st.positions.size() != n) {
      fail(src, "uavs.count", std::to_string(config.uav_count),
           std::to_string(st.positions.size()) + " (the number of points in uavs.start)");
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = st.positions[i];
      const std::string key = index_key("uavs.start", i);
      if (!config.region.contains(p))
        fail(src, key, fmt(p), "a point inside region Q " + fmt(config.region));
      if (surface.inside(p))
        fail(src, key, fmt(p), "a point outside the object (it is inside the solid)");
      const double d = surface.distance(p);
      if (d < config.clearance_margin) {
        fail(src, key, fmt(p),
             "a point at least " + fmt(config.clearance_margin) +
                 " m from the object's surface (limits.clearance_margin); it is " + fmt(d) +
                 " m away");
      }
      for (std::size_t j = 0; j < i; ++j) {
        const double dij = (p - st.positions[j]).norm();
        if (dij < st.min_separation) {
          fail(src, key, fmt(p),
               "a point at least " + fmt(st.min_separation) + " m from " +
                   index_key("uavs.start", j) + " " + fmt(st.positions[j]) + "; it is " + fmt(dij) +
                   " m away");
        }
      }
    }
    return st.positions;
  }

  // Seeded rejection sampling in random_box (within Q). The uniform variate is built from the top
  // 53 bits of each 64-bit draw, so the sequence is the same on every platform; x, y, z are drawn
  // in that order.
  Box box;
  box.lo = st.random_box.lo.cwiseMax(config.region.lo);
  box.hi = st.random_box.hi.cwiseMin(config.region.hi);
  std::mt19937_64 rng(st.seed);
  const auto uniform = [&rng]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double surface_min = std::max(config.clearance_margin, st.min_separation);
  std::vector<Vec3> out;
  out.reserve(n);
  const long max_attempts = static_cast<long>(kRandomAttemptsPerUav) * static_cast<long>(n);
  long attempts = 0;
  while (out.size() < n && attempts < max_attempts) {
    ++attempts;
    Vec3 p;
    for (Eigen::Index k = 0; k < 3; ++k) p[k] = box.lo[k] + uniform() * (box.hi[k] - box.lo[k]);
    const bool crowded = std::any_of(
        out.begin(), out.end(), [&](const Vec3& q) { return (p - q).norm() < st.min_separation; });
    if (crowded || surface.distance(p) < surface_min || surface.inside(p)) continue;
    out.push_back(p);
  }
  if (out.size() < n) {
    fail(src, "uavs.random",
         "{seed: " + std::to_string(st.seed) + ", box: " + fmt(st.random_box) +
             ", min_separation: " + fmt(st.min_separation) + "}",
         "a box with room for " + std::to_string(n) + " UAVs at least " + fmt(st.min_separation) +
             " m apart and " + fmt(surface_min) + " m from the object; placed " +
             std::to_string(out.size()) + " in " + std::to_string(attempts) + " attempts");
  }
  return out;
}

}  // namespace uavinspect
