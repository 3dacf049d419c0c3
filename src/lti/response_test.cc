#include "quadlab/lti/response.h"

#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/core/error.h"

namespace quadlab::lti {
namespace {

StateSpace lag(double K, double tau) {  // K/(τs + 1)
  return StateSpace(Matrix::Constant(1, 1, -1.0 / tau), Matrix::Constant(1, 1, K / tau),
                    Matrix::Ones(1, 1), Matrix::Zero(1, 1));
}

StateSpace double_integrator() {
  Matrix A(2, 2);
  A << 0, 1, 0, 0;
  Matrix B(2, 1);
  B << 0, 1;
  Matrix C(1, 2);
  C << 1, 0;
  return StateSpace(A, B, C, Matrix::Zero(1, 1));
}

// Exact discretization: errors are rounding only (1e-12 absolute on O(1) responses).
constexpr double kExact = 1e-12;

TEST(Response, StepOfFirstOrderLagIsExactOnTheGrid) {
  const auto r = step(lag(2.0, 0.5), 0, TimeGridOptions{.t_final_s = 3.0, .dt_s = 0.01});
  ASSERT_EQ(r.t.size(), 301);
  EXPECT_NEAR(r.t(300), 3.0, 1e-12);
  ASSERT_EQ(r.y.rows(), 1);
  ASSERT_EQ(r.x.rows(), 1);
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y(0, k), 2.0 * (1.0 - std::exp(-r.t(k) / 0.5)), kExact) << k;
  }
}

TEST(Response, StepOfDoubleIntegratorIsParabola) {
  const auto r = step(double_integrator(), 0, TimeGridOptions{.t_final_s = 10.0, .dt_s = 0.1});
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y(0, k), r.t(k) * r.t(k) / 2.0, 1e-11 * (1 + r.t(k) * r.t(k))) << k;
    EXPECT_NEAR(r.x(1, k), r.t(k), 1e-12 * (1 + r.t(k)));
  }
}

TEST(Response, FohIsExactForRampInputZohIsNot) {
  // Integrator driven by u = t: y = t²/2. FOH interpolates the ramp exactly; ZOH lags by h·t/2.
  const StateSpace integ(Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                         Matrix::Zero(1, 1));
  const Vector t = Vector::LinSpaced(51, 0.0, 5.0);
  const Matrix u = t.transpose();
  const auto f = lsim(integ, u, t, {.hold = InputHold::kFoh, .x0 = {}});
  const auto z = lsim(integ, u, t, {.hold = InputHold::kZoh, .x0 = {}});
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(f.y(0, k), t(k) * t(k) / 2.0, kExact * 10) << k;
    EXPECT_NEAR(z.y(0, k), t(k) * t(k) / 2.0 - 0.1 * t(k) / 2.0, kExact * 10) << k;
  }
}

TEST(Response, NonuniformGridDiscretizesPerStep) {
  // Steps of 0.01, 0.05, 0.2 and jitter: the lag step response is still exact at every sample.
  std::vector<double> tv{0.0};
  for (int k = 0; k < 40; ++k) tv.push_back(tv.back() + (k % 3 == 0 ? 0.01 : k % 3 == 1 ? 0.05 : 0.2));
  for (int k = 0; k < 40; ++k) tv.push_back(tv.back() + 0.01 * (1.0 + 0.1 * std::sin(k)));
  const Vector t = Eigen::Map<const Vector>(tv.data(), static_cast<Eigen::Index>(tv.size()));
  const auto r = step(lag(1.0, 0.3), 0, t);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(r.y(0, k), 1.0 - std::exp(-t(k) / 0.3), kExact) << k;
  }
  // FOH on the nonuniform grid: integrator with u = t is exact.
  const StateSpace integ(Matrix::Zero(1, 1), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                         Matrix::Zero(1, 1));
  const auto f = lsim(integ, t.transpose(), t, {.hold = InputHold::kFoh, .x0 = {}});
  for (Eigen::Index k = 0; k < t.size(); ++k) EXPECT_NEAR(f.y(0, k), t(k) * t(k) / 2, 1e-11);
}

TEST(Response, DiscreteRecursionAndFeedthrough) {
  // x[k+1] = 0.5 x[k] + u[k], y = 2x + 3u, u = 1: x = 0, 1, 1.5, 1.75; y = 3, 5, 6, 6.5.
  const StateSpace d(Matrix::Constant(1, 1, 0.5), Matrix::Ones(1, 1), Matrix::Constant(1, 1, 2.0),
                     Matrix::Constant(1, 1, 3.0), 0.1);
  const auto r = step(d, 0, TimeGridOptions{.t_final_s = 0.3});
  ASSERT_EQ(r.t.size(), 4);
  EXPECT_NEAR(r.t(3), 0.3, 1e-15);
  const double y[] = {3, 5, 6, 6.5};
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(r.y(0, k), y[k]);
  // Impulse (unit pulse u[0] = 1, as Octave): y = 3, 2, 1, 0.5.
  const auto i = impulse(d, 0, TimeGridOptions{.t_final_s = 0.3});
  const double yi[] = {3, 2, 1, 0.5};
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(i.y(0, k), yi[k]);
}

TEST(Response, ContinuousImpulseAndInitial) {
  const auto r = impulse(lag(2.0, 0.5), 0, TimeGridOptions{.t_final_s = 2.0, .dt_s = 0.05});
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y(0, k), 4.0 * std::exp(-r.t(k) / 0.5), 1e-11) << k;
  }
  // Harmonic oscillator ẍ = −ω²x from x(0) = 1: cos(ωt).
  Matrix A(2, 2);
  A << 0, 1, -9, 0;
  const auto osc = StateSpace::full_state(A, Matrix::Zero(2, 1));
  const auto f = initial(osc, Vector::Unit(2, 0), TimeGridOptions{.t_final_s = 5, .dt_s = 0.01});
  ASSERT_EQ(f.y.rows(), 2);
  for (Eigen::Index k = 0; k < f.t.size(); ++k) {
    EXPECT_NEAR(f.y(0, k), std::cos(3 * f.t(k)), 1e-11) << k;
    EXPECT_NEAR(f.y(1, k), -3 * std::sin(3 * f.t(k)), 1e-11) << k;
  }
}

TEST(Response, MimoStepSelectsInput) {
  Matrix A(2, 2);
  A << -1, 0, 0, -2;
  const auto s = StateSpace::full_state(A, Matrix::Identity(2, 2));
  const auto r = step(s, 1, TimeGridOptions{.t_final_s = 1, .dt_s = 0.1});
  EXPECT_DOUBLE_EQ(r.y.row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(r.y(1, 10), 0.5 * (1 - std::exp(-2.0)), kExact);
  EXPECT_THROW(step(s, 2), InputError);
  EXPECT_THROW(step(s, -1), InputError);
}

TEST(Response, AutomaticGridCoversSlowestModeAndResolvesFastest) {
  Matrix A(2, 2);
  A << 0, 1, -260.51213, -26.66667;  // poles −13.33 ± 9.10j, |p| = 16.14 rad/s
  Matrix B(2, 1);
  B << 0, 260.51213;
  Matrix C(1, 2);
  C << 1, 0;
  const StateSpace rig(A, B, C, Matrix::Zero(1, 1));
  const Vector t = time_grid(rig);
  EXPECT_NEAR(t(t.size() - 1), 8.0 / 13.333335, 1e-3);
  EXPECT_LE(t(1), 0.2 * M_PI / 16.14);
  // Nothing decays (double integrator): 10 s.
  EXPECT_NEAR(time_grid(double_integrator())(Eigen::last), 10.0, 1e-9);
  // Discrete systems use their own sample time.
  const StateSpace d(Matrix::Constant(1, 1, 0.9), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                     Matrix::Zero(1, 1), 0.02);
  const Vector td = time_grid(d);
  EXPECT_NEAR(td(1), 0.02, 1e-15);
  EXPECT_THROW(time_grid(d, {.t_final_s = 1, .dt_s = 0.01}), InputError);
  EXPECT_THROW(time_grid(rig, {.t_final_s = -1}), InputError);
  EXPECT_THROW(time_grid(rig, {.t_final_s = 1e3, .dt_s = 1e-6}), InputError);
}

TEST(Response, RejectsBadInputs) {
  const auto s = lag(1, 1);
  const Vector t = Vector::LinSpaced(5, 0, 1);
  EXPECT_THROW(lsim(s, Matrix::Zero(2, 5), t), InputError);      // wrong number of inputs
  EXPECT_THROW(lsim(s, Matrix::Zero(1, 4), t), InputError);      // wrong number of samples
  Vector tb = t;
  tb(3) = tb(2);
  EXPECT_THROW(lsim(s, Matrix::Zero(1, 5), tb), InputError);     // repeated time
  Matrix un = Matrix::Zero(1, 5);
  un(0, 2) = std::nan("");
  EXPECT_THROW(lsim(s, un, t), InputError);                      // NaN input
  EXPECT_THROW(lsim(s, Matrix::Zero(1, 0), Vector(0)), InputError);  // empty
  EXPECT_THROW(lsim(s, Matrix::Zero(1, 5), t, {.hold = InputHold::kZoh, .x0 = Vector::Ones(2)}),
               InputError);
  const StateSpace d(Matrix::Constant(1, 1, 0.9), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                     Matrix::Zero(1, 1), 0.1);
  EXPECT_THROW(lsim(d, Matrix::Zero(1, 5), t), InputError);      // grid step 0.25 ≠ Ts 0.1
}

TEST(Response, UnstableOverflowIsNumericalError) {
  EXPECT_THROW(step(lag(1.0, -0.01), 0, TimeGridOptions{.t_final_s = 100, .dt_s = 0.01}),
               NumericalError);
}


TEST(Response, LsimIntoReusedOutputEqualsFreshResult) {
  Matrix A(2, 2);
  A << -1, 2, -2, -1;
  const auto s = StateSpace::full_state(A, Matrix::Identity(2, 2));
  const Vector t = Vector::LinSpaced(200, 0.0, 4.0);
  Matrix u(2, 200);
  u.row(0) = t.array().sin().transpose();
  u.row(1) = t.array().cos().transpose();
  const auto fresh = lsim(s, u, t);
  TimeResponse out;
  lsim(s, 2 * u, t, {}, out);  // first call sizes the buffers
  const double* data = out.x.data();
  lsim(s, u, t, {}, out);      // second call reuses them
  EXPECT_EQ(out.x.data(), data);
  EXPECT_EQ(out.y, fresh.y);
  EXPECT_EQ(out.x, fresh.x);
}

}  // namespace
}  // namespace quadlab::lti
