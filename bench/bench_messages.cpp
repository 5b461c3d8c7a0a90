// What a wire sample costs to construct (every take loop and every write constructs one): the
// generated constructors call the type-object registration, which idl/register_once.cmake makes a
// once-per-process step (docs/performance.md, "Type objects registered at every construction").
#include <benchmark/benchmark.h>

#include "uavinspect_msgs.h"

namespace {

template <class T>
void BM_ConstructSample(benchmark::State& state) {
  for (auto _ : state) {
    T s;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK_TEMPLATE(BM_ConstructSample, uavinspect::msgs::PositionSample);
BENCHMARK_TEMPLATE(BM_ConstructSample, uavinspect::msgs::MeasuredState);
BENCHMARK_TEMPLATE(BM_ConstructSample, uavinspect::msgs::Heartbeat);

}  // namespace

BENCHMARK_MAIN();
