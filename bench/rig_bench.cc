// The 1-DOF rig simulated as its firmware runs it: the 60 s reference schedule of Appendix B with
// every effect on (affine thrust curves, motor lag, pivot friction, PWM truncation, one-sample
// delay, saturation, MPU6050 noise/bias/quantization + complementary filter), controller at
// 10 ms, RK4 plant steps of 1 ms. Reports the real-time factor (simulated s per wall-clock s).
// Run: build/<preset>/bench/rig_bench   (docs/PERFORMANCE.md, "1-DOF rig simulation")
#include <benchmark/benchmark.h>

#include "quadlab/models/rig_1dof.h"
#include "quadlab/sim/rig_sampled_loop.h"

namespace {

using namespace quadlab;

// The firmware scenario both benchmarks run: the thesis rig (its two motor fits), every plant and
// sensor effect on, the printed 1-DOF gains, the 25° schedule.
struct FirmwareScenario {
  models::Rig1DofParameters rig;
  models::RigPlantOptions plant;  // affine thrust, motor lag, friction: all on by default
  models::Mpu6050Options imu;     // noise, quantization, complementary filter on
  sim::RigLoopOptions loop;
  Eigen::Matrix2d K;
  sim::RigReference reference = sim::firmware_schedule(25.0);

  FirmwareScenario() {
    rig.inertia_kg_m2 = 0.01368508;
    rig.arm_length_m = 0.21;
    rig.motor4 = {4.026559090909073e-3, -4.7910702272727};
    rig.motor2 = {4.673127272727251e-3, -5.511436363636337};
    imu.gyro_bias_deg_s = 0.5;
    loop.duration_s = 60.0;
    loop.plant_step_s = 1e-3;
    loop.control_period_s = 1e-2;
    loop.saturation = true;
    loop.pwm_quantization = true;
    loop.computation_delay = true;
    K << 1.796473, 0.183891, -2.084943, -0.213420;
  }
  sim::StateFeedbackLaw law() const { return sim::StateFeedbackLaw(K, K.col(0), 1300.0); }
};

// Real-time factor (simulated seconds per wall-clock second) and plant steps per second.
void set_rate_counters(benchmark::State& state, const FirmwareScenario& sc) {
  const double runs = static_cast<double>(state.iterations());
  state.counters["realtime_factor"] = benchmark::Counter(sc.loop.duration_s * runs, benchmark::Counter::kIsRate);
  state.counters["plant_steps_per_s"] =
      benchmark::Counter(sc.loop.duration_s / sc.loop.plant_step_s * runs, benchmark::Counter::kIsRate);
}

void BM_RigFirmwareSchedule60s(benchmark::State& state) {
  const FirmwareScenario sc;
  auto law = sc.law();
  for (auto _ : state) {
    const auto tr = sim::simulate_rig(sc.rig, sc.plant, sc.imu, law, sc.reference, sc.loop);
    benchmark::DoNotOptimize(tr.angle_deg(tr.angle_deg.size() - 1));
  }
  set_rate_counters(state, sc);
}
BENCHMARK(BM_RigFirmwareSchedule60s)->Unit(benchmark::kMillisecond);

// The same run writing into one reused trace (simulate_rig's output-argument overload): no
// allocation and no fresh pages per run. The returning overload frees ~480 kB of trace per run;
// glibc gives the heap top back to the kernel and the next run faults the pages in again, which on
// this VM (TLB shoot-downs) cost about as much as the simulation itself.
void BM_RigFirmwareSchedule60sReusedTrace(benchmark::State& state) {
  const FirmwareScenario sc;
  auto law = sc.law();
  sim::RigTrace tr;
  for (auto _ : state) {
    sim::simulate_rig(sc.rig, sc.plant, sc.imu, law, sc.reference, sc.loop, tr);
    benchmark::DoNotOptimize(tr.angle_deg.data());
    benchmark::ClobberMemory();
  }
  set_rate_counters(state, sc);
}
BENCHMARK(BM_RigFirmwareSchedule60sReusedTrace)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
