// One agent's control step (cell, M_V, C_V, the default complete law) on the configs in config/:
// paper-5-complete.yaml (the paper's 132 targets) and bunny-10k.yaml (10 092 targets; needs
// scripts/fetch-structures for data/bunny.xyz). Then the cell integrals alone, by method.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "uavinspect/agent/agent_core.hpp"
#include "uavinspect/config/config.hpp"

namespace uavinspect {
namespace {

const char* const kConfigs[] = {"config/paper-5-complete.yaml", "config/bunny-10k.yaml"};

// The scenario of config `i`, built once per process (the bunny's reconstruction and routing
// graph take minutes): both benchmarks share it.
std::shared_ptr<const Scenario> scenario(int i) {
  static std::map<int, std::shared_ptr<const Scenario>> built;
  auto& s = built[i];
  if (!s)
    s = Scenario::build(load_config(std::filesystem::path(UAVINSPECT_SOURCE_DIR) / kConfigs[i]));
  return s;
}

// UAV 5 (id 4) at its configured start, the other four at theirs: the first cell of the mission,
// stepped again and again at rest.
void BM_AgentStep(benchmark::State& state) {
  const auto world = scenario(static_cast<int>(state.range(0)));
  AgentCore agent(world, 4);
  std::vector<PositionMsg> others;
  for (int j = 0; j < 4; ++j)
    others.push_back({j, 0, 0.0, world->starts[static_cast<std::size_t>(j)]});
  AgentInput in;
  in.measured.p = world->starts[4];
  in.positions = others;
  agent.announce(in.measured);
  std::int64_t k = 1;
  AgentOutput out;
  for (auto _ : state) {
    in.step = k++;
    in.t = static_cast<double>(in.step) * world->config.dt;
    out = agent.step(in);
    benchmark::DoNotOptimize(out.u);
  }
  state.counters["targets"] = static_cast<double>(world->targets.size());
  state.counters["points"] = static_cast<double>(out.diag.integrals.points);
  state.counters["mass"] = out.diag.integrals.mass;
}
BENCHMARK(BM_AgentStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The integrals of that first cell (all weights 1): the default choice (kAuto), the semi-analytic
// method, the adaptive cubature at two tolerances, and kAuto with the tail cut (tail_tol), in
// the same run.
void BM_CellIntegrals(benchmark::State& state) {
  const auto world = scenario(static_cast<int>(state.range(0)));
  std::vector<Generator> others;
  for (int j = 0; j < 4; ++j) others.push_back({j, world->starts[static_cast<std::size_t>(j)]});
  const VoronoiCell cell = voronoi_cell(world->config.region, world->starts[4], 4, others);
  GaussianField field;
  field.centers = world->projected;
  field.weights.assign(field.centers.size(), 1.0);
  field.alpha = world->config.alpha;
  field.beta = world->config.beta;
  IntegrationOptions opt;
  const int mode = static_cast<int>(state.range(1));
  opt.method = mode == 1                ? IntegrationMethod::kAnalytic
               : mode == 2 || mode == 3 ? IntegrationMethod::kCubature
                                        : IntegrationMethod::kAuto;
  opt.rel_tol = mode == 3 ? 1e-5 : 1e-3;  // 1e-3: what AgentCore uses
  if (mode == 4) opt.tail_tol = 1e-4;
  CellIntegrals r;
  for (auto _ : state) {
    r = integrate_cell(cell.polytope, field, world->starts[4], opt);
    benchmark::DoNotOptimize(r.mass);
  }
  state.counters["points"] = static_cast<double>(r.points);
  state.counters["mass"] = r.mass;
}
BENCHMARK(BM_CellIntegrals)
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3, 4}})
    ->ArgNames({"config", "method"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavinspect

BENCHMARK_MAIN();
