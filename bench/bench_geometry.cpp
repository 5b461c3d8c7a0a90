// Geometric queries and the routing graph's build at 10^3, 10^4 and 10^5 faces: the
// fast inside test against the brute-force winding number, distance, segment clearance, and
// RoutingGraph construction. Meshes: tests/mesh_fixtures.hpp's holey spheres (radius 10 m,
// scaled x3), so that inside() uses the winding-number rule.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "mesh_fixtures.hpp"
#include "uavinspect/object/object_model.hpp"
#include "uavinspect/object/winding_tree.hpp"
#include "uavinspect/planning/routing.hpp"

namespace uavinspect {
namespace {

// Faces ~ 2 rings segments: 10^3 -> (22, 24), 10^4 -> (70, 72), 10^5 -> (222, 224).
SurfaceMesh mesh_of(int faces) {
  const int rings = static_cast<int>(std::lround(std::sqrt(faces / 2.0)));
  const SurfaceMesh soup = test::holey_spheres(rings, rings + 2);
  // Through the loader's repair (merges the poles' copies, drops unused vertices) so that every
  // vertex is a target with a normal.
  std::vector<Vec3> points;
  for (const Vec3& v : soup.vertices) points.push_back(3.0 * v + Vec3(60, 60, 40));
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& f : soup.faces)
    polygons.push_back({static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                        static_cast<std::size_t>(f[2])});
  return mesh_from_polygon_soup(std::move(points), std::move(polygons));
}

struct Scene {
  SurfaceMesh mesh;
  std::unique_ptr<WindingTree> tree;
  std::unique_ptr<SurfaceDistance> surface;
  std::vector<Vec3> points;  // uniform in the mesh's bounding box
};

const Scene& scene(int faces) {
  static std::map<int, std::unique_ptr<Scene>> cache;
  auto& s = cache[faces];
  if (!s) {
    s = std::make_unique<Scene>();
    s->mesh = mesh_of(faces);
    s->tree = std::make_unique<WindingTree>(s->mesh.vertices, s->mesh.faces);
    s->surface = std::make_unique<SurfaceDistance>(s->mesh);
    const Box b = s->mesh.bounding_box();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 4096; ++k)
      s->points.push_back(b.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(b.size()));
  }
  return *s;
}

void BM_InsideFast(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.tree->at_least_half(s.points[k++ % 4096]));
  state.counters["faces"] = static_cast<double>(s.mesh.faces.size());
}
BENCHMARK(BM_InsideFast)->Arg(1000)->Arg(10000)->Arg(100000);

void BM_InsideBruteForce(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(std::abs(s.tree->winding(s.points[k++ % 4096])) >= 0.5);
  state.counters["faces"] = static_cast<double>(s.mesh.faces.size());
}
BENCHMARK(BM_InsideBruteForce)->Arg(1000)->Arg(10000)->Arg(100000);

void BM_Distance(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(s.surface->distance(s.points[k++ % 4096]));
}
BENCHMARK(BM_Distance)->Arg(1000)->Arg(10000)->Arg(100000);

Box region_around(const SurfaceMesh& m) {
  const Box b = m.bounding_box();
  return Box{b.lo - Vec3(25, 25, 25), b.hi + Vec3(25, 25, 25)};
}

std::vector<Vec3> projected_targets(const SurfaceMesh& m) {
  return project_targets(make_targets(m), 12.0);
}

// sight_clear (clearance by sphere tracing, then inside() every 0.5 m) on 30 m segments between
// random free points around the mesh: the routing graph's edge test.
void BM_SegmentClear(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  static std::map<int, std::unique_ptr<RoutingGraph>> graphs;
  auto& g = graphs[static_cast<int>(state.range(0))];
  RoutingOptions opt;
  opt.lattice_spacing = 30.0;  // a coarse graph: only its segment test is measured
  if (!g)
    g = std::make_unique<RoutingGraph>(*s.surface, region_around(s.mesh), std::span<const Vec3>{},
                                       opt);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<Vec3, Vec3>> segments;
  for (int k = 0; k < 1024; ++k) {
    const Vec3 a = s.points[static_cast<std::size_t>(k)] + Vec3(0, 0, 0);
    segments.emplace_back(a, a + 30.0 * Vec3(u(rng), u(rng), u(rng)).normalized());
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& [a, b] = segments[k++ % segments.size()];
    benchmark::DoNotOptimize(g->sight_clear(a, b, 5.0));
  }
}
BENCHMARK(BM_SegmentClear)->Arg(1000)->Arg(10000)->Arg(100000);

// The whole routing graph (viewpoints for every target, lattice, edges, reachability).
void BM_RoutingGraphBuild(benchmark::State& state) {
  const Scene& s = scene(static_cast<int>(state.range(0)));
  const std::vector<Vec3> projected = projected_targets(s.mesh);
  for (auto _ : state) {
    const RoutingGraph g(*s.surface, region_around(s.mesh), projected, RoutingOptions{});
    benchmark::DoNotOptimize(g.edge_count());
    state.counters["targets"] = static_cast<double>(projected.size());
    state.counters["reachable"] = static_cast<double>(projected.size() - g.unreachable_count());
  }
}
BENCHMARK(BM_RoutingGraphBuild)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace uavinspect

BENCHMARK_MAIN();
