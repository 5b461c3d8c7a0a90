// Orientation per connected piece: volume for closed pieces, the file's
// normals, visibility from Q (floor excluded), the undecided case, and the independent normals
// check, on meshes whose outside is known.
#include <gtest/gtest.h>

#include <algorithm>

#include "mesh_fixtures.hpp"
#include "uavinspect/object/orientation.hpp"

namespace uavinspect {
namespace {

const Box kRegion{{0, 0, 0}, {180, 180, 40}};

void flip_all(SurfaceMesh& m) {
  for (auto& f : m.faces) std::swap(f[1], f[2]);
}

/// A box without its bottom face, standing on the floor of Q (like the stand-in).
SurfaceMesh open_box(const Vec3& lo, const Vec3& hi) {
  SurfaceMesh m = test::box_mesh(lo, hi);
  std::vector<std::array<int, 3>> kept;
  for (const auto& f : m.faces) {
    const bool bottom = m.vertices[f[0]].z() == lo.z() && m.vertices[f[1]].z() == lo.z() &&
                        m.vertices[f[2]].z() == lo.z();
    if (!bottom) kept.push_back(f);
  }
  m.faces = kept;
  return m;
}

/// Every face's normal points away from the box centre.
bool faces_point_away(const SurfaceMesh& m, const Vec3& centre) {
  for (const auto& f : m.faces) {
    const Vec3& a = m.vertices[f[0]];
    const Vec3 n = (m.vertices[f[1]] - a).cross(m.vertices[f[2]] - a);
    if (n.dot((a + m.vertices[f[1]] + m.vertices[f[2]]) / 3.0 - centre) <= 0) return false;
  }
  return true;
}

TEST(Orientation, ClosedPieceByVolumeAndOpenPieceByVisibility) {
  // Two pieces: an inside-out closed box and an inside-out open box on the floor.
  SurfaceMesh closed = test::box_mesh({20, 20, 5}, {40, 40, 25});
  SurfaceMesh open = open_box({100, 100, 0}, {140, 120, 20});
  flip_all(closed);
  flip_all(open);
  SurfaceMesh both = closed;
  const int off = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), open.vertices.begin(), open.vertices.end());
  for (auto f : open.faces) both.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  OrientationOptions o;
  o.region = kRegion;
  const OrientationReport r = orient_outward(both, o);
  ASSERT_EQ(r.pieces.size(), 2u);
  EXPECT_EQ(r.pieces[0].method, PieceMethod::kVolume);
  EXPECT_EQ(r.pieces[1].method, PieceMethod::kVisibility);
  EXPECT_TRUE(r.pieces[0].flipped && r.pieces[1].flipped);
  EXPECT_EQ(r.flipped_faces, both.faces.size());
  EXPECT_TRUE(r.undecided().empty());
  SurfaceMesh a, b;
  a.vertices = b.vertices = both.vertices;
  a.faces.assign(both.faces.begin(), both.faces.begin() + 12);
  b.faces.assign(both.faces.begin() + 12, both.faces.end());
  EXPECT_TRUE(faces_point_away(a, {30, 30, 15}));
  EXPECT_TRUE(faces_point_away(b, {120, 110, 10}));
  // Going up only (an airborne scan) decides it the same way.
  SurfaceMesh again = open;
  o.from_above = true;
  EXPECT_TRUE(orient_outward(again, o).pieces[0].flipped);
}

// A vertical plate in the middle of Q is seen alike from both sides: undecided, and named;
// with normals from the file it is decided by them.
TEST(Orientation, SymmetricPlateIsUndecidedUnlessTheFileGivesNormals) {
  SurfaceMesh plate;
  plate.vertices = {{90, 80, 10}, {90, 100, 10}, {90, 100, 30}, {90, 80, 30}};
  plate.faces = {{0, 1, 2}, {0, 2, 3}};  // normal +x
  OrientationOptions o;
  o.region = kRegion;
  SurfaceMesh m = plate;
  const OrientationReport r = orient_outward(m, o);
  ASSERT_EQ(r.undecided(), std::vector<std::size_t>{0});
  EXPECT_NEAR(r.pieces[0].outward, r.pieces[0].inward, 0.5 * r.pieces[0].outward);
  EXPECT_EQ(r.describe(r.undecided())
                .rfind("piece 0 (2 faces, 400 m^2, bounding box {min: "
                       "[90, 80, 10], max: [90, 100, 30]}",
                       0),
            0u)
      << r.describe(r.undecided());
  o.vertex_normals.assign(4, Vec3(-1, 0, 0));
  m = plate;
  const OrientationReport n = orient_outward(m, o);
  EXPECT_EQ(n.pieces[0].method, PieceMethod::kFileNormals);
  EXPECT_TRUE(n.pieces[0].flipped);
  const Vec3 normal = (m.vertices[m.faces[0][1]] - m.vertices[m.faces[0][0]])
                          .cross(m.vertices[m.faces[0][2]] - m.vertices[m.faces[0][0]]);
  EXPECT_LT(normal.x(), 0.0);
}

// A small plate beside a large open box: undecided, and removed when it has at most the
// fraction of the area; a plate above the fraction stays undecided (the caller refuses it).
TEST(Orientation, SmallUndecidedPieceIsRemovedALargeOneIsNot) {
  const auto scene = [](double plate_half) {
    SurfaceMesh m = open_box({100, 100, 0}, {140, 120, 20});  // 2400 m^2 without the bottom
    const int off = static_cast<int>(m.vertices.size());
    const double y0 = 150.0 - plate_half, y1 = 150.0 + plate_half;
    m.vertices.insert(
        m.vertices.end(),
        {{30, y0, 10}, {30, y1, 10}, {30, y1, 10 + 2 * plate_half}, {30, y0, 10 + 2 * plate_half}});
    m.faces.push_back({off, off + 1, off + 2});
    m.faces.push_back({off, off + 2, off + 3});
    return m;
  };
  OrientationOptions o;
  o.region = kRegion;
  o.drop_undecided_below = 1e-3;
  SurfaceMesh small = scene(0.5);  // 1 m^2: 0.04 % of the surface
  const std::size_t faces = small.faces.size();
  const OrientationReport r = orient_outward(small, o);
  ASSERT_EQ(r.pieces.size(), 2u);
  EXPECT_TRUE(r.undecided().empty());
  ASSERT_EQ(r.dropped(), std::vector<std::size_t>{1});
  EXPECT_EQ(r.dropped_faces, 2u);
  EXPECT_EQ(small.faces.size(), faces - 2);
  EXPECT_EQ(small.vertices.size(), 8u) << "the open box's vertices only";
  std::vector<bool> used(small.vertices.size(), false);
  for (const auto& f : small.faces) {
    for (const int v : f) used[static_cast<std::size_t>(v)] = true;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), true), 8);
  EXPECT_NE(r.summary().find("removed 1 small piece(s) whose side could not be told (2 faces): "
                             "piece 1 (2 faces, 1 m^2"),
            std::string::npos)
      << r.summary();
  SurfaceMesh large = scene(2.5);  // 25 m^2: 1 % of the surface
  const OrientationReport l = orient_outward(large, o);
  EXPECT_EQ(l.undecided(), std::vector<std::size_t>{1});
  EXPECT_TRUE(l.dropped().empty());
  EXPECT_EQ(large.faces.size(), faces);
}

// A loaded open mesh keeps its faces; visibility only disputes an inside-out one.
TEST(Orientation, LoadedOpenMeshKeepsItsFacesAndIsAudited) {
  SurfaceMesh m = open_box({100, 100, 0}, {140, 120, 20});
  flip_all(m);
  const auto faces = m.faces;
  OrientationOptions o;
  o.region = kRegion;
  o.keep_open_faces = true;
  const OrientationReport r = orient_outward(m, o);
  EXPECT_EQ(m.faces, faces);
  EXPECT_EQ(r.pieces[0].method, PieceMethod::kFileFaces);
  EXPECT_EQ(r.disputed(), std::vector<std::size_t>{0});
  EXPECT_NE(r.summary().find("visibility disputes the file's faces of piece 0"), std::string::npos)
      << r.summary();
}

// The check counts q + probe n inside the solid: all targets of an inside-out box, none of an
// outward one (the inside test does not depend on the faces' orientation).
TEST(Orientation, NormalsCheckCountsNormalsIntoTheSolid) {
  SurfaceMesh m = test::box_mesh({20, 20, 5}, {40, 40, 25});
  const SurfaceDistance outward(m);
  const TargetSet good = make_targets(m);
  const NormalsCheck a =
      check_normals(good, project_targets(good, 12.0), outward, normals_probe(m));
  EXPECT_EQ(a.inward, 0u);
  EXPECT_EQ(a.projected_inside, 0u);
  EXPECT_DOUBLE_EQ(a.probe, 1e-3 * std::sqrt(3.0) * 20.0);
  flip_all(m);
  const SurfaceDistance inverted(m);
  const TargetSet bad = make_targets(m);
  const NormalsCheck b = check_normals(bad, project_targets(bad, 5.0), inverted, normals_probe(m));
  EXPECT_EQ(b.inward, bad.size());
  EXPECT_EQ(b.projected_inside, bad.size());  // 5 m inward from a 20 m box stays inside
}

TEST(Orientation, CloudNormalsAreFoundAtTheVerticesExactPositions) {
  SurfaceMesh m;
  m.vertices = {{1, 2, 3}, {4, 5, 6}, {0.1, 0.2, 0.3}};
  m.faces = {{0, 1, 2}};
  PointCloud c;
  c.points = {{4, 5, 6}, {1, 2, 3}, {7, 7, 7}};
  c.normals = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec3> n = vertex_normals_from_cloud(m, c);
  EXPECT_TRUE(n[0] == Vec3(1, 0, 0));
  EXPECT_TRUE(n[1] == Vec3(0, 0, 1));
  EXPECT_TRUE(n[2] == Vec3::Zero());  // not in the cloud
}

}  // namespace
}  // namespace uavinspect
