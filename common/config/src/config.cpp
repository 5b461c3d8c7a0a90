// Scenario configuration: strict YAML parsing (yaml-cpp) and the paper's defaults (Section VI).
// Schema reference: docs/config.md. The writer is config_writer.cpp; building the object and
// placing the UAVs belong to the scenario component.
#include "uavinspect/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string_view>
#include <system_error>
#include <utility>

#include "uavinspect/config/text.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

using text::fail;
using text::fmt;
using text::index_key;

constexpr double kMinDt = 1e-3;            ///< [s] smallest simulation.dt
constexpr double kMaxTimeLimit = 86400.0;  ///< [s] largest simulation.time_limit: one day
constexpr double kMaxSteps = 1e7;          ///< largest time_limit / dt
constexpr std::size_t kMinMaxPoints = 4;
constexpr std::size_t kMaxMaxPoints = 100'000'000;

/// The start positions of Section VI-B [m].
const std::array<Vec3, 5> kPaperStarts = {Vec3{10, 20, 15}, Vec3{30, 9, 14}, Vec3{40, 17, 10},
                                          Vec3{15, 30, 5}, Vec3{25, 20, 10}};

/// The items of a sequence or map node, each as `item` renders it, between `open` and `close`.
template <typename Item>
std::string joined(const YAML::Node& n, const char* open, const char* close, Item item) {
  std::string s = open;
  bool first = true;
  for (const auto& child : n) {
    if (!first) s += ", ";
    s += item(child);
    first = false;
  }
  return s + close;
}

/// YAML text of a node, flow style, for messages (long values are shortened).
std::string render(const YAML::Node& n) {
  std::string s;
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      s = n.Scalar();
      break;
    case YAML::NodeType::Sequence:
      s = joined(n, "[", "]", [](const auto& child) { return render(child); });
      break;
    case YAML::NodeType::Map:
      s = joined(n, "{", "}",
                 [](const auto& kv) { return render(kv.first) + ": " + render(kv.second); });
      break;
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
                       "complete", "exchange", "uavs", "simulation"});
    // Q first: later checks (starts, random box) need it, whatever the order in the file.
    if (const auto* n = top.find("region")) c.region = box(*n, "region", "region Q", c.region);
    if (const auto* n = top.find("object")) parse_object(*n, c.object);
    if (const auto* n = top.find("targets")) parse_targets(*n, c);
    if (const auto* n = top.find("density")) parse_density(*n, c);
    if (const auto* n = top.find("inspection")) parse_inspection(*n, c);
    if (const auto* n = top.find("control")) parse_control(*n, c);
    if (const auto* n = top.find("limits")) parse_limits(*n, c);
    if (const auto* n = top.find("complete")) parse_complete(*n, c);
    if (const auto* n = top.find("exchange")) parse_exchange(*n, c);
    if (const auto* n = top.find("simulation")) parse_simulation(*n, c);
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
    const Section s(source_, n, "object",
                    {"builtin", "mesh", "point_cloud", "scale", "offset", "center_in_region",
                     "max_points", "rotate", "sensor_side", "reference_mesh"});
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
    parse_object_frame(s, o);
  }

  // object.rotate, object.sensor_side, object.reference_mesh.
  void parse_object_frame(const Section& s, ObjectConfig& o) const {
    if (const auto* v = s.find("rotate")) o.rotate = rotation(*v, s.path("rotate"));
    if (const auto* v = s.find("sensor_side")) {
      const std::string side = text(*v, s.path("sensor_side"));
      if (side != "any" && side != "above") {
        fail(source_, s.path("sensor_side"), side,
             "one of any, above (above: an airborne scan, seen from above)");
      }
      o.sensor_side = side == "above" ? SensorSide::kAbove : SensorSide::kAny;
    }
    if (const auto* v = s.find("reference_mesh")) {
      o.reference_mesh =
          existing_file(*v, s.path("reference_mesh"), "mesh", {".off", ".obj", ".ply", ".stl"});
    }
  }

  ObjectRotation rotation(const YAML::Node& n, const std::string& key) const {
    const Section r(source_, n, key, {"up", "axis", "angle_deg"});
    const auto* up = r.find("up");
    const auto* axis = r.find("axis");
    const auto* angle = r.find("angle_deg");
    const std::string forms =
        r.path("up") + " or " + r.path("axis") + " with " + r.path("angle_deg");
    ObjectRotation out;
    if (up != nullptr) {
      if (axis != nullptr || angle != nullptr)
        fail(source_, key, render(n), "either " + forms + ", not both");
      out.up = text(*up, r.path("up"));
      const std::array<std::string_view, 6> axes{"x", "-x", "y", "-y", "z", "-z"};
      if (std::find(axes.begin(), axes.end(), out.up) == axes.end()) {
        fail(source_, r.path("up"), out.up,
             "one of x, -x, y, -y, z, -z (the file's axis that points up)");
      }
      return out;
    }
    if (axis == nullptr || angle == nullptr) fail(source_, key, render(n), forms);
    out.axis = vec3(*axis, r.path("axis"));
    if (out.axis.squaredNorm() == 0.0) {
      fail(source_, r.path("axis"), render(*axis),
           "a rotation axis [x, y, z] other than [0, 0, 0]");
    }
    real(r, "angle_deg", kAny, out.angle_deg);
    return out;
  }

  void parse_targets(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "targets", {"projection_offset"});
    real(s, "projection_offset", kNonNegative, c.projection_offset);
  }

  void parse_density(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "density", {"alpha", "beta", "exclude_object"});
    real(s, "alpha", kPositive, c.alpha);  // eq. (12): alpha, beta > 0
    real(s, "beta", kPositive, c.beta);
    boolean(s, "exclude_object", c.exclude_object_from_density);
  }

  void parse_inspection(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "inspection", {"rule", "r", "camera"});
    choice(s, "rule",
           {InspectionRule::kRadius, InspectionRule::kPaperHalfSquare, InspectionRule::kCamera},
           c.inspection_rule);
    real(s, "r", kPositive, c.inspection_r);  // eq. (13)
    if (const auto* m = s.find("camera")) parse_camera(*m, c.camera);
  }

  void parse_camera(const YAML::Node& n, CameraModel& m) const {
    const std::string key = "inspection.camera";
    const Section s(source_, n, key,
                    {"d_min", "d_max", "max_incidence_deg", "fov_h_deg", "fov_v_deg",
                     "occlusion_tolerance", "gimbal_pitch_min_deg", "gimbal_pitch_max_deg"});
    real(s, "d_min", kNonNegative, m.d_min);
    real(s, "d_max", kPositive, m.d_max);
    real(s, "max_incidence_deg", Range{0.0, 90.0, true, false}, m.max_incidence_deg);
    real(s, "fov_h_deg", Range{0.0, 180.0, true, true}, m.fov_h_deg);
    real(s, "fov_v_deg", Range{0.0, 180.0, true, true}, m.fov_v_deg);
    real(s, "occlusion_tolerance", kNonNegative, m.occlusion_tolerance);
    real(s, "gimbal_pitch_min_deg", Range{-90.0, 90.0}, m.gimbal_pitch_min_deg);
    real(s, "gimbal_pitch_max_deg", Range{-90.0, 90.0}, m.gimbal_pitch_max_deg);
    if (m.d_max <= m.d_min) {
      fail(source_, key + ".d_max", fmt(m.d_max), "a number > inspection.camera.d_min");
    }
    if (m.gimbal_pitch_max_deg < m.gimbal_pitch_min_deg) {
      fail(source_, key + ".gimbal_pitch_max_deg", fmt(m.gimbal_pitch_max_deg),
           "a number >= inspection.camera.gimbal_pitch_min_deg");
    }
  }

  void parse_control(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "control", {"law", "kp", "kd", "mu_o", "d_o"});
    choice(s, "law",
           {LawVariant::kPaperLiteral, LawVariant::kPaperNormalised, LawVariant::kComplete,
            LawVariant::kGreedy, LawVariant::kCentralisedTour},
           c.law);
    real(s, "kp", kPositive, c.kp);  // eq. (15): k_p, k_d > 0
    real(s, "kd", kPositive, c.kd);
    real(s, "mu_o", kNonNegative, c.mu_o);  // eq. (19); 0 switches avoidance off
    real(s, "d_o", kPositive, c.d_o);
  }

  void parse_limits(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "limits",
                    {"v_max", "a_max", "clearance_margin", "separation", "yaw_rate_max"});
    real(s, "v_max", kPositive, c.v_max);
    real(s, "a_max", kPositive, c.a_max);
    real(s, "clearance_margin", kNonNegative, c.clearance_margin);
    real(s, "separation", kNonNegative, c.separation);
    real(s, "yaw_rate_max", Range{0.0, 3600.0, true, false}, c.yaw_rate_max_deg);
  }

  void parse_complete(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "complete",
                    {"stall_speed", "stall_time", "plan_buffer", "guard_buffer", "brake_fraction",
                     "claim_weight", "replan_period"});
    real(s, "stall_speed", kPositive, c.stall_speed);
    real(s, "stall_time", kPositive, c.stall_time);
    real(s, "plan_buffer", kNonNegative, c.plan_buffer);
    real(s, "guard_buffer", kNonNegative, c.guard_buffer);
    real(s, "brake_fraction", Range{0.0, 1.0, true, false}, c.brake_fraction);
    real(s, "claim_weight", Range{0.0, 10.0, false, false}, c.claim_weight);
    real(s, "replan_period", kPositive, c.replan_period);
  }

  void parse_exchange(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "exchange", {"positions", "filter"});
    choice(s, "positions", {PositionExchange::kAdaptiveRadius, PositionExchange::kFlower},
           c.position_exchange);
    choice(s, "filter", {ExchangeFilter::kBox, ExchangeFilter::kBalls}, c.exchange_filter);
  }

  /// A key naming one of `choices` as to_string() spells it; anything else fails with the list.
  template <class E>
  void choice(const Section& s, const char* key, std::initializer_list<E> choices, E& out) const {
    const auto* v = s.find(key);
    if (v == nullptr) return;
    const std::string name = text(*v, s.path(key));
    std::string names;
    for (const E e : choices) {
      if (name == to_string(e)) {
        out = e;
        return;
      }
      names += (names.empty() ? "" : ", ") + std::string(to_string(e));
    }
    fail(source_, s.path(key), name, "one of " + names);
  }

  void parse_simulation(const YAML::Node& n, ScenarioConfig& c) const {
    const Section s(source_, n, "simulation", {"dt", "time_limit", "cost_period"});
    // Bounds no physical run crosses: a step of 1 ms (the quadrotor model's substep; a control
    // step over a network is far coarser), a day of flight, and a step count whose series
    // fits in memory.
    real(s, "dt", Range{kMinDt, 1.0, false, false}, c.dt);
    real(s, "time_limit", Range{0.0, kMaxTimeLimit, true, false}, c.time_limit);
    if (c.time_limit < c.dt) {
      fail(source_, s.path("time_limit"), fmt(c.time_limit),
           "a number >= simulation.dt (" + fmt(c.dt) + ")");
    }
    if (c.time_limit / c.dt > kMaxSteps) {
      fail(source_, s.path("time_limit"), fmt(c.time_limit),
           "a number <= " + fmt(kMaxSteps * c.dt) + " (at most " +
               std::to_string(static_cast<long long>(kMaxSteps)) +
               " steps of simulation.dt = " + fmt(c.dt) + ")");
    }
    real(s, "cost_period", Range{0.0, kMaxTimeLimit, true, false}, c.cost_period);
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

}  // namespace

ScenarioConfig default_scenario() {
  ScenarioConfig c;
  c.start.positions.assign(kPaperStarts.begin(), kPaperStarts.end());
  c.uav_count = static_cast<int>(c.start.positions.size());
  return c;
}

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

}  // namespace uavinspect
