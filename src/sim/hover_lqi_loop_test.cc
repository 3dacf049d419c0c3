#include "quadlab/sim/hover_lqi_loop.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/sim/hover_lqi_reference.h"

namespace quadlab::sim {
namespace {

TEST(HoverLqiLoop, WorkloadGainStabilisesTheAugmentedModel) {
  const HoverLqiWorkload w = issue8_workload();
  Matrix A, B;
  hover_lqi_augmented_model(w.params, A, B);
  const ComplexVector p = lti::sorted_eigenvalues(A - B * w.K);
  EXPECT_LT(p.real().maxCoeff(), -1e-3);
  EXPECT_EQ(w.params.Iyy_kg_m2, 0.01683);
  EXPECT_EQ(w.steps, 20000);
  EXPECT_EQ(w.dt_s, 1e-3);
}

TEST(HoverLqiLoop, FastEngineEqualsPlainReference) {
  const HoverLqiWorkload w = issue8_workload();
  const HoverLqiSimulator sim(w);
  EXPECT_TRUE(sim.uses_block_gain());
  const LoopState fast = sim.run();
  const LoopState plain = simulate_hover_lqi_plain(w, LoopState::Zero(), 0, w.steps);
  // The two differ only in rounding (fdlibm polynomials vs libm, angle-addition reference, block
  // vs dense gain product): the issue's acceptance bound is 1e-9 on every state.
  EXPECT_LT((fast - plain).cwiseAbs().maxCoeff(), 1e-9) << "fast " << fast.transpose() << "\nplain " << plain.transpose();
  // The run did something: after 20 s the vehicle has climbed ≈ 6 m and follows the helix.
  EXPECT_LT(fast[models::kZ], -5.0);
  EXPECT_NEAR(fast[models::kZ], -0.3 * 20.0, 0.5);
  // Restarting mid-way gives the same end state as one run (t = k·dt is recomputed, not summed).
  const LoopState half = sim.run(LoopState::Zero(), 0, 10000);
  EXPECT_LT((sim.run(half, 10000, 10000) - fast).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(HoverLqiLoop, DenseFallbackWhenGainHasNoBlockStructure) {
  HoverLqiWorkload w = issue8_workload();
  w.K(models::kU1, models::kX) = 1e-3;  // couple x into thrust: block path must not be used
  w.steps = 3000;
  const HoverLqiSimulator sim(w);
  EXPECT_FALSE(sim.uses_block_gain());
  EXPECT_LT((sim.run() - simulate_hover_lqi_plain(w, LoopState::Zero(), 0, w.steps)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((sim.run_stagewise(LoopState::Zero(), 0, w.steps) - simulate_hover_lqi_plain(w, LoopState::Zero(), 0, w.steps))
                .cwiseAbs().maxCoeff(),
            1e-9);
}

// A start away from hover: roll, pitch and rates nonzero, yaw 2.5 rad (beyond π/4, so the stage
// angles' sin/cos take the argument reduction) and integrators preloaded.
LoopState perturbed_start() {
  LoopState s0 = LoopState::Zero();
  s0[models::kX] = 0.4;
  s0[models::kY] = -0.2;
  s0[models::kZ] = 0.3;
  s0[models::kVx] = 0.2;
  s0[models::kVz] = -0.1;
  s0[models::kPhi] = 0.3;
  s0[models::kTheta] = -0.2;
  s0[models::kPsi] = 2.5;
  s0[models::kP] = 0.5;
  s0[models::kQ] = -0.3;
  s0[models::kR] = 0.8;
  s0[kXiX] = 0.05;
  s0[kXiPsi] = -0.1;
  return s0;
}

TEST(HoverLqiLoop, RestructuredStepEqualsStagewiseAndPlainFromAPerturbedStart) {
  HoverLqiWorkload w = issue8_workload();
  w.steps = 4000;
  const HoverLqiSimulator sim(w);
  ASSERT_TRUE(sim.uses_restructured_step());
  const LoopState s0 = perturbed_start();
  const LoopState fast = sim.run(s0, 0, w.steps);
  // Rounding differences only (re-associated RK4 sums, closed-form translational stages, fdlibm vs
  // libm sin/cos): the issue's 1e-9.
  EXPECT_LT((fast - simulate_hover_lqi_plain(w, s0, 0, w.steps)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((fast - sim.run_stagewise(s0, 0, w.steps)).cwiseAbs().maxCoeff(), 1e-9);
  // The yaw excursion was real and has been regulated away (the test is not comparing rest states).
  EXPECT_LT(std::abs(fast[models::kPsi]), 0.5);
  EXPECT_GT(std::abs(fast[kXiPsi] - s0[kXiPsi]), 0.1);
  // Starting later on the helix (t = 7.5 s): the reference phase also needs the reduction.
  const LoopState later = sim.run(s0, 7500, 2000);
  EXPECT_LT((later - simulate_hover_lqi_plain(w, s0, 7500, 2000)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(HoverLqiLoop, EveryInstructionSetPathGivesTheSameBits) {
  // run() picks AVX2 when the CPU has it; the baseline (SSE2) path performs the same IEEE
  // operations lane for lane without FMA, so the results are identical, not merely close.
  HoverLqiWorkload w = issue8_workload();
  w.steps = 3000;
  const HoverLqiSimulator sim(w);
  const LoopState s0 = perturbed_start();
  EXPECT_EQ(sim.run(s0, 0, w.steps), sim.run_baseline_isa(s0, 0, w.steps)) << "run() path " << HoverLqiSimulator::isa();
  w.K(models::kU1, models::kX) = 1e-3;  // dense-gain instantiation too
  const HoverLqiSimulator dense(w);
  ASSERT_FALSE(dense.uses_block_gain());
  EXPECT_EQ(dense.run(s0, 0, w.steps), dense.run_baseline_isa(s0, 0, w.steps));
}

TEST(HoverLqiLoop, FullEulerKinematicsTakesTheGeneralStagewisePath) {
  HoverLqiWorkload w = issue8_workload();
  w.params.kinematics = models::Kinematics::kFullEuler;
  w.steps = 3000;
  const HoverLqiSimulator sim(w);
  EXPECT_FALSE(sim.uses_restructured_step());
  const LoopState s0 = perturbed_start();
  const LoopState full = sim.run(s0, 0, w.steps);
  EXPECT_EQ(full, sim.run_stagewise(s0, 0, w.steps));
  EXPECT_LT((full - simulate_hover_lqi_plain(w, s0, 0, w.steps)).cwiseAbs().maxCoeff(), 1e-9);
  // The kinematics matter from this start: the small-angle run ends elsewhere.
  HoverLqiWorkload ws = w;
  ws.params.kinematics = models::Kinematics::kSmallAngle;
  EXPECT_GT((HoverLqiSimulator(ws).run(s0, 0, w.steps) - full).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(HoverLqiLoop, RejectsBadWorkload) {
  HoverLqiWorkload w = issue8_workload();
  w.dt_s = 0.0;
  EXPECT_THROW(HoverLqiSimulator{w}, InputError);
  w = issue8_workload();
  w.params.mass_kg = -1;
  EXPECT_THROW(HoverLqiSimulator{w}, InputError);
}

}  // namespace
}  // namespace quadlab::sim
