// Example: a user's own plant. A 2-DOF gimbal rig (roll φ and pitch θ on a pendulous gimbal, four
// motors) is defined here, outside the library, and the library's design, discretization and
// simulation layers are reused unchanged:
//
//   model (below) → linearization at rest (central differences) → lti::StateSpace →
//   design::lqi_sampled (exact sampled-data LQI for Ts = 10 ms: c2d of plant and cost) →
//   sim::run_sampled_loop (RK4 of the NONLINEAR model, control computed every Ts and held) →
//   lti::step_info on the simulated roll step.
//
// Model (SI): Jx φ̈ = l(F1 − F3) − c φ̇ − kg sin φ,   Jy θ̈ = l(F2 − F4) − c θ̇ − kg sin θ cos φ,
// inputs Fi [N] (thrust deviations from the base thrust), outputs φ, θ [rad]. Two motors act on
// each axis: B has rank 2 with 4 inputs, and the LQR weights share the effort between them.
#include <cmath>
#include <cstdio>

#include "quadlab/design/bryson.h"
#include "quadlab/design/lqi.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/sim/sampled_loop.h"

namespace {

struct GimbalRig {
  double Jx_kg_m2 = 0.02, Jy_kg_m2 = 0.025;
  double arm_m = 0.2;
  double damping_N_m_s = 0.01;
  double pendulum_N_m = 0.3;  ///< kg = m·g·d of the gimbal's centre-of-mass offset

  using State = Eigen::Vector4d;  // φ θ φ̇ θ̇
  using Input = Eigen::Vector4d;  // F1..F4

  State derivative(const State& x, const Input& F) const {
    State dx;
    dx << x[2], x[3],
        (arm_m * (F[0] - F[2]) - damping_N_m_s * x[2] - pendulum_N_m * std::sin(x[0])) / Jx_kg_m2,
        (arm_m * (F[1] - F[3]) - damping_N_m_s * x[3] - pendulum_N_m * std::sin(x[1]) * std::cos(x[0])) / Jy_kg_m2;
    return dx;
  }
};

}  // namespace

int main() {
  using namespace quadlab;
  const GimbalRig rig;

  // Linearization at rest by central differences (the model is smooth; h = 1e-6 gives ~1e-10).
  Matrix A(4, 4), B(4, 4);
  const double h = 1e-6;
  for (int j = 0; j < 4; ++j) {
    GimbalRig::State e = GimbalRig::State::Zero();
    e[j] = h;
    A.col(j) = (rig.derivative(e, GimbalRig::Input::Zero()) - rig.derivative(-e, GimbalRig::Input::Zero())) / (2 * h);
    B.col(j) = (rig.derivative(GimbalRig::State::Zero(), e) - rig.derivative(GimbalRig::State::Zero(), -e)) / (2 * h);
  }
  const lti::StateSpace plant(A, B, Matrix{{1, 0, 0, 0}, {0, 1, 0, 0}}, Matrix::Zero(2, 4));
  std::printf("A20 %.10g A31 %.10g B20 %.10g\n", A(2, 0), A(3, 1), B(2, 0));

  // Sampled-data LQI at Ts = 10 ms. Bryson: angles 0.1 rad, rates 1 rad/s, integrals 0.05 rad·s;
  // each motor 0.5 N.
  const double Ts = 0.01;
  const design::BrysonWeights w =
      design::bryson(Vector{{0.1, 0.1, 1.0, 1.0, 0.05, 0.05}}, Vector::Constant(4, 0.5));
  const design::LqiResult lqi = design::lqi_sampled(plant, Ts, w.Q, w.R);
  double max_abs_pole = 0.0;
  for (const Complex& z : lqi.lqr.poles) max_abs_pole = std::max(max_abs_pole, std::abs(z));
  std::printf("augmented_nx %ld discrete %d max_abs_pole %.10g\n", static_cast<long>(lqi.augmented.nx()),
              lqi.augmented.is_discrete() ? 1 : 0, max_abs_pole);
  const lti::StateSpace discrete_plant = lti::c2d(plant, Ts, lti::Discretization::kZoh);
  std::printf("discrete_plant_Ts %.10g\n", discrete_plant.Ts());

  // Nonlinear sampled-data simulation: loop state z = [φ θ φ̇ θ̇ d_φ d_θ], ḋ = r − y.
  using Loop = Eigen::Matrix<double, 6, 1>;
  const Eigen::Matrix<double, 4, 6> K = lqi.K;
  const Eigen::Vector2d r(0.2, -0.1);  // reference step [rad]
  const auto f = [&](double, const Loop& z, const GimbalRig::Input& u) {
    Loop dz;
    dz.head<4>() = rig.derivative(z.head<4>(), u);
    dz.tail<2>() = r - z.head<2>();
    return dz;
  };
  const auto control = [&](double, const Loop& z) { return GimbalRig::Input(-K * z); };
  const long steps = 500;  // 5 s
  Vector t(steps + 1), roll(steps + 1);
  Loop z = Loop::Zero();
  t[0] = 0.0;
  roll[0] = 0.0;
  double max_thrust = 0.0;
  sim::run_sampled_loop(
      f, control,
      [&](long k, double tk, const Loop& zk, const GimbalRig::Input& u) {
        t[k] = tk;
        roll[k] = zk[0];
        max_thrust = std::max(max_thrust, u.cwiseAbs().maxCoeff());
      },
      z, Ts, 0, steps);
  lti::DataStepInfoOptions o;
  o.y_initial = 0.0;
  o.y_final = r[0];
  const lti::StepInfo info = lti::step_info(t, roll, o);
  std::printf("final_phi %.10g final_theta %.10g\n", z[0], z[1]);
  std::printf("roll_overshoot_percent %.6g roll_settling_time_s %.6g max_thrust_N %.6g\n",
              info.overshoot_percent.value_or(-1), info.settling_time_s.value_or(-1), max_thrust);
  return 0;
}
