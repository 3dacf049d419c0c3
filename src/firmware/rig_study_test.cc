// The rig study hands its design to the firmware (RigStudyDesign, filled as the CLI fills it), the
// firmware's law gives the same command as the study's law for the same state (one sign
// convention, docs/conventions.md "Rig firmware law"), and the SIL/PIL plant is the study's
// nonlinear rig model. The study is used here only by the test: the firmware library does not
// depend on it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/firmware/design.h"
#include "quadlab/firmware/inputs.h"
#include "quadlab/firmware/sil.h"
#include "quadlab/io/config.h"
#include "quadlab/models/rig_1dof.h"
#include "quadlab/sim/rig_sampled_loop.h"
#include "quadlab/studies/rig_1dof.h"

namespace {

using namespace quadlab;
using namespace quadlab::firmware;

struct StudyRun {
  studies::Rig1DofStudy study;
  io::Json results;
};

// The shipped study, run once (a few seconds).
const StudyRun& study_run() {
  static const StudyRun r = [] {
    const auto root = io::ConfigNode::load_file(std::string(QUADLAB_SOURCE_DIR) +
                                                "/examples/rig-1dof/study.yaml");
    StudyRun s{studies::load_rig_1dof(root), {}};
    s.results = studies::run_rig_1dof_study(s.study).results;
    return s;
  }();
  return r;
}

// What apps/quadlab/firmware_commands.cc does with a study file.
RigStudyDesign design_for(RigStudyLaw law) {
  const auto& s = study_run();
  RigStudyDesign d;
  d.origin = "examples/rig-1dof/study.yaml";
  d.sample_time_s = s.study.controller_sample_time_s;
  d.base_signal_us = s.study.base_signal_us;
  d.min_signal_us = s.study.min_signal_us;
  d.max_signal_us = s.study.max_signal_us;
  d.rig.arm_length_m = s.study.arm_length_m;
  d.plant_options = s.study.plant;
  d.plant_options.affine_thrust = s.study.effects.affine_thrust;
  d.plant_options.motor_lag = s.study.effects.motor_lag;
  d.plant_options.friction = s.study.effects.friction;
  take_from_rig_results(s.results, law, d);
  return d;
}

Matrix results_matrix(const io::Json& j) { return io::matrix_from_json(j, "K"); }

// Drives the firmware's float law with a deterministic sensor sequence (swinging through ±40°,
// fast rates, into both saturation limits, across reference steps) and feeds the firmware's own
// filtered angle and rate, and its reference, to the study's double law. Every command must agree
// after clamping. Tolerance: the float law's rounding — gains rounded to float (6e-8 relative of
// commands ≤ 200 µs: 1e-5 µs), the float ulp of 2600 ticks (1.2e-4 µs), the shared-row ratio
// (1e-6 relative: 2e-4 µs) and, with an integrator, z summed in float over 3000 steps (|z| ≤ 20
// °·s, ulp 1.9e-6 °·s, K_i ≤ 35 µs/(°·s): ≤ 2e-3 µs as a random walk; the bound used is
// 5e-3 µs).
void expect_same_commands(const FirmwareDesign& fd, sim::RigLaw& study_law, double tol_us) {
  FirmwareDesign d = fd;
  d.schedule = {{5.0, 0.0}, {12.0, 25.0 * std::numbers::pi / 180.0}, {20.0, -10.0 * std::numbers::pi / 180.0},
                {30.0, 0.0}};
  const auto p = controller_params(d);
  embedded::RigController c;
  c.reset(&p);
  study_law.reset();
  int saturated = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = 0.01 * k;
    RigState x = RigState::Zero();
    x[0] = (40.0 * std::sin(0.9 * t) + 3.0 * std::sin(7.3 * t)) * std::numbers::pi / 180.0;
    x[1] = (150.0 * std::cos(1.7 * t)) * std::numbers::pi / 180.0;
    embedded::StepOutput o{};
    c.step(sensor_sample(x), &o);
    const models::RigMeasurement m{o.angle_deg, o.rate_deg_s()};
    const Eigen::Vector2d u = study_law.update(o.reference_deg, m, d.sample_time_s);
    for (int i = 0; i < 2; ++i) {
      const double expected = std::clamp(u[i], d.min_us, d.max_us);
      ASSERT_NEAR(o.pwm_us(static_cast<std::uint8_t>(i), p.ticks_per_us), expected, tol_us)
          << "step " << k << " motor " << i;
    }
    saturated += o.saturated;
  }
  EXPECT_GT(saturated, 100);  // the sequence does reach the limits
  EXPECT_LT(saturated, 2900);
}

TEST(RigStudyDesign, PolePlacementGainsAreTheStudysDesign) {
  const auto d = design_for(RigStudyLaw::kPolePlacement);
  const auto& R = study_run().results;
  const Matrix K = results_matrix(R["design"]["K"]);
  // SPEC.md: K = [1.796473 0.183891; −2.084943 −0.213420] µs/° (printed to 6 decimals).
  EXPECT_NEAR(d.K_deg(0, 0), 1.796473, 1e-6);
  EXPECT_NEAR(d.K_deg(1, 1), -0.213420, 1e-6);
  EXPECT_EQ(d.K_deg, K);
  EXPECT_TRUE(d.k_int_deg.isZero());
  const auto in = inputs_from_rig_study(d);
  EXPECT_NEAR(in.design.K(0, 0) * std::numbers::pi / 180.0, 1.796473, 1e-6);
  EXPECT_EQ(in.design.sample_time_s, 0.01);
  EXPECT_EQ(in.design.min_us, 1200.0);
  EXPECT_EQ(in.design.max_us, 1400.0);
}

TEST(RigStudyDesign, FirmwareLawEqualsTheStudysStateFeedbackLaw) {
  const auto d = design_for(RigStudyLaw::kPolePlacement);
  sim::StateFeedbackLaw law(d.K_deg, d.k_ref_deg, d.base_signal_us);
  expect_same_commands(inputs_from_rig_study(d).design, law, 1e-3);
}

TEST(RigStudyDesign, FirmwareLawEqualsTheStudysLqiLaw) {
  const auto d = design_for(RigStudyLaw::kLqi);
  const auto& s = study_run();
  // The study's LQI law exactly as the study builds it (src/studies/rig_1dof.cc, comparison):
  // K = [K_x K_i] from its results, reference feed-forward K_x(:, 1), conditional integration.
  Matrix K;
  for (const auto& row : s.results["comparison"]) {
    if (row["name"] == "lqi") K = results_matrix(row["K"]);
  }
  ASSERT_EQ(K.cols(), 3);
  const Eigen::Matrix2d Kx = K.leftCols(2);
  const Eigen::Vector2d Ki = K.col(2);
  const Eigen::Vector2d kr = Kx.col(0);
  sim::IntegralStateFeedbackLaw law(Kx, Ki, kr, s.study.base_signal_us,
                                    Eigen::Vector2d(s.study.min_signal_us, s.study.max_signal_us));
  EXPECT_EQ(d.k_int_deg, Ki);  // the same sign: both laws subtract K_i·z
  ASSERT_FALSE(Ki.isZero());
  expect_same_commands(inputs_from_rig_study(d).design, law, 5e-3);
}

TEST(RigStudyDesign, PhysicalPlantGainIsSelectable) {
  const auto d = design_for(RigStudyLaw::kPolePlacementPhysical);
  const Matrix K = results_matrix(study_run().results["design"]["physical_plant_gain"]["K"]);
  EXPECT_EQ(d.K_deg, K);
  // 17.45 times the as-published gain (models/rig_1dof.h: B is 17.453 times smaller)
  EXPECT_NEAR(d.K_deg(0, 0) / design_for(RigStudyLaw::kPolePlacement).K_deg(0, 0), 17.453, 0.01);
}

TEST(RigStudyDesign, PlantIsTheStudysNonlinearRigModel) {
  const auto d = design_for(RigStudyLaw::kPolePlacement);
  const auto in = inputs_from_rig_study(d, RigStudyPlant::kNonlinear);
  ASSERT_NE(dynamic_cast<const NonlinearRigPlant*>(in.plant.get()), nullptr);
  models::RigPlantOptions o = d.plant_options;
  o.base_signal_us = d.base_signal_us;
  const RigState x(0.1, -0.3, 0.4, 0.5);
  const EscCommand u(1320.0, 1290.0);
  EXPECT_EQ(in.plant->derivative(x, u), models::rig_dynamics(d.rig, o, x, u, 0.0));
  EXPECT_EQ(in.plant->rest_state(u), models::rig_rest_state(d.rig, o, u));
  EXPECT_TRUE(d.plant_options.motor_lag);  // the shipped study has every effect on
  // The linear option is the as-published eq. 3.8.
  const auto lin = inputs_from_rig_study(d, RigStudyPlant::kLinearAsPublished);
  EXPECT_NE(dynamic_cast<const LinearRigPlant*>(lin.plant.get()), nullptr);
}

// On the nonlinear rig the two thrust curves differ at the base signal (a constant torque
// l·(F4 − F2) = l·0.12 N in the study), which the linear model does not have. The study's LQI
// removes the offset that torque causes, so the SIL with the firmware's float law must settle at
// θ = 0 with the motors' thrusts balanced through the identified curves: F4(δ4) = F2(δ2).
// Tolerances: θ within 0.01° after 7 s (what motion is left); thrusts within 2e-3 N, the 0.5 µs
// pulse quantization (±0.25 µs · 4.0e-3 N/µs per motor) — against an imbalance of 0.12 N at the
// base signal.
TEST(RigStudyDesign, SilOnTheNonlinearPlantBalancesTheThrustCurves) {
  const auto d = design_for(RigStudyLaw::kLqi);
  const auto in = inputs_from_rig_study(d);
  SilOptions o;
  o.duration_s = 7.0;  // the schedule's first segment is 0° until 7 s
  const auto f = simulate_sil(in.design, *in.plant, o);
  const double imbalance_N = d.rig.motor4.thrust_N(d.base_signal_us) - d.rig.motor2.thrust_N(d.base_signal_us);
  ASSERT_GT(std::abs(imbalance_N), 0.05);
  EXPECT_NEAR(f.angle_deg.back(), 0.0, 0.01);
  const double settled_N = d.rig.motor4.thrust_N(f.pwm4_us.back()) - d.rig.motor2.thrust_N(f.pwm2_us.back());
  EXPECT_NEAR(settled_N, 0.0, 2e-3);
  o.precision = LawPrecision::kDoubleReference;
  const auto r = simulate_sil(in.design, *in.plant, o);
  EXPECT_LT(rms_difference(f.angle_deg, r.angle_deg), 0.05);
}

TEST(RigStudyDesign, MissingResultsAreNumericalErrors) {
  RigStudyDesign d;
  EXPECT_THROW(take_from_rig_results(io::Json::object(), RigStudyLaw::kPolePlacement, d),
               NumericalError);
  io::Json R = study_run().results;
  R["design"]["K"] = io::Json::array({io::Json::array({1.0, 2.0})});
  EXPECT_THROW(take_from_rig_results(R, RigStudyLaw::kPolePlacement, d), NumericalError);
}

}  // namespace
