// The hover-6dof study (issue 5): loops, closed-loop simulation, scenarios, cascade, trajectories.
#include "quadlab/studies/hover_6dof.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "quadlab/core/error.h"
#include "quadlab/design/bryson.h"
#include "quadlab/design/lqi.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/response.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/core/random.h"
#include "quadlab/studies/hover_6dof_guard_rails.h"
#include "quadlab/sim/sampled_loop.h"

namespace quadlab::studies {
namespace {

using namespace models;  // NOLINT: state index names
using io::Json;

// Loop state of the study simulator: 12 plant states, 6 controller integrators, 4 rotor speeds.
constexpr int kDphi = 12, kDtheta = 13, kDpsi = 14, kDz = 15, kDx = 16, kDy = 17, kRotor = 18;
constexpr int kSimStates = 22;
using SimState = Eigen::Matrix<double, kSimStates, 1>;
constexpr int kCascadeStates = 18;  // without rotor speeds

struct Control {
  Input6 u = Input6::Zero();             // applied input (design-model plant without motor lag)
  RotorSpeeds omega_cmd = RotorSpeeds::Zero();
  double phi_c = 0, theta_c = 0;         // attitude references held over the step
  bool saturated = false;
  State6 noise = State6::Zero();         // measurement noise held over the step
};

// U of a HoverPlant from its rotor speeds (HoverPlant's comment: per-rotor eq. 3.3).
Input6 vehicle_input(const HoverPlant& v, const RotorSpeeds& w) {
  const RotorSpeeds w2 = w.cwiseAbs2();
  double F[4];
  for (int i = 0; i < 4; ++i) F[i] = v.Kf[i] * w2[i] + v.thrust_offset_N[i];
  const double l = v.body.arm_length_m;
  Input6 u;
  u << F[0] + F[1] + F[2] + F[3], l * (F[3] - F[1]), l * (F[0] - F[2]),
      v.Km[0] * w2[0] - v.Km[1] * w2[1] + v.Km[2] * w2[2] - v.Km[3] * w2[3];
  return u;
}

struct LoopModel {
  const HoverLoopConfig& cfg;
  Mixer mixer;
  Linearization lin;
  const HoverPlant* vehicle;  // the simulated vehicle when it differs from cfg.params
  MotorLag lag;               // the simulated plant's motor lag
  bool noisy;
  explicit LoopModel(const HoverLoopConfig& c)
      : cfg(c),
        mixer(c.params),
        lin(linearize_hover(c.params)),
        vehicle(c.actual_plant ? &*c.actual_plant : nullptr),
        lag(vehicle ? vehicle->motor_lag : c.motor_lag),
        noisy(c.noise.any()) {}

  // `n`: measurement noise of this step (used only when `noisy`).
  Control control(const SimState& z, const HoverReferences& r, const State6& n) const {
    Control c;
    const HoverGains& g = cfg.gains;
    // What the controller measures (the integrator states are its own).
    const State6 m = noisy ? State6(z.head<12>() + n) : State6(z.head<12>());
    if (noisy) c.noise = n;
    if (cfg.xy_loop) {
      Eigen::Matrix<double, 6, 1> e;
      e << m[kX], m[kY], m[kVx], m[kVy], z[kDx], z[kDy];
      const Eigen::Vector2d a = -g.K_xy * e;
      c.phi_c = a[0];
      c.theta_c = a[1];
    } else {
      c.phi_c = r.phi;
      c.theta_c = r.theta;
    }
    Eigen::Matrix<double, 11, 1> ea;
    ea << m[kVx], m[kVy], m[kPhi], m[kTheta], m[kPsi], m[kP], m[kQ], m[kR], z[kDphi], z[kDtheta], z[kDpsi];
    const Eigen::Vector3d mom = -g.K_att * ea;
    const Eigen::Vector3d ez(m[kZ], m[kVz], z[kDz]);
    const double du1 = -(g.K_alt * ez)(0, 0);
    c.u << cfg.params.hover_thrust_N() + du1, mom[0], mom[1], mom[2];
    if (cfg.plant == PlantKind::kNonlinear && (cfg.saturate || lag.enabled() || vehicle)) {
      const RotorLimits limits = cfg.saturate ? cfg.rotor_limits : RotorLimits{};
      const Allocation a = mixer.allocate(c.u, limits);
      c.omega_cmd = a.rotor_speeds_rad_s;
      c.u = a.achieved;
      c.saturated = a.saturated && cfg.saturate;
    }
    return c;
  }

  SimState derivative(const SimState& z, const Control& c, const HoverReferences& r) const {
    SimState dz = SimState::Zero();
    const State6 x = z.head<12>();
    Input6 u = c.u;
    if (cfg.plant == PlantKind::kNonlinear && vehicle) {
      RotorSpeeds w = c.omega_cmd;
      if (lag.enabled()) {
        w = z.segment<4>(kRotor);
        dz.segment<4>(kRotor) = lag.derivative(w, c.omega_cmd);
      }
      dz.head<12>() = quadrotor_derivative<double>(vehicle->body, x, vehicle_input(*vehicle, w));
    } else if (cfg.plant == PlantKind::kNonlinear) {
      if (lag.enabled()) {
        const RotorSpeeds w = z.segment<4>(kRotor);
        u = mixer.mix(w);
        dz.segment<4>(kRotor) = lag.derivative(w, c.omega_cmd);
      }
      dz.head<12>() = quadrotor_derivative<double>(cfg.params, x, u);
    } else {
      dz.head<12>() = lin.A * x + lin.B * (u - lin.trim.u);
    }
    if (noisy) {
      const State6& n = c.noise;
      dz[kDphi] = c.phi_c - (z[kPhi] + n[kPhi]);
      dz[kDtheta] = c.theta_c - (z[kTheta] + n[kTheta]);
      dz[kDpsi] = r.psi - (z[kPsi] + n[kPsi]);
      dz[kDz] = r.z - (z[kZ] + n[kZ]);
      dz[kDx] = r.x - (z[kX] + n[kX]);
      dz[kDy] = r.y - (z[kY] + n[kY]);
    } else {
      dz[kDphi] = c.phi_c - z[kPhi];
      dz[kDtheta] = c.theta_c - z[kTheta];
      dz[kDpsi] = r.psi - z[kPsi];
      dz[kDz] = r.z - z[kZ];
      dz[kDx] = r.x - z[kX];
      dz[kDy] = r.y - z[kY];
    }
    return dz;
  }
};

// Every k-th sample (and the last) so that at most ~`max_points` remain: the report's series.
std::vector<double> thinned(const Eigen::Ref<const Vector>& v, std::size_t max_points = 5000) {
  const Eigen::Index n = v.size();
  const Eigen::Index k = std::max<Eigen::Index>(1, (n + static_cast<Eigen::Index>(max_points) - 1) /
                                                       static_cast<Eigen::Index>(max_points));
  std::vector<double> o;
  for (Eigen::Index i = 0; i < n; i += k) o.push_back(v[i]);
  if (n > 0 && (n - 1) % k != 0) o.push_back(v[n - 1]);
  return o;
}

Json opt(const std::optional<double>& v) { return v ? io::number_or_null(*v) : Json(nullptr); }

struct ThesisValue {
  double value;
  int decimals;  // printed decimals: reproduced if |computed − value| ≤ 10^−decimals (truncation)
};
Json thesis_json(const ThesisValue& t) { return t.value; }
bool reproduced(const std::optional<double>& c, const ThesisValue& t) {
  return c && std::abs(*c - t.value) <= std::pow(10.0, -t.decimals) + 1e-12;
}

// Table 4.2 (delay, rise 0–100 %, peak time, overshoot %, settling 2 %), 4.3, 4.4, per channel.
const ThesisValue kTable42[6][5] = {
    {{0.65, 2}, {1.02, 2}, {1.30, 2}, {3.38, 2}, {1.55, 2}}, {{0.66, 2}, {1.03, 2}, {1.33, 2}, {3.28, 2}, {1.54, 2}},
    {{1.16, 2}, {1.72, 2}, {2.32, 2}, {4.76, 2}, {3.14, 2}}, {{0.54, 2}, {0.8, 1}, {1.07, 2}, {4.24, 2}, {1.45, 2}},
    {{0.54, 2}, {0.8, 1}, {1.07, 2}, {4.26, 2}, {1.46, 2}},  {{0.67, 2}, {1.06, 2}, {1.35, 2}, {4.92, 2}, {3.02, 2}}};
const ThesisValue kTable43[6] = {{0.21, 2}, {0.19, 2}, {0.72, 2}, {0.34, 2}, {0.34, 2}, {0.45, 2}};
const ThesisValue kTable44[6][2] = {{{0.68, 2}, {0.21, 2}}, {{0.72, 2}, {0.21, 2}}, {{0.1, 1}, {0.76, 2}},
                                    {{0.55, 2}, {0.32, 2}}, {{0.55, 2}, {0.31, 2}}, {{0.37, 2}, {0.54, 2}}};

struct SineFit {
  double amplitude_ratio, phase_lag;
};
// Least-squares y ≈ a sin ωt + b cos ωt + c over t ≥ t_from; y = A sin(ωt − φ) ⇒ A = hypot(a, b),
// φ = atan2(−b, a). Input amplitude `amp`.
SineFit fit_sine(const Vector& t, const Vector& y, double omega, double t_from, double amp) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < t.size(); ++i)
    if (t[i] >= t_from) idx.push_back(i);
  Matrix M(idx.size(), 3);
  Vector b(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) {
    M(k, 0) = std::sin(omega * t[idx[k]]);
    M(k, 1) = std::cos(omega * t[idx[k]]);
    M(k, 2) = 1.0;
    b[k] = y[idx[k]];
  }
  const Vector c = M.colPivHouseholderQr().solve(b);
  return {std::hypot(c[0], c[1]) / amp, std::atan2(-c[1], c[0])};
}

// Where a channel lives in the thesis loops: loop (0 att, 1 alt, 2 xy), reference input, output.
struct ChannelMap {
  int loop, input, output;
};
ChannelMap channel_map(Channel c) {
  switch (c) {
    case Channel::kPhi: return {0, 0, 0};
    case Channel::kTheta: return {0, 1, 1};
    case Channel::kPsi: return {0, 2, 2};
    case Channel::kX: return {2, 0, 0};
    case Channel::kY: return {2, 1, 1};
    case Channel::kZ: return {1, 0, 0};
  }
  return {0, 0, 0};
}
int state_of(Channel c) {
  static const int s[] = {kPhi, kTheta, kPsi, kX, kY, kZ};
  return s[static_cast<int>(c)];
}
bool is_angle(Channel c) { return c == Channel::kPhi || c == Channel::kTheta || c == Channel::kPsi; }

enum class Shape { kStep, kRamp, kSine };
double shape_value(Shape s, double t, double omega) {
  switch (s) {
    case Shape::kStep: return 1.0;
    case Shape::kRamp: return t;
    case Shape::kSine: return std::sin(omega * t);
  }
  return 0.0;
}

HoverReferences channel_reference(Channel c, double v) {
  HoverReferences r;
  switch (c) {
    case Channel::kPhi: r.phi = v; break;
    case Channel::kTheta: r.theta = v; break;
    case Channel::kPsi: r.psi = v; break;
    case Channel::kX: r.x = v; break;
    case Channel::kY: r.y = v; break;
    case Channel::kZ: r.z = v; break;
  }
  return r;
}

Json step_json(const lti::StepInfo& s) {
  return Json{{"DelayTime", opt(s.delay_time_s)},   {"RiseTime0to100", opt(s.rise_time_0to100_s)},
              {"RiseTime", opt(s.rise_time_s)},     {"PeakTime", opt(s.peak_time_s)},
              {"Overshoot", opt(s.overshoot_percent)}, {"SettlingTime", opt(s.settling_time_s)},
              {"notes", s.notes}};
}

}  // namespace

// ------------------------------------------------------------------------------------------
LoopDesign design_loop(const lti::StateSpace& plant, const BrysonSpec& b) {
  const auto w = design::bryson(b.max_states, b.max_inputs);
  const design::LqiResult r = design::lqi(plant, w.Q, w.R);
  const Eigen::Index n = plant.nx(), p = plant.ny();
  const Matrix Acl = r.augmented.A() - r.augmented.B() * r.K;
  Matrix Br = Matrix::Zero(n + p, p);
  Br.bottomRows(p) = Matrix::Identity(p, p);
  Matrix Ccl = Matrix::Zero(p, n + p);
  Ccl.leftCols(n) = plant.C();
  return LoopDesign{r.K, r.lqr.poles, r.lqr.warnings, lti::StateSpace(Acl, Br, Ccl, Matrix::Zero(p, p))};
}

ThesisLoops design_thesis_loops(const QuadrotorParams& P, const BrysonSpec& attitude, const BrysonSpec& altitude,
                                const BrysonSpec& xy) {
  const HoverSubsystems sub = hover_subsystems(P);
  return {design_loop(sub.attitude, attitude), design_loop(sub.altitude, altitude), design_loop(sub.xy, xy)};
}

HoverPlant nominal_hover_plant(const QuadrotorParams& P, const MotorLag& lag) {
  HoverPlant p;
  p.body = P;
  p.Kf.fill(P.thrust_coeff_N_s2);
  p.Km.fill(P.moment_coeff_N_m_s2);
  p.thrust_offset_N.fill(0.0);
  p.motor_lag = lag;
  return p;
}

HoverRun simulate_hover_loop(const HoverLoopConfig& cfg, const std::function<HoverReferences(double)>& refs,
                             long steps, long record_every) {
  if (cfg.actual_plant && cfg.plant != PlantKind::kNonlinear)
    throw InputError("simulate_hover_loop: actual_plant needs the nonlinear plant");
  if (record_every < 1) record_every = 1;
  const LoopModel model(cfg);
  SimState z = SimState::Zero();
  z.segment<4>(kRotor).setConstant(cfg.params.hover_rotor_speed_rad_s());
  HoverRun run;
  const long n = steps / record_every + 1;
  run.t.resize(n);
  run.states.resize(12, n);
  run.t[0] = 0.0;
  run.states.col(0) = z.head<12>();
  long col = 1;
  bool saturated = false;
  // Measurement noise: one standard normal per state with σ > 0 and control step, in state order.
  const SensorNoise& sn = cfg.noise;
  const std::array<double, 12> sigma = {sn.position_m,   sn.position_m,   sn.position_m, sn.velocity_m_s,
                                        sn.velocity_m_s, sn.velocity_m_s, sn.angle_rad,  sn.angle_rad,
                                        sn.angle_rad,    sn.rate_rad_s,   sn.rate_rad_s, sn.rate_rad_s};
  Rng rng(cfg.noise_seed);
  State6 noise = State6::Zero();
  const auto control = [&](double t, const SimState& s) {
    if (model.noisy) {
      for (int i = 0; i < 12; ++i) noise[i] = sigma[i] > 0.0 ? sigma[i] * rng.normal() : 0.0;
    }
    Control c = model.control(s, refs(t), noise);
    saturated = saturated || c.saturated;
    return c;
  };
  const auto f = [&](double tau, const SimState& s, const Control& c) { return model.derivative(s, c, refs(tau)); };
  const bool may_stop = std::isfinite(cfg.stop_tilt_rad);
  bool diverged = false;
  const auto observe = [&](long k, double t, const SimState& s, const Control&) {
    if (may_stop) {
      if (!s.allFinite()) {
        run.stopped = diverged = true;
        return;
      }
      const double tilt = std::max(std::abs(s[kPhi]), std::abs(s[kTheta]));
      run.max_tilt_rad = std::max(run.max_tilt_rad, tilt);
      if (tilt > cfg.stop_tilt_rad) {
        run.stopped = true;
        return;
      }
    }
    if (k % record_every == 0 && col < n) {
      run.t[col] = t;
      run.states.col(col) = s.head<12>();
      ++col;
    }
  };
  if (!may_stop) {
    sim::run_sampled_loop(f, control, observe, z, cfg.dt_s, 0, steps);
  } else {
    for (long k = 0; k < steps && !run.stopped; ++k) sim::run_sampled_loop(f, control, observe, z, cfg.dt_s, k, 1);
    run.t.conservativeResize(col);
    run.states.conservativeResize(12, col);
  }
  run.saturated = saturated;
  run.finite = !diverged && run.states.allFinite();
  return run;
}

Matrix cascade_closed_loop_matrix(const QuadrotorParams& P, const HoverGains& g) {
  HoverLoopConfig cfg;
  cfg.params = P;
  cfg.gains = g;
  cfg.plant = PlantKind::kLinear;
  cfg.xy_loop = true;
  const LoopModel model(cfg);
  Matrix A(kCascadeStates, kCascadeStates);
  const HoverReferences zero;
  for (int j = 0; j < kCascadeStates; ++j) {
    SimState z = SimState::Zero();
    z[j] = 1.0;
    A.col(j) = model.derivative(z, model.control(z, zero, State6::Zero()), zero).head<kCascadeStates>();
  }
  return A;
}

double bandwidth_rad_s(const lti::StateSpace& sys, Eigen::Index input, Eigen::Index output) {
  const Eigen::Index n = sys.nx();
  const auto gain = [&](double w) {
    const Eigen::MatrixXcd M = Complex(0, w) * Eigen::MatrixXcd::Identity(n, n) - sys.A().cast<Complex>();
    const Eigen::VectorXcd x = M.partialPivLu().solve(sys.B().col(input).cast<Complex>());
    return std::abs((sys.C().row(output).cast<Complex>() * x)(0, 0));
  };
  const double g0 = gain(1e-6);
  const double target = g0 / std::sqrt(2.0);
  double lo = 1e-6, hi = -1;
  for (double w = 1e-3; w < 1e5; w *= 1.05) {
    if (gain(w) < target) {
      hi = w;
      break;
    }
    lo = w;
  }
  if (hi < 0) throw NumericalError("bandwidth: the response does not fall 3 dB below 1e5 rad/s");
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    (gain(mid) < target ? hi : lo) = mid;
  }
  return std::sqrt(lo * hi);
}

HoverRedesign design_redesign(const Hover6dofStudy& s, const ThesisLoops& loops) {
  HoverRedesign r{design_loop(hover_subsystems(s.vehicle).altitude, s.altitude_redesign),
                  design_cascade(s.vehicle, loops, s.xy_redesign, s.cascade_bandwidth_ratio), loops.gains()};
  r.gains.K_xy = r.cascade.K_xy;
  r.gains.K_alt = r.altitude.K;
  return r;
}

CascadeDesign design_cascade(const QuadrotorParams& P, const ThesisLoops& loops, const BrysonSpec& xy, double ratio) {
  CascadeDesign d;
  d.inner_bandwidth_rad_s = bandwidth_rad_s(loops.attitude.closed_loop, 0, 0);
  const double target = d.inner_bandwidth_rad_s / ratio;
  const HoverSubsystems sub = hover_subsystems(P);
  const auto w = design::bryson(xy.max_states, xy.max_inputs);
  const auto outer = [&](double log_rho, Matrix* K) {
    const design::LqiResult r = design::lqi(sub.xy, w.Q, w.R * std::pow(10.0, log_rho));
    if (K) *K = r.K;
    const Matrix Acl = r.augmented.A() - r.augmented.B() * r.K;
    Matrix Br = Matrix::Zero(6, 2);
    Br.bottomRows(2) = Matrix::Identity(2, 2);
    Matrix C = Matrix::Zero(2, 6);
    C(0, 0) = C(1, 1) = 1;
    return bandwidth_rad_s(lti::StateSpace(Acl, Br, C, Matrix::Zero(2, 2)), 0, 0);
  };
  double lo = -6, hi = 12;  // log10 ρ; bandwidth falls as ρ grows
  if (outer(lo, nullptr) < target) lo = hi = -6;
  for (int i = 0; i < 50 && hi - lo > 1e-6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (outer(mid, nullptr) > target ? lo : hi) = mid;
  }
  d.rho = std::pow(10.0, hi);
  d.outer_bandwidth_rad_s = outer(hi, &d.K_xy);
  HoverGains g = loops.gains();
  g.K_xy = d.K_xy;
  d.poles = lti::sorted_eigenvalues(cascade_closed_loop_matrix(P, g));
  d.stable = d.poles.real().maxCoeff() < -1e-9;
  return d;
}

// ------------------------------------------------------------------------------------------
StudyOutput run_hover_6dof(const io::ConfigNode& root) {
  const Hover6dofStudy s = load_hover_6dof(root);
  const QuadrotorParams& P = s.vehicle;
  StudyOutput out;
  HoverReportData D;
  D.sine_omega_rad_s = s.sine_omega_rad_s;
  Json& R = out.results;
  R["study"] = "hover-6dof";
  R["units"] = "SI: m, s, rad, N, N·m; z down (NED)";

  // Linearization.
  const Linearization lin = linearize_hover(P);
  Json tfs = Json::array();
  for (const auto& tf : open_loop_transfer_functions(P)) tfs.push_back({{"output", tf.output}, {"input", tf.input}, {"gain_over_s2", tf.gain}});
  R["linearization"] = {{"A", io::matrix_to_json(lin.A)},
                        {"B", io::matrix_to_json(lin.B)},
                        {"trim_input", io::vector_to_json(lin.trim.u)},
                        {"equilibrium_residual", lin.equilibrium_residual},
                        {"controllability_rank", lin.controllability_rank},
                        {"transfer_functions", tfs},
                        {"hover_rotor_speed_rad_s", P.hover_rotor_speed_rad_s()}};

  // Loops.
  const ThesisLoops loops = design_thesis_loops(P, s.attitude, s.altitude, s.xy);
  const auto loop_json = [](const LoopDesign& l) {
    return Json{{"K", io::matrix_to_json(l.K)}, {"poles", io::complex_to_json(l.poles)}, {"warnings", l.warnings}};
  };
  R["loops"] = {{"attitude", loop_json(loops.attitude)}, {"altitude", loop_json(loops.altitude)}, {"xy", loop_json(loops.xy)}};
  const LoopDesign* loop_of[3] = {&loops.attitude, &loops.altitude, &loops.xy};
  D.attitude_poles = loops.attitude.poles;
  D.altitude_poles = loops.altitude.poles;
  D.xy_poles = loops.xy.poles;

  // Cascade: the thesis's loops in cascade, and the redesign.
  const Matrix A_thesis_cascade = cascade_closed_loop_matrix(P, loops.gains());
  const ComplexVector thesis_poles = lti::sorted_eigenvalues(A_thesis_cascade);
  // The redesigned gains (Table 3.1): thesis attitude loop, redesigned altitude loop, XY loop of
  // the cascade redesign. Used for x/y on the nonlinear plant and for the trajectories.
  const HoverRedesign redesign = design_redesign(s, loops);
  const CascadeDesign& cd = redesign.cascade;
  const LoopDesign& alt_re = redesign.altitude;
  const HoverGains& cascade_gains = redesign.gains;
  D.cascade_thesis_poles = thesis_poles;
  D.cascade_designed_poles = cd.poles;

  // Linear cascade step metrics for x, y (references x_r, y_r enter ḋx, ḋy: rows 16, 17).
  Json cascade_metrics;
  const auto cascade_system = [&](const HoverGains& g) {
    const Matrix Acl = cascade_closed_loop_matrix(P, g);
    Matrix Br = Matrix::Zero(kCascadeStates, 2);
    Br(kDx, 0) = Br(kDy, 1) = 1.0;
    Matrix C = Matrix::Zero(2, kCascadeStates);
    C(0, kX) = C(1, kY) = 1.0;
    return lti::StateSpace(Acl, Br, C, Matrix::Zero(2, 2));
  };
  std::optional<lti::StepInfo> cascade_step[2];
  {
    const lti::StateSpace cl = cascade_system(cascade_gains);
    if (cd.stable) {
      cascade_step[0] = lti::step_info(cl, 0, 0);
      cascade_step[1] = lti::step_info(cl, 1, 1);
      cascade_metrics["x"] = step_json(*cascade_step[0]);
      cascade_metrics["y"] = step_json(*cascade_step[1]);
    }
  }
  // Why the bandwidth ratio alone cannot meet Table 3.1: the x step of the cascade against the
  // ratio, from the thesis's XY maxima and from the redesign's (integral maxima dx, dy).
  Json ratio_sweep = Json::array();
  for (const double ratio : {3.0, 5.0, 8.0, 10.0}) {
    for (const auto& [base, spec] : {std::pair<const char*, const BrysonSpec*>{"thesis", &s.xy},
                                     std::pair<const char*, const BrysonSpec*>{"redesign", &s.xy_redesign}}) {
      const CascadeDesign c = design_cascade(P, loops, *spec, ratio);
      HoverGains g = cascade_gains;
      g.K_xy = c.K_xy;
      Json row{{"bandwidth_ratio", ratio}, {"xy_maxima", base}, {"stable", c.stable}, {"rho", c.rho}};
      if (c.stable) {
        const lti::StepInfo si = lti::step_info(cascade_system(g), 0, 0);
        row["overshoot"] = opt(si.overshoot_percent);
        row["rise_time"] = opt(si.rise_time_s);
        row["meets_table_3_1"] = si.overshoot_percent.value_or(1e9) <= s.max_overshoot_percent[3] &&
                                 si.rise_time_s.value_or(1e9) <= s.max_rise_time_s[3];
      }
      ratio_sweep.push_back(row);
    }
  }
  R["cascade"] = {{"thesis_poles", io::complex_to_json(thesis_poles)},
                  {"stable", thesis_poles.real().maxCoeff() < 0},
                  {"explanation", "the thesis's XY loop (poles near −562) is faster than the attitude loop it "
                                  "commands, so fed in cascade the loops are unstable"},
                  {"designed",
                   {{"method", "time-scale separation: R_xy scaled by rho so that the x-reference bandwidth is the "
                               "attitude (phi) bandwidth divided by bandwidth_ratio"},
                    {"bandwidth_ratio", s.cascade_bandwidth_ratio},
                    {"rho", cd.rho},
                    {"inner_bandwidth_rad_s", cd.inner_bandwidth_rad_s},
                    {"outer_bandwidth_rad_s", cd.outer_bandwidth_rad_s},
                    {"xy_maxima", {{"max_states", io::vector_to_json(s.xy_redesign.max_states)},
                                   {"max_inputs", io::vector_to_json(s.xy_redesign.max_inputs)}}},
                    {"K_xy", io::matrix_to_json(cd.K_xy)},
                    {"poles", io::complex_to_json(cd.poles)},
                    {"stable", cd.stable},
                    {"step", cascade_metrics},
                    {"ratio_sweep", ratio_sweep}}}};

  // The redesign against Table 3.1 (the thesis's loops stay as printed above).
  {
    const lti::StepInfo zs = lti::step_info(alt_re.closed_loop, 0, 0);
    R["redesign"] = {
        {"explanation",
         "Table 3.1 asks overshoot <= 5 % and rise time <= 2 s (x, y) / 4 s (z). The thesis's altitude loop "
         "overshoots 6.78 %: the redesign weights the climb rate more (smaller Bryson maximum of vz) and the "
         "integral less (larger maximum of dz). The cascade's x/y overshoot barely depends on the bandwidth ratio "
         "(ratio_sweep: about 5.3 % at ratio 3 to 7.2 % at 10, and rise times above 2 s from ratio 10), so the "
         "redesign lowers the integral weight of the XY loop (larger maxima of dx, dy) at the same ratio."},
        {"altitude",
         {{"max_states", io::vector_to_json(s.altitude_redesign.max_states)},
          {"max_inputs", io::vector_to_json(s.altitude_redesign.max_inputs)},
          {"K", io::matrix_to_json(alt_re.K)},
          {"poles", io::complex_to_json(alt_re.poles)},
          {"step", step_json(zs)}}},
        {"xy",
         {{"max_states", io::vector_to_json(s.xy_redesign.max_states)},
          {"max_inputs", io::vector_to_json(s.xy_redesign.max_inputs)},
          {"bandwidth_ratio", s.cascade_bandwidth_ratio},
          {"rho", cd.rho},
          {"K_xy", io::matrix_to_json(cd.K_xy)},
          {"step", cascade_metrics}}}};
  }

  // Nonlinear-plant closed loop used by the scenarios: thesis loops; x/y through the designed
  // cascade (the thesis cascade is unstable).
  // `gains`: nullptr = the thesis loops for φ θ ψ z and the redesigned cascade for x, y (the
  // scenarios); otherwise these gains (x, y always through the cascade).
  const auto nl_config = [&](Channel c, PlantKind plant, const HoverGains* gains = nullptr) {
    HoverLoopConfig cfg;
    cfg.params = P;
    cfg.plant = plant;
    cfg.dt_s = s.dt_s;
    cfg.rotor_limits = s.rotor_limits;
    cfg.motor_lag = s.motor_lag;
    cfg.saturate = false;
    cfg.xy_loop = c == Channel::kX || c == Channel::kY;
    cfg.gains = gains ? *gains : cfg.xy_loop ? cascade_gains : loops.gains();
    return cfg;
  };
  const auto nl_run = [&](Channel c, Shape shape, double amp, double duration, PlantKind plant,
                          const HoverGains* gains = nullptr) {
    const long steps = std::lround(duration / s.dt_s);
    const double w = s.sine_omega_rad_s;
    const HoverRun run = simulate_hover_loop(
        nl_config(c, plant, gains), [&](double t) { return channel_reference(c, amp * shape_value(shape, t, w)); }, steps,
        std::max(1L, std::lround(0.005 / s.dt_s)));
    const Vector y = run.states.row(state_of(c)).transpose() / amp;
    return std::make_pair(run, y);
  };

  // Scenarios. Linear responses by lsim with a first-order hold: exact for the ramp, and the
  // sine's interpolation error is O(dt²).
  lti::LsimOptions foh;
  foh.hold = lti::InputHold::kFoh;
  Json step = Json::object(), ramp = Json::object(), sine = Json::object(), reqs = Json::array();
  Json req_summary = Json::object();
  for (Channel c : s.channels) {
    const int ci = static_cast<int>(c);
    const ChannelMap m = channel_map(c);
    const lti::StateSpace& cl = loop_of[m.loop]->closed_loop;
    const double amp = is_angle(c) ? s.nonlinear_angle_amplitude_rad : s.nonlinear_position_amplitude_m;
    const std::string name = to_string(c);

    // Step: linear single loop (exact), nonlinear plant (normalized by the amplitude).
    lti::StepInfoOptions so;
    lti::StepInfo lin_step = lti::step_info(cl, m.input, m.output, so);
    if (!lin_step.rise_time_s) {
      // φ, θ: the loop keeps two marginal modes (uncontrollable vx − g·dθ, vy + g·dφ) that the
      // reference excites, so the response has no DC gain to settle to. Measure the simulated
      // step against the reference value 1, which the integrator enforces (SPEC.md's numbers).
      const double dt = 1e-3;
      const long n = std::lround(s.step_duration_s / dt) + 1;
      const Vector t = Vector::LinSpaced(n, 0.0, (n - 1) * dt);
      const lti::TimeResponse resp = lti::step(cl, m.input, t);
      lti::DataStepInfoOptions o;
      o.y_initial = 0.0;
      o.y_final = 1.0;
      o.step_time_s = 0.0;
      lin_step = lti::step_info(t, Vector(resp.y.row(m.output).transpose()), o);
      lin_step.notes.push_back(fmt::format(
          "marginal (uncontrollable) modes: metrics of the simulated step over {} s against the reference "
          "value 1; maximum of the response {:.6g}", s.step_duration_s, resp.y.row(m.output).maxCoeff()));
    }
    Json js = step_json(lin_step);
    const std::optional<double> computed[5] = {lin_step.delay_time_s, lin_step.rise_time_0to100_s,
                                               lin_step.peak_time_s, lin_step.overshoot_percent,
                                               lin_step.settling_time_s};
    const char* keys[5] = {"DelayTime", "RiseTime0to100", "PeakTime", "Overshoot", "SettlingTime"};
    Json th, rep;
    for (int k = 0; k < 5; ++k) {
      th[keys[k]] = thesis_json(kTable42[ci][k]);
      rep[keys[k]] = reproduced(computed[k], kTable42[ci][k]);
    }
    js["thesis"] = th;
    js["reproduced"] = rep;
    const auto [nrun, ny] = nl_run(c, Shape::kStep, amp, s.step_duration_s, PlantKind::kNonlinear);
    lti::DataStepInfoOptions dso;
    dso.y_initial = 0.0;
    dso.y_final = 1.0;
    dso.step_time_s = 0.0;
    std::optional<lti::StepInfo> nl_step;
    if (nrun.finite) nl_step = lti::step_info(nrun.t, ny, dso);
    js["nonlinear"] = nl_step ? step_json(*nl_step) : Json{{"diverged", true}};
    js["nonlinear"]["amplitude"] = amp;
    js["nonlinear"]["loop"] = (c == Channel::kX || c == Channel::kY) ? "redesigned cascade" : "thesis loops";
    step[name] = js;
    {
      const double dt = 1e-3;
      const long n = std::lround(s.step_duration_s / dt) + 1;
      const Vector t = Vector::LinSpaced(n, 0.0, (n - 1) * dt);
      const lti::TimeResponse resp = lti::step(cl, m.input, t);
      HoverReportData::Response r;
      r.channel = name;
      r.t_s = thinned(t);
      r.linear = thinned(resp.y.row(m.output).transpose());
      if (nrun.finite) {
        r.nl_t_s = thinned(nrun.t);
        r.nonlinear = thinned(ny);
      }
      r.linear_info = lin_step;
      D.steps.push_back(std::move(r));
    }

    // Requirements (Table 3.1), for the thesis's loops and for the redesign.
    // `saturated`: a rotor limit clipped the run's allocation (nonlinear rows; the guard rail
    // saturation_in_linear_spec, hover_6dof_guard_rails.h, reads it).
    const auto req_row = [&](const std::string& design, const std::string& plant, const std::optional<lti::StepInfo>& si,
                             const std::string& loop, bool saturated = false) {
      Json row{{"design", design},
               {"channel", name},
               {"plant", plant},
               {"loop", loop},
               {"max_overshoot", s.max_overshoot_percent[ci]},
               {"max_rise_time", s.max_rise_time_s[ci]},
               {"saturated", saturated}};
      if (!si) {
        row["diverged"] = true;
        row["overshoot"] = nullptr;
        row["rise_time"] = nullptr;
        row["overshoot_ok"] = false;
        row["rise_ok"] = false;
      } else {
        const std::optional<double> rise = s.rise_time_0to100 ? si->rise_time_0to100_s : si->rise_time_s;
        const double os = si->overshoot_percent.value_or(0.0);
        row["overshoot"] = io::number_or_null(os);
        row["rise_time"] = opt(rise);
        row["overshoot_ok"] = si->overshoot_percent.has_value() && os <= s.max_overshoot_percent[ci];
        row["rise_ok"] = rise.has_value() && *rise <= s.max_rise_time_s[ci];
      }
      Json& sum = req_summary[design];
      if (!sum.contains("met")) sum = {{"met", true}, {"failures", Json::array()}};
      if (!row["overshoot_ok"].get<bool>() || !row["rise_ok"].get<bool>()) {
        sum["met"] = false;
        sum["failures"].push_back(
            !si ? fmt::format("{} {}: diverged ({})", name, plant, loop)
                : fmt::format("{} {}: overshoot {:.3f} % (max {:g}), rise time {} s (max {:g})", name, plant,
                              row["overshoot"].get<double>(), s.max_overshoot_percent[ci],
                              row["rise_time"].is_null() ? "none" : fmt::format("{:.4f}", row["rise_time"].get<double>()),
                              s.max_rise_time_s[ci]));
      }
      reqs.push_back(row);
    };
    const bool xy_channel = c == Channel::kX || c == Channel::kY;
    req_row("thesis", "linear", lin_step, "thesis single loop");
    if (xy_channel) {
      // The thesis's XY loop really fed in cascade (it is unstable there, see `cascade`).
      const HoverGains thesis_gains = loops.gains();
      const auto [trun, ty] = nl_run(c, Shape::kStep, amp, s.step_duration_s, PlantKind::kNonlinear, &thesis_gains);
      std::optional<lti::StepInfo> ts;
      if (trun.finite && ty.cwiseAbs().maxCoeff() < 10.0) ts = lti::step_info(trun.t, ty, dso);
      req_row("thesis", "nonlinear", ts, "thesis loops in cascade", trun.saturated);
    } else {
      req_row("thesis", "nonlinear", nl_step, "thesis single loop", nrun.saturated);
    }
    if (c == Channel::kZ) {
      req_row("redesigned", "linear", lti::step_info(alt_re.closed_loop, 0, 0), "redesigned altitude loop");
      const auto [zrun, zy] = nl_run(c, Shape::kStep, amp, s.step_duration_s, PlantKind::kNonlinear, &cascade_gains);
      std::optional<lti::StepInfo> zs;
      if (zrun.finite) zs = lti::step_info(zrun.t, zy, dso);
      req_row("redesigned", "nonlinear", zs, "redesigned altitude loop", zrun.saturated);
    } else if (xy_channel) {
      req_row("redesigned", "linear", cascade_step[c == Channel::kX ? 0 : 1], "redesigned cascade");
      req_row("redesigned", "nonlinear", nl_step, "redesigned cascade", nrun.saturated);
    } else {
      req_row("redesigned", "linear", lin_step, "thesis attitude loop (unchanged)");
      req_row("redesigned", "nonlinear", nl_step, "thesis attitude loop (unchanged)", nrun.saturated);
    }

    // Ramp: linear single loop by lsim on a uniform grid; lag t − y(t).
    {
      const double dt = 1e-3;
      const long n = std::lround(s.ramp_duration_s / dt) + 1;
      const Vector t = Vector::LinSpaced(n, 0.0, (n - 1) * dt);
      Matrix u = Matrix::Zero(cl.nu(), n);
      u.row(m.input) = t.transpose();
      const auto resp = lti::lsim(cl, u, t, foh);
      const long ia = std::lround(s.ramp_lag_time_s / dt);
      const double lag_at = t[ia] - resp.y(m.output, ia);
      const double lag_end = t[n - 1] - resp.y(m.output, n - 1);
      const double rate = ia < n - 1 ? (lag_end - lag_at) / (t[n - 1] - t[ia]) : 0.0;
      Json jr{{"lag", lag_at},
              {"at_time", t[ia]},
              {"lag_at_end", lag_end},
              {"end_time", t[n - 1]},
              {"lag_rate", rate},
              {"constant", std::abs(rate) < 1e-6},
              {"thesis", thesis_json(kTable43[ci])},
              {"reproduced", reproduced(lag_at, kTable43[ci])}};
      const auto [rrun, ry] = nl_run(c, Shape::kRamp, amp, s.ramp_duration_s, PlantKind::kNonlinear);
      {
        HoverReportData::Response r;
        r.channel = name;
        r.t_s = thinned(t);
        r.linear = thinned(resp.y.row(m.output).transpose());
        if (rrun.finite) {
          r.nl_t_s = thinned(rrun.t);
          r.nonlinear = thinned(ry);
        }
        D.ramps.push_back(std::move(r));
      }
      if (rrun.finite) {
        const Eigen::Index j = std::min<Eigen::Index>(rrun.t.size() - 1,
                                                     std::lround(s.ramp_lag_time_s / (rrun.t[1] - rrun.t[0])));
        jr["nonlinear"] = {{"lag", rrun.t[j] - ry[j]}, {"at_time", rrun.t[j]}, {"slope", amp}};
      } else {
        jr["nonlinear"] = {{"diverged", true}};
      }
      ramp[name] = jr;
    }

    // Sine: lsim then a least-squares fit over the last 5 periods.
    {
      const double w = s.sine_omega_rad_s;
      const double period = 2 * M_PI / w;
      const double T = s.sine_periods * period;
      const double dt = std::min(1e-3, period / 200.0);
      const long n = std::lround(T / dt) + 1;
      const Vector t = Vector::LinSpaced(n, 0.0, (n - 1) * dt);
      Matrix u = Matrix::Zero(cl.nu(), n);
      for (long k = 0; k < n; ++k) u(m.input, k) = std::sin(w * t[k]);
      const auto resp = lti::lsim(cl, u, t, foh);
      const Vector y = resp.y.row(m.output).transpose();
      const SineFit f = fit_sine(t, y, w, T - 5 * period, 1.0);
      Json jsn{{"omega", w},
               {"amplitude_ratio", f.amplitude_ratio},
               {"phase_lag", f.phase_lag},
               {"thesis", {{"amplitude_ratio", kTable44[ci][0].value}, {"phase_lag", kTable44[ci][1].value}}},
               {"reproduced",
                {{"amplitude_ratio", reproduced(f.amplitude_ratio, kTable44[ci][0])},
                 {"phase_lag", reproduced(f.phase_lag, kTable44[ci][1])}}}};
      const auto [srun, sy] = nl_run(c, Shape::kSine, amp, T, PlantKind::kNonlinear);
      {
        HoverReportData::Response r;
        r.channel = name;
        r.t_s = thinned(t);
        r.linear = thinned(y);
        if (srun.finite) {
          r.nl_t_s = thinned(srun.t);
          r.nonlinear = thinned(sy);
        }
        D.sines.push_back(std::move(r));
      }
      if (srun.finite) {
        const SineFit g = fit_sine(srun.t, sy, w, T - 5 * period, 1.0);
        jsn["nonlinear"] = {{"amplitude_ratio", g.amplitude_ratio}, {"phase_lag", g.phase_lag}, {"amplitude", amp}};
      } else {
        jsn["nonlinear"] = {{"diverged", true}};
      }
      sine[name] = jsn;
    }
  }
  R["step"] = step;
  R["ramp"] = ramp;
  R["sine"] = sine;
  R["requirements"] = reqs;
  R["requirements_summary"] = req_summary;

  // The cascade step comparison (figure cascade_steps): x and z steps.
  {
    const double dt = 1e-3;
    const long n = std::lround(s.step_duration_s / dt) + 1;
    const Vector t = Vector::LinSpaced(n, 0.0, (n - 1) * dt);
    const auto add = [&](std::vector<HoverReportData::Comparison>& to, const std::string& label,
                         const lti::StateSpace& sys, Eigen::Index in, Eigen::Index outp) {
      const lti::TimeResponse r = lti::step(sys, in, t);
      HoverReportData::Comparison c{label, {}, {}};
      // An unstable response is cut where it leaves the plotted range |y| <= 2.5.
      Eigen::Index k = 0;
      while (k < n && std::isfinite(r.y(outp, k)) && std::abs(r.y(outp, k)) <= 2.5) ++k;
      c.t_s = thinned(t.head(k));
      c.y = thinned(r.y.row(outp).head(k).transpose());
      to.push_back(std::move(c));
    };
    add(D.cascade_x_steps, "thesis XY loop, ideal attitude (linear)", loops.xy.closed_loop, 0, 0);
    add(D.cascade_x_steps, "thesis loops in cascade (linear, unstable)", cascade_system(loops.gains()), 0, 0);
    if (cd.stable) add(D.cascade_x_steps, "redesigned cascade (linear)", cascade_system(cascade_gains), 0, 0);
    for (const auto& r : D.steps)
      if (r.channel == "x" && !r.nonlinear.empty())
        D.cascade_x_steps.push_back({"redesigned cascade (nonlinear plant)", r.nl_t_s, r.nonlinear});
    add(D.altitude_steps, "thesis altitude loop (linear)", loops.altitude.closed_loop, 0, 0);
    add(D.altitude_steps, "redesigned altitude loop (linear)", alt_re.closed_loop, 0, 0);
  }

  // Trajectories on the nonlinear plant with the designed cascade and rotor saturation.
  Json traj = Json::object();
  if (!cd.stable && !s.trajectories.empty()) {
    throw NumericalError(fmt::format(
        "the designed cascade is not stable (largest real part {}); raise cascade.bandwidth_ratio",
        cd.poles.real().maxCoeff()));
  }
  for (sim::Trajectory tr : s.trajectories) {
    const int ti = tr == sim::Trajectory::kCircle ? 0 : tr == sim::Trajectory::kHelix ? 1 : 2;
    const double duration = s.trajectory_duration_s[ti];
    HoverLoopConfig cfg;
    cfg.params = P;
    cfg.gains = cascade_gains;
    cfg.plant = PlantKind::kNonlinear;
    cfg.xy_loop = true;
    cfg.saturate = s.saturate_rotors;
    cfg.rotor_limits = s.rotor_limits;
    cfg.motor_lag = s.motor_lag;
    cfg.dt_s = s.dt_s;
    const auto refs = [&](double t) {
      const sim::PositionReference p = sim::trajectory_reference(tr, t, s.trajectory_options);
      HoverReferences r;
      r.x = p.position_m.x();
      r.y = p.position_m.y();
      r.z = p.position_m.z();
      return r;
    };
    const long steps = std::lround(duration / s.dt_s);
    const HoverRun run = simulate_hover_loop(cfg, refs, steps, s.trace_every);
    Eigen::Vector3d sq = Eigen::Vector3d::Zero(), mx = Eigen::Vector3d::Zero();
    std::string csv = "t_s,x_m,y_m,z_m,x_ref_m,y_ref_m,z_ref_m\n";
    HoverReportData::Path path;
    path.name = sim::to_string(tr);
    for (Eigen::Index k = 0; k < run.t.size(); ++k) {
      const sim::PositionReference p = sim::trajectory_reference(tr, run.t[k], s.trajectory_options);
      const Eigen::Vector3d pos = run.states.col(k).segment<3>(kX);
      const Eigen::Vector3d e = pos - p.position_m;
      sq += e.cwiseAbs2();
      mx = mx.cwiseMax(e.cwiseAbs());
      if (pos.allFinite()) {
        path.x.push_back(pos.x());
        path.y.push_back(pos.y());
        path.z.push_back(pos.z());
        path.x_ref.push_back(p.position_m.x());
        path.y_ref.push_back(p.position_m.y());
        path.z_ref.push_back(p.position_m.z());
      }
      csv += fmt::format("{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", run.t[k], pos.x(), pos.y(), pos.z(),
                         p.position_m.x(), p.position_m.y(), p.position_m.z());
    }
    const Eigen::Vector3d rms = (sq / static_cast<double>(run.t.size())).cwiseSqrt();
    // Followed: finite, and the error over the second half of the run (after the start-up
    // transient: the helix starts 1 m away from the vehicle) below max_tracking_error_m.
    double late_error = 0.0;
    for (Eigen::Index k = run.t.size() / 2; k < run.t.size(); ++k) {
      const sim::PositionReference p = sim::trajectory_reference(tr, run.t[k], s.trajectory_options);
      const double e = (run.states.col(k).segment<3>(kX) - p.position_m).cwiseAbs().maxCoeff();
      late_error = std::isfinite(e) ? std::max(late_error, e) : std::numeric_limits<double>::infinity();
    }
    const bool followed = run.finite && late_error <= s.max_tracking_error_m;
    const std::string name = sim::to_string(tr);
    out.files.emplace_back("trajectories/" + name + ".csv", csv);
    if (!path.x.empty()) D.trajectories.push_back(std::move(path));
    traj[name] = {{"rms_error", {{"x", rms.x()}, {"y", rms.y()}, {"z", rms.z()}}},
                  {"max_error", {{"x", mx.x()}, {"y", mx.y()}, {"z", mx.z()}}},
                  {"duration_s", duration},
                  {"samples", run.t.size()},
                  {"sample_period_s", s.trace_every * s.dt_s},
                  {"rotor_saturation", s.saturate_rotors},
                  {"saturated", run.saturated},
                  {"finite", run.finite},
                  {"max_error_second_half", io::number_or_null(late_error)},
                  {"max_tracking_error_m", s.max_tracking_error_m},
                  {"followed", followed},
                  {"trace", "trajectories/" + name + ".csv"}};
    if (tr == sim::Trajectory::kCircle) traj[name]["climb_rate_m_s"] = s.trajectory_options.circle_climb_rate_m_s;
    if (!followed)
      traj[name]["diagnosis"] = fmt::format(
          "not followed: the largest error over the second half of the run is {:.4g} m (limit {:g} m){}{}",
          late_error, s.max_tracking_error_m, run.saturated ? "; the rotors saturated" : "",
          tr == sim::Trajectory::kCircle && s.trajectory_options.circle_climb_rate_m_s > 5.0
              ? fmt::format("; eq. 4.1 as printed climbs at {:g} m/s, and the altitude loop trails a ramp by "
                            "its ramp lag (Table 4.3) times the climb rate",
                            s.trajectory_options.circle_climb_rate_m_s)
              : "");
  }
  R["trajectories"] = traj;

  // Linearization validity: step of growing amplitude, linear vs nonlinear closed loop.
  Json validity = Json::array();
  const auto sweep = [&](Channel c, const std::vector<double>& amps, const char* unit) {
    for (double a : amps) {
      const auto [lrun, ly] = nl_run(c, Shape::kStep, a, s.step_duration_s, PlantKind::kLinear);
      const auto [nrun, nyv] = nl_run(c, Shape::kStep, a, s.step_duration_s, PlantKind::kNonlinear);
      const double err = nrun.finite ? (nyv - ly).cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
      validity.push_back({{"channel", to_string(c)},
                          {"amplitude", a},
                          {"unit", unit},
                          {"max_error_normalized", io::number_or_null(err)},
                          {"nonlinear_finite", nrun.finite}});
      D.validity.push_back({to_string(c), a, err});
    }
  };
  sweep(Channel::kPhi, s.validity_angles_rad, "rad");
  sweep(Channel::kX, s.validity_positions_m, "m");
  R["validity"] = validity;
  add_hover_6dof_warnings(root, out);  // numerical guard rails (issue 9) into results.json
  add_hover_6dof_report(root, D, out);
  return out;
}

}  // namespace quadlab::studies
