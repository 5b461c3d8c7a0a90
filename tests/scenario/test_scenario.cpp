// Tests of building a scenario from its config: the object W (built-in, mesh, point cloud;
// scale, offset, centring) and the start positions, with exact error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {
namespace {

using test::error_of;
using test::expect_vec_eq;
using test::write_file;
namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
  return test::scratch_dir("test_scenario_files", name);
}

ScenarioConfig parse(const std::string& yaml, const fs::path& base = {}) {
  return parse_config(yaml, "test.yaml", base);
}

// ---- the object W ------------------------------------------------------------------------------

void expect_box_near(const Box& b, const Vec3& lo, const Vec3& hi, double tol) {
  for (Eigen::Index k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.lo[k], lo[k], tol) << "min[" << k << "]";
    EXPECT_NEAR(b.hi[k], hi[k], tol) << "max[" << k << "]";
  }
}

/// The unit cube [0, 1]^3, 12 outward triangles, as OFF text.
const char* const kUnitCubeOff =
    "OFF\n8 12 0\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
    "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";

TEST(ScenarioObject, BuiltinStandInIsCentredOnQsFloor) {
  // 156 x 78 x 26 m centred in x-y in the 180 x 180 x 40 m region, standing on z = 0.
  const SurfaceMesh m = load_object(default_scenario());
  EXPECT_EQ(m.vertices.size(), 52u);
  EXPECT_EQ(m.faces.size(), 80u);
  expect_box_near(m.bounding_box(), {12, 51, 0}, {168, 129, 26}, 1e-12);
}

TEST(ScenarioObject, ScaleIsAboutTheOriginThenCentringThenOffset) {
  const SurfaceMesh a = load_object(parse("object: {scale: 0.5}"));
  expect_box_near(a.bounding_box(), {6, 25.5, 0}, {84, 64.5, 13}, 1e-12);
  const SurfaceMesh b =
      load_object(parse("object: {scale: 0.5, center_in_region: true, offset: [0, 0, 5]}"));
  expect_box_near(b.bounding_box(), {51, 70.5, 5}, {129, 109.5, 18}, 1e-12);
  const SurfaceMesh c = load_object(parse("object: {offset: [-12, 51, 14]}"));
  expect_box_near(c.bounding_box(), {0, 102, 14}, {156, 180, 40}, 1e-12);
}

TEST(ScenarioObject, ObjectOutsideQIsRefusedNamingScaleAndOffset) {
  EXPECT_EQ(error_of([] { load_object(parse("object: {scale: 2}")); }),
            "test.yaml: object.scale/object.offset: value 'scale 2, offset [0, 0, 0], "
            "center_in_region false': expected the object's bounding box {min: [24, 102, 0], max: "
            "[336, 258, 52]} to lie inside region Q {min: [0, 0, 0], max: [180, 180, 40]}");
  EXPECT_EQ(error_of([] { load_object(parse("object: {offset: [0, 0, 20]}")); }),
            "test.yaml: object.scale/object.offset: value 'scale 1, offset [0, 0, 20], "
            "center_in_region false': expected the object's bounding box {min: [12, 51, 20], max: "
            "[168, 129, 46]} to lie inside region Q {min: [0, 0, 0], max: [180, 180, 40]}");
}

TEST(ScenarioObject, RegionTooSmallForTheStandInNamesBuiltin) {
  const std::string msg = error_of([] { load_object(parse("region: {max: [150, 150, 40]}")); });
  const std::string prefix =
      "test.yaml: object.builtin: value 'paper-standin': expected a region that can hold the "
      "built-in object: ";
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << msg;
  EXPECT_GT(msg.size(), prefix.size()) << "the object library's message follows";
}

TEST(ScenarioObject, MeshFileIsScaledAndOffset) {
  const fs::path dir = scratch_dir("mesh_ok");
  write_file(dir / "cube.off", kUnitCubeOff);
  write_file(dir / "scene.yaml", "object: {mesh: cube.off, scale: 10, offset: [50, 50, 0]}\n");
  MeshReport report;
  const SurfaceMesh m = load_object(load_config(dir / "scene.yaml"), &report);
  expect_box_near(m.bounding_box(), {50, 50, 0}, {60, 60, 10}, 1e-12);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.signed_volume(), 1000.0, 1e-9);  // 10^3, outward
}

TEST(ScenarioObject, MalformedMeshIsReportedWithConfigFileAndKey) {
  const fs::path dir = scratch_dir("mesh_bad");
  write_file(dir / "bad.off", "OFF\n3 1 0\n0 0 0\n1 0\n");
  write_file(dir / "paper.yaml", "object: {mesh: bad.off}\n");
  const ScenarioConfig c = load_config(dir / "paper.yaml");
  const std::string msg = error_of([&] { load_object(c); });
  const std::string prefix = (dir / "paper.yaml").string() + ": object.mesh: value '" +
                             (dir / "bad.off").string() + "': expected a readable triangle mesh: ";
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << msg;
  // The object library's own message follows and names the mesh file.
  EXPECT_NE(msg.find((dir / "bad.off").string(), prefix.size()), std::string::npos) << msg;
}

TEST(ScenarioObject, PointCloudIsReconstructedAndCentred) {
  // 2000 points of a Fibonacci sphere of radius 10 m about the origin; centred in Q on its floor.
  const fs::path dir = scratch_dir("cloud");
  std::ostringstream xyz;
  xyz.precision(17);
  constexpr int kN = 2000;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kN; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kN, rho = std::sqrt(1.0 - z * z);
    xyz << 10 * rho * std::cos(golden * k) << ' ' << 10 * rho * std::sin(golden * k) << ' '
        << 10 * z << '\n';
  }
  write_file(dir / "sphere.xyz", xyz.str());
  write_file(dir / "scene.yaml", "object: {point_cloud: sphere.xyz, center_in_region: true}\n");
  const SurfaceMesh m = load_object(load_config(dir / "scene.yaml"));
  const Box bb = m.bounding_box();
  EXPECT_NEAR(bb.center().x(), 90.0, 1e-9);
  EXPECT_NEAR(bb.center().y(), 90.0, 1e-9);
  EXPECT_NEAR(bb.lo.z(), 0.0, 1e-12);
  // Extreme sample heights are 10 (1 - 1/2000) m from the centre; x-y extremes within 0.2 m.
  EXPECT_NEAR(bb.hi.z(), 20.0 * (1.0 - 1.0 / kN), 1e-9);
  EXPECT_NEAR(bb.size().x(), 20.0, 0.2);
  EXPECT_NEAR(bb.size().y(), 20.0, 0.2);
  // A triangulated sphere of 2000 vertices: area within 1 % of 4 pi r^2 (measured: 0.16 % less).
  EXPECT_NEAR(m.area(), 4 * std::numbers::pi * 100, 0.01 * 4 * std::numbers::pi * 100);
}

TEST(ScenarioObject, EmptyPointCloudIsReportedWithConfigFileAndKey) {
  const fs::path dir = scratch_dir("cloud_empty");
  write_file(dir / "empty.xyz", "");
  const ScenarioConfig c = parse("object: {point_cloud: empty.xyz}", dir);
  const std::string msg = error_of([&] { load_object(c); });
  const std::string prefix =
      "test.yaml: object.point_cloud: value '" + (dir / "empty.xyz").string() + "': expected a ";
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << msg;
}

// ---- start positions ---------------------------------------------------------------------------

class ScenarioStarts : public ::testing::Test {
 protected:
  ScenarioStarts() : standin_(make_paper_standin(Box{})), surface_(standin_) {}
  SurfaceMesh standin_;  ///< x in [12, 168], y in [51, 129], z in [0, 26]
  SurfaceDistance surface_;
};

TEST_F(ScenarioStarts, PaperStartsAreAccepted) {
  const std::vector<Vec3> p = resolve_start_positions(default_scenario(), surface_);
  ASSERT_EQ(p.size(), 5u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    expect_vec_eq(p[i], default_scenario().start.positions[i], "start " + std::to_string(i));
  }
}

TEST_F(ScenarioStarts, StartInsideTheSolidIsRefusedWithItsKey) {
  const ScenarioConfig c =
      parse("uavs: {start: [[10, 20, 15], [30, 9, 14], [90, 90, 10], [15, 30, 5]]}");
  EXPECT_EQ(error_of([&] { resolve_start_positions(c, surface_); }),
            "test.yaml: uavs.start[2]: value '[90, 90, 10]': expected a point outside the object "
            "(it is inside the solid)");
}

TEST_F(ScenarioStarts, StartTooCloseToTheSurfaceIsRefused) {
  // 2 m in front of the y = 51 wall, with a 3 m clearance margin.
  const ScenarioConfig c = parse("uavs: {start: [[10, 20, 15], [90, 49, 10]]}");
  const std::string msg = error_of([&] { resolve_start_positions(c, surface_); });
  const std::string prefix =
      "test.yaml: uavs.start[1]: value '[90, 49, 10]': expected a point at least 3 m from the "
      "object's surface (limits.clearance_margin); it is ";
  ASSERT_EQ(msg.substr(0, prefix.size()), prefix) << msg;
  EXPECT_NEAR(std::stod(msg.substr(prefix.size())), 2.0, 1e-9);
  // With the margin lowered below 2 m the same start is fine.
  EXPECT_EQ(
      resolve_start_positions(
          parse("limits: {clearance_margin: 1.5}\nuavs: {start: [[10, 20, 15], [90, 49, 10]]}"),
          surface_)
          .size(),
      2u);
}

TEST_F(ScenarioStarts, StartsTooCloseToEachOtherAreRefused) {
  const ScenarioConfig c = parse("uavs: {start: [[10, 20, 15], [30, 9, 14], [11, 20, 15]]}");
  EXPECT_EQ(error_of([&] { resolve_start_positions(c, surface_); }),
            "test.yaml: uavs.start[2]: value '[11, 20, 15]': expected a point at least 2 m from "
            "uavs.start[0] [10, 20, 15]; it is 1 m away");
}

TEST_F(ScenarioStarts, RandomPlacementIsReproducibleAndRespectsEveryConstraint) {
  const std::string yaml =
      "uavs: {count: 40, random: {seed: SEED, box: {min: [0, 0, 0], max: [180, 180, 40]}, "
      "min_separation: 5}}";
  auto with_seed = [&](const std::string& seed) {
    std::string y = yaml;
    y.replace(y.find("SEED"), 4, seed);
    return parse(y);
  };
  const ScenarioConfig c = with_seed("3");
  const std::vector<Vec3> a = resolve_start_positions(c, surface_);
  const std::vector<Vec3> b = resolve_start_positions(c, surface_);
  const std::vector<Vec3> other = resolve_start_positions(with_seed("4"), surface_);
  ASSERT_EQ(a.size(), 40u);
  ASSERT_EQ(other.size(), 40u);
  for (std::size_t i = 0; i < a.size(); ++i) expect_vec_eq(a[i], b[i], "same seed, same start");
  std::size_t moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) moved += (a[i] - other[i]).norm() > 1e-6 ? 1 : 0;
  EXPECT_EQ(moved, a.size()) << "another seed places every UAV elsewhere";
  for (const auto& starts : {a, other}) {
    for (std::size_t i = 0; i < starts.size(); ++i) {
      EXPECT_TRUE(c.region.contains(starts[i])) << i;
      EXPECT_FALSE(surface_.inside(starts[i])) << i;
      EXPECT_GE(surface_.distance(starts[i]), 5.0) << i << ": max(clearance 3, separation 5)";
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE((starts[i] - starts[j]).norm(), 5.0) << i << j;
    }
  }
}

TEST_F(ScenarioStarts, RandomDrawFollowsTheDocumentedConversion) {
  // The default box [0, 50] x [0, 40] x [0, 20] lies more than 10 m from the stand-in, so the
  // first candidate is always kept: it is lo + u (hi - lo), u = (rng() >> 11) 2^-53, x then y, z.
  const ScenarioConfig c = parse("uavs: {random: {seed: 12345}}");
  const std::vector<Vec3> p = resolve_start_positions(c, surface_);
  ASSERT_EQ(p.size(), 5u);
  std::mt19937_64 rng(12345);
  const Vec3 hi{50, 40, 20};
  for (Eigen::Index k = 0; k < 3; ++k) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    EXPECT_EQ(p[0][k], u * hi[k]) << k;
  }
}

TEST_F(ScenarioStarts, RandomPlacementWithoutRoomIsAnError) {
  // Any two points of a 1 m cube are less than sqrt(3) m apart: only one UAV fits.
  const ScenarioConfig c =
      parse("uavs: {random: {box: {min: [0, 0, 0], max: [1, 1, 1]}, min_separation: 2}}");
  EXPECT_EQ(error_of([&] { resolve_start_positions(c, surface_); }),
            "test.yaml: uavs.random: value '{seed: 1, box: {min: [0, 0, 0], max: [1, 1, 1]}, "
            "min_separation: 2}': expected a box with room for 5 UAVs at least 2 m apart and 3 m "
            "from the object; placed 1 in 50000 attempts");
}

}  // namespace
}  // namespace uavinspect
