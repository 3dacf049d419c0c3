#include "quadlab/sim/hover_lqi_batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "quadlab/core/error.h"
#include "quadlab/sim/hover_lqi_reference.h"

namespace quadlab::sim {
namespace {

using models::Input6;
using models::QuadrotorParams;

// A plain, stage-by-stage implementation of the batch loop with the actuator (hover_lqi_batch.h):
// quadrotor_derivative with libm trig at every stage, the reference's sin/cos at every stage, the
// dense gain, the lag's exact solution evaluated at each stage time. Independent of the kernel's
// restructured arithmetic.
LoopState plain_with_actuator(const HoverLqiController& c, const HoverLqiTrajectory& tr, long steps) {
  const HelixReference& R = c.reference;
  const double h = c.dt_s;
  const double tau = tr.motor_time_constant_s;
  LoopState s = tr.initial_state;
  Input6 a = Input6::Zero();
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    LoopState ref = LoopState::Zero();
    ref[models::kX] = R.x0_m + R.radius_m * std::sin(R.rate_rad_s * t);
    ref[models::kY] = R.y0_m + R.radius_m * std::cos(R.rate_rad_s * t);
    ref[models::kZ] = R.z0_m + R.climb_rate_m_s * t;
    ref[models::kVx] = R.radius_m * R.rate_rad_s * std::cos(R.rate_rad_s * t);
    ref[models::kVy] = -R.radius_m * R.rate_rad_s * std::sin(R.rate_rad_s * t);
    ref[models::kVz] = R.climb_rate_m_s;
    ref[models::kPsi] = R.yaw_rad;
    const Input6 u = Input6(c.hover_thrust_N, 0, 0, 0) - c.K * (s - ref);
    if (k == 0) a = u;
    const auto applied = [&](double frac) {
      const double alpha = tau > 0.0 ? std::exp(-frac * h / tau) : 0.0;
      const Input6 w = u + (a - u) * alpha;
      return Input6(tr.input_gain.cwiseProduct(w) + tr.input_offset);
    };
    const auto f = [&](double tt, const LoopState& z, const Input6& U) {
      LoopState dz;
      dz.head<12>() = models::quadrotor_derivative<double>(tr.vehicle, models::State6(z.head<12>()), U);
      dz[kXiX] = z[models::kX] - (R.x0_m + R.radius_m * std::sin(R.rate_rad_s * tt));
      dz[kXiY] = z[models::kY] - (R.y0_m + R.radius_m * std::cos(R.rate_rad_s * tt));
      dz[kXiZ] = z[models::kZ] - (R.z0_m + R.climb_rate_m_s * tt);
      dz[kXiPsi] = z[models::kPsi] - R.yaw_rad;
      return dz;
    };
    const LoopState k1 = f(t, s, applied(0.0));
    const LoopState k2 = f(t + 0.5 * h, LoopState(s + 0.5 * h * k1), applied(0.5));
    const LoopState k3 = f(t + 0.5 * h, LoopState(s + 0.5 * h * k2), applied(0.5));
    const LoopState k4 = f(t + h, LoopState(s + h * k3), applied(1.0));
    s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    a = u + (a - u) * (tau > 0.0 ? std::exp(-h / tau) : 0.0);
  }
  return s;
}

// Trajectories with varied vehicles and initial states (ideal actuator).
std::vector<HoverLqiTrajectory> varied_trajectories(const HoverLqiWorkload& w, int n) {
  std::vector<HoverLqiTrajectory> out;
  for (int i = 0; i < n; ++i) {
    HoverLqiTrajectory t = issue8_trajectory(w);
    t.vehicle.Ixx_kg_m2 *= 1.0 + 0.03 * i;
    t.vehicle.Iyy_kg_m2 *= 1.0 - 0.02 * i;
    t.vehicle.Izz_kg_m2 *= 1.0 + 0.01 * i;
    t.vehicle.rotor_inertia_kg_m2 *= 1.0 + 0.1 * i;
    t.initial_state[models::kX] = 0.1 * i;
    t.initial_state[models::kPhi] = 0.02 * (i % 3);
    t.initial_state[models::kR] = -0.05 * (i % 2);
    out.push_back(t);
  }
  return out;
}

TEST(HoverLqiBatch, EqualsSingleRuns) {
  // Ideal actuator, mass and g of the workload (so ū = m g is the vehicle's own, as
  // HoverLqiSimulator assumes), other vehicle constants and initial states varied; 11 trajectories
  // so that the last SIMD block is partly padding.
  HoverLqiWorkload w = issue8_workload();
  w.steps = 3000;
  const auto trajectories = varied_trajectories(w, 11);
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  EXPECT_TRUE(batch.uses_block_gain());
  HoverLqiBatchOptions opt;
  opt.steps = w.steps;
  const HoverLqiBatchResult res = batch.run(trajectories, opt);
  ASSERT_EQ(res.final_state.size(), trajectories.size());
  for (size_t i = 0; i < trajectories.size(); ++i) {
    HoverLqiWorkload wi = w;
    wi.params = trajectories[i].vehicle;
    // The batch kernel run for one trajectory in scalar code: same IEEE operations per lane, no
    // contraction, so bitwise equality is expected.
    const LoopState kernel1 = detail::hover_lqi_run_single(HoverLqiController::from_workload(wi), true,
                                                           wi.params, trajectories[i].initial_state, 0, w.steps);
    EXPECT_EQ(res.final_state[i], kernel1) << "trajectory " << i;
    EXPECT_TRUE(res.finite[i]);
    // The single-trajectory engine (stage-by-stage RK4, sequential gain sums): the same RK4 step
    // with its sums associated differently, so the two differ by accumulated rounding only. Observed
    // 2.0–2.3e-11 after 3,000 steps (not the 1e-12 hoped for: the closed loop with integral action
    // carries the per-step rounding differences along); bound 1e-10.
    const LoopState si = HoverLqiSimulator(wi).run(trajectories[i].initial_state, 0, w.steps);
    EXPECT_LT((res.final_state[i] - si).cwiseAbs().maxCoeff(), 1e-10) << "trajectory " << i;
    // And the independent plain reference agrees to the issue's 1e-9.
    EXPECT_LT((res.final_state[i] - simulate_hover_lqi_plain(wi, trajectories[i].initial_state, 0, w.steps)).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Trajectories differ (the test is not comparing copies of one run).
  EXPECT_GT((res.final_state[0] - res.final_state[10]).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(HoverLqiBatch, ResultDoesNotDependOnPositionInBatch) {
  HoverLqiWorkload w = issue8_workload();
  auto trajectories = varied_trajectories(w, 9);
  for (int i = 0; i < 9; ++i) {  // masses, actuators and lags vary too
    trajectories[i].vehicle.mass_kg *= 1.0 + 0.04 * (i - 4);
    trajectories[i].input_gain[models::kU1] = 1.0 + 0.01 * i;
    trajectories[i].input_offset[models::kU4] = 1e-4 * i;
    trajectories[i].motor_time_constant_s = 0.005 * (i % 4);
  }
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  HoverLqiBatchOptions opt;
  opt.steps = 2000;
  const HoverLqiBatchResult all = batch.run(trajectories, opt);
  std::vector<HoverLqiTrajectory> reversed(trajectories.rbegin(), trajectories.rend());
  const HoverLqiBatchResult rev = batch.run(reversed, opt);
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const HoverLqiBatchResult one = batch.run(std::span(&trajectories[i], 1), opt);
    EXPECT_EQ(one.final_state[0], all.final_state[i]) << "trajectory " << i;
    EXPECT_EQ(rev.final_state[trajectories.size() - 1 - i], all.final_state[i]) << "trajectory " << i;
  }
}

TEST(HoverLqiBatch, SameBitsOnEverySimdCodePath) {
  // SSE2 (2 lanes), AVX2 (4) and AVX-512 (8) code, where this CPU has them: no FMA contraction,
  // lane-wise IEEE operations, so the results must be identical (the claim that a campaign's
  // results do not depend on the machine it runs on).
  const HoverLqiWorkload w = issue8_workload();
  auto trajectories = varied_trajectories(w, 13);
  for (int i = 0; i < 13; ++i) trajectories[i].motor_time_constant_s = 0.004 * (i % 3);
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  HoverLqiBatchOptions opt;
  opt.steps = 2000;
  const HoverLqiBatchResult best = batch.run(trajectories, opt);
  const int top = detail::set_batch_isa_limit(2);
  for (int level = 0; level < top; ++level) {
    EXPECT_EQ(detail::set_batch_isa_limit(level), level);
    const HoverLqiBatchResult r = batch.run(trajectories, opt);
    for (size_t i = 0; i < trajectories.size(); ++i) {
      EXPECT_EQ(r.final_state[i], best.final_state[i]) << "level " << level << " trajectory " << i;
    }
  }
  detail::set_batch_isa_limit(2);
}

TEST(HoverLqiBatch, ActuatorGainOffsetAndLagMatchPlainImplementation) {
  const HoverLqiWorkload w = issue8_workload();
  HoverLqiController c = HoverLqiController::from_workload(w);
  c.hover_thrust_N = 1.0 * 9.81;  // controller's nominal mass differs from the vehicle's
  c.reference.x0_m = 0.2;
  c.reference.yaw_rad = 0.1;
  std::vector<HoverLqiTrajectory> trajectories(3, issue8_trajectory(w));
  trajectories[0].input_gain = Input6(1.05, 0.98, 1.02, 1.0);
  trajectories[0].input_offset = Input6(-0.1, 1e-3, 0.0, -2e-4);
  trajectories[1].motor_time_constant_s = 0.03;
  trajectories[1].vehicle.mass_kg = 1.2;
  trajectories[2] = trajectories[0];
  trajectories[2].motor_time_constant_s = 0.015;
  trajectories[2].initial_state[models::kTheta] = 0.05;
  const long steps = 5000;
  const HoverLqiBatchSimulator batch(c);
  HoverLqiBatchOptions opt;
  opt.steps = steps;
  const HoverLqiBatchResult res = batch.run(trajectories, opt);
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const LoopState ref = plain_with_actuator(c, trajectories[i], steps);
    // Rounding only (libm vs fdlibm polynomials, re-associated RK4): the issue's 1e-9.
    EXPECT_LT((res.final_state[i] - ref).cwiseAbs().maxCoeff(), 1e-9) << "trajectory " << i << "\nbatch "
                                                                       << res.final_state[i].transpose()
                                                                       << "\nplain " << ref.transpose();
  }
  // The actuator terms matter: the lagged run differs from the ideal one by far more than 1e-9.
  HoverLqiTrajectory ideal = trajectories[1];
  ideal.motor_time_constant_s = 0.0;
  EXPECT_GT((batch.run(std::span(&ideal, 1), opt).final_state[0] - res.final_state[1]).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(HoverLqiBatch, RecordsSamplesEqualToShorterRuns) {
  const HoverLqiWorkload w = issue8_workload();
  const auto trajectories = varied_trajectories(w, 3);
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  HoverLqiBatchOptions opt;
  opt.steps = 1050;
  opt.record_every = 250;
  const HoverLqiBatchResult res = batch.run(trajectories, opt);
  ASSERT_EQ(res.samples_per_trajectory, 5);
  ASSERT_EQ(res.samples.size(), 15u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(res.samples[i * 5], trajectories[i].initial_state);
    for (long j = 1; j < 5; ++j) {
      HoverLqiBatchOptions shorter;
      shorter.steps = 250 * j;
      EXPECT_EQ(res.samples[i * 5 + j], batch.run(std::span(&trajectories[i], 1), shorter).final_state[0]);
    }
  }
  // Continuing from a later first_step equals one long run (t = k·dt is recomputed, not summed).
  HoverLqiBatchOptions first;
  first.steps = 600;
  HoverLqiBatchOptions second;
  second.steps = 450;
  second.first_step = 600;
  HoverLqiTrajectory cont = trajectories[2];
  cont.initial_state = batch.run(std::span(&trajectories[2], 1), first).final_state[0];
  EXPECT_EQ(batch.run(std::span(&cont, 1), second).final_state[0], res.final_state[2]);
}

TEST(HoverLqiBatch, DenseGainPathMatchesPlain) {
  HoverLqiWorkload w = issue8_workload();
  w.K(models::kU1, models::kX) = 1e-3;
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  EXPECT_FALSE(batch.uses_block_gain());
  HoverLqiBatchOptions opt;
  opt.steps = 3000;
  const HoverLqiTrajectory t = issue8_trajectory(w);
  const LoopState b = batch.run(std::span(&t, 1), opt).final_state[0];
  EXPECT_LT((b - simulate_hover_lqi_plain(w, LoopState::Zero(), 0, opt.steps)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(HoverLqiBatch, DivergingTrajectoryIsFlaggedAndOthersUnaffected) {
  const HoverLqiWorkload w = issue8_workload();
  std::vector<HoverLqiTrajectory> trajectories(2, issue8_trajectory(w));
  trajectories[1].input_gain[models::kU2] = -1.0;  // roll moment reversed: unstable
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  HoverLqiBatchOptions opt;
  opt.steps = 20000;
  const HoverLqiBatchResult res = batch.run(trajectories, opt);
  EXPECT_TRUE(res.finite[0]);
  EXPECT_FALSE(res.finite[1] && res.final_state[1].cwiseAbs().maxCoeff() < 1e3);
  EXPECT_EQ(res.final_state[0], detail::hover_lqi_run_single(HoverLqiController::from_workload(w), true, w.params,
                                                              LoopState::Zero(), 0, opt.steps));
  EXPECT_LT((res.final_state[0] - HoverLqiSimulator(w).run()).cwiseAbs().maxCoeff(), 1e-9);  // rounding (see above)
}

TEST(HoverLqiBatch, RejectsBadInputNamingTheTrajectory) {
  const HoverLqiWorkload w = issue8_workload();
  HoverLqiController c = HoverLqiController::from_workload(w);
  c.dt_s = -1;
  EXPECT_THROW(HoverLqiBatchSimulator{c}, InputError);
  c = HoverLqiController::from_workload(w);
  c.K(0, 0) = NAN;
  EXPECT_THROW(HoverLqiBatchSimulator{c}, InputError);
  const HoverLqiBatchSimulator batch(HoverLqiController::from_workload(w));
  std::vector<HoverLqiTrajectory> t(3, issue8_trajectory(w));
  t[2].motor_time_constant_s = -0.01;
  try {
    batch.run(t, HoverLqiBatchOptions{});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory 2"), std::string::npos) << e.what();
  }
  t[2] = issue8_trajectory(w);
  t[1].vehicle.kinematics = models::Kinematics::kFullEuler;
  EXPECT_THROW(batch.run(t, HoverLqiBatchOptions{}), InputError);
  t[1] = issue8_trajectory(w);
  t[0].vehicle.mass_kg = 0.0;
  EXPECT_THROW(batch.run(t, HoverLqiBatchOptions{}), InputError);
  t[0] = issue8_trajectory(w);
  HoverLqiBatchOptions bad;
  bad.steps = -1;
  EXPECT_THROW(batch.run(t, bad), InputError);
  EXPECT_TRUE(batch.run(std::span<const HoverLqiTrajectory>(), HoverLqiBatchOptions{}).final_state.empty());
}

}  // namespace
}  // namespace quadlab::sim
