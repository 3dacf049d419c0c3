// Issue 8: the 6-DOF closed-loop workload (sim/hover_lqi_loop.h) — fast engine and the plain
// reference implementation in the same run. Items processed = RK4 steps (one control step each).
//   build/<dir>/bench/sim6dof_bench
//   valgrind --tool=callgrind build/<dir>/bench/sim6dof_bench --benchmark_filter=Fast ...
#include <benchmark/benchmark.h>

#include "quadlab/sim/hover_lqi_loop.h"
#include "quadlab/sim/hover_lqi_reference.h"

namespace {

using namespace quadlab::sim;

const HoverLqiWorkload& workload() {
  static const HoverLqiWorkload w = issue8_workload();
  return w;
}

void BM_Sim6dofFast(benchmark::State& state) {
  const HoverLqiSimulator sim(workload());
  for (auto _ : state) {
    LoopState s = sim.run();
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * workload().steps);
}
BENCHMARK(BM_Sim6dofFast)->Unit(benchmark::kMillisecond);

void BM_Sim6dofPlain(benchmark::State& state) {
  const HoverLqiWorkload& w = workload();
  for (auto _ : state) {
    LoopState s = simulate_hover_lqi_plain(w, LoopState::Zero(), 0, w.steps);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * w.steps);
}
BENCHMARK(BM_Sim6dofPlain)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
