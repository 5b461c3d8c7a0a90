// The centralised tour baseline at 3,000, 20,000 and 100,000 targets (tests/planning/
// tour_fixtures.hpp: a 20 x 20 x 30 m box in Q, targets uniform at random, seed 7, 5 UAVs):
// the plan alone (the routing graph is built before the timed loop; BM_TourWorld times that
// build). Arg 1 = 1: the dense planner (n <= 3000 only), 0: the sparse one. Peak memory: run one
// case under /usr/bin/time -v with --benchmark_filter (docs/algorithm.md, "Baselines").
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "tour_fixtures.hpp"
#include "uavinspect/planning/tour.hpp"

namespace uavinspect {
namespace {

const test::TourWorld& world(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<test::TourWorld>> cache;
  auto& w = cache[n];
  if (!w) w = std::make_unique<test::TourWorld>(n, 7);
  return *w;
}

void BM_TourWorld(benchmark::State& state) {
  for (auto _ : state) {
    const test::TourWorld w(static_cast<std::size_t>(state.range(0)), 7);
    benchmark::DoNotOptimize(w.graph.edge_count());
  }
}
BENCHMARK(BM_TourWorld)
    ->Arg(3000)
    ->Arg(20000)
    ->Arg(100000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

void BM_TourPlan(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const test::TourWorld& w = world(n);
  TourOptions opt;
  opt.dense_max_targets = state.range(1) ? n : 0;
  const std::vector<Vec3> starts = w.starts(5);
  for (auto _ : state) {
    const TourPlan plan = plan_centralised_tours(w.graph, starts, opt);
    state.counters["longest_m"] = plan.longest;
  }
}
BENCHMARK(BM_TourPlan)
    ->Args({3000, 1})
    ->Args({3000, 0})
    ->Args({20000, 0})
    ->Args({100000, 0})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace uavinspect
BENCHMARK_MAIN();
