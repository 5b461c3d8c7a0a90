// Surfaces the right way out and safety against the truth: a
// synthetic airborne scan (points on the roofs, the walls and the ground around them: seen
// from above and the sides, never from below) of two box buildings, reconstructed with
// object.sensor_side: above and object.reference_mesh = the buildings. The roofs must face up,
// and no UAV position of a complete-law run may lie inside a building, checked against the
// boxes themselves (not through the code under test).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "test_support.hpp"
#include "uavinspect/mission/mission.hpp"
#include "uavinspect/recorder/results.hpp"

namespace uavinspect {
namespace {

namespace fs = std::filesystem;

struct Building {
  Vec3 lo, hi;  ///< an axis-aligned box standing on z = 0
  [[nodiscard]] bool contains(const Vec3& p) const {
    return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
  }
};
// Two buildings in the middle of a wide stretch of scanned ground (140 x 110 m): the ground
// outweighs the walls, so orienting the whole scan by its bounding box turns the roofs down.
const std::vector<Building> kBuildings = {{{55, 48, 0}, {95, 72, 16}},
                                          {{101, 52, 0}, {117, 68, 8}}};

bool in_footprint(double x, double y, double margin) {
  for (const Building& b : kBuildings) {
    if (x >= b.lo.x() - margin && x <= b.hi.x() + margin && y >= b.lo.y() - margin &&
        y <= b.hi.y() + margin) {
      return true;
    }
  }
  return false;
}

/// Points every `h` metres on the roofs and the walls (not the floors) and on the ground around
/// the buildings, jittered within the surfaces (seeded), as an XYZ file.
void write_scan(const fs::path& file, double h) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.2 * h, 0.2 * h);
  std::ostringstream out;
  out.precision(10);
  const auto put = [&out](double x, double y, double z) {
    out << x << ' ' << y << ' ' << z << '\n';
  };
  for (const Building& b : kBuildings) {
    const Vec3 size = b.hi - b.lo;
    const int nx = static_cast<int>(size.x() / h), ny = static_cast<int>(size.y() / h);
    const int nz = std::max(1, static_cast<int>(size.z() / h));
    for (int i = 0; i <= nx; ++i) {
      for (int j = 0; j <= ny; ++j) {
        const double x = b.lo.x() + size.x() * i / nx + (i > 0 && i < nx ? jitter(rng) : 0.0);
        const double y = b.lo.y() + size.y() * j / ny + (j > 0 && j < ny ? jitter(rng) : 0.0);
        put(x, y, b.hi.z());
      }
    }
    for (int k = 1; k < nz; ++k) {
      const double z = size.z() * k / nz;
      for (int i = 0; i <= nx; ++i) {
        const double x = b.lo.x() + size.x() * i / nx;
        put(x, b.lo.y(), z);
        put(x, b.hi.y(), z);
      }
      for (int j = 1; j < ny; ++j) {
        const double y = b.lo.y() + size.y() * j / ny;
        put(b.lo.x(), y, z);
        put(b.hi.x(), y, z);
      }
    }
  }
  for (double x = 5; x <= 145; x += 1.1 * h) {
    for (double y = 5; y <= 115; y += 1.05 * h) {
      if (!in_footprint(x, y, 0.01)) put(x + jitter(rng), y + jitter(rng), 0.0);
    }
  }
  test::write_file(file, out.str());
}

/// The buildings as closed OFF boxes (with floors): the truth.
void write_reference(const fs::path& file) {
  std::ostringstream out;
  out << "OFF\n" << 8 * kBuildings.size() << ' ' << 6 * kBuildings.size() << " 0\n";
  for (const Building& b : kBuildings) {
    for (const double z : {b.lo.z(), b.hi.z()}) {
      out << b.lo.x() << ' ' << b.lo.y() << ' ' << z << '\n'
          << b.hi.x() << ' ' << b.lo.y() << ' ' << z << '\n'
          << b.hi.x() << ' ' << b.hi.y() << ' ' << z << '\n'
          << b.lo.x() << ' ' << b.hi.y() << ' ' << z << '\n';
    }
  }
  for (std::size_t k = 0; k < kBuildings.size(); ++k) {
    const std::size_t o = 8 * k;
    for (const std::array<std::size_t, 4> q : {std::array<std::size_t, 4>{0, 3, 2, 1},
                                               {4, 5, 6, 7},
                                               {0, 1, 5, 4},
                                               {1, 2, 6, 5},
                                               {2, 3, 7, 6},
                                               {3, 0, 4, 7}}) {
      out << "4 " << o + q[0] << ' ' << o + q[1] << ' ' << o + q[2] << ' ' << o + q[3] << '\n';
    }
  }
  test::write_file(file, out.str());
}

std::string scan_yaml(const std::string& side) {
  return "region: {min: [0, 0, 0], max: [150, 120, 40]}\n"
         "object: {point_cloud: scan.xyz, sensor_side: " +
         side +
         ", reference_mesh: ref.off}\n"
         "control: {law: complete}\n"
         "uavs: {start: [[50, 40, 30], [60, 40, 30], [70, 40, 30]]}\n"
         "simulation: {dt: 0.02, time_limit: 16}\n";
}

class AirborneScan : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::scratch_dir("test-results", "airborne-scan");
    write_scan(dir_ / "scan.xyz", 3.0);
    write_reference(dir_ / "ref.off");
  }
  static fs::path dir_;
};
fs::path AirborneScan::dir_;

/// Targets on a roof (within 0.5 m of its height, 2 m inside its edges), and how many face up
/// (n_z > 0; a facet the reconstruction tilted across an edge still faces up).
std::pair<std::size_t, std::size_t> roof_targets(const TargetSet& t) {
  std::size_t roof = 0, up = 0;
  for (std::size_t l = 0; l < t.size(); ++l) {
    const Vec3& q = t.points[l];
    for (const Building& b : kBuildings) {
      const bool on_roof = std::abs(q.z() - b.hi.z()) < 0.5 && q.x() > b.lo.x() + 2 &&
                           q.x() < b.hi.x() - 2 && q.y() > b.lo.y() + 2 && q.y() < b.hi.y() - 2;
      if (!on_roof) continue;
      ++roof;
      up += t.normals[l].z() > 0.0;
    }
  }
  return {roof, up};
}

TEST_F(AirborneScan, RoofNormalsPointUp) {
  for (const char* side : {"above", "any"}) {
    const auto world = Scenario::build(parse_config(scan_yaml(side), "scan.yaml", dir_));
    const auto [roof, up] = roof_targets(world->targets);
    EXPECT_GT(roof, 200u) << side;
    EXPECT_EQ(up, roof) << side;
    ASSERT_TRUE(world->normals_reference.has_value());
    std::printf(
        "sensor_side %s: %zu of %zu roof targets face up; target normals into the "
        "solid: %zu (object), %zu (reference mesh); %s\n",
        side, up, roof, world->normals.inward, world->normals_reference->inward,
        world->orientation.summary().c_str());
  }
  // What the reconstruction alone gives (its bounding-box heuristic), for comparison.
  const auto [roof, up] =
      roof_targets(make_targets(reconstruct_surface(load_point_cloud(dir_ / "scan.xyz"))));
  std::printf("reconstruction alone: %zu of %zu roof targets face up\n", up, roof);
}

// No UAV position of the run lies inside a building; the runner's own reference figures agree.
TEST_F(AirborneScan, NoUavPositionInsideTheReferenceMesh) {
  const auto world = Scenario::build(parse_config(scan_yaml("above"), "scan.yaml", dir_));
  const MissionResult r = run_mission(world);
  ASSERT_EQ(r.series.size(), 801u);
  std::size_t inside = 0;
  for (const StepRecord& row : r.series) {
    for (const Vec3& p : row.p) {
      for (const Building& b : kBuildings) inside += b.contains(p);
    }
  }
  EXPECT_EQ(inside, 0u);
  ASSERT_TRUE(r.safety.reference.has_value());
  EXPECT_FALSE(r.safety.reference->entered_object);
  EXPECT_EQ(r.safety.reference->samples_inside, 0);
  const nlohmann::json s = nlohmann::json::parse(summary_json(*world, r, RunInfo{}));
  EXPECT_EQ(s["reference"]["entered_object"], false);
  EXPECT_GE(s["reference"]["min_surface_distance_m"].get<double>(), 0.0);
  std::printf(
      "airborne scan: %zu targets, %.1f %% inspected in %.1f s, min clearance %.2f m "
      "(reference %.2f m), normals inward %zu (reference %zu)\n",
      world->targets.size(), 100 * r.completeness, r.end_time, r.safety.min_clearance,
      r.safety.reference->min_clearance, world->normals.inward, world->normals_reference->inward);
}

}  // namespace
}  // namespace uavinspect
