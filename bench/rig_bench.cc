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

models::Rig1DofParameters thesis() {
  models::Rig1DofParameters p;
  p.inertia_kg_m2 = 0.01368508;
  p.arm_length_m = 0.21;
  p.motor4 = {4.026559090909073e-3, -4.7910702272727};
  p.motor2 = {4.673127272727251e-3, -5.511436363636337};
  return p;
}

void BM_RigFirmwareSchedule60s(benchmark::State& state) {
  const auto p = thesis();
  models::RigPlantOptions plant;  // affine thrust, motor lag, friction: all on by default
  models::Mpu6050Options imu;     // noise, quantization, complementary filter on
  imu.gyro_bias_deg_s = 0.5;
  sim::RigLoopOptions loop;
  loop.duration_s = 60.0;
  loop.plant_step_s = 1e-3;
  loop.control_period_s = 1e-2;
  loop.saturation = true;
  loop.pwm_quantization = true;
  loop.computation_delay = true;
  Eigen::Matrix2d K;
  K << 1.796473, 0.183891, -2.084943, -0.213420;
  sim::StateFeedbackLaw law(K, K.col(0), 1300.0);
  const auto ref = sim::firmware_schedule(25.0);
  double last = 0.0;
  for (auto _ : state) {
    const auto tr = sim::simulate_rig(p, plant, imu, law, ref, loop);
    last = tr.angle_deg(tr.angle_deg.size() - 1);
    benchmark::DoNotOptimize(last);
  }
  // Real-time factor: simulated seconds per second of wall-clock time.
  state.counters["realtime_factor"] =
      benchmark::Counter(60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["plant_steps_per_s"] =
      benchmark::Counter(60000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RigFirmwareSchedule60s)->Unit(benchmark::kMillisecond);

// The same run writing into one reused trace (simulate_rig's output-argument overload): no
// allocation and no fresh pages per run. The returning overload frees ~480 kB of trace per run;
// glibc gives the heap top back to the kernel and the next run faults the pages in again, which on
// this VM (TLB shoot-downs) cost about as much as the simulation itself.
void BM_RigFirmwareSchedule60sReusedTrace(benchmark::State& state) {
  const auto p = thesis();
  models::RigPlantOptions plant;
  models::Mpu6050Options imu;
  imu.gyro_bias_deg_s = 0.5;
  sim::RigLoopOptions loop;
  loop.duration_s = 60.0;
  loop.plant_step_s = 1e-3;
  loop.control_period_s = 1e-2;
  loop.saturation = true;
  loop.pwm_quantization = true;
  loop.computation_delay = true;
  Eigen::Matrix2d K;
  K << 1.796473, 0.183891, -2.084943, -0.213420;
  sim::StateFeedbackLaw law(K, K.col(0), 1300.0);
  const auto ref = sim::firmware_schedule(25.0);
  sim::RigTrace tr;
  for (auto _ : state) {
    sim::simulate_rig(p, plant, imu, law, ref, loop, tr);
    benchmark::DoNotOptimize(tr.angle_deg.data());
    benchmark::ClobberMemory();
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["plant_steps_per_s"] =
      benchmark::Counter(60000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RigFirmwareSchedule60sReusedTrace)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
