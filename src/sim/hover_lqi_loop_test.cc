#include "quadlab/sim/hover_lqi_loop.h"

#include <gtest/gtest.h>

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
