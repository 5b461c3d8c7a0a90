// Tests of the object model (paper Section III-B): mesh I/O and repair, the paper's stand-in
// structure, the target set and its normals, and reconstruction. Surface distance and inside
// queries are in test_surface_distance.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "mesh_fixtures.hpp"
#include "uavinspect/object/object_model.hpp"

namespace uavinspect {
namespace {

using test::box_mesh;
using test::tetrahedron;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// A fresh directory per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("uavinspect_object_model_" + std::string(info->name()) +
                                        "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

std::string off_text(const SurfaceMesh& m) {
  std::string s =
      "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.faces.size()) + " 0\n";
  char buf[128];
  for (const Vec3& v : m.vertices) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    s += buf;
  }
  for (const auto& f : m.faces)
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
         "\n";
  return s;
}

std::vector<Vec3> fibonacci_sphere(std::size_t n, double radius) {
  std::vector<Vec3> p;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
    const double r = std::sqrt(1.0 - z * z);
    const double phi = golden * static_cast<double>(i);
    p.emplace_back(radius * r * std::cos(phi), radius * r * std::sin(phi), radius * z);
  }
  return p;
}

// For every facet centre c with normal n of a closed mesh: c + 1e-3 n is outside, c - 1e-3 n
// inside.
void expect_outward_normals(const SurfaceMesh& mesh, const std::string& what) {
  const SurfaceDistance sd(mesh);
  const TargetSet t = make_targets(mesh);
  for (std::size_t l = t.vertex_count; l < t.size(); ++l) {
    EXPECT_FALSE(sd.inside(t.points[l] + 1e-3 * t.normals[l])) << what << " target " << l;
    EXPECT_TRUE(sd.inside(t.points[l] - 1e-3 * t.normals[l])) << what << " target " << l;
  }
}

// ---------------------------------------------------------------------------------------------
// Mesh I/O

using MeshIo = TempDirTest;

TEST_F(MeshIo, EveryFormatRoundTrips) {
  for (const std::string ext : {".off", ".obj", ".ply", ".stl", ".OFF", ".Stl"}) {
    for (const SurfaceMesh& original : {tetrahedron(), box_mesh({-1.5, 2, 0.25}, {3.7, 5, 9})}) {
      SCOPED_TRACE("extension " + ext + ", " + std::to_string(original.faces.size()) + " faces");
      const fs::path file = dir_ / ("mesh" + ext);
      save_mesh(file, original);
      MeshReport report;
      const SurfaceMesh back = load_mesh(file, &report);
      ASSERT_EQ(back.vertices.size(), original.vertices.size());
      ASSERT_EQ(back.faces.size(), original.faces.size());
      for (const Vec3& v : original.vertices) {
        double best = 1e300;
        for (const Vec3& w : back.vertices) best = std::min(best, (v - w).norm());
        EXPECT_LT(best, 1e-6);
      }
      EXPECT_NEAR(back.area(), original.area(), 1e-9 * original.area());
      EXPECT_NEAR(back.signed_volume(), original.signed_volume(), 1e-9 * original.area());
      EXPECT_TRUE(report.closed);
      EXPECT_FALSE(report.reoriented);
      EXPECT_EQ(report.removed_degenerate_faces, 0u);
      EXPECT_EQ(report.source, file.string());
      if (ext != ".stl" && ext != ".Stl") {  // STL stores triangles, not shared vertices
        EXPECT_EQ(report.removed_duplicate_vertices, 0u);
        EXPECT_EQ(back.faces, original.faces);
      }
    }
  }
}

TEST_F(MeshIo, SoupWithDuplicateVertexFlippedFaceDegenerateAndDuplicateFaceIsRepaired) {
  SurfaceMesh cube = box_mesh({0, 0, 0}, {2, 2, 2});
  // Vertex 8 duplicates vertex 0; the faces after the first two that use 0 use 8 instead.
  std::string text = "OFF\n9 15 0\n";
  for (const Vec3& v : cube.vertices)
    text +=
        std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  text += "0 0 0\n";
  int uses_of_zero = 0;
  for (std::size_t f = 0; f < cube.faces.size(); ++f) {
    auto face = cube.faces[f];
    for (int& v : face)
      if (v == 0 && ++uses_of_zero > 2) v = 8;
    if (f == 5) std::swap(face[1], face[2]);  // the flipped face
    text += "3 " + std::to_string(face[0]) + " " + std::to_string(face[1]) + " " +
            std::to_string(face[2]) + "\n";
  }
  text += "3 1 1 2\n";  // degenerate: repeated vertex
  text += "3 3 2 7\n";  // duplicate (vertex set) of a +y face triangle, outward
  text += "3 0 3 1\n";  // duplicate (vertex set) of a bottom face triangle, outward
  const fs::path file = write("soup.off", text);

  MeshReport report;
  const SurfaceMesh mesh = load_mesh(file, &report);
  EXPECT_EQ(report.input_vertices, 9u);
  EXPECT_EQ(report.input_faces, 15u);
  EXPECT_EQ(report.removed_duplicate_vertices, 1u);
  EXPECT_EQ(report.removed_degenerate_faces, 3u);  // 1 degenerate + 2 duplicates
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(report.reoriented);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.faces.size(), 12u);
  EXPECT_TRUE(mesh.is_closed());
  EXPECT_NEAR(mesh.area(), 24.0, 1e-12);
  EXPECT_NEAR(mesh.signed_volume(), 8.0, 1e-12);
  const std::string notes = ::testing::PrintToString(report.notes);
  EXPECT_THAT(notes, HasSubstr("merged 1 duplicate vertices"));
  EXPECT_THAT(notes, HasSubstr("flipped 1 of 12 faces"));
  EXPECT_THAT(notes, HasSubstr("removed 1 degenerate faces"));
  EXPECT_THAT(notes, HasSubstr("removed 2 duplicate faces"));
  expect_outward_normals(mesh, "repaired cube");
}

TEST_F(MeshIo, InwardClosedMeshIsTurnedOutward) {
  SurfaceMesh cube = box_mesh({0, 0, 0}, {1, 2, 3});
  for (auto& f : cube.faces) std::swap(f[1], f[2]);
  ASSERT_LT(cube.signed_volume(), 0.0);
  MeshReport report;
  const SurfaceMesh mesh = load_mesh(write("inward.off", off_text(cube)), &report);
  EXPECT_TRUE(report.reoriented);
  EXPECT_THAT(::testing::PrintToString(report.notes), HasSubstr("flipped 12 of 12 faces"));
  EXPECT_NEAR(mesh.signed_volume(), 6.0, 1e-12);
  expect_outward_normals(mesh, "re-oriented cube");
}

TEST_F(MeshIo, QuadFacesAreTriangulated) {
  const std::string text =
      "OFF\n8 6 0\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
  MeshReport report;
  const SurfaceMesh mesh = load_mesh(write("quads.off", text), &report);
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.faces.size(), 12u);
  EXPECT_TRUE(report.closed);
  EXPECT_FALSE(report.reoriented);
  EXPECT_NEAR(mesh.area(), 6.0, 1e-12);
  EXPECT_NEAR(mesh.signed_volume(), 1.0, 1e-12);
  EXPECT_THAT(::testing::PrintToString(report.notes), HasSubstr("triangulated 6 polygons"));
}

TEST_F(MeshIo, OpenMeshKeepsTheOrientationOfMostOfItsFaces) {
  const SurfaceMesh standin = make_paper_standin(Box{});
  MeshReport report;
  const SurfaceMesh back = load_mesh(write("standin.off", off_text(standin)), &report);
  EXPECT_FALSE(report.closed);
  EXPECT_FALSE(report.reoriented);
  EXPECT_EQ(back.faces, standin.faces);

  SurfaceMesh one_flipped = standin;
  std::swap(one_flipped.faces[7][1], one_flipped.faces[7][2]);
  const SurfaceMesh fixed = load_mesh(write("flipped.off", off_text(one_flipped)), &report);
  EXPECT_TRUE(report.reoriented);
  EXPECT_THAT(::testing::PrintToString(report.notes), HasSubstr("flipped 1 of 80 faces"));
  EXPECT_EQ(fixed.faces, standin.faces);
}

TEST_F(MeshIo, PolygonSoupInMemoryIsRepairedLikeAFile) {
  const SurfaceMesh tet = tetrahedron();
  std::vector<std::vector<std::size_t>> polys;
  for (const auto& f : tet.faces)
    polys.push_back({std::size_t(f[0]), std::size_t(f[2]), std::size_t(f[1])});  // all inward
  MeshReport report;
  const SurfaceMesh mesh = mesh_from_polygon_soup(tet.vertices, polys, &report);
  EXPECT_TRUE(report.reoriented);
  EXPECT_NEAR(mesh.signed_volume(), tet.signed_volume(), 1e-12);
  EXPECT_THROW(mesh_from_polygon_soup(tet.vertices, {{0, 1, 9}}), InputError);
}

TEST_F(MeshIo, BadFilesGiveInputErrorNamingTheFile) {
  auto message = [](const fs::path& file) {
    try {
      (void)load_mesh(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const fs::path missing = dir_ / "missing.off";
  EXPECT_THAT(message(missing), HasSubstr(missing.string() + ": cannot read mesh: no such file"));
  EXPECT_THAT(message(missing), HasSubstr("expected a triangle mesh in OFF, OBJ, PLY or STL"));

  const fs::path unknown = write("mesh.foo", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THAT(message(unknown), HasSubstr(unknown.string()));
  EXPECT_THAT(message(unknown), HasSubstr("unknown extension '.foo'"));

  const fs::path garbage = write("garbage.off", "this is not a mesh\nat all 1 2 3\n");
  EXPECT_THAT(message(garbage),
              HasSubstr(garbage.string() + ": cannot read mesh: not a valid OFF"));

  const fs::path empty = write("empty.obj", "");
  EXPECT_THAT(message(empty), HasSubstr(empty.string() + ": cannot read mesh: the file is empty"));

  const fs::path bad_index = write("bad_index.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  EXPECT_THAT(message(bad_index), HasSubstr(bad_index.string() + ": cannot read mesh: face 0 "
                                                                 "refers to vertex 2"));

  const fs::path flat = write("flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  EXPECT_THAT(message(flat), HasSubstr("no non-degenerate face"));

  EXPECT_THAT(message(dir_), HasSubstr("unknown extension"));
  const fs::path dir_off = dir_ / "folder.off";
  fs::create_directories(dir_off);
  EXPECT_THAT(message(dir_off),
              HasSubstr(dir_off.string() + ": cannot read mesh: it is a directory"));

  try {
    save_mesh(dir_ / "mesh.xyz", tetrahedron());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("mesh.xyz: cannot write mesh: unknown extension '.xyz'"));
  }
}

// ---------------------------------------------------------------------------------------------
// Point clouds

using PointCloud = TempDirTest;

TEST_F(PointCloud, ReadsXyzWithAndWithoutNormals) {
  const fs::path file = write("cloud.XYZ",
                              "# a comment\n"
                              "1 2 3\n"
                              "\n"
                              "  -4.5\t5e-1 6.25 0 0 1\r\n"
                              "7,8,9\n");
  const std::vector<Vec3> p = load_point_cloud(file);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], Vec3(1, 2, 3));
  EXPECT_EQ(p[1], Vec3(-4.5, 0.5, 6.25));
  EXPECT_EQ(p[2], Vec3(7, 8, 9));
}

TEST_F(PointCloud, ReadsPlyVertices) {
  const fs::path file = write("cloud.ply",
                              "ply\nformat ascii 1.0\nelement vertex 3\n"
                              "property double x\nproperty double y\nproperty double z\n"
                              "end_header\n"
                              "1.5 2 3\n4 5 6.125\n-7 8 9\n");
  const std::vector<Vec3> p = load_point_cloud(file);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], Vec3(1.5, 2, 3));
  EXPECT_EQ(p[1], Vec3(4, 5, 6.125));
  EXPECT_EQ(p[2], Vec3(-7, 8, 9));
}

TEST_F(PointCloud, BadFilesGiveInputErrorNamingTheFileAndLine) {
  auto message = [](const fs::path& file) {
    try {
      (void)load_point_cloud(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  const fs::path bad = write("bad.xyz", "1 2 3\n4 5\n");
  EXPECT_THAT(message(bad), HasSubstr(bad.string() + ": cannot read point cloud: line 2 is '4 5'"));
  EXPECT_THAT(message(bad), HasSubstr("expected XYZ (x y z [nx ny nz] per line) or PLY"));
  const fs::path words = write("words.xyz", "1 2 three\n");
  EXPECT_THAT(message(words), HasSubstr("line 1"));
  const fs::path empty = write("empty.xyz", "# nothing\n");
  EXPECT_THAT(message(empty),
              HasSubstr(empty.string() + ": cannot read point cloud: the file has no points"));
  const fs::path missing = dir_ / "missing.xyz";
  EXPECT_THAT(message(missing),
              HasSubstr(missing.string() + ": cannot read point cloud: no such file"));
  const fs::path unknown = write("cloud.las", "1 2 3\n");
  EXPECT_THAT(message(unknown), HasSubstr("unknown extension '.las'"));
  const fs::path bad_ply = write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend\n");
  EXPECT_THAT(message(bad_ply), HasSubstr(bad_ply.string() + ": cannot read point cloud"));
}

// ---------------------------------------------------------------------------------------------
// The paper's stand-in structure and its targets

TEST(Standin, HasThePaperCountsSizeAndPlacement) {
  const Box region;  // 180 x 180 x 40 at the origin (Section VI-A)
  const SurfaceMesh m = make_paper_standin(region);
  EXPECT_EQ(m.vertices.size(), 52u);
  EXPECT_EQ(m.faces.size(), 80u);
  const TargetSet t = make_targets(m);
  EXPECT_EQ(t.size(), 132u);
  EXPECT_EQ(t.vertex_count, 52u);
  EXPECT_EQ(t.facets.size(), 80u);
  const Box bb = m.bounding_box();
  EXPECT_NEAR(bb.size().x(), 156.0, 1e-9);
  EXPECT_NEAR(bb.size().y(), 78.0, 1e-9);
  EXPECT_NEAR(bb.size().z(), 26.0, 1e-9);
  EXPECT_NEAR(bb.center().x(), 90.0, 1e-9);
  EXPECT_NEAR(bb.center().y(), 90.0, 1e-9);
  EXPECT_NEAR(bb.lo.z(), 0.0, 1e-9);
  EXPECT_FALSE(m.is_closed());  // no bottom face
  EXPECT_NEAR(m.area(), 156.0 * 78.0 + 2.0 * (156.0 + 78.0) * 26.0, 1e-9);
  // No face lies on the ground.
  for (const auto& f : m.faces)
    EXPECT_GT(std::max({m.vertices[f[0]].z(), m.vertices[f[1]].z(), m.vertices[f[2]].z()}), 0.0);

  const Box shifted{Vec3(10, -20, 5), Vec3(210, 180, 60)};
  const Box bb2 = make_paper_standin(shifted).bounding_box();
  EXPECT_NEAR(bb2.center().x(), 110.0, 1e-9);
  EXPECT_NEAR(bb2.center().y(), 80.0, 1e-9);
  EXPECT_NEAR(bb2.lo.z(), 5.0, 1e-9);
  EXPECT_NEAR(bb2.hi.z(), 31.0, 1e-9);

  try {
    (void)make_paper_standin(Box{Vec3(0, 0, 0), Vec3(100, 100, 40)});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("100 x 100 x 40"));
  }
}

TEST(Standin, NormalsAreUnitAndPointAwayFromTheBoxCentre) {
  const SurfaceMesh m = make_paper_standin(Box{});
  const TargetSet t = make_targets(m);
  const Vec3 c(90, 90, 13);
  for (std::size_t l = 0; l < t.size(); ++l) {
    EXPECT_NEAR(t.normals[l].norm(), 1.0, 1e-12) << l;
    EXPECT_GT(t.normals[l].dot(t.points[l] - c), 0.0) << l;
  }
  // Facet normals are the box's axis directions; facet targets are centroids.
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const Vec3& n = t.normals[52 + f];
    EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0, 1e-12) << f;
    EXPECT_GE(n.z(), -1e-12) << f;
    EXPECT_EQ(t.facets[f][3], static_cast<int>(52 + f));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(t.facets[f][k], m.faces[f][k]);
    const Vec3 centroid =
        (m.vertices[m.faces[f][0]] + m.vertices[m.faces[f][1]] + m.vertices[m.faces[f][2]]) / 3.0;
    EXPECT_LT((t.points[52 + f] - centroid).norm(), 1e-12);
  }
}

TEST(Targets, VertexNormalIsTheAreaWeightedMeanOfItsFaces) {
  // Stand-in ground corner (x0, y0, z0) = vertex 0: both triangles of the first -y wall quad
  // ((156/9) x 26 m) and one triangle of the last -x wall quad ((78/2) x 26 / 2) touch it.
  const TargetSet t = make_targets(make_paper_standin(Box{}));
  const Vec3 expected = Vec3(-39.0 * 26.0 / 2.0, -156.0 / 9.0 * 26.0, 0.0).normalized();
  EXPECT_LT((t.normals[0] - expected).norm(), 1e-12);
  EXPECT_LT((t.points[0] - Vec3(12, 51, 0)).norm(), 1e-12);
}

TEST(Targets, ProjectedTargetsLieExactlyAtTheOffset) {
  const TargetSet t = make_targets(make_paper_standin(Box{}));
  for (const double offset : {0.0, 2.5, 7.0}) {
    const std::vector<Vec3> q = project_targets(t, offset);
    ASSERT_EQ(q.size(), t.size());
    for (std::size_t l = 0; l < t.size(); ++l) {
      EXPECT_NEAR((q[l] - t.points[l]).norm(), offset, 1e-12);
      EXPECT_NEAR((q[l] - t.points[l]).dot(t.normals[l]), offset, 1e-12);
    }
  }
  TargetSet broken = t;
  broken.normals.pop_back();
  EXPECT_THROW((void)project_targets(broken, 1.0), InputError);
}

TEST(Targets, DegenerateInputIsRejected) {
  SurfaceMesh m = tetrahedron();
  m.vertices.emplace_back(9, 9, 9);  // used by no face
  EXPECT_THROW((void)make_targets(m), InputError);
  m = tetrahedron();
  m.faces.push_back({0, 1, 7});
  EXPECT_THROW((void)make_targets(m), InputError);
}

TEST(Targets, NormalsPointOutOfClosedMeshes) {
  expect_outward_normals(tetrahedron(), "tetrahedron");
  expect_outward_normals(box_mesh({-1, -2, -3}, {4, 5, 6}), "box");
}

// ---------------------------------------------------------------------------------------------
// Reconstruction

TEST(Reconstruction, FibonacciSphereGivesAClosedOutwardMeshWithTheSphereArea) {
  const double r = 10.0;
  const std::vector<Vec3> points = fibonacci_sphere(3000, r);
  MeshReport report;
  const SurfaceMesh mesh = reconstruct_surface(points, {}, &report);
  EXPECT_TRUE(report.closed);
  EXPECT_TRUE(mesh.is_closed());
  EXPECT_EQ(mesh.vertices.size(), 3000u);
  const double area_error = mesh.area() / (4.0 * kPi * r * r) - 1.0;
  const double volume_error = mesh.signed_volume() / (4.0 / 3.0 * kPi * r * r * r) - 1.0;
  std::printf("sphere R=10, 3000 points: %zu facets, area error %.4f %%, volume error %.4f %%\n",
              mesh.faces.size(), 100 * area_error, 100 * volume_error);
  RecordProperty("area_error_percent", std::to_string(100 * area_error));
  EXPECT_LT(std::abs(area_error), 0.02);
  EXPECT_LT(std::abs(volume_error), 0.03);
  const TargetSet t = make_targets(mesh);
  for (std::size_t l = 0; l < t.size(); ++l)
    EXPECT_GT(t.normals[l].dot(t.points[l].normalized()), 0.9) << l;
}

TEST(Reconstruction, OpenHemisphereIsOrientedAwayFromItsCentre) {
  const double r = 10.0;
  std::vector<Vec3> points;
  for (const Vec3& p : fibonacci_sphere(3000, r))
    if (p.z() >= 0.0) points.push_back(p);
  MeshReport report;
  const SurfaceMesh mesh = reconstruct_surface(points, {}, &report);
  EXPECT_FALSE(report.closed);
  const double area_error = mesh.area() / (2.0 * kPi * r * r) - 1.0;
  std::printf("hemisphere R=10, %zu points: %zu facets, area error %.4f %%\n", points.size(),
              mesh.faces.size(), 100 * area_error);
  // The rim is jagged: about half a lattice spacing (0.65 m) is missing along the 63 m equator,
  // i.e. ~3 % at most; measured -1.9 %.
  EXPECT_LT(std::abs(area_error), 0.03);
  const TargetSet t = make_targets(mesh);
  for (std::size_t l = t.vertex_count; l < t.size(); ++l)
    EXPECT_GT(t.normals[l].dot(t.points[l].normalized()), 0.9) << l;
}

TEST(Reconstruction, LargeCloudsAreSubsampledToTheBudget) {
  const double r = 10.0;
  ReconstructionOptions options;
  options.max_points = 1000;
  MeshReport report;
  const SurfaceMesh mesh = reconstruct_surface(fibonacci_sphere(3000, r), options, &report);
  EXPECT_LE(mesh.vertices.size(), 1000u);
  EXPECT_GE(mesh.vertices.size(), 400u);
  EXPECT_EQ(report.input_vertices, 3000u);
  EXPECT_THAT(::testing::PrintToString(report.notes), HasSubstr("subsampled 3000 points"));
  const double area_error = mesh.area() / (4.0 * kPi * r * r) - 1.0;
  std::printf("sphere R=10, 3000 points subsampled to %zu: closed %d, area error %.4f %%\n",
              mesh.vertices.size(), static_cast<int>(report.closed), 100 * area_error);
  EXPECT_LT(std::abs(area_error), 0.05);
  EXPECT_THROW((void)reconstruct_surface({Vec3(0, 0, 0), Vec3(1, 0, 0)}), InputError);
}

}  // namespace
}  // namespace uavinspect
