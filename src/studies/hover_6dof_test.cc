#include "quadlab/studies/hover_6dof.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "quadlab/core/error.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/response.h"
#include "quadlab/lti/step_info.h"

namespace quadlab::studies {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The bundled study with short settings (same vehicle and loops).
std::string short_study() {
  std::string y = read_text(std::string(QUADLAB_SOURCE_DIR) + "/examples/hover-6dof/study.yaml");
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto p = y.find(a);
    if (p == std::string::npos) throw std::runtime_error("short_study: missing " + a);
    y.replace(p, a.size(), b);
  };
  replace("step_duration_s: 10", "step_duration_s: 6");
  replace("ramp_duration_s: 20", "ramp_duration_s: 13");
  replace("sine_periods: 20", "sine_periods: 8");
  replace("circle_duration_s: 120", "circle_duration_s: 2");
  replace("helix_duration_s: 120", "helix_duration_s: 4");
  replace("complex_helix_duration_s: 250", "complex_helix_duration_s: 4");
  replace("angles_deg: [1, 5, 10, 20, 30, 45, 60]", "angles_deg: [1, 60]");
  replace("positions_m: [0.1, 0.5, 1, 2, 5, 10]", "positions_m: [0.1, 10]");
  return y;
}

const Hover6dofStudy& bundled() {
  static const Hover6dofStudy s = load_hover_6dof(
      io::ConfigNode::load_file(std::string(QUADLAB_SOURCE_DIR) + "/examples/hover-6dof/study.yaml"));
  return s;
}

const ThesisLoops& loops() {
  static const ThesisLoops l = design_thesis_loops(bundled().vehicle, bundled().attitude, bundled().altitude, bundled().xy);
  return l;
}

// SPEC.md values are printed to 6–8 significant digits: compare at 1e-5 relative.
void expect_rel(double a, double b, double rel = 1e-5) { EXPECT_NEAR(a, b, rel * std::max(1.0, std::abs(b))); }

TEST(Hover6dof, LoopGainsAndPolesMatchSpec) {
  const Matrix& Ka = loops().altitude.K;
  expect_rel(Ka(0, 0), -45.437555);
  expect_rel(Ka(0, 1), -10.322856);
  expect_rel(Ka(0, 2), 100.0);
  const Matrix& Kxy = loops().xy.K;  // columns x y vx vy dx dy; rows φ θ
  expect_rel(Kxy(0, 1), 340.288223);
  expect_rel(Kxy(0, 3), 57.898032);
  expect_rel(Kxy(0, 5), -1000.0);
  expect_rel(Kxy(1, 0), -340.288223);
  expect_rel(Kxy(1, 2), -57.898032);
  expect_rel(Kxy(1, 4), 1000.0);
  EXPECT_NEAR(Kxy(0, 0), 0.0, 1e-8);
  const Matrix& K = loops().attitude.K;  // rows L M N; columns vx vy φ θ ψ p q r dφ dθ dψ
  const double L[11] = {-5.9534e-4, 0.0442913, 19.144326, 0.244411, 0, 1.024486, -0.0016292, 0, -114.36417, -1.537263, 0};
  const double M[11] = {-0.221457, -0.0029750, -1.222015, 86.104131, 0, -0.041848, 3.599145, 0, 7.68632, -571.82081, 0};
  for (int j = 0; j < 11; ++j) {
    // SPEC prints 5–8 significant digits: half a unit of the last digit.
    EXPECT_NEAR(K(0, j), L[j], 5e-5 * std::max(1.0, std::abs(L[j])) + 1e-7) << "L col " << j;
    EXPECT_NEAR(K(1, j), M[j], 5e-5 * std::max(1.0, std::abs(M[j])) + 1e-7) << "M col " << j;
  }
  expect_rel(K(2, 4), 1.150811);
  expect_rel(K(2, 7), 0.408104);
  expect_rel(K(2, 10), -1.591549);
  EXPECT_FALSE(loops().attitude.warnings.empty());  // not stabilizable: the unique gain, with a warning
  // Poles: altitude −5.106590, −2.457800 ± 3.601582j; attitude's fastest −193.4833.
  const ComplexVector& pa = loops().altitude.poles;
  expect_rel(pa[0].real(), -5.106590);
  expect_rel(std::abs(pa[1].imag()), 3.601582);
  expect_rel(loops().attitude.poles[0].real(), -193.4833, 1e-6);
  expect_rel(loops().xy.poles[0].real(), -562.07160, 1e-6);
}

TEST(Hover6dof, XyStepRowOfTable4_2) {
  const lti::StepInfo s = lti::step_info(loops().xy.closed_loop, 0, 0);
  ASSERT_TRUE(s.rise_time_0to100_s && s.peak_time_s);
  EXPECT_NEAR(*s.rise_time_0to100_s, 0.7994, 1e-4);  // SPEC: 4 decimals
  EXPECT_NEAR(*s.peak_time_s, 1.0652, 1e-4);
  EXPECT_NEAR(*s.overshoot_percent, 4.322, 1e-3);
}

TEST(Hover6dof, ThesisCascadeIsUnstableAndDesignedCascadeIsStable) {
  const ComplexVector p = lti::sorted_eigenvalues(cascade_closed_loop_matrix(bundled().vehicle, loops().gains()));
  const Eigen::Index i = [&] { Eigen::Index k; p.real().maxCoeff(&k); return k; }();
  EXPECT_NEAR(p[i].real(), 18.93, 0.01);  // SPEC: +18.93 ± 29.99j
  EXPECT_NEAR(std::abs(p[i].imag()), 29.99, 0.01);
  const CascadeDesign d = design_cascade(bundled().vehicle, loops(), bundled().xy, 5.0);
  EXPECT_TRUE(d.stable);
  EXPECT_NEAR(d.outer_bandwidth_rad_s, d.inner_bandwidth_rad_s / 5.0, 1e-3 * d.outer_bandwidth_rad_s);
  EXPECT_GT(d.rho, 1.0);  // slower than the thesis's outer loop
}

TEST(Hover6dof, ClosedLoopNonlinearEqualsLinearAtSmallAmplitude) {
  HoverLoopConfig cfg;
  cfg.params = bundled().vehicle;
  cfg.gains = loops().gains();
  const auto refs = [](double) { HoverReferences r; r.phi = 1e-4; r.z = -1e-4; return r; };
  cfg.plant = PlantKind::kLinear;
  const HoverRun lin = simulate_hover_loop(cfg, refs, 3000, 10);
  cfg.plant = PlantKind::kNonlinear;
  const HoverRun nl = simulate_hover_loop(cfg, refs, 3000, 10);
  // Second-order remainder at amplitude 1e-4: relative difference ~1e-4 at most.
  EXPECT_LT((nl.states - lin.states).cwiseAbs().maxCoeff(), 1e-4 * 1e-4 * 10);
  EXPECT_NEAR(nl.states(models::kPhi, nl.t.size() - 1), 1e-4, 2e-6);
}

// Motor lag inside the closed hover loop (nonlinear plant, rotor speeds as states).
HoverRun lag_run(double tau_s, double dt_s, long steps, const HoverReferences& r, const HoverGains& g) {
  HoverLoopConfig cfg;
  cfg.params = bundled().vehicle;
  cfg.gains = g;
  cfg.plant = PlantKind::kNonlinear;
  cfg.dt_s = dt_s;
  cfg.motor_lag.time_constant_s = tau_s;
  return simulate_hover_loop(cfg, [r](double) { return r; }, steps, 10);
}

// τ → 0: the lagged loop converges to the loop without lag, at first order in τ (halving τ
// halves the difference: the rotor speed trails its command by ≈ τ·Ω̇). RK4 needs τ ≳ dt/2.8,
// hence dt = 1e-4 s and τ down to 2.5e-4 s.
TEST(Hover6dof, MotorLagToZeroConvergesToNoLag) {
  HoverReferences r;
  r.phi = 0.01;
  r.z = -0.01;
  const long steps = 20000;  // 2 s
  const HoverRun ref = lag_run(0.0, 1e-4, steps, r, loops().gains());
  double e[3];
  const double taus[3] = {1e-3, 5e-4, 2.5e-4};
  for (int k = 0; k < 3; ++k) {
    const HoverRun run = lag_run(taus[k], 1e-4, steps, r, loops().gains());
    ASSERT_TRUE(run.finite);
    e[k] = (run.states - ref.states).cwiseAbs().maxCoeff();
  }
  EXPECT_GT(e[0], 1e-7);  // the lag is really applied
  EXPECT_NEAR(e[0] / e[1], 2.0, 0.2);
  EXPECT_NEAR(e[1] / e[2], 2.0, 0.2);
  // Richardson: the first-order term removed, the remainder is far below the difference itself.
  const HoverRun a = lag_run(taus[1], 1e-4, steps, r, loops().gains());
  const HoverRun b = lag_run(taus[2], 1e-4, steps, r, loops().gains());
  const double extrapolated = (2.0 * b.states - a.states - ref.states).cwiseAbs().maxCoeff();
  EXPECT_LT(extrapolated, 0.1 * e[2]);
}

// A known lag in the altitude loop: linearized, the thrust follows its command with the same
// first-order lag (T = Kf ΣΩ², ΔṪ = 2 Kf Ω0 Σ ΔΩ̇ = (ΔT_cmd − ΔT)/τ), so the loop is the 4-state
// system [z vz dz ΔT]. τ = 0.1 s lowers the smallest damping ratio from 0.564 to 0.239; the
// simulated nonlinear loop (1 mm step, so second-order terms are ~1e-3 relative) follows that
// prediction and not the loop without lag.
TEST(Hover6dof, MotorLagInAltitudeLoopMatchesLinearPredictionAndLowersDamping) {
  const double tau = 0.1, m = bundled().vehicle.mass_kg, amp = 1e-3;
  const Matrix& K = loops().altitude.K;  // [z vz dz]
  Matrix A = Matrix::Zero(4, 4);
  A(0, 1) = 1.0;
  A(1, 3) = -1.0 / m;  // z down: more thrust accelerates up
  A(2, 0) = -1.0;
  A.block(3, 0, 1, 3) = -K / tau;
  A(3, 3) = -1.0 / tau;
  Matrix B = Matrix::Zero(4, 1);
  B(2, 0) = 1.0;
  Matrix C = Matrix::Zero(1, 4);
  C(0, 0) = 1.0;
  const lti::StateSpace lagged(A, B, C, Matrix::Zero(1, 1));
  const auto min_damping = [](const ComplexVector& p) {
    double z = 1.0;
    for (const Complex& s : p) z = std::min(z, -s.real() / std::abs(s));
    return z;
  };
  const double zeta0 = min_damping(loops().altitude.poles), zeta = min_damping(lti::poles(lagged));
  EXPECT_NEAR(zeta0, 0.5637, 1e-4);
  EXPECT_NEAR(zeta, 0.2391, 1e-4);
  EXPECT_LT(zeta, zeta0);

  HoverReferences r;
  r.z = amp;
  const long steps = 60000;  // 6 s at 1e-4 s
  const HoverRun lag = lag_run(tau, 1e-4, steps, r, loops().gains());
  const HoverRun nolag = lag_run(0.0, 1e-4, steps, r, loops().gains());
  const lti::TimeResponse pred = lti::step(lagged, 0, lag.t);
  const lti::TimeResponse pred0 = lti::step(loops().altitude.closed_loop, 0, lag.t);
  const Vector y = lag.states.row(models::kZ).transpose() / amp;
  const Vector y0 = nolag.states.row(models::kZ).transpose() / amp;
  // Sampled control (held 1e-4 s) and the second-order terms: 2e-3 of the step.
  EXPECT_LT((y - pred.y.row(0).transpose()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((y0 - pred0.y.row(0).transpose()).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_GT((y - y0).cwiseAbs().maxCoeff(), 0.05);  // the lag visibly changes the response
}

// ---- A simulated plant that differs from the design model, measurement noise, the stop rule ----

HoverRun hold_run(const HoverLoopConfig& cfg, const HoverReferences& r, long steps, long every = 1) {
  return simulate_hover_loop(cfg, [r](double) { return r; }, steps, every);
}

HoverLoopConfig nominal_config(bool xy_loop) {
  HoverLoopConfig cfg;
  cfg.params = bundled().vehicle;
  cfg.gains = xy_loop ? design_redesign(bundled(), loops()).gains : loops().gains();
  cfg.xy_loop = xy_loop;
  return cfg;
}

TEST(Hover6dof, RedesignIsTheThesisAttitudeLoopWithTheRedesignedAltitudeAndCascade) {
  const HoverRedesign re = design_redesign(bundled(), loops());
  EXPECT_EQ(re.gains.K_att, loops().attitude.K);
  EXPECT_EQ(re.gains.K_alt, design_loop(models::hover_subsystems(bundled().vehicle).altitude,
                                        bundled().altitude_redesign).K);
  EXPECT_EQ(re.gains.K_xy, design_cascade(bundled().vehicle, loops(), bundled().xy_redesign,
                                          bundled().cascade_bandwidth_ratio).K_xy);
  EXPECT_TRUE(re.cascade.stable);
  EXPECT_EQ(re.altitude.K, re.gains.K_alt);
}

// The design model passed as actual_plant (equal rotors, no offsets, same lag) is the nominal
// loop: the controller's U goes through the allocation Ω² = M⁻¹U and back through the per-rotor
// sums, which only rounds (~1e-16 relative per step); over 3 s the states agree to 1e-9.
TEST(Hover6dof, ActualPlantEqualToTheDesignModelIsTheNominalLoop) {
  for (const double tau : {0.0, 0.02}) {
    for (const bool xy : {false, true}) {
      HoverLoopConfig cfg = nominal_config(xy);
      cfg.motor_lag.time_constant_s = tau;
      HoverReferences r;
      (xy ? r.x : r.phi) = xy ? 1.0 : 0.1;
      const HoverRun ref = hold_run(cfg, r, 3000, 5);
      cfg.actual_plant = nominal_hover_plant(cfg.params, cfg.motor_lag);
      cfg.motor_lag.time_constant_s = 0.5;  // ignored: the actual plant's own lag applies
      const HoverRun run = hold_run(cfg, r, 3000, 5);
      ASSERT_EQ(run.t.size(), ref.t.size());
      EXPECT_LT((run.states - ref.states).cwiseAbs().maxCoeff(), 1e-9) << tau << " " << xy;
      EXPECT_GT(ref.states.cwiseAbs().maxCoeff(), 0.05);  // something happened
    }
  }
}

// The controller keeps the design model (hover feed-forward m̄g, mixer); the plant has its own
// body and rotors. The run starts at the design model's hover, so over the first control step the
// held input is the hover input and the plant moves open loop with constant accelerations
// z̈ = g − ΣF/m, q̇ = l (F1 − F3)/Iyy, ṗ = l (F4 − F2)/Ixx: after t = dt, z = ½ z̈ t² etc. RK4 is
// exact on these quadratics; the tilt couplings are O(1e-10) relative, hence 1e-6 relative.
TEST(Hover6dof, ActualPlantHasItsOwnMassThrustSlopesAndOffsets) {
  const models::QuadrotorParams& P = bundled().vehicle;
  const double t = 1e-3, g = P.gravity_m_s2, T0 = P.hover_thrust_N(), l = P.arm_length_m;
  const long k = 1;  // one step of dt = 1 ms
  HoverLoopConfig cfg = nominal_config(false);
  {
    HoverPlant heavy = nominal_hover_plant(P, {});
    heavy.body.mass_kg *= 1.2;
    cfg.actual_plant = heavy;
    const HoverRun run = hold_run(cfg, {}, k);
    const double expect = 0.5 * (g - T0 / heavy.body.mass_kg) * t * t;  // sinks (z down)
    EXPECT_NEAR(run.states(models::kZ, k), expect, 1e-6 * expect);
  }
  {
    HoverPlant strong = nominal_hover_plant(P, {});
    for (double& kf : strong.Kf) kf *= 1.1;
    cfg.actual_plant = strong;
    const HoverRun run = hold_run(cfg, {}, k);
    const double expect = 0.5 * (g - 1.1 * T0 / P.mass_kg) * t * t;  // climbs
    EXPECT_NEAR(run.states(models::kZ, k), expect, 1e-6 * std::abs(expect));
  }
  // One offset at a time: the gyroscopic term Jr·Ω couples p and q (0.74 rad/s per rad/s), which
  // feeds back into the tested axis only at third order, ~(0.74 t)² ≈ 5e-7 relative: 1e-5.
  {
    HoverPlant offset = nominal_hover_plant(P, {});
    offset.thrust_offset_N = {0.0, 0.0, 0.0, -0.02};  // rotor 4 (left): a roll moment
    cfg.actual_plant = offset;
    const HoverRun run = hold_run(cfg, {}, k);
    const double phi = 0.5 * l * (-0.02) / P.Ixx_kg_m2 * t * t;
    EXPECT_NEAR(run.states(models::kPhi, k), phi, 1e-5 * std::abs(phi));
  }
  {
    HoverPlant offset = nominal_hover_plant(P, {});
    offset.thrust_offset_N = {0.05, 0.0, 0.0, 0.0};  // rotor 1 (front): a pitch moment
    cfg.actual_plant = offset;
    const HoverRun run = hold_run(cfg, {}, k);
    const double theta = 0.5 * l * 0.05 / P.Iyy_kg_m2 * t * t;
    EXPECT_NEAR(run.states(models::kTheta, k), theta, 1e-5 * theta);
    // The integrators remove the offsets' effect: after 6 s the attitude is back near 0.
    const HoverRun late = hold_run(cfg, {}, 6000, 100);
    ASSERT_TRUE(late.finite);
    EXPECT_LT(std::abs(late.states(models::kTheta, late.t.size() - 1)), 0.01 * late.states.row(models::kTheta).cwiseAbs().maxCoeff());
  }
  cfg.plant = PlantKind::kLinear;
  EXPECT_THROW(hold_run(cfg, {}, 10), InputError);
}

TEST(Hover6dof, MeasurementNoiseIsSeededAndOnlyEntersWhatTheControllerSees) {
  HoverLoopConfig cfg = nominal_config(true);
  const HoverRun clean = hold_run(cfg, {}, 2000, 10);
  EXPECT_EQ(clean.states.cwiseAbs().maxCoeff(), 0.0);  // hover is an equilibrium
  cfg.noise_seed = 99;  // no σ: the seed changes nothing
  EXPECT_EQ(hold_run(cfg, {}, 2000, 10).states, clean.states);
  cfg.noise.position_m = 0.01;
  cfg.noise.angle_rad = 0.001;
  const HoverRun a = hold_run(cfg, {}, 2000, 10);
  const HoverRun b = hold_run(cfg, {}, 2000, 10);
  EXPECT_EQ(a.states, b.states);  // same seed, same noise
  cfg.noise_seed = 100;
  const HoverRun c = hold_run(cfg, {}, 2000, 10);
  EXPECT_GT((a.states - c.states).cwiseAbs().maxCoeff(), 0.0);
  // The vehicle reacts to measurement noise, but far less than the noise itself: the loops
  // low-pass it (x, y, z stay well within σ = 1 cm).
  const double pos = a.states.topRows(3).cwiseAbs().maxCoeff();
  EXPECT_GT(pos, 1e-6);
  EXPECT_LT(pos, 0.01);
}

TEST(Hover6dof, StopTiltEndsADivergingRunAndKeepsTheSamplesBefore) {
  HoverLoopConfig cfg = nominal_config(false);
  cfg.motor_lag.time_constant_s = 0.3;  // destroys the attitude loop (poles near −190 rad/s)
  HoverReferences r;
  r.phi = 0.1;
  const HoverRun full = hold_run(cfg, r, 3000, 5);
  EXPECT_FALSE(full.stopped);
  EXPECT_EQ(full.t.size(), 601);
  cfg.stop_tilt_rad = 1.0;
  const HoverRun run = hold_run(cfg, r, 3000, 5);
  ASSERT_TRUE(run.stopped);
  EXPECT_TRUE(run.finite);
  EXPECT_GT(run.max_tilt_rad, 1.0);
  ASSERT_LT(run.t.size(), full.t.size());
  ASSERT_GT(run.t.size(), 2);
  // Up to the stop, the same trajectory; every kept sample is within the bound.
  EXPECT_EQ(run.states, full.states.leftCols(run.t.size()));
  EXPECT_LE(run.states.topRows(8).bottomRows(2).cwiseAbs().maxCoeff(), 1.0);
}

TEST(Hover6dof, ShortStudyRunsAndReportsTheIssueKeys) {
  const StudyOutput o = run_hover_6dof(io::ConfigNode::load_string(short_study(), "short.yaml"));
  const io::Json& r = o.results;
  for (const char* k : {"loops", "step", "ramp", "sine", "requirements", "cascade", "trajectories", "validity"})
    EXPECT_TRUE(r.contains(k)) << k;
  // Ramp lags (Table 4.3 / SPEC): ψ 0.723076, z 0.454376, x 0.340288 (constant); φ, θ at 12 s.
  EXPECT_NEAR(r["ramp"]["psi"]["lag"].get<double>(), 0.723076, 2e-5);
  EXPECT_NEAR(r["ramp"]["z"]["lag"].get<double>(), 0.454376, 2e-5);
  EXPECT_NEAR(r["ramp"]["x"]["lag"].get<double>(), 0.340288, 2e-5);
  EXPECT_NEAR(r["ramp"]["phi"]["lag"].get<double>(), 0.21, 0.01);
  EXPECT_NEAR(r["ramp"]["theta"]["lag"].get<double>(), 0.19, 0.01);
  EXPECT_TRUE(r["ramp"]["x"]["reproduced"].get<bool>());
  // Sine at 1 rad/s, phase lags (SPEC): φ 0.16656, θ 0.14980, ψ 0.75896, z 0.45980, x 0.34652.
  // The fit over the last 5 of 8 periods leaves a transient of the slowest modes: 1e-3.
  EXPECT_NEAR(r["sine"]["phi"]["phase_lag"].get<double>(), 0.16656, 1e-3);
  EXPECT_NEAR(r["sine"]["theta"]["phase_lag"].get<double>(), 0.14980, 1e-3);
  EXPECT_NEAR(r["sine"]["psi"]["phase_lag"].get<double>(), 0.75896, 1e-3);
  EXPECT_NEAR(r["sine"]["z"]["phase_lag"].get<double>(), 0.45980, 1e-3);
  EXPECT_NEAR(r["sine"]["x"]["phase_lag"].get<double>(), 0.34652, 1e-3);
  // φ, θ step rows (SPEC: delay 0.1473 / 0.1286, rise 10–90 % 0.2441 / 0.2435, settling
  // 0.4465 / 0.4333, never reaching 100 %); 1 ms samples, crossings interpolated: 2e-4.
  EXPECT_NEAR(r["step"]["phi"]["DelayTime"].get<double>(), 0.1473, 2e-4);
  EXPECT_NEAR(r["step"]["phi"]["RiseTime"].get<double>(), 0.2441, 2e-4);
  EXPECT_NEAR(r["step"]["phi"]["SettlingTime"].get<double>(), 0.4465, 2e-4);
  EXPECT_TRUE(r["step"]["phi"]["RiseTime0to100"].is_null());
  EXPECT_NEAR(r["step"]["theta"]["DelayTime"].get<double>(), 0.1286, 2e-4);
  EXPECT_NEAR(r["step"]["theta"]["SettlingTime"].get<double>(), 0.4333, 2e-4);
  // Step rows: x rise 0–100 % and peak time reproduced, delay not.
  EXPECT_TRUE(r["step"]["x"]["reproduced"]["RiseTime0to100"].get<bool>());
  EXPECT_FALSE(r["step"]["x"]["reproduced"]["DelayTime"].get<bool>());
  EXPECT_FALSE(r["cascade"]["stable"].get<bool>());
  EXPECT_TRUE(r["cascade"]["designed"]["stable"].get<bool>());
  for (const char* t : {"circle", "helix", "complex_helix"}) {
    ASSERT_TRUE(r["trajectories"].contains(t)) << t;
    EXPECT_TRUE(r["trajectories"][t]["finite"].get<bool>());
  }
  // The helix starts at (0, 1, 0) while the vehicle is at the origin: a real tracking error.
  EXPECT_GT(r["trajectories"]["helix"]["max_error"]["y"].get<double>(), 0.5);
  // Validity: 1° is linear, 60° is not.
  const auto& v = r["validity"];
  ASSERT_EQ(v.size(), 4u);
  EXPECT_LT(v[0]["max_error_normalized"].get<double>(), 0.01);
  EXPECT_GT(v[1]["max_error_normalized"].get<double>(), v[0]["max_error_normalized"].get<double>() * 10);
  // The bundled circle climbs at 0.2 m/s (eq. 4.1's misprint read; whether it is followed over a
  // full run is tested in tests/cli/hover_cli_test.cc). The redesign meets Table 3.1, the thesis
  // loops do not (z overshoot, x/y cascade diverges).
  EXPECT_EQ(r["trajectories"]["circle"]["climb_rate_m_s"].get<double>(), 0.2);
  EXPECT_TRUE(r["trajectories"]["circle"]["followed"].is_boolean());
  EXPECT_FALSE(r["requirements_summary"]["thesis"]["met"].get<bool>());
  EXPECT_TRUE(r["requirements_summary"]["redesigned"]["met"].get<bool>()) << r["requirements_summary"].dump();
  // 3 trajectory traces, 10 figures × (SVG, PNG, CSV), report.html.
  EXPECT_EQ(o.files.size(), 3u + 30u + 1u);
  std::size_t n_traces = 0, n_figures = 0, n_reports = 0;
  for (const auto& [name, content] : o.files) {
    EXPECT_FALSE(content.empty()) << name;
    if (name.rfind("trajectories/", 0) == 0) ++n_traces;
    if (name.rfind("figures/", 0) == 0) ++n_figures;
    if (name == "figures/step_responses.svg") {
      // φ, θ never exceed the reference: the legend says 0 % (step_info's max(0, ·)), never a
      // negative overshoot; x, y name the two different loops they compare.
      EXPECT_NE(content.find("overshoot 0 %"), std::string::npos);
      EXPECT_EQ(content.find("overshoot -"), std::string::npos);
      EXPECT_NE(content.find("thesis XY loop, ideal attitude (linear)"), std::string::npos);
      EXPECT_NE(content.find("redesigned cascade, attitude loop inside (nonlinear plant)"), std::string::npos);
    }
    if (name == "report.html") {
      ++n_reports;
      EXPECT_NE(content.find("<svg"), std::string::npos);
      EXPECT_NE(content.find("figures/pole_maps.png"), std::string::npos);
    }
  }
  EXPECT_EQ(n_traces, 3u);
  EXPECT_EQ(n_figures, 30u);
  EXPECT_EQ(n_reports, 1u);
}

TEST(Hover6dof, BadInputsAreInputErrors) {
  const auto expect_error = [](const std::string& from, const std::string& to, const std::string& needle) {
    std::string y = short_study();
    const auto p = y.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    y.replace(p, from.size(), to);
    try {
      load_hover_6dof(io::ConfigNode::load_string(y, "bad.yaml"));
      ADD_FAILURE() << "no error for " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    }
  };
  expect_error("mass_kg: 1.03", "mass_kg: 0", "mass_kg");
  expect_error("Izz_kg_m2: 0.02834", "Izz_kg_m2: -0.02834", "Izz_kg_m2");
  expect_error("channels: [phi,", "channels: [phy,", "did you mean 'phi'");
  expect_error("names: [circle,", "names: [square,", "unknown trajectory 'square'");
  expect_error("max_speed_rad_s: 750", "max_speed_rad_s: 400", "hover rotor speed");
  expect_error("bandwidth_ratio: 5", "bandwith_ratio: 5", "did you mean 'bandwidth_ratio'");
}

}  // namespace
}  // namespace quadlab::studies
