#include "quadlab/design/lqi.h"

#include <gtest/gtest.h>

#include "quadlab/core/error.h"
#include "quadlab/design/servo.h"
#include "quadlab/design/specs.h"
#include "quadlab/lti/analysis.h"
#include "test_helpers.h"
#include "testdata_6dof.h"

namespace quadlab::design {
namespace {

using testing::expect_printed;
using testing::rel_diff;

lti::StateSpace plant_of(const Matrix& A_aug, const Matrix& B_aug, const Matrix& C_aug) {
  // The thesis's loops are written augmented; strip the integrators back off (last p states).
  const auto p = C_aug.rows();
  const auto n = A_aug.rows() - p;
  return lti::StateSpace(A_aug.topLeftCorner(n, n), B_aug.topRows(n), C_aug.leftCols(n),
                         Matrix::Zero(p, B_aug.cols()));
}

TEST(Lqi, AltitudeThroughTheAugmentationReproducesTheThesis) {
  const auto l = testdata::altitude();
  const auto plant = plant_of(l.A, l.B, l.C);
  const auto r = lqi(plant, l.Q, l.R);
  EXPECT_LT(rel_diff(r.augmented.A(), l.A), 1e-15);  // Ã = [A 0; −C 0] is the thesis's matrix
  expect_printed(r.Kx(0, 0), "-45.437555", "Kx z");
  expect_printed(r.Kx(0, 1), "-10.322856", "Kx vz");
  expect_printed(r.Ki(0, 0), "100.000000", "Ki");
  EXPECT_EQ(r.K.cols(), 3);
}

TEST(Lqi, AttitudeSplitsIntoKxAndKiAndWarnsAboutTheUncontrollableModes) {
  const auto l = testdata::attitude();
  const auto plant = plant_of(l.A, l.B, l.C);
  const auto r = lqi(plant, l.Q, l.R);
  ASSERT_EQ(r.Kx.cols(), 8);
  ASSERT_EQ(r.Ki.cols(), 3);
  expect_printed(r.Ki(0, 0), "-114.36417", "Ki φ");
  expect_printed(r.Ki(2, 2), "-1.591549", "Ki ψ");
  EXPECT_EQ(r.lqr.uncontrollable_modes.size(), 2u);
  EXPECT_FALSE(r.lqr.warnings.empty());
}

TEST(Lqi, RejectsWrongWeightSizes) {
  const auto l = testdata::altitude();
  const auto plant = plant_of(l.A, l.B, l.C);
  EXPECT_THROW(lqi(plant, Matrix::Identity(2, 2), l.R), InputError);
  EXPECT_THROW(lqi(plant, l.Q, Matrix::Identity(2, 2)), InputError);
}

// Sampled-data loop: the continuous plant and its integrator d = ∫(r − y) integrated by RK4 with
// a fine step, the control held over each sample, u[k] = −K_d [x(kTs); d(kTs)]. Returns the
// trajectory of y at the sample instants and the accumulated continuous cost.
struct SampledRun {
  std::vector<double> y;
  double cost = 0;
};
SampledRun run_sampled(const lti::StateSpace& plant, const Matrix& Kd, const Matrix& Q,
                       const Matrix& R, const Vector& z0, double r_ref, double Ts, int samples,
                       int substeps) {
  const auto n = plant.nx(), p = plant.ny();
  SampledRun out;
  Vector z(n + p + 1);
  z.head(n + p) = z0;
  z(n + p) = 0;
  for (int k = 0; k < samples; ++k) {
    out.y.push_back((plant.C() * z.head(n))(0));
    const Vector u = -Kd * z.head(n + p);
    const auto f = [&](const Vector& s) {
      Vector ds(n + p + 1);
      ds.head(n) = plant.A() * s.head(n) + plant.B() * u;
      ds.segment(n, p) = Vector::Constant(p, r_ref) - plant.C() * s.head(n);
      ds(n + p) = s.head(n + p).dot(Q * s.head(n + p)) + u.dot(R * u);
      return ds;
    };
    z = testing::rk4(f, z, Ts / substeps, substeps);
  }
  out.cost = z(n + p);
  return out;
}

TEST(Lqi, SampledDesignMatchesFineStepSimulationOfTheContinuousOne) {
  const auto l = testdata::altitude();
  const auto plant = plant_of(l.A, l.B, l.C);
  const auto cont = lqi(plant, l.Q, l.R);
  const Vector z0 = (Vector(3) << 0.5, -0.2, 0.1).finished();
  // (1) Cost: the exact sampled-data design's x0ᵀS_d x0 is the continuous cost of the sampled
  // loop (regulation, r = 0). RK4 with 200 substeps: error ≪ 1e-9 relative.
  const double Ts = 0.02;
  const auto disc = lqi_sampled(plant, Ts, l.Q, l.R);
  const auto run = run_sampled(plant, disc.K, l.Q, l.R, z0, 0.0, Ts, 1500, 200);
  const double predicted = z0.dot(disc.lqr.S * z0);
  EXPECT_NEAR(run.cost, predicted, 1e-7 * predicted);
  // … and approaches the continuous optimum from above.
  const double continuous_cost = z0.dot(cont.lqr.S * z0);
  EXPECT_GT(predicted, continuous_cost);
  EXPECT_LT(predicted - continuous_cost, 0.05 * continuous_cost);
  // (2) Gains converge to the continuous ones linearly in Ts.
  const double e1 = rel_diff(lqi_sampled(plant, 0.01, l.Q, l.R).K, cont.K);
  const double e2 = rel_diff(lqi_sampled(plant, 0.001, l.Q, l.R).K, cont.K);
  EXPECT_LT(e2, e1 / 5);
  EXPECT_LT(e2, 1e-2);
  // (3) Step response of the sampled loop follows the continuous closed loop (reference into
  // the integrator), within O(Ts).
  const auto slow = run_sampled(plant, lqi_sampled(plant, 0.001, l.Q, l.R).K, l.Q, l.R,
                                Vector::Zero(3), 1.0, 0.001, 4000, 10);
  const lti::StateSpace cl = integral_closed_loop(plant, cont.Kx, cont.Ki);
  const Matrix& Acl = cl.A();
  Vector x = Vector::Zero(3);
  double worst = 0;
  for (int k = 0; k < 4000; ++k) {
    worst = std::max(worst, std::abs((cl.C() * x)(0) - slow.y[static_cast<std::size_t>(k)]));
    x = testing::rk4([&](const Vector& s) { return Vector(Acl * s + cl.B() * Vector::Ones(1)); }, x,
                     0.001 / 10, 10);
  }
  EXPECT_LT(worst, 0.01);            // 1 % of the unit step at Ts = 1 ms
  EXPECT_NEAR(slow.y.back(), 1.0, 0.02);  // integral action: no offset (4 s ≈ 2.6 settling times)
}

TEST(Lqi, DiscretePlantUsesTheTsScaledAccumulator) {
  const auto l = testdata::altitude();
  const auto plant = plant_of(l.A, l.B, l.C);
  const lti::StateSpace pd(Matrix::Identity(2, 2) + 0.001 * plant.A(), 0.001 * plant.B(),
                           plant.C(), plant.D(), 0.001);
  const auto r = lqi(pd, 0.001 * l.Q, 0.001 * l.R);
  EXPECT_NEAR(r.augmented.A()(2, 0), -0.001, 1e-15);
  EXPECT_NEAR(r.augmented.A()(2, 2), 1.0, 1e-15);
  // Euler-discretized plant and Ts-scaled cost: the gains approach the continuous design, O(Ts).
  EXPECT_LT(rel_diff(r.K, lqi(plant, l.Q, l.R).K), 0.02);
}

TEST(Servo, RigType1ServoMatchesThesisClosedLoop) {
  Matrix A(2, 2), B(2, 2), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 0, 61.78827, -71.70997;
  C << 1, 0;
  const lti::StateSpace plant(A, B, C, Matrix::Zero(1, 2));
  const auto pl = place(A, B, poles_from_specs(0.3, 1.0).poles);
  const auto s = type1_servo(plant, pl.K);
  EXPECT_NEAR(s.Kr(0, 0), pl.K(0, 0), 1e-15);  // the thesis's [K(1,1); K(2,1)]
  EXPECT_NEAR(s.Kr(1, 0), pl.K(1, 0), 1e-15);
  expect_printed(s.closed_loop.A()(1, 0), "-260.51213", "Acl21");
  expect_printed(s.closed_loop.B()(1, 0), "260.51213", "B·k1");
  EXPECT_NEAR(lti::dc_gain(s.closed_loop)(0, 0), 1.0, 1e-12);
}

TEST(Servo, Type1RejectsPlantWithoutIntegrator) {
  const lti::StateSpace plant(-Matrix::Identity(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                              Matrix::Zero(1, 1));
  EXPECT_THROW(type1_servo(plant, Matrix::Ones(1, 1)), InputError);
}

TEST(Servo, IntegralServoPlacesAugmentedPolesAndTracksWithoutOffset) {
  // First-order lag 1/(s + 1) with a constant input disturbance: integral servo poles −2 ± j.
  const lti::StateSpace plant(-Matrix::Identity(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                              Matrix::Zero(1, 1));
  ComplexVector p(2);
  p << Complex(-2, 1), Complex(-2, -1);
  const auto s = integral_servo(plant, p);
  EXPECT_LT(max_pole_error(p, lti::poles(s.closed_loop)), 1e-14);
  EXPECT_NEAR(lti::dc_gain(s.closed_loop)(0, 0), 1.0, 1e-12);
  // Analytic: Ã − B̃K = [−1 − kx, −ki; −1, 0], char. poly s² + (1 + kx)s − ki = s² + 4s + 5.
  EXPECT_NEAR(s.Kx(0, 0), 3.0, 1e-12);
  EXPECT_NEAR(s.Ki(0, 0), -5.0, 1e-12);
}

}  // namespace
}  // namespace quadlab::design
