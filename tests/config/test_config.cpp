// Tests of the scenario config: defaults (paper Section VI), strict parsing with exact error
// messages, the YAML writer.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "uavinspect/config/config.hpp"

namespace uavinspect {
namespace {

using test::error_of;
using test::expect_vec_eq;
using test::read_file;
using test::write_file;
namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
  return test::scratch_dir("test_config_files", name);
}

/// Field-by-field equality (exact; every value is a decimal that round-trips), `source` aside.
void expect_same(const ScenarioConfig& a, const ScenarioConfig& b) {
  expect_vec_eq(a.region.lo, b.region.lo, "region.min");
  expect_vec_eq(a.region.hi, b.region.hi, "region.max");
  EXPECT_EQ(a.object.kind, b.object.kind);
  EXPECT_EQ(a.object.builtin, b.object.builtin);
  EXPECT_EQ(a.object.file, b.object.file);
  EXPECT_EQ(a.object.scale, b.object.scale);
  expect_vec_eq(a.object.offset, b.object.offset, "object.offset");
  EXPECT_EQ(a.object.center_in_region, b.object.center_in_region);
  EXPECT_EQ(a.object.max_points, b.object.max_points);
  EXPECT_EQ(a.projection_offset, b.projection_offset);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.inspection_rule, b.inspection_rule);
  EXPECT_EQ(a.position_exchange, b.position_exchange);
  EXPECT_EQ(a.exchange_filter, b.exchange_filter);
  EXPECT_EQ(a.inspection_r, b.inspection_r);
  EXPECT_EQ(a.camera.d_min, b.camera.d_min);
  EXPECT_EQ(a.camera.d_max, b.camera.d_max);
  EXPECT_EQ(a.camera.max_incidence_deg, b.camera.max_incidence_deg);
  EXPECT_EQ(a.camera.fov_h_deg, b.camera.fov_h_deg);
  EXPECT_EQ(a.camera.fov_v_deg, b.camera.fov_v_deg);
  EXPECT_EQ(a.camera.occlusion_tolerance, b.camera.occlusion_tolerance);
  EXPECT_EQ(a.camera.gimbal_pitch_min_deg, b.camera.gimbal_pitch_min_deg);
  EXPECT_EQ(a.camera.gimbal_pitch_max_deg, b.camera.gimbal_pitch_max_deg);
  EXPECT_EQ(a.yaw_rate_max_deg, b.yaw_rate_max_deg);
  EXPECT_EQ(a.kp, b.kp);
  EXPECT_EQ(a.kd, b.kd);
  EXPECT_EQ(a.mu_o, b.mu_o);
  EXPECT_EQ(a.d_o, b.d_o);
  EXPECT_EQ(a.law, b.law);
  EXPECT_EQ(a.exclude_object_from_density, b.exclude_object_from_density);
  EXPECT_EQ(a.uav_count, b.uav_count);
  ASSERT_EQ(a.start.positions.size(), b.start.positions.size());
  for (std::size_t i = 0; i < a.start.positions.size(); ++i) {
    expect_vec_eq(a.start.positions[i], b.start.positions[i], "start " + std::to_string(i));
  }
  EXPECT_EQ(a.start.random, b.start.random);
  EXPECT_EQ(a.start.seed, b.start.seed);
  expect_vec_eq(a.start.random_box.lo, b.start.random_box.lo, "random box min");
  expect_vec_eq(a.start.random_box.hi, b.start.random_box.hi, "random box max");
  EXPECT_EQ(a.start.min_separation, b.start.min_separation);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_EQ(a.time_limit, b.time_limit);
  EXPECT_EQ(a.cost_period, b.cost_period);
  EXPECT_EQ(a.v_max, b.v_max);
  EXPECT_EQ(a.a_max, b.a_max);
  EXPECT_EQ(a.clearance_margin, b.clearance_margin);
  EXPECT_EQ(a.separation, b.separation);
  EXPECT_EQ(a.stall_speed, b.stall_speed);
  EXPECT_EQ(a.stall_time, b.stall_time);
}

ScenarioConfig parse(const std::string& yaml, const fs::path& base = {}) {
  return parse_config(yaml, "test.yaml", base);
}

// ---- defaults ----------------------------------------------------------------------------------

TEST(ConfigDefaults, AreThePapersSectionVI) {
  const ScenarioConfig c = default_scenario();
  expect_vec_eq(c.region.lo, {0, 0, 0}, "Q min");
  expect_vec_eq(c.region.hi, {180, 180, 40}, "Q max (180 x 180 x 40 m)");
  EXPECT_EQ(c.object.kind, ObjectKind::kBuiltin);
  EXPECT_EQ(c.object.builtin, "paper-standin");
  EXPECT_EQ(c.alpha, 1.0);
  EXPECT_EQ(c.beta, 0.0075);
  EXPECT_EQ(c.inspection_r, 10.0);
  EXPECT_EQ(c.kp, 0.32);
  EXPECT_EQ(c.kd, 0.86);
  EXPECT_EQ(c.mu_o, 1000.0);
  EXPECT_EQ(c.d_o, 12.0);
  EXPECT_EQ(c.uav_count, 5);
  EXPECT_FALSE(c.start.random);
  const std::vector<Vec3> paper = {
      {10, 20, 15}, {30, 9, 14}, {40, 17, 10}, {15, 30, 5}, {25, 20, 10}};
  ASSERT_EQ(c.start.positions.size(), paper.size());
  for (std::size_t i = 0; i < paper.size(); ++i)
    expect_vec_eq(c.start.positions[i], paper[i], "p_i^0");
}

TEST(ConfigDefaults, EmbeddedYamlParsesToDefaultScenario) {
  const ScenarioConfig parsed = parse_config(default_config_yaml(), "<built-in default>");
  expect_same(parsed, default_scenario());
  EXPECT_EQ(parsed.source, default_scenario().source);
}

TEST(ConfigDefaults, PaperFileIsTheEmbeddedDefault) {
  const fs::path file = fs::path(UAVINSPECT_SOURCE_DIR) / "config" / "paper-5.yaml";
  EXPECT_EQ(read_file(file), default_config_yaml());
  const ScenarioConfig c = load_config(file);
  expect_same(c, default_scenario());
  EXPECT_EQ(c.source, file.string());
}

TEST(ConfigDefaults, PartialConfigKeepsEveryOtherDefault) {
  const ScenarioConfig c = parse("control: {kp: 0.5}\n");
  ScenarioConfig expected = default_scenario();
  expected.kp = 0.5;
  expect_same(c, expected);
  EXPECT_EQ(c.source, "test.yaml");
}

TEST(ConfigDefaults, ToYamlRoundTripsEveryField) {
  const fs::path dir = scratch_dir("round_trip");
  write_file(dir / "cloud.xyz", "0 0 0\n");
  ScenarioConfig c = default_scenario();
  c.region = Box{{-10, -20, -1.5}, {100, 200, 60}};
  c.object.kind = ObjectKind::kPointCloud;
  c.object.file = dir / "cloud.xyz";
  c.object.scale = 2.5;
  c.object.offset = {1.25, -3, 0.1};
  c.object.center_in_region = true;
  c.object.max_points = 1234;
  c.projection_offset = 7.5;
  c.alpha = 2;
  c.beta = 0.01;
  c.inspection_rule = InspectionRule::kPaperHalfSquare;
  c.position_exchange = PositionExchange::kFlower;
  c.exchange_filter = ExchangeFilter::kBalls;
  c.inspection_r = 50;
  c.camera = CameraModel{2.5, 30, 45, 60, 40, 0.5, -20, 80};
  c.yaw_rate_max_deg = 90;
  c.kp = 0.1;
  c.kd = 0.2;
  c.mu_o = 0;
  c.d_o = 8;
  c.law = LawVariant::kComplete;
  c.exclude_object_from_density = true;
  c.uav_count = 12;
  c.start.positions.clear();
  c.start.random = true;
  c.start.seed = 18446744073709551615ULL;
  c.start.random_box = Box{{-5, -5, 0}, {20, 30, 10}};
  c.start.min_separation = 4.5;
  c.dt = 0.02;
  c.time_limit = 123.456;
  c.cost_period = 0.25;
  c.v_max = 5;
  c.a_max = 3;
  c.clearance_margin = 0;
  c.separation = 1.5;
  c.stall_speed = 0.25;
  c.stall_time = 7;
  expect_same(parse(to_yaml(c)), c);

  // The explicit-start branch too.
  ScenarioConfig d = default_scenario();
  d.start.positions = {{1, 2, 3}, {4.5, 6, 7}};
  d.uav_count = 2;
  expect_same(parse(to_yaml(d)), d);
}

TEST(ConfigDefaults, NamesOfLawsAndRules) {
  EXPECT_STREQ(to_string(LawVariant::kPaperLiteral), "paper-literal");
  EXPECT_STREQ(to_string(LawVariant::kPaperNormalised), "paper-normalised");
  EXPECT_STREQ(to_string(LawVariant::kComplete), "complete");
  EXPECT_STREQ(to_string(InspectionRule::kRadius), "radius");
  EXPECT_STREQ(to_string(InspectionRule::kPaperHalfSquare), "paper-half-square");
  EXPECT_EQ(parse("control: {law: paper-literal}").law, LawVariant::kPaperLiteral);
  EXPECT_EQ(parse("control: {law: complete}").law, LawVariant::kComplete);
  EXPECT_EQ(parse("inspection: {rule: paper-half-square}").inspection_rule,
            InspectionRule::kPaperHalfSquare);
  EXPECT_STREQ(to_string(InspectionRule::kCamera), "camera");
  EXPECT_EQ(parse("inspection: {rule: camera}").inspection_rule, InspectionRule::kCamera);
  EXPECT_STREQ(to_string(PositionExchange::kAdaptiveRadius), "adaptive-radius");
  EXPECT_STREQ(to_string(PositionExchange::kFlower), "flower");
  EXPECT_EQ(default_scenario().position_exchange, PositionExchange::kAdaptiveRadius);
  EXPECT_EQ(parse("exchange: {positions: flower}").position_exchange, PositionExchange::kFlower);
  EXPECT_EQ(parse("exchange: {positions: adaptive-radius}").position_exchange,
            PositionExchange::kAdaptiveRadius);
  EXPECT_STREQ(to_string(ExchangeFilter::kBox), "box");
  EXPECT_STREQ(to_string(ExchangeFilter::kBalls), "balls");
  EXPECT_EQ(default_scenario().exchange_filter, ExchangeFilter::kBox);
  EXPECT_EQ(parse("exchange: {filter: balls}").exchange_filter, ExchangeFilter::kBalls);
}

TEST(ConfigParse, StartCountAndRandom) {
  const ScenarioConfig a = parse("uavs: {start: [[1, 2, 3], [4, 5, 6], [7, 8, 9]]}");
  EXPECT_EQ(a.uav_count, 3);
  ASSERT_EQ(a.start.positions.size(), 3u);
  expect_vec_eq(a.start.positions[2], {7, 8, 9}, "start[2]");
  EXPECT_EQ(parse("uavs: {count: 2, start: [[1, 2, 3], [4, 5, 6]]}").uav_count, 2);
  EXPECT_EQ(parse("uavs: {count: 5}").uav_count, 5);
  const ScenarioConfig r = parse("uavs: {count: 9, random: {seed: 42, min_separation: 3}}");
  EXPECT_EQ(r.uav_count, 9);
  EXPECT_TRUE(r.start.random);
  EXPECT_TRUE(r.start.positions.empty());
  EXPECT_EQ(r.start.seed, 42u);
  EXPECT_EQ(r.start.min_separation, 3.0);
  expect_vec_eq(r.start.random_box.hi, {50, 40, 20}, "default random box");
  EXPECT_EQ(parse("uavs: {random: {}}").uav_count, 5);
}

TEST(ConfigParse, RelativeFilesResolveAgainstTheConfigFolder) {
  const fs::path dir = scratch_dir("relative");
  write_file(dir / "model.OFF", "OFF\n");
  write_file(dir / "scene.yaml", "object: {mesh: model.OFF}\n");
  const ScenarioConfig c = load_config(dir / "scene.yaml");
  EXPECT_EQ(c.object.kind, ObjectKind::kMesh);
  EXPECT_EQ(c.object.file, dir / "model.OFF");
}

// ---- strict parsing: one case per rule, each asserting the whole message prefix ---------------

struct BadCase {
  std::string yaml;
  std::string key;
  std::string value;
  std::string expected;  ///< the start of the text after "expected "
};

class ConfigRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigRejects, WithFileKeyValueAndExpectation) {
  const BadCase& c = GetParam();
  // Relative files resolve against a folder that holds none of them (never created, so that
  // cases running in parallel processes share nothing).
  const fs::path dir = fs::path(UAVINSPECT_BINARY_DIR) / "test_config_files" / "rejects";
  const std::string msg = error_of([&] { parse(c.yaml, dir); });
  const std::string prefix =
      "test.yaml: " + c.key + ": value '" + c.value + "': expected " + c.expected;
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << "yaml: " << c.yaml << "\nmessage: " << msg;
}

const std::string kTop =
    "region, object, targets, density, inspection, control, limits, complete, exchange, uavs, "
    "simulation";
const std::string kQ = "{min: [0, 0, 0], max: [180, 180, 40]}";

INSTANTIATE_TEST_SUITE_P(
    Cases, ConfigRejects,
    ::testing::Values(
        // unknown keys, at every level
        BadCase{"regoin: {}", "regoin", "{}", "a known key (one of " + kTop + ")"},
        BadCase{"exchange: {positions: all}", "exchange.positions", "all",
                "one of adaptive-radius, flower"},
        BadCase{"exchange: {radius: 3}", "exchange.radius", "3",
                "a known key of exchange (one of positions, filter)"},
        BadCase{"exchange: {filter: sphere}", "exchange.filter", "sphere", "one of box, balls"},
        // the camera rule's camera
        BadCase{"inspection: {rule: eye}", "inspection.rule", "eye",
                "one of radius, paper-half-square, camera"},
        BadCase{"inspection: {camera: {d_max: 0.5}}", "inspection.camera.d_max", "0.5",
                "a number > inspection.camera.d_min"},
        BadCase{"inspection: {camera: {max_incidence_deg: 95}}",
                "inspection.camera.max_incidence_deg", "95", "a number in (0, 90]"},
        BadCase{"inspection: {camera: {fov_h_deg: 180}}", "inspection.camera.fov_h_deg", "180",
                "a number in (0, 180)"},
        BadCase{"inspection: {camera: {gimbal_pitch_min_deg: 10, gimbal_pitch_max_deg: 5}}",
                "inspection.camera.gimbal_pitch_max_deg", "5",
                "a number >= inspection.camera.gimbal_pitch_min_deg"},
        BadCase{"inspection: {camera: {zoom: 2}}", "inspection.camera.zoom", "2",
                "a known key of inspection.camera (one of d_min, d_max,"},
        BadCase{"limits: {yaw_rate_max: 0}", "limits.yaw_rate_max", "0", "a number in (0, 3600]"},
        BadCase{"control: {kq: 1}", "control.kq", "1",
                "a known key of control (one of law, kp, kd, mu_o, d_o)"},
        BadCase{"uavs: {random: {sed: 3}}", "uavs.random.sed", "3",
                "a known key of uavs.random (one of seed, box, min_separation)"},
        BadCase{"uavs: {random: {box: {mn: [0, 0, 0]}}}", "uavs.random.box.mn", "[0, 0, 0]",
                "a known key of uavs.random.box (one of min, max)"},
        BadCase{"control: {kp: 1}\ncontrol: {kd: 1}", "control", "{kd: 1}", "the key only once"},
        // wrong shapes and types
        BadCase{"- 1\n- 2", "(top level)", "[1, 2]", "a map with the keys " + kTop},
        BadCase{"control: 5", "control", "5", "a map with the keys law, kp, kd, mu_o, d_o"},
        BadCase{"density: {alpha: abc}", "density.alpha", "abc", "a number > 0"},
        BadCase{"density: {beta: \"0.1\"}", "density.beta", "0.1",
                "a number > 0, not a quoted string"},
        BadCase{"uavs: {count: '5'}", "uavs.count", "5",
                "an integer in [1, 256], not a quoted string"},
        BadCase{"density: {alpha: [1]}", "density.alpha", "[1]", "a number > 0"},
        BadCase{"control: {kp: .inf}", "control.kp", ".inf", "a number > 0"},
        BadCase{"control: {kd: 1.5x}", "control.kd", "1.5x", "a number > 0"},
        BadCase{"object: {scale: }", "object.scale", "null", "a number > 0"},
        BadCase{"region: {min: [0, 0]}", "region.min", "[0, 0]", "a list of 3 numbers [x, y, z]"},
        BadCase{"region: {max: {x: 1}}", "region.max", "{x: 1}", "a list of 3 numbers [x, y, z]"},
        BadCase{"object: {offset: [0, zero, 0]}", "object.offset[1]", "zero", "a finite number"},
        BadCase{"uavs: {start: {a: 1}}", "uavs.start", "{a: 1}",
                "a list of 1 to 256 points [x, y, z]"},
        BadCase{"uavs: {start: []}", "uavs.start", "[]", "a list of 1 to 256 points [x, y, z]"},
        BadCase{"uavs: {start: [[1, 2, 3], [1, 2]]}", "uavs.start[1]", "[1, 2]",
                "a list of 3 numbers [x, y, z]"},
        BadCase{"uavs: {start: [[1, 2, 3], [1, x, 3]]}", "uavs.start[1][1]", "x",
                "a finite number"},
        BadCase{"density: {exclude_object: yes}", "density.exclude_object", "yes", "true or false"},
        BadCase{"object: {center_in_region: \"true\"}", "object.center_in_region", "true",
                "true or false, not a quoted string"},
        BadCase{"object: {builtin: [a]}", "object.builtin", "[a]", "a non-empty string"},
        // out of range
        BadCase{"density: {alpha: 0}", "density.alpha", "0", "a number > 0"},
        BadCase{"density: {beta: -0.0075}", "density.beta", "-0.0075", "a number > 0"},
        BadCase{"inspection: {r: 0}", "inspection.r", "0", "a number > 0"},
        BadCase{"control: {kp: -0.32}", "control.kp", "-0.32", "a number > 0"},
        BadCase{"control: {kd: 0}", "control.kd", "0", "a number > 0"},
        BadCase{"control: {mu_o: -1}", "control.mu_o", "-1", "a number >= 0"},
        BadCase{"control: {d_o: 0}", "control.d_o", "0", "a number > 0"},
        BadCase{"targets: {projection_offset: -1}", "targets.projection_offset", "-1",
                "a number >= 0"},
        BadCase{"limits: {v_max: 0}", "limits.v_max", "0", "a number > 0"},
        BadCase{"limits: {a_max: -10}", "limits.a_max", "-10", "a number > 0"},
        BadCase{"limits: {clearance_margin: -3}", "limits.clearance_margin", "-3", "a number >= 0"},
        BadCase{"limits: {separation: -0.1}", "limits.separation", "-0.1", "a number >= 0"},
        BadCase{"complete: {stall_speed: 0}", "complete.stall_speed", "0", "a number > 0"},
        BadCase{"complete: {stall_time: -2}", "complete.stall_time", "-2", "a number > 0"},
        BadCase{"simulation: {dt: 0}", "simulation.dt", "0", "a number in [0.001, 1]"},
        BadCase{"simulation: {dt: 1.5}", "simulation.dt", "1.5", "a number in [0.001, 1]"},
        BadCase{"simulation: {dt: 1e-9}", "simulation.dt", "1e-9", "a number in [0.001, 1]"},
        BadCase{"simulation: {cost_period: 0}", "simulation.cost_period", "0",
                "a number in (0, 86400]"},
        BadCase{"simulation: {time_limit: 0}", "simulation.time_limit", "0",
                "a number in (0, 86400]"},
        BadCase{"simulation: {time_limit: 1e308}", "simulation.time_limit", "1e308",
                "a number in (0, 86400]"},
        BadCase{"simulation: {dt: 0.001, time_limit: 10000.5}", "simulation.time_limit", "10000.5",
                "a number <= 10000 (at most 10000000 steps of simulation.dt = 0.001)"},
        BadCase{"simulation: {dt: 0.5, time_limit: 0.25}", "simulation.time_limit", "0.25",
                "a number >= simulation.dt (0.5)"},
        BadCase{"uavs: {count: 0}", "uavs.count", "0", "an integer in [1, 256]"},
        BadCase{"uavs: {count: 257}", "uavs.count", "257", "an integer in [1, 256]"},
        BadCase{"uavs: {count: 5.0}", "uavs.count", "5.0", "an integer in [1, 256]"},
        BadCase{"uavs: {random: {seed: -1}}", "uavs.random.seed", "-1",
                "an integer in [0, 18446744073709551615]"},
        BadCase{"object: {max_points: 0}", "object.max_points", "0",
                "an integer in [4, 100000000]"},
        BadCase{"object: {scale: 0}", "object.scale", "0", "a number > 0"},
        BadCase{"region: {min: [0, 0, 50]}", "region", "{min: [0, 0, 50], max: [180, 180, 40]}",
                "region Q with min < max in every coordinate"},
        BadCase{"uavs: {random: {box: {min: [0, 0, 0], max: [10, 0, 10]}}}", "uavs.random.box",
                "{min: [0, 0, 0], max: [10, 0, 10]}", "a box with min < max in every coordinate"},
        BadCase{"uavs: {random: {box: {max: [50, 40, 41]}}}", "uavs.random.box",
                "{min: [0, 0, 0], max: [50, 40, 41]}", "a box inside region Q " + kQ},
        BadCase{"uavs: {random: {min_separation: -2}}", "uavs.random.min_separation", "-2",
                "a number >= 0"},
        // names
        BadCase{"control: {law: paper}", "control.law", "paper",
                "one of paper-literal, paper-normalised, complete"},
        BadCase{"inspection: {rule: sphere}", "inspection.rule", "sphere",
                "one of radius, paper-half-square"},
        BadCase{"object: {builtin: castle}", "object.builtin", "castle", "paper-standin"},
        // cross-field
        BadCase{"object: {builtin: paper-standin, mesh: m.off}", "object",
                "{builtin: paper-standin, mesh: m.off}",
                "exactly one of object.builtin, object.mesh, object.point_cloud (got "
                "object.builtin and object.mesh)"},
        BadCase{"uavs: {count: 3}", "uavs.count", "3",
                "5 (the number of default start positions); for another count give uavs.start or "
                "uavs.random"},
        BadCase{"uavs: {count: 3, start: [[1, 2, 3], [4, 5, 6]]}", "uavs.count", "3",
                "2 (the number of points in uavs.start)"},
        BadCase{"uavs: {start: [[1, 2, 3]], random: {}}", "uavs",
                "{start: [[1, 2, 3]], random: {}}", "either uavs.start or uavs.random, not both"},
        BadCase{"uavs: {start: [[10, 20, 15], [200, 9, 14]]}", "uavs.start[1]", "[200, 9, 14]",
                "a point inside region Q " + kQ},
        BadCase{"region: {max: [100, 100, 10]}", "uavs.start[0]", "[10, 20, 15]",
                "a point inside region Q {min: [0, 0, 0], max: [100, 100, 10]}"},
        // files (checked at parse time)
        BadCase{"object: {mesh: model.txt}", "object.mesh", "model.txt",
                "a mesh file name ending in .off, .obj, .ply, .stl"},
        BadCase{"object: {point_cloud: cloud.off}", "object.point_cloud", "cloud.off",
                "a point cloud file name ending in .xyz, .ply"},
        BadCase{
            "object: {mesh: nothere.off}", "object.mesh", "nothere.off",
            "an existing, readable mesh file (looked for '" +
                (fs::path(UAVINSPECT_BINARY_DIR) / "test_config_files" / "rejects" / "nothere.off")
                    .string() +
                "')"},
        BadCase{"object: {point_cloud: nothere.xyz}", "object.point_cloud", "nothere.xyz",
                "an existing, readable point cloud file (looked for '"}));

TEST(ConfigParse, YamlSyntaxErrorNamesLineAndColumn) {
  const std::string msg =
      error_of([] { parse("density: {alpha: 1}\ncontrol: {kp: 0.3\nlimits: {}\n"); });
  // yaml-cpp reports the unterminated flow map where it notices it (line 3, column 7).
  EXPECT_EQ(msg.substr(0, 29), "test.yaml: line 3, column 7: ") << msg;
  EXPECT_NE(msg.find("value 'limits: {}': expected valid YAML ("), std::string::npos) << msg;
}

TEST(ConfigParse, EmptyOrMultiDocumentTextIsRejected) {
  EXPECT_EQ(error_of([] { parse(""); }),
            "test.yaml: (top level): value '0 YAML documents': expected exactly one YAML document");
  EXPECT_EQ(error_of([] { parse("a: 1\n---\nb: 2\n"); }),
            "test.yaml: (top level): value '2 YAML documents': expected exactly one YAML document");
}

TEST(ConfigLoad, MissingFileIsNamed) {
  const fs::path file = scratch_dir("missing") / "nope.yaml";
  EXPECT_EQ(error_of([&] { load_config(file); }),
            file.string() + ": value '" + file.string() +
                "': expected an existing, readable YAML config file");
}

}  // namespace
}  // namespace uavinspect
