// Issue 5: the complex-helix trajectory (eq. 4.3, 250 s, the longest) on the nonlinear plant with
// the designed (time-scale-separated) cascade and rotor saturation, through the study's
// sampled-data loop (studies/hover_6dof.h). Items = RK4 steps of 1 ms; real-time factor =
// items_per_second × 1 ms.
#include <benchmark/benchmark.h>

#include "quadlab/studies/hover_6dof.h"

namespace {

using namespace quadlab;

struct Setup {
  studies::HoverLoopConfig cfg;
  Setup() {
    const studies::Hover6dofStudy s = studies::thesis_study();
    const auto loops = studies::design_thesis_loops(s.vehicle, s.attitude, s.altitude, s.xy);
    const auto cascade = studies::design_cascade(s.vehicle, loops, s.xy, 5.0);
    cfg.params = s.vehicle;
    cfg.gains = loops.gains();
    cfg.gains.K_xy = cascade.K_xy;
    cfg.plant = studies::PlantKind::kNonlinear;
    cfg.xy_loop = true;
    cfg.saturate = true;
    cfg.rotor_limits = s.rotor_limits;
    cfg.dt_s = 1e-3;
  }
};

void BM_ComplexHelixNonlinear(benchmark::State& state) {
  static const Setup setup;
  const long steps = 250000;
  const auto refs = [](double t) {
    const auto p = sim::trajectory_reference(sim::Trajectory::kComplexHelix, t);
    studies::HoverReferences r;
    r.x = p.position_m.x();
    r.y = p.position_m.y();
    r.z = p.position_m.z();
    return r;
  };
  for (auto _ : state) {
    const auto run = studies::simulate_hover_loop(setup.cfg, refs, steps, 100);
    benchmark::DoNotOptimize(run.states.data());
  }
  state.SetItemsProcessed(state.iterations() * steps);
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * 1e-3, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ComplexHelixNonlinear)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
