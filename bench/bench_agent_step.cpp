// One agent's control step (cell, M_V, C_V, control) at the paper's 132 targets and at 10^4.
#include <benchmark/benchmark.h>

#include "uavinspect/agent/agent_core.hpp"

namespace uavinspect {
namespace {

// A box surface without a bottom, its faces split into an n x m grid of quads (2 triangles each).
SurfaceMesh grid_box(const Box& b, int nx, int ny, int nz) {
  SurfaceMesh m;
  auto add = [&](const Vec3& o, const Vec3& du, const Vec3& dv, int nu, int nv) {
    const int base = static_cast<int>(m.vertices.size());
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) m.vertices.push_back(o + du * (double(i) / nu) + dv * (double(j) / nv));
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const int a = base + j * (nu + 1) + i, c = a + nu + 1;
        m.faces.push_back({a, a + 1, c + 1});
        m.faces.push_back({a, c + 1, c});
      }
  };
  const Vec3 s = b.size();
  add(Vec3(b.lo.x(), b.lo.y(), b.hi.z()), Vec3(s.x(), 0, 0), Vec3(0, s.y(), 0), nx, ny);  // roof
  add(b.lo, Vec3(0, 0, s.z()), Vec3(s.x(), 0, 0), nz, nx);                                 // y = lo
  add(Vec3(b.lo.x(), b.hi.y(), b.lo.z()), Vec3(s.x(), 0, 0), Vec3(0, 0, s.z()), nx, nz);  // y = hi
  add(b.lo, Vec3(0, s.y(), 0), Vec3(0, 0, s.z()), ny, nz);                                 // x = lo
  add(Vec3(b.hi.x(), b.lo.y(), b.lo.z()), Vec3(0, 0, s.z()), Vec3(0, s.y(), 0), nz, ny);  // x = hi
  return m;
}

std::shared_ptr<Scenario> make_world(bool large) {
  auto w = std::make_shared<Scenario>();
  w->config = default_scenario();
  w->config.law = LawVariant::kPaperNormalised;
  const Box& q = w->config.region;
  if (large) {
    const Box obj{Vec3(q.center().x() - 78, q.center().y() - 39, 0), Vec3(q.center().x() + 78, q.center().y() + 39, 26)};
    w->mesh = grid_box(obj, 56, 28, 11);  // 10549 targets (vertices + facet centres)
  } else {
    w->mesh = make_paper_standin(q);
  }
  w->targets = make_targets(w->mesh);
  w->projected = project_targets(w->targets, w->config.projection_offset);
  w->surface = std::make_unique<SurfaceDistance>(w->mesh);
  w->starts = w->config.start.positions;
  w->inspection_radius = w->config.inspection_r;
  return w;
}

void BM_AgentStep(benchmark::State& state) {
  const bool large = state.range(0) != 0;
  auto world = make_world(large);
  AgentCore agent(world, 4);
  std::vector<PositionMsg> others;
  for (int j = 0; j < 4; ++j) others.push_back({j, 0, 0.0, world->starts[static_cast<std::size_t>(j)]});
  AgentInput in;
  in.measured.p = world->starts[4];
  in.positions = others;
  agent.announce(in.measured);
  std::int64_t k = 1;
  for (auto _ : state) {
    in.step = k++;
    AgentOutput out = agent.step(in);
    benchmark::DoNotOptimize(out.u);
  }
  state.counters["targets"] = static_cast<double>(world->targets.size());
}
BENCHMARK(BM_AgentStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The integrals of one paper-scenario cell (UAV 5 at the Section VI-B start, 132 Gaussians):
// the semi-analytic method against the adaptive cubature at two tolerances, in the same run.
void BM_CellIntegrals(benchmark::State& state) {
  auto world = make_world(false);
  std::vector<Generator> others;
  for (int j = 0; j < 4; ++j) others.push_back({j, world->starts[static_cast<std::size_t>(j)]});
  const VoronoiCell cell = voronoi_cell(world->config.region, world->starts[4], 4, others);
  GaussianField field;
  field.centers = world->projected;
  field.weights.assign(field.centers.size(), 1.0);
  IntegrationOptions opt;
  const int mode = static_cast<int>(state.range(0));
  opt.method = mode == 0 ? IntegrationMethod::kAnalytic : IntegrationMethod::kCubature;
  opt.rel_tol = mode == 1 ? 1e-3 : 1e-5;
  for (auto _ : state) {
    CellIntegrals r = integrate_cell(cell.polytope, field, world->starts[4], opt);
    benchmark::DoNotOptimize(r.mass);
  }
}
BENCHMARK(BM_CellIntegrals)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavinspect

BENCHMARK_MAIN();
