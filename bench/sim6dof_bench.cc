// Issue 8: the 6-DOF closed-loop workload (sim/hover_lqi_loop.h) — fast engine, the plain
// reference implementation and the batch engine (sim/hover_lqi_batch.h) in the same run. Items
// processed = RK4 steps (one control step each); for the batch, trajectory-steps (N trajectories ×
// 20,000 steps per iteration).
//   build/<dir>/bench/sim6dof_bench
//   valgrind --tool=callgrind "--toggle-collect=quadlab::sim::HoverLqiSimulator::run(*"
//     build/<dir>/bench/sim6dof_bench --benchmark_filter='Fast$' --benchmark_min_time=0.001
// (one call of run() = 20,000 steps; divide the collected instructions by 20,000).
#include <benchmark/benchmark.h>

#include <vector>

#include "quadlab/sim/hover_lqi_batch.h"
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
  state.SetLabel(HoverLqiSimulator::isa());
}
BENCHMARK(BM_Sim6dofFast)->Unit(benchmark::kMillisecond);

// The restructured step on the x86-64 baseline (SSE2) code path, what a CPU without AVX2 runs.
void BM_Sim6dofFastBaselineIsa(benchmark::State& state) {
  const HoverLqiSimulator sim(workload());
  for (auto _ : state) {
    LoopState s = sim.run_baseline_isa(LoopState::Zero(), 0, workload().steps);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * workload().steps);
}
BENCHMARK(BM_Sim6dofFastBaselineIsa)->Unit(benchmark::kMillisecond);

// The general stage-by-stage path (HoverLqiSimulator::run_stagewise, the single engine's loop
// before the restructured small-angle step): the baseline of BM_Sim6dofFast in the same run.
void BM_Sim6dofStagewise(benchmark::State& state) {
  const HoverLqiSimulator sim(workload());
  for (auto _ : state) {
    LoopState s = sim.run_stagewise(LoopState::Zero(), 0, workload().steps);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * workload().steps);
}
BENCHMARK(BM_Sim6dofStagewise)->Unit(benchmark::kMillisecond);

void BM_Sim6dofPlain(benchmark::State& state) {
  const HoverLqiWorkload& w = workload();
  for (auto _ : state) {
    LoopState s = simulate_hover_lqi_plain(w, LoopState::Zero(), 0, w.steps);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * w.steps);
}
BENCHMARK(BM_Sim6dofPlain)->Unit(benchmark::kMillisecond);

// N copies of the issue-8 trajectory through the batch engine (SIMD lanes across trajectories).
void BM_Sim6dofBatch(benchmark::State& state) {
  const HoverLqiWorkload& w = workload();
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  const std::vector<HoverLqiTrajectory> trajectories(static_cast<size_t>(state.range(0)), issue8_trajectory(w));
  HoverLqiBatchOptions opt;
  opt.steps = w.steps;
  HoverLqiBatchResult out;
  for (auto _ : state) {
    batch.run(trajectories, opt, out);
    benchmark::DoNotOptimize(out.final_state.data());
  }
  state.SetItemsProcessed(state.iterations() * w.steps * state.range(0));
  state.SetLabel(HoverLqiBatchSimulator::isa());
}
BENCHMARK(BM_Sim6dofBatch)->Arg(8)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
