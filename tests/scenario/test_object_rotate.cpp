// object.rotate: the up-axis key and axis-angle rotations, checked against
// the rotations worked out by hand, the order rotate -> scale -> centring -> offset, and the
// FILE: KEY: value: expected messages of docs/config.md.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "test_support.hpp"
#include "uavinspect/scenario/scenario.hpp"

namespace uavinspect {
namespace {

using test::error_of;
using test::expect_vec_eq;
namespace fs = std::filesystem;

ScenarioConfig parse(const std::string& yaml, const fs::path& base = {}) {
  return parse_config(yaml, "test.yaml", base);
}

ObjectRotation up(const std::string& axis) {
  ObjectRotation r;
  r.up = axis;
  return r;
}

// Each up key turns its axis into +z exactly, by a proper rotation (orthonormal, det 1).
TEST(ObjectRotate, UpKeyTurnsThatAxisIntoPlusZExactly) {
  const std::vector<std::pair<std::string, Vec3>> axes = {
      {"x", Vec3::UnitX()},   {"-x", -Vec3::UnitX()}, {"y", Vec3::UnitY()},
      {"-y", -Vec3::UnitY()}, {"z", Vec3::UnitZ()},   {"-z", -Vec3::UnitZ()}};
  for (const auto& [name, axis] : axes) {
    const Eigen::Matrix3d r = object_rotation(up(name));
    expect_vec_eq(r * axis, Vec3::UnitZ(), "up " + name);
    EXPECT_EQ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0) << name;
    EXPECT_EQ(r.determinant(), 1.0) << name;
  }
  // y up is the quarter turn about x: (x, y, z) -> (x, -z, y).
  expect_vec_eq(object_rotation(up("y")) * Vec3(1, 2, 3), Vec3(1, -3, 2), "y up");
  expect_vec_eq(object_rotation(up("x")) * Vec3(1, 2, 3), Vec3(-3, 2, 1), "x up");
}

TEST(ObjectRotate, AxisAngleIsTheRightHandRule) {
  ObjectRotation r;
  r.axis = {0, 0, 2};  // not normalised
  r.angle_deg = 90;
  expect_vec_eq(object_rotation(r) * Vec3(1, 0, 0), Vec3(0, 1, 0), "90 about z");
  r.angle_deg = -270;
  expect_vec_eq(object_rotation(r) * Vec3(1, 0, 0), Vec3(0, 1, 0), "-270 about z");
  // 120 degrees about (1, 1, 1) permutes the axes cyclically: x -> y -> z -> x.
  r.axis = {1, 1, 1};
  r.angle_deg = 120;
  const Eigen::Matrix3d m = object_rotation(r);
  EXPECT_LT((m * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((m * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-15);
  // 30 degrees about z: (cos 30, sin 30, 0).
  r.axis = {0, 0, 1};
  r.angle_deg = 30;
  EXPECT_LT((object_rotation(r) * Vec3::UnitX() - Vec3(std::sqrt(3.0) / 2, 0.5, 0)).norm(), 1e-15);
}

// A box lying on its side in a y-up file (10 x 30 x 20 m, 30 m along y) stands up 30 m tall;
// rotation comes before scale, centring and offset, and the normals turn with it.
TEST(ObjectRotate, YUpMeshStandsUpBeforeScaleAndOffset) {
  const fs::path dir = test::scratch_dir("test_scenario_files", "rotate");
  test::write_file(dir / "lying.off",
                   "OFF\n8 6 0\n0 0 0\n10 0 0\n10 30 0\n0 30 0\n0 0 20\n10 0 20\n10 30 20\n"
                   "0 30 20\n4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
  const ScenarioConfig c = parse(
      "region: {min: [0, 0, 0], max: [100, 100, 80]}\n"
      "object: {mesh: lying.off, rotate: {up: y}, scale: 2, offset: [10, 60, 0]}\n"
      "uavs: {start: [[90, 90, 70]]}\n",
      dir);
  const SurfaceMesh m = load_object(c);
  ASSERT_EQ(m.vertices.size(), 8u);
  // (x, y, z) -> 2 (x, -z, y) + (10, 60, 0), exactly.
  const Box bb = m.bounding_box();
  expect_vec_eq(bb.lo, Vec3(10, 20, 0), "min");
  expect_vec_eq(bb.hi, Vec3(30, 60, 60), "max");
  const TargetSet t = make_targets(m);
  std::size_t top = 0;
  for (std::size_t l = t.vertex_count; l < t.size(); ++l) {
    if (t.points[l].z() != 60.0) continue;  // the file's y = 30 face
    ++top;
    EXPECT_LT((t.normals[l] - Vec3::UnitZ()).norm(), 1e-15) << l;
  }
  EXPECT_EQ(top, 2u);  // its two triangles
  // Centring uses the rotated, scaled object: the x-y centre moves to Q's and the base to z = 0.
  const SurfaceMesh centred =
      load_object(parse("region: {min: [0, 0, 0], max: [100, 100, 80]}\n"
                        "object: {mesh: lying.off, rotate: {up: y}, center_in_region: true}\n",
                        dir));
  expect_vec_eq(centred.bounding_box().lo, Vec3(45, 40, 0), "centred min");
  expect_vec_eq(centred.bounding_box().hi, Vec3(55, 60, 30), "centred max");
}

TEST(ObjectRotate, BadRotationsAreRejectedWithTheKey) {
  EXPECT_EQ(error_of([] { parse("object: {rotate: {up: w}}"); }),
            "test.yaml: object.rotate.up: value 'w': expected one of x, -x, y, -y, z, -z (the "
            "file's axis that points up)");
  EXPECT_EQ(error_of([] { parse("object: {rotate: {up: y, angle_deg: 90}}"); }),
            "test.yaml: object.rotate: value '{up: y, angle_deg: 90}': expected either "
            "object.rotate.up or object.rotate.axis with object.rotate.angle_deg, not both");
  EXPECT_EQ(error_of([] { parse("object: {rotate: {axis: [0, 0, 1]}}"); }),
            "test.yaml: object.rotate: value '{axis: [0, 0, 1]}': expected object.rotate.up or "
            "object.rotate.axis with object.rotate.angle_deg");
  EXPECT_EQ(error_of([] { parse("object: {rotate: {axis: [0, 0, 0], angle_deg: 5}}"); }),
            "test.yaml: object.rotate.axis: value '[0, 0, 0]': expected a rotation axis [x, y, "
            "z] other than [0, 0, 0]");
  EXPECT_EQ(error_of([] { parse("object: {rotate: {axis: [0, 0, 1], angle_deg: .nan}}"); }),
            "test.yaml: object.rotate.angle_deg: value '.nan': expected a finite number");
  EXPECT_EQ(error_of([] { parse("object: {rotate: {angle: 5}}"); }),
            "test.yaml: object.rotate.angle: value '5': expected a known key of object.rotate "
            "(one of up, axis, angle_deg)");
  EXPECT_EQ(error_of([] { parse("object: {rotate: 90}"); }),
            "test.yaml: object.rotate: value '90': expected a map with the keys up, axis, "
            "angle_deg");
  EXPECT_EQ(error_of([] { parse("object: {sensor_side: below}"); }),
            "test.yaml: object.sensor_side: value 'below': expected one of any, above (above: an "
            "airborne scan, seen from above)");
}

// A rotation that puts the object out of Q names the rotation too.
TEST(ObjectRotate, RotatedObjectOutsideQNamesTheRotation) {
  EXPECT_EQ(error_of([] { load_object(parse("object: {rotate: {up: y}}")); }),
            "test.yaml: object.rotate/object.scale/object.offset: value 'rotate {up: y}, scale 1, "
            "offset [0, 0, 0], center_in_region false': expected the object's bounding box {min: "
            "[12, -26, 51], max: [168, 0, 129]} to lie inside region Q {min: [0, 0, 0], max: "
            "[180, 180, 40]}");
}

TEST(ObjectRotate, WriterRoundTripsTheRotation) {
  for (const char* yaml :
       {"object: {rotate: {up: -x}}", "object: {rotate: {axis: [0.5, 0, -1], angle_deg: 12.5}}",
        "object: {sensor_side: above}"}) {
    const ScenarioConfig a = parse(yaml);
    const ScenarioConfig b = parse(to_yaml(a));
    EXPECT_EQ(a.object.rotate.up, b.object.rotate.up) << yaml;
    expect_vec_eq(a.object.rotate.axis, b.object.rotate.axis, yaml);
    EXPECT_EQ(a.object.rotate.angle_deg, b.object.rotate.angle_deg) << yaml;
    EXPECT_EQ(a.object.sensor_side, b.object.sensor_side) << yaml;
  }
  EXPECT_EQ(to_yaml(default_scenario()).find("rotate"), std::string::npos);
}

}  // namespace
}  // namespace uavinspect
