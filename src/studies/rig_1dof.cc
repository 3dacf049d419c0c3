// Running the rig-1dof study (see include/quadlab/studies/rig_1dof.h and docs/study-rig-1dof.md).
#include "quadlab/studies/rig_1dof.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>
#include <optional>
#include <tuple>

#include "quadlab/core/error.h"
#include "quadlab/design/guard_rails.h"
#include "quadlab/design/lqi.h"
#include "quadlab/design/lqr.h"
#include "quadlab/design/pole_placement.h"
#include "quadlab/design/servo.h"
#include "quadlab/design/specs.h"
#include "quadlab/ident/inertia.h"
#include "quadlab/ident/thrust_curve.h"
#include "quadlab/io/table.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/fit.h"
#include "quadlab/lti/response.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/studies/study_warnings.h"

namespace quadlab::studies {
namespace {

using io::Json;
constexpr double kPi = 3.14159265358979323846;

Json opt(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json stepinfo_json(const lti::StepInfo& s) {
  return Json{{"rise_time_s", opt(s.rise_time_s)},
              {"settling_time_s", opt(s.settling_time_s)},
              {"overshoot_percent", opt(s.overshoot_percent)},
              {"undershoot_percent", opt(s.undershoot_percent)},
              {"peak", opt(s.peak)},
              {"peak_time_s", opt(s.peak_time_s)},
              {"delay_time_s", opt(s.delay_time_s)},
              {"settling_min", opt(s.settling_min)},
              {"settling_max", opt(s.settling_max)},
              {"y_initial", s.y_initial},
              {"y_final", s.y_final},
              {"notes", s.notes}};
}

// A CSV with a header row; every column the same length.
std::string csv(const std::vector<std::string>& names, const std::vector<const Vector*>& cols) {
  std::string out;
  for (std::size_t j = 0; j < names.size(); ++j) out += (j ? "," : "") + names[j];
  out += "\n";
  const Eigen::Index n = cols.empty() ? 0 : cols[0]->size();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      out += fmt::format("{}{:.10g}", j ? "," : "", (*cols[j])(i));
    }
    out += "\n";
  }
  return out;
}

std::string trace_csv(const sim::RigTrace& t) {
  return csv({"t_s", "reference_deg", "angle_deg", "rate_deg_s", "measured_angle_deg",
              "measured_rate_deg_s", "pwm4_us", "pwm2_us", "command4_us", "command2_us"},
             {&t.t_s, &t.reference_deg, &t.angle_deg, &t.rate_deg_s, &t.measured_angle_deg,
              &t.measured_rate_deg_s, &t.pwm4_us, &t.pwm2_us, &t.command4_us, &t.command2_us});
}

std::string ts_label(double Ts) { return fmt::format("{:g}", Ts); }

models::Rig1DofParameters with_inertia(models::Rig1DofParameters p, double scale) {
  p.inertia_kg_m2 *= scale;
  return p;
}

// The rig loop settings of the study with its effect switches.
struct RigSetup {
  models::RigPlantOptions plant;
  models::Mpu6050Options imu;
  sim::RigLoopOptions loop;
};

RigSetup rig_setup(const Rig1DofStudy& s) {
  RigSetup r;
  r.plant = s.plant;
  r.plant.affine_thrust = s.effects.affine_thrust;
  r.plant.motor_lag = s.effects.motor_lag;
  r.plant.friction = s.effects.friction;
  r.imu = s.imu;
  r.imu.enabled = s.effects.imu;
  r.loop.control_period_s = s.controller_sample_time_s;
  r.loop.plant_step_s = s.plant_step_s;
  r.loop.saturation = s.effects.saturation;
  r.loop.pwm_min_us = s.min_signal_us;
  r.loop.pwm_max_us = s.max_signal_us;
  r.loop.pwm_quantization = s.effects.pwm_quantization;
  r.loop.computation_delay = s.effects.computation_delay;
  r.loop.base_signal_us = s.base_signal_us;
  return r;
}

// Mean of the last `fraction` of v.
double tail_mean(const Vector& v, double fraction) {
  const auto n = std::max<Eigen::Index>(1, static_cast<Eigen::Index>(fraction * static_cast<double>(v.size())));
  return v.tail(n).mean();
}

double peak_command_us(const sim::RigTrace& t, double base) {
  return std::max((t.command4_us.array() - base).abs().maxCoeff(),
                  (t.command2_us.array() - base).abs().maxCoeff());
}

// 4 × (time to 63.2 % of the change) — the thesis's settling estimate for noisy data (section 4.9).
std::optional<double> four_tau(const Vector& t, const Vector& y, double t_step, double y0, double yf) {
  const double level = y0 + 0.632 * (yf - y0);
  const double s = yf >= y0 ? 1.0 : -1.0;
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    if (t(i) >= t_step && s * (y(i) - level) >= 0.0) return 4.0 * (t(i) - t_step);
  }
  return std::nullopt;
}

lti::StepInfo data_stepinfo(const Vector& t, const Vector& y, double t_step,
                            std::optional<double> y0 = std::nullopt) {
  lti::DataStepInfoOptions o;
  o.step_time_s = t_step;
  o.y_initial = y0;
  o.initial_window_s = y0 ? 0.0 : 0.5;
  o.final_window_fraction = 0.1;
  return lti::step_info(t, y, o);
}

Json matrix(const Eigen::Ref<const Matrix>& m) { return io::matrix_to_json(m); }

// The firmware lines of a law, generated from its gains (Appendix B's form).
std::vector<std::string> firmware_lines(const Eigen::Matrix2d& K, const Eigen::Vector2d& kr,
                                        const Rig1DofStudy& s) {
  auto term = [](double c, const char* var, bool first) {
    const std::string sign = c < 0 ? "-" : (first ? "" : "+");
    return fmt::format("{}{}{:.6f} * {}", first ? "" : " ", sign + (first || c < 0 ? "" : " "),
                       std::abs(c), var);
  };
  std::vector<std::string> lines;
  const char* pwm[2] = {"PWM_4", "PWM_2"};
  for (int i = 0; i < 2; ++i) {
    lines.push_back(fmt::format("{} = PWM_base + ({}{}){};", pwm[i],
                                term(-K(i, 0), "Total_angle[1]", true),
                                term(-K(i, 1), "Gyro_angle[1]", false),
                                term(kr(i), "r", false)));
  }
  lines.push_back(fmt::format("if ({0} < {1}) {0} = {1}; if ({0} > {2}) {0} = {2};", "PWM_4",
                              s.min_signal_us, s.max_signal_us));
  lines.push_back(fmt::format("if ({0} < {1}) {0} = {1}; if ({0} > {2}) {0} = {2};", "PWM_2",
                              s.min_signal_us, s.max_signal_us));
  return lines;
}

// Linear closed loop of δ = −Kx + k_r·r on `plant` (states [deg, deg/s] or the variant's units).
lti::StateSpace closed_loop(const lti::StateSpace& plant, const Matrix& K, const Matrix& kr) {
  return lti::StateSpace(plant.A() - plant.B() * K, plant.B() * kr, plant.C(),
                         Matrix::Zero(1, 1));
}

struct LawSpec {
  std::string name;
  std::string description;
  std::unique_ptr<sim::RigLaw> law;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

namespace {

// ---- the specs on the rig (settling / overshoot under saturation, delay and sensor bias) ----

// Time-optimal transfer of the pivoting bar by A [deg] from rest, with the largest angular
// accelerations the saturated motors give, a_up (towards the target) and a_down (braking)
// [deg/s²], and viscous friction k = c/Jx [1/s]; the motor lag is ignored (thrust changes at
// once), so this is a lower bound for any law. The response must enter the band A·(1 − band) and
// never pass A·(1 + overshoot): at the band edge the rate may be at most the one that brakes to
// rest within A·(band + overshoot). Returns the bang-bang time [s] (without sampling latency).
double min_transfer_time_s(double A, double a_up, double a_down, double k, double band, double overshoot) {
  const bool fr = k > 1e-12;
  // distance to brake from rate v to rest with deceleration a_down + k·v
  auto brake_dist = [&](double v) {
    return fr ? (v - a_down / k * std::log1p(k * v / a_down)) / k : v * v / (2.0 * a_down);
  };
  // the largest rate at the band edge that stops within the allowance (bisection: monotone)
  const double allow = A * (band + overshoot);
  double lo = 0.0, hi = 1e6;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (brake_dist(m) <= allow ? lo : hi) = m;
  }
  const double ve = lo, xe = A * (1.0 - band);
  if (fr && a_up / k <= 0.0) return std::numeric_limits<double>::infinity();
  // accelerate to vp (time t1, distance x1), brake from vp to ve (time t2, distance x2)
  auto accel = [&](double vp, double& t1) {
    if (!fr) {
      t1 = vp / a_up;
      return vp * vp / (2.0 * a_up);
    }
    t1 = -std::log1p(-k * vp / a_up) / k;
    return (a_up / k) * (t1 - (1.0 - std::exp(-k * t1)) / k);
  };
  auto decel = [&](double vp, double& t2) {
    if (!fr) {
      t2 = (vp - ve) / a_down;
      return (vp * vp - ve * ve) / (2.0 * a_down);
    }
    t2 = std::log((vp + a_down / k) / (ve + a_down / k)) / k;
    return (vp + a_down / k) * (1.0 - std::exp(-k * t2)) / k - a_down / k * t2;
  };
  const double vmax = fr ? a_up / k * (1.0 - 1e-12) : 1e9;
  lo = ve;
  hi = vmax;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    double t1 = 0, t2 = 0;
    (accel(m, t1) + decel(m, t2) < xe ? lo : hi) = m;
  }
  double t1 = 0, t2 = 0;
  accel(lo, t1);
  decel(lo, t2);
  return t1 + t2;
}

struct SpecTrial {
  double angle_max_deg = 0.0, rate_max_deg_s = 0.0, integral_max_deg_s = 0.0;
  lti::StepInfo info;
  double peak_command_us = 0.0;
  double saturated_fraction = 0.0;  // control samples with a signal clipped at the limits
};


std::vector<double> stdv(const Eigen::Ref<const Vector>& v) { return {v.data(), v.data() + v.size()}; }

// Identification, model and every design of the study (no simulation): shared by the run and by
// `quadlab check` (check_rig_1dof_designs).
struct RigDesigns {
  ident::ThrustCurve c4, c2;
  double Jx = 0.0;
  models::Rig1DofParameters P;
  lti::StateSpace pub, phys, physdeg, appA;
  design::SpecsResult spec;
  design::PlaceResult placed;       // the thesis design, on the as-published model
  design::Type1Servo servo;
  design::PlaceResult placed_phys;  // the same poles on the physical plant [deg]
  design::Type1Servo servo_phys;
  design::LqrResult lqr;            // comparison.lqr on the physical plant [deg]
  design::LqiResult lqi;            // comparison.lqi, sampled-data at the controller's Ts
  design::SpecsResult spec3;        // the spec poles plus a real pole at 5·ζωn
  design::IntegralServo integral;   // integral servo placed at spec3's poles
};

RigDesigns design_rig(const Rig1DofStudy& s) {
  auto fit_motor = [&](const RigMotorData& m) {
    ident::ThrustCurveOptions o;
    o.unit = ident::parse_thrust_unit(m.thrust_unit);
    try {
      return ident::fit_thrust_curve(m.signal_us, m.thrust, m.sigma, o);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: motors.{}.data: {}: {}", m.where, m.name, m.file, e.what()));
    }
  };
  ident::ThrustCurve c4 = fit_motor(s.motor4), c2 = fit_motor(s.motor2);
  double Jx = s.inertia_kg_m2;
  if (!s.inertia_given) {
    Jx = ident::sphere_and_point_masses_inertia(
        {s.body_mass_kg, s.body_radius_m, s.motor_mass_kg, s.arm_length_m});
  }
  models::Rig1DofParameters P;
  P.inertia_kg_m2 = Jx;
  P.arm_length_m = s.arm_length_m;
  P.motor4 = {c4.fit.slope, c4.fit.intercept};
  P.motor2 = {c2.fit.slope, c2.fit.intercept};
  // The model from the fitted lines (a slope that is not positive makes it unusable): the error
  // points at the thrust data it came from.
  const auto model = [&](models::Rig1DofVariant v) {
    try {
      return models::rig_linear_model(P, v);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: motors: the thrust lines fitted to {} and {} give no usable model: {}",
                                   s.motor4.where, s.motor4.file, s.motor2.file, e.what()));
    }
  };
  const auto pub = model(models::Rig1DofVariant::kAsPublished);
  const auto physdeg = model(models::Rig1DofVariant::kPhysicalDegrees);
  const design::SpecsResult spec = design::poles_from_specs(s.settling_time_s, s.overshoot_percent);
  const design::PlaceResult placed = design::place(pub.A(), pub.B(), spec.poles);
  const design::PlaceResult placed_phys = design::place(physdeg.A(), physdeg.B(), spec.poles);
  design::SpecsOptions so;
  so.order = 3;
  const design::SpecsResult sp3 = design::poles_from_specs(s.settling_time_s, s.overshoot_percent, so);
  return RigDesigns{c4,
                    c2,
                    Jx,
                    P,
                    pub,
                    models::rig_linear_model(P, models::Rig1DofVariant::kPhysical),
                    physdeg,
                    models::rig_linear_model(P, models::Rig1DofVariant::kAppendixA),
                    spec,
                    placed,
                    design::type1_servo(pub, placed.K),
                    placed_phys,
                    design::type1_servo(physdeg, placed_phys.K),
                    design::lqr(physdeg.A(), physdeg.B(), s.lqr_Q, s.lqr_R),
                    design::lqi_sampled(physdeg, s.controller_sample_time_s, s.lqi_Q, s.lqi_R),
                    sp3,
                    design::integral_servo(physdeg, sp3.poles)};
}

// The augmented continuous plant [A 0; −C 0], [B; 0] of an integral servo.
std::pair<Matrix, Matrix> integral_augmentation(const lti::StateSpace& p) {
  const Eigen::Index n = p.nx(), m = p.nu(), q = p.ny();
  Matrix A = Matrix::Zero(n + q, n + q), B = Matrix::Zero(n + q, m);
  A.topLeftCorner(n, n) = p.A();
  A.bottomLeftCorner(q, n) = -p.C();
  B.topRows(n) = p.B();
  return {A, B};
}

// The design-time guard rails of every design (issue 9): controllability of the design model,
// Riccati conditioning of the LQR/LQI designs, and the controller's sample time against the
// designed poles of every continuous design the sampled controller runs (a direct discrete
// design — the sampled-data LQI — accounts for its sample time and gets no such check).
void add_design_warnings(const Rig1DofStudy& s, const RigDesigns& d, StudyWarnings& W) {
  const double Tc = s.controller_sample_time_s;
  W.add("controllability", design::check_controllability(d.pub.A(), d.pub.B()), "pole_placement_thesis");
  W.add("controller sample time", design::check_controller_sample_time(d.placed.poles, Tc), "pole_placement_thesis");
  W.add("controllability", design::check_controllability(d.physdeg.A(), d.physdeg.B()), "pole_placement_physical");
  W.add("controller sample time", design::check_controller_sample_time(d.placed_phys.poles, Tc),
        "pole_placement_physical");
  W.add("controllability", design::check_controllability(d.physdeg.A(), d.physdeg.B()), "lqr");
  W.add("riccati", design::check_riccati(d.physdeg.A(), d.physdeg.B(), s.lqr_Q, s.lqr_R, Matrix(0, 0), d.lqr.S),
        "lqr");
  W.add("controller sample time", design::check_controller_sample_time(d.lqr.poles, Tc), "lqr");
  W.add("controllability", design::check_controllability(d.lqi.augmented.A(), d.lqi.augmented.B()), "lqi");
  W.add("riccati (discrete: residual)", design::check_riccati_residual(d.lqi.lqr.residual), "lqi");
  const auto [Ai, Bi] = integral_augmentation(d.physdeg);
  W.add("controllability", design::check_controllability(Ai, Bi), "integral_pole_placement");
  W.add("controller sample time", design::check_controller_sample_time(d.integral.placement.poles, Tc),
        "integral_pole_placement");
  for (const auto& pl : s.printed_laws) {
    // A printed law is a gain: its closed-loop poles on the model it was designed for.
    const Matrix Kl = pl.K;
    W.add("controller sample time",
          design::check_controller_sample_time(lti::poles(closed_loop(d.pub, Kl, Matrix(pl.k_r))), Tc), pl.name);
  }
}

// The whole study; fills `D` (the figures' series) when it is not null.
StudyOutput run_study(const Rig1DofStudy& s, RigReportData* D) {
  StudyOutput out;
  Json& R = out.results;
  R["study"] = "rig-1dof";
  R["title"] = s.title;
  R["source"] = s.source;

  // Every design first (identification, model, the laws compared), with their guard rails.
  const RigDesigns designs = design_rig(s);
  StudyWarnings W;
  add_design_warnings(s, designs, W);

  // ---- 1. identification ----
  const ident::ThrustCurve& c4 = designs.c4;
  const ident::ThrustCurve& c2 = designs.c2;
  Json motors = Json::array();
  for (const auto* pr : {&c4, &c2}) {
    const auto& c = *pr;
    const std::string name = pr == &c4 ? "motor4" : "motor2";
    const double k = 1e3;  // the thesis's units: mN and mN/µs
    motors.push_back({{"name", name},
                      {"slope", c.fit.slope},
                      {"intercept", c.fit.intercept},
                      {"slope_se", io::number_or_null(c.fit.slope_se)},
                      {"intercept_se", io::number_or_null(c.fit.intercept_se)},
                      {"r2", c.fit.r2},
                      {"n", c.fit.n},
                      {"method", c.method},
                      {"units", "slope N/us, intercept N"},
                      {"slope_mN_per_us", k * c.fit.slope},
                      {"intercept_mN", k * c.fit.intercept},
                      {"thrust_at_base_N", c.thrust_N(s.base_signal_us)},
                      {"residuals_N", io::vector_to_json(c.fit.residuals)}});
  }
  R["identification"] = {{"motors", motors}};
  if (D) {
    for (const auto* pr : {&c4, &c2}) {
      const auto& c = *pr;
      const RigMotorData& m = pr == &c4 ? s.motor4 : s.motor2;
      RigReportData::Motor dm;
      dm.name = m.name;
      if (!c.groups.empty()) {
        for (const auto& g : c.groups) {
          dm.signal_us.push_back(g.signal_us);
          dm.thrust_N.push_back(g.mean_N);
        }
      } else {
        const double k = ident::newtons_per(ident::parse_thrust_unit(m.thrust_unit));
        dm.signal_us = stdv(m.signal_us);
        for (Eigen::Index i = 0; i < m.thrust.size(); ++i) dm.thrust_N.push_back(k * m.thrust(i));
      }
      dm.residual_N = stdv(c.fit.residuals);
      dm.slope_N_per_us = c.fit.slope;
      dm.intercept_N = c.fit.intercept;
      dm.r2 = c.fit.r2;
      D->motors.push_back(std::move(dm));
    }
  }

  // ---- 2. inertia ----
  const double Jx = designs.Jx;
  R["inertia"] = {{"Jx", Jx},
                  {"unit", "kg m^2"},
                  {"source", s.inertia_given ? "given" : "eq. 2.29: 2/5 m R^2 + 2 l^2 M"}};

  const models::Rig1DofParameters& P = designs.P;

  // ---- 3. model ----
  const lti::StateSpace& pub = designs.pub;
  const lti::StateSpace& phys = designs.phys;
  const lti::StateSpace& physdeg = designs.physdeg;
  const lti::StateSpace& appA = designs.appA;
  auto model_json = [](const lti::StateSpace& m, const char* units) {
    const auto rk = lti::numerical_rank(lti::ctrb(m.A(), m.B()));
    return Json{{"A", matrix(m.A())}, {"B", matrix(m.B())}, {"C", matrix(m.C())},
                {"D", matrix(m.D())}, {"units", units},
                {"poles", io::complex_to_json(lti::poles(m))},
                {"controllability_rank", rk.rank}, {"rank_B", lti::numerical_rank(m.B()).rank}};
  };
  R["model"] = {
      {"as_published", model_json(pub, "thrust slopes in mN/us; states read as [deg, deg/s]; "
                                       "inputs: PWM deviations [us]")},
      {"physical", model_json(phys, "SI: states [rad, rad/s], thrust in N; inputs [us]")},
      {"physical_deg", model_json(physdeg, "the physical plant in the firmware's [deg, deg/s]")},
      {"appendix_a", model_json(appA, "Appendix A's script: l dropped (B = K/Jx), not the thesis")},
      {"gain_ratio_as_published_over_physical_deg", pub.B()(1, 0) / physdeg.B()(1, 0)},
      {"imbalance_torque_at_base_N_m", models::imbalance_torque_N_m(P, s.base_signal_us)}};

  // ---- 4. design ----
  const design::SpecsResult& spec = designs.spec;
  const design::PlaceResult& placed = designs.placed;
  const Matrix K = placed.K;
  const design::Type1Servo& servo = designs.servo;
  const lti::StepInfo design_si = lti::step_info(servo.closed_loop);
  // The same specs placed on the physical plant (firmware units): the gain the rig needed.
  const design::PlaceResult& placed_phys = designs.placed_phys;
  const design::Type1Servo& servo_phys = designs.servo_phys;
  R["design"] = {
      {"zeta", spec.zeta},
      {"wn", spec.wn_rad_s},
      {"poles", io::complex_to_json(spec.poles)},
      {"K", matrix(K)},
      {"K_r", matrix(servo.Kr)},
      {"achieved_poles", io::complex_to_json(placed.poles)},
      {"rank_B", placed.rank_B},
      {"closed_loop", io::system_to_json(servo.closed_loop)},
      {"stepinfo", stepinfo_json(design_si)},
      {"physical_plant_gain", {{"K", matrix(placed_phys.K)}, {"K_r", matrix(servo_phys.Kr)},
                               {"note", "the same poles placed on the physical plant in deg: "
                                        "what the firmware should have run"}}}};
  {
    const Vector t = Vector::LinSpaced(2001, 0.0, 2.0);
    const auto y = lti::step(servo.closed_loop, 0, t);
    const Vector y25 = 25.0 * y.y.row(0).transpose();
    out.files.emplace_back("design_step_25deg.csv", csv({"t_s", "angle_deg"}, {&t, &y25}));
    if (D) {
      // Open loop (Figure 14): the double integrator's response to a unit pulse (impulse:
      // y = b·t) and to a 1 µs step (y = b·t²/2) of each input, over 1 s.
      const Vector to = Vector::LinSpaced(201, 0.0, 1.0);
      D->open_t_s = stdv(to);
      const Vector s4 = lti::step(pub, 0, to).y.row(0).transpose();
      const Vector s2 = lti::step(pub, 1, to).y.row(0).transpose();
      D->open_step4 = stdv(s4);
      D->open_step2 = stdv(s2);
      for (Eigen::Index i = 0; i < to.size(); ++i) {
        // C·e^{At}·B_j for A = [0 1; 0 0]: the rate gain times t (the plant is exactly this)
        const Matrix eAt = (Matrix(2, 2) << 1.0, to(i), 0.0, 1.0).finished();
        D->open_impulse4.push_back((pub.C() * eAt * pub.B().col(0))(0, 0));
        D->open_impulse2.push_back((pub.C() * eAt * pub.B().col(1))(0, 0));
      }
      D->open_loop_poles = lti::poles(pub);
      D->closed_loop_poles = lti::poles(servo.closed_loop);
      D->physical_closed_loop_poles = lti::poles(design::type1_servo(physdeg, K).closed_loop);
      D->closed_t_s = stdv(t);
      D->closed_step = stdv(y.y.row(0).transpose());
      lti::TimeGridOptions g;
      g.t_final_s = 2.0;
      g.dt_s = 0.001;
      const auto imp = lti::impulse(servo.closed_loop, 0, g);
      // same grid as t (2001 points on [0, 2])
      const Eigen::Index ni = std::min<Eigen::Index>(imp.t.size(), t.size());
      D->closed_impulse = stdv(imp.y.row(0).transpose().head(ni));
      D->closed_t_s.resize(static_cast<std::size_t>(ni));
      D->closed_step.resize(static_cast<std::size_t>(ni));
      D->closed_step_info = design_si;
      const auto yp = lti::step(design::type1_servo(physdeg, K).closed_loop, 0, t);
      D->physical_step = stdv(yp.y.row(0).transpose().head(ni));
    }
  }

  // ---- 5. discretization ----
  Json disc = Json::array();
  {
    const double h = s.continuous_grid_s;
    const auto nc = static_cast<Eigen::Index>(std::llround(s.discretization_horizon_s / h)) + 1;
    const Vector tc = Vector::LinSpaced(nc, 0.0, h * static_cast<double>(nc - 1));
    const Matrix uc = Matrix::Constant(1, nc, s.discretization_step_deg);
    const Vector yc = lti::lsim(servo.closed_loop, uc, tc).y.row(0).transpose();
    if (D) {
      D->continuous_t_s = stdv(tc);
      D->continuous_deg = stdv(yc);
    }
    for (const auto method : s.methods) {
      for (const double Ts : s.sample_times_s) {
        const auto d = lti::c2d(servo.closed_loop, Ts, method);
        if (method == lti::Discretization::kTustin) {
          W.add("tustin sample time", design::check_tustin_sample_time(lti::poles(servo.closed_loop), Ts),
                "pole_placement_thesis", fmt::format("discretization tustin Ts = {} s", ts_label(Ts)));
        }
        const auto nd = static_cast<Eigen::Index>(std::floor(s.discretization_horizon_s / Ts + 1e-9)) + 1;
        Vector td(nd);
        for (Eigen::Index k = 0; k < nd; ++k) td(k) = static_cast<double>(k) * Ts;
        const Matrix ud = Matrix::Constant(1, nd, s.discretization_step_deg);
        const Vector yd = lti::lsim(d, ud, td).y.row(0).transpose();
        // interp1(t_cont, y_cont, t_d, 'linear', 'extrap') as the script does
        Vector yci(nd);
        for (Eigen::Index k = 0; k < nd; ++k) {
          const double x = td(k) / h;
          auto i = std::min<Eigen::Index>(nc - 2, static_cast<Eigen::Index>(std::floor(x)));
          i = std::max<Eigen::Index>(0, i);
          const double f = x - static_cast<double>(i);
          yci(k) = yc(i) + f * (yc(i + 1) - yc(i));
        }
        const lti::FitMetrics fm = lti::fit_metrics(yci, yd);
        disc.push_back({{"method", lti::to_string(method)},
                        {"Ts", Ts},
                        {"A", matrix(d.A())},
                        {"B", matrix(d.B())},
                        {"C", matrix(d.C())},
                        {"D", matrix(d.D())},
                        {"poles", io::complex_to_json(lti::poles(d))},
                        {"mae", fm.mae},
                        {"percent_error", opt(fm.mae_percent_of_mean_abs)},
                        {"stepinfo", stepinfo_json(lti::step_info(d))}});
        if (D) {
          D->discrete.push_back({lti::to_string(method), Ts, stdv(td), stdv(yd), stdv(yci), fm.mae,
                                 fm.mae_percent_of_mean_abs, lti::poles(d)});
        }
        out.files.emplace_back(fmt::format("discretization/{}_{}.csv", lti::to_string(method), ts_label(Ts)),
                               csv({"t_s", "discrete_deg", "continuous_deg"}, {&td, &yd, &yci}));
      }
    }
  }
  R["discretization"] = disc;

  // ---- 6. embedded laws ----
  const Eigen::Matrix2d K2 = K;
  const Eigen::Vector2d kr2 = servo.Kr.col(0);
  Json laws = Json::array();
  auto law_json = [&](const std::string& name, const std::string& desc, const Eigen::Matrix2d& Kl,
                      const Eigen::Vector2d& krl) {
    const double dc_pub = lti::dc_gain(closed_loop(pub, Kl, krl))(0, 0);
    const double dc_phys = lti::dc_gain(closed_loop(physdeg, Kl, krl))(0, 0);
    return Json{{"name", name},
                {"description", desc},
                {"K", matrix(Kl)},
                {"k_r", io::vector_to_json(krl)},
                {"firmware", firmware_lines(Kl, krl, s)},
                {"dc_gain", dc_pub},
                {"dc_gain_physical", dc_phys},
                {"steady_angle_for_25deg", 25.0 * dc_pub},
                {"closed_loop_poles_as_published",
                 io::complex_to_json(lti::poles(closed_loop(pub, Kl, krl)))}};
  };
  laws.push_back(law_json("generated", "generated from the design: delta = base - K x + K_r r", K2, kr2));
  for (const auto& pl : s.printed_laws) {
    Json j = law_json(pl.name, pl.description, pl.K, pl.k_r);
    if (pl.intended_settling_time_s) {
      const auto isp = design::poles_from_specs(*pl.intended_settling_time_s, *pl.intended_overshoot_percent);
      const auto ipl = design::place(pub.A(), pub.B(), isp.poles);
      const auto isv = design::type1_servo(pub, ipl.K);
      const Eigen::Matrix2d Ki = ipl.K;
      const Eigen::Vector2d kri = isv.Kr.col(0);
      j["intended"] = law_json(pl.name + "_intended",
                               fmt::format("the design it was meant to be: Ts = {} s, Mp = {} %",
                                           *pl.intended_settling_time_s, *pl.intended_overshoot_percent),
                               Ki, kri);
      j["coefficient_differences"] = {{"K", matrix(pl.K - Ki)}, {"k_r", io::vector_to_json(pl.k_r - kri)}};
    }
    laws.push_back(j);
  }
  R["embedded_laws"] = laws;

  // ---- 7. simulations of the rig as it runs ----
  const RigSetup rig = rig_setup(s);
  Json sims = Json::array();
  for (const auto& sc : s.scenarios) {
    sim::StateFeedbackLaw law(K2, kr2, s.base_signal_us);
    sim::RigLoopOptions lo = rig.loop;
    lo.duration_s = sc.duration_s;
    lo.disturbances = sc.disturbances;
    const sim::RigTrace tr = sim::simulate_rig(P, rig.plant, rig.imu, law, sc.reference, lo);
    Json j{{"name", sc.name},
           {"reference", sc.reference_kind},
           {"law", "generated"},
           {"final_value", tail_mean(tr.angle_deg, 0.05)},
           {"peak_command", peak_command_us(tr, s.base_signal_us)},
           {"max_angle_deg", tr.angle_deg.maxCoeff()},
           {"min_angle_deg", tr.angle_deg.minCoeff()},
           {"csv", "simulations/" + sc.name + ".csv"}};
    if (sc.reference_kind == "step") {
      const double ts = sc.reference.switch_times_s.empty() ? 0.0 : std::max(0.0, sc.reference.switch_times_s[0]);
      j["stepinfo"] = stepinfo_json(data_stepinfo(tr.t_s, tr.angle_deg, ts, 0.0));
      // The law is the pole placement designed for the specs on the linear model: a step
      // scenario is its claim (settling and overshoot of `design`).
      const double clipped = s.effects.saturation
                                 ? clipped_fraction(tr.command4_us, tr.command2_us, s.min_signal_us, s.max_signal_us)
                                 : 0.0;
      j["saturated_fraction"] = clipped;
      W.add("saturation", design::check_saturation_in_linear_spec(
                              clipped, true, fmt::format("the linear design's {:g} s settling time and {:g} % overshoot",
                                                         s.settling_time_s, s.overshoot_percent)),
            "pole_placement_thesis", "simulation " + sc.name);
    } else {
      j["stepinfo"] = nullptr;
    }
    sims.push_back(j);
    out.files.emplace_back("simulations/" + sc.name + ".csv", trace_csv(tr));
    if (D) D->scenarios.push_back({sc.name, sc.reference_kind, tr});
  }
  R["simulations"] = sims;

  // ---- 8. explaining the experiment ----
  {
    const design::Type1Servo on_phys = design::type1_servo(physdeg, K);
    const lti::StepInfo lin = lti::step_info(on_phys.closed_loop);
    const double step = s.comparison_step_deg, t0 = s.comparison_step_time_s;
    sim::RigLoopOptions lo = rig.loop;
    lo.duration_s = t0 + s.comparison_duration_s;
    sim::StateFeedbackLaw law(K2, kr2, s.base_signal_us);
    const auto tr = sim::simulate_rig(P, rig.plant, rig.imu, law, sim::step_reference(step, t0), lo);
    const auto si = data_stepinfo(tr.t_s, tr.angle_deg, t0);
    sim::StateFeedbackLaw law0(K2, kr2, s.base_signal_us);
    const auto tz = sim::simulate_rig(P, rig.plant, rig.imu, law0, sim::step_reference(0.0, 0.0), lo);
    const double offset = tail_mean(tz.angle_deg, 0.2);
    // Offset predicted by the linear model: torque / stiffness.
    const double stiffness = (physdeg.B().row(1) * K.col(0))(0);
    const double predicted = 180.0 / kPi * models::imbalance_torque_N_m(P, s.base_signal_us) / Jx / stiffness;
    R["explaining_experiment"] = {
        {"thesis_design", {{"settling_time_s", opt(design_si.settling_time_s)},
                           {"peak_time_s", opt(design_si.peak_time_s)},
                           {"overshoot_percent", opt(design_si.overshoot_percent)}}},
        {"thesis_measured_quadro7", {{"settling_time_s_4tau", s.measured_settling_s},
                                     {"peak_time_s", s.measured_peak_time_s},
                                     {"overshoot_percent", s.measured_overshoot_percent},
                                     {"offset_deg", s.measured_offset_deg}}},
        {"thesis_gain_on_physical_plant_linear",
         {{"stepinfo", stepinfo_json(lin)}, {"poles", io::complex_to_json(lti::poles(on_phys.closed_loop))}}},
        {"thesis_gain_on_simulated_rig",
         {{"stepinfo", stepinfo_json(si)},
          {"step_time_s", t0},
          {"settling_time_s_4tau", opt(four_tau(tr.t_s, tr.angle_deg, t0, si.y_initial, si.y_final))},
          {"offset_at_zero_reference_deg", offset},
          {"offset_predicted_linear_deg", predicted},
          {"effects", {{"affine_thrust", s.effects.affine_thrust}, {"motor_lag", s.effects.motor_lag},
                       {"friction", s.effects.friction}, {"pwm_quantization", s.effects.pwm_quantization},
                       {"computation_delay", s.effects.computation_delay},
                       {"saturation", s.effects.saturation}, {"imu", s.effects.imu}}}}}};
    out.files.emplace_back("explaining/thesis_gain_step.csv", trace_csv(tr));
    if (D) {
      D->thesis_gain_step = tr;
      D->thesis_gain_zero = tz;
    }
    out.files.emplace_back("explaining/thesis_gain_zero_reference.csv", trace_csv(tz));
  }

  // ---- 9a. can the specs be met on the simulated rig? (settling, overshoot of a step) ----
  // A physical bound first (saturated authority, latency), then the sensor's floor, then a search
  // over the LQI's Bryson maxima on the simulated rig itself.
  Json spec_check;
  Eigen::Matrix2d tuned_Kx = Eigen::Matrix2d::Zero();
  Eigen::Vector2d tuned_Ki = Eigen::Vector2d::Zero();
  std::string tuned_what;
  {
    const double kDeg = 180.0 / kPi;
    const double A = std::abs(s.comparison_step_deg);
    const double band = 0.02, os = s.overshoot_percent / 100.0;
    const double Ts = s.controller_sample_time_s;
    // the reference switches just after the step time, so the law sees it one sample later; a
    // computation delay adds one more sample before the motors get it
    const double latency = Ts * (1.0 + (s.effects.computation_delay ? 1.0 : 0.0));
    const double lo = s.min_signal_us, hi = s.max_signal_us;
    auto F = [&](const models::ThrustLine& m, double u) { return models::rig_commanded_thrust_N(m, rig.plant, u); };
    double a_up = kDeg * s.arm_length_m * (F(P.motor4, hi) - F(P.motor2, lo)) / Jx;
    double a_down = kDeg * s.arm_length_m * (F(P.motor2, hi) - F(P.motor4, lo)) / Jx;
    if (s.comparison_step_deg < 0) std::swap(a_up, a_down);
    const double kf = s.effects.friction ? s.plant.viscous_friction_N_m_s_per_rad / Jx : 0.0;
    const bool bounded = s.effects.saturation && a_up > 0.0 && a_down > 0.0;
    auto bound = [&](double amp) {
      return latency + min_transfer_time_s(amp, a_up, a_down, kf, band, os);
    };
    const double T_min = bounded ? bound(A) : latency;
    double A_max = std::numeric_limits<double>::infinity();
    if (bounded) {
      double l = 0.0, h = 360.0;
      if (bound(h) > s.settling_time_s) {
        for (int i = 0; i < 100; ++i) {
          const double m = 0.5 * (l + h);
          (bound(m) <= s.settling_time_s ? l : h) = m;
        }
        A_max = l;
      }
    }
    // The complementary filter's steady error from an uncalibrated gyro bias b:
    // a = w(a + b·Ts) + (1 − w)·a_acc  ⇒  a − a_acc = w·b·Ts/(1 − w). A law that nulls the measured
    // error leaves the true angle off by this much; the 2 % band must be wider.
    const double w = rig.imu.gyro_weight;
    const double sensor_error = rig.imu.enabled && w < 1.0 ? w * rig.imu.gyro_bias_deg_s * Ts / (1.0 - w) : 0.0;
    const double A_min = std::abs(sensor_error) / band;
    const bool window = A_min < A_max;
    const double A_ok = window ? (std::isfinite(A_max) ? 0.5 * (A_min + A_max) : std::max(A, A_min * 2.0)) : 0.0;

    // The search: sampled-data LQI (integral of r − angle) with reference feedforward K_x(:,1)·r
    // and conditional anti-windup, for each triple of Bryson maxima, on the simulated rig.
    const double t0 = s.comparison_step_time_s;
    auto trial = [&](double amp, double qa, double qr, double qi, Eigen::Matrix2d* Kx_out, Eigen::Vector2d* Ki_out) {
      Matrix Q = Matrix::Zero(3, 3);
      Q(0, 0) = 1.0 / (qa * qa);
      Q(1, 1) = 1.0 / (qr * qr);
      Q(2, 2) = 1.0 / (qi * qi);
      const auto d = design::lqi_sampled(physdeg, Ts, Q, s.lqi_R);
      const Eigen::Matrix2d Kx = d.Kx;
      const Eigen::Vector2d Ki = d.Ki.col(0);
      if (Kx_out) *Kx_out = Kx;
      if (Ki_out) *Ki_out = Ki;
      sim::IntegralStateFeedbackLaw law(Kx, Ki, Kx.col(0), s.base_signal_us,
                                        s.effects.saturation ? Eigen::Vector2d(lo, hi) : Eigen::Vector2d(0.0, 0.0));
      sim::RigLoopOptions lo2 = rig.loop;
      lo2.duration_s = t0 + s.comparison_duration_s;
      const double sgn = s.comparison_step_deg < 0 ? -1.0 : 1.0;
      const auto tr = sim::simulate_rig(P, rig.plant, rig.imu, law, sim::step_reference(sgn * amp, t0), lo2);
      lti::DataStepInfoOptions o;
      o.step_time_s = t0;
      o.y_initial = 0.0;       // the reference before the step
      o.y_final = sgn * amp;   // and after it: the spec is on tracking, offsets included
      SpecTrial t{qa, qr, qi, lti::step_info(tr.t_s, tr.angle_deg, o), peak_command_us(tr, s.base_signal_us),
                  s.effects.saturation ? clipped_fraction(tr.command4_us, tr.command2_us, lo, hi) : 0.0};
      return t;
    };
    auto meets = [&](const lti::StepInfo& si) {
      return si.settling_time_s && si.overshoot_percent && *si.settling_time_s <= s.settling_time_s &&
             *si.overshoot_percent <= s.overshoot_percent;
    };
    // How far from the specs: the larger of settling/spec and overshoot/spec (≤ 1 meets both).
    auto score = [&](const lti::StepInfo& si) {
      const double st = si.settling_time_s ? *si.settling_time_s / s.settling_time_s : 1e9;
      const double ov = si.overshoot_percent ? *si.overshoot_percent / std::max(1e-9, s.overshoot_percent) : 1e9;
      return std::max(st, ov);
    };
    std::size_t failed_designs = 0;
    auto search = [&](double amp) {
      std::optional<SpecTrial> best;
      std::size_t n = 0, met = 0;
      for (double qa : s.lqi_search.angle_max_deg)
        for (double qr : s.lqi_search.rate_max_deg_s)
          for (double qi : s.lqi_search.integral_max_deg_s) {
            SpecTrial t;
            try {
              t = trial(amp, qa, qr, qi, nullptr, nullptr);
            } catch (const NumericalError&) {
              ++failed_designs;  // the Riccati solver gave up on this weighting: not a candidate
              continue;
            }
            ++n;
            met += meets(t.info);
            if (!best || score(t.info) < score(best->info)) best = t;
          }
      return std::make_tuple(best, n, met);
    };
    auto trial_json = [&](const SpecTrial& t, double amp) {
      return Json{{"step_deg", amp},
                  {"bryson_max", {{"angle_deg", t.angle_max_deg}, {"rate_deg_s", t.rate_max_deg_s},
                                  {"integral_deg_s", t.integral_max_deg_s}}},
                  {"stepinfo", stepinfo_json(t.info)},
                  {"peak_command", t.peak_command_us},
                  {"saturated_fraction", t.saturated_fraction},
                  {"meets_specs", meets(t.info)}};
    };
    // A trial that meets the specs claims them: saturation in it is a guard-rail warning.
    auto saturation_rail = [&](const SpecTrial& t, double amp) {
      W.add("saturation",
            design::check_saturation_in_linear_spec(
                t.saturated_fraction, meets(t.info),
                fmt::format("to meet the {:g} s settling time and {:g} % overshoot specs", s.settling_time_s,
                            s.overshoot_percent)),
            "lqi_search", fmt::format("spec_check best LQI at a {:g}° step", amp));
    };
    const auto [best_A, n_A, met_A] = search(A);
    Json rows = Json::array();
    auto row = [&](const std::string& check, double value, double limit, bool met) {
      rows.push_back({{"check", check}, {"value", value}, {"limit", limit}, {"met", met}});
    };
    spec_check["step_deg"] = s.comparison_step_deg;
    spec_check["settling_time_spec_s"] = s.settling_time_s;
    spec_check["overshoot_spec_percent"] = s.overshoot_percent;
    spec_check["latency_s"] = latency;
    spec_check["max_acceleration_towards_deg_s2"] = a_up;
    spec_check["max_braking_deg_s2"] = a_down;
    spec_check["min_settling_time_s"] = bounded ? Json(T_min) : Json(nullptr);
    spec_check["min_settling_time_note"] =
        "time-optimal (bang-bang at the saturation limits) from rest into the 2 % band without passing the "
        "overshoot limit, plus the sampling and computation latency; the motor lag is ignored, so every law "
        "is slower";
    spec_check["max_step_for_settling_deg"] = std::isfinite(A_max) ? Json(A_max) : Json(nullptr);
    spec_check["sensor_error_deg"] = sensor_error;
    spec_check["min_step_for_band_deg"] = A_min;
    spec_check["search"] = {{"designs", n_A}, {"meeting_specs", met_A}, {"failed_designs", failed_designs}};
    if (best_A) {
      spec_check["best_at_step"] = trial_json(*best_A, A);
      saturation_rail(*best_A, A);
    }
    row(fmt::format("lower bound on the settling time of a {:g}° step [s]", A), T_min, s.settling_time_s,
        T_min <= s.settling_time_s);
    row("sensor error from the gyro bias [deg] vs the 2 % band", std::abs(sensor_error), band * A,
        std::abs(sensor_error) < band * A);
    if (best_A && best_A->info.settling_time_s)
      row("best LQI found: settling time [s]", *best_A->info.settling_time_s, s.settling_time_s,
          *best_A->info.settling_time_s <= s.settling_time_s);
    if (best_A && best_A->info.overshoot_percent)
      row("best LQI found: overshoot [%]", *best_A->info.overshoot_percent, s.overshoot_percent,
          *best_A->info.overshoot_percent <= s.overshoot_percent);
    const bool feasible = T_min <= s.settling_time_s && std::abs(sensor_error) < band * A;
    spec_check["feasible"] = feasible;
    spec_check["met"] = met_A > 0;
    std::string expl = fmt::format(
        "A {:g}° step cannot settle within {:g} s on this rig: ", A, s.settling_time_s);
    if (feasible) expl = fmt::format("A {:g}° step could settle within {:g} s on this rig by the bound below; ", A, s.settling_time_s);
    std::vector<std::string> why;
    if (bounded)
      why.push_back(fmt::format(
          "with the signals saturated at [{:g}, {:g}] µs the motors accelerate the bar by at most {:.0f} deg/s² "
          "towards the target and brake it by {:.0f} deg/s² (the thrust curves' intercepts make these differ), so "
          "even bang-bang control with instantaneous thrust needs {:.3f} s (including {:.3f} s of sampling and "
          "computation latency) to enter the 2 % band without exceeding {:g} % overshoot; a {:g} s settling "
          "is possible only for steps up to {:.1f}°, before counting the {:g} s motor lag",
          lo, hi, a_up, a_down, T_min, latency, s.overshoot_percent, s.settling_time_s, A_max,
          s.plant.motor_time_constant_s));
    if (sensor_error != 0.0)
      why.push_back(fmt::format(
          "the uncalibrated gyro bias of {:g} deg/s makes the complementary filter read {:.3f}° off in steady "
          "state (w·b·Ts/(1 − w)), which no law using that reading can remove; the 2 % band is narrower than "
          "this for steps below {:.1f}°",
          rig.imu.gyro_bias_deg_s, sensor_error, A_min));
    expl += why.empty() ? std::string("no physical bound applies") : why[0];
    for (std::size_t i = 1; i < why.size(); ++i) expl += "; " + why[i];
    expl += ". ";
    if (best_A && best_A->info.settling_time_s && best_A->info.overshoot_percent)
      expl += fmt::format(
          "Of {} LQI weightings tried on the simulated rig (Bryson maxima angle × rate × integral), {} meet both "
          "specs at {:g}°; the closest settles in {:.3f} s with {:.2f} % overshoot (angle {:g}°, rate {:g} deg/s, "
          "integral {:g} deg·s). These laws feed back only the filtered angle and the gyro rate; the motor "
          "lag and the one-sample delay are outside their model.",
          n_A, met_A, A, *best_A->info.settling_time_s, *best_A->info.overshoot_percent, best_A->angle_max_deg,
          best_A->rate_max_deg_s, best_A->integral_max_deg_s);
    if (window && A_ok > 0.0 && std::abs(A_ok - A) > 1e-9) {
      const auto [best_ok, n_ok, met_ok] = search(A_ok);
      spec_check["feasible_step_deg"] = A_ok;
      spec_check["search_at_feasible_step"] = {{"designs", n_ok}, {"meeting_specs", met_ok}};
      if (best_ok) {
        spec_check["best_at_feasible_step"] = trial_json(*best_ok, A_ok);
        saturation_rail(*best_ok, A_ok);
        if (best_ok->info.settling_time_s && best_ok->info.overshoot_percent) {
          row(fmt::format("best LQI at a {:.1f}° step: settling time [s]", A_ok), *best_ok->info.settling_time_s,
              s.settling_time_s, *best_ok->info.settling_time_s <= s.settling_time_s);
          row(fmt::format("best LQI at a {:.1f}° step: overshoot [%]", A_ok), *best_ok->info.overshoot_percent,
              s.overshoot_percent, *best_ok->info.overshoot_percent <= s.overshoot_percent);
          expl += fmt::format(
              " At a {:.1f}° step (inside the window the bounds leave) {} of {} meet both; the closest settles in "
              "{:.3f} s with {:.2f} % overshoot.",
              A_ok, met_ok, n_ok, *best_ok->info.settling_time_s, *best_ok->info.overshoot_percent);
        }
      }
    } else if (!window) {
      expl += fmt::format(" No step size satisfies both bounds (sensor floor {:.1f}° > saturation limit {:.1f}°).",
                          A_min, A_max);
    }
    spec_check["explanation"] = expl;
    spec_check["rows"] = rows;
    if (best_A) {
      trial(A, best_A->angle_max_deg, best_A->rate_max_deg_s, best_A->integral_max_deg_s, &tuned_Kx, &tuned_Ki);
      {
        // The tuned LQI's guard rails (the same design as the trial's).
        Matrix Q = Matrix::Zero(3, 3);
        Q(0, 0) = 1.0 / (best_A->angle_max_deg * best_A->angle_max_deg);
        Q(1, 1) = 1.0 / (best_A->rate_max_deg_s * best_A->rate_max_deg_s);
        Q(2, 2) = 1.0 / (best_A->integral_max_deg_s * best_A->integral_max_deg_s);
        const auto d = design::lqi_sampled(physdeg, Ts, Q, s.lqi_R);
        W.add("controllability", design::check_controllability(d.augmented.A(), d.augmented.B()), "lqi_tuned");
        W.add("riccati (discrete: residual)", design::check_riccati_residual(d.lqr.residual), "lqi_tuned");
      }
      tuned_what = fmt::format("the LQI closest to the specs on the rig at {:g}° (Bryson maxima angle {:g}°, rate "
                               "{:g} deg/s, integral {:g} deg·s), reference feedforward K_x(:,1) r",
                               A, best_A->angle_max_deg, best_A->rate_max_deg_s, best_A->integral_max_deg_s);
    }
  }
  R["spec_check"] = spec_check;

  // ---- 9. controllers compared on the same rig ----
  Json table = Json::array();
  {
    std::vector<LawSpec> specs;
    specs.push_back({"pole_placement_thesis", "the thesis's gain (designed on the as-published model)",
                     std::make_unique<sim::StateFeedbackLaw>(K2, kr2, s.base_signal_us)});
    {
      const Eigen::Matrix2d Kp = placed_phys.K;
      const Eigen::Vector2d krp = servo_phys.Kr.col(0);
      specs.push_back({"pole_placement_physical", "the same poles placed on the physical plant",
                       std::make_unique<sim::StateFeedbackLaw>(Kp, krp, s.base_signal_us)});
    }
    const design::LqrResult& lqr = designs.lqr;
    {
      const design::Type1Servo sv = design::type1_servo(physdeg, lqr.K);
      const Eigen::Matrix2d Kl = lqr.K;
      const Eigen::Vector2d krl = sv.Kr.col(0);
      specs.push_back({"lqr", "LQR on the physical plant (deg), type-1 servo reference gain",
                       std::make_unique<sim::StateFeedbackLaw>(Kl, krl, s.base_signal_us)});
    }
    const design::LqiResult& lqi = designs.lqi;
    {
      const Eigen::Matrix2d Kx = lqi.Kx;
      const Eigen::Vector2d Ki = lqi.Ki.col(0);
      // Reference feedforward K_x·N_x·r (the type-1 term: N_x = [1; 0]) so the step is tracked
      // at once; the integrator only removes the offset.
      const Eigen::Vector2d krq = lqi.Kx.col(0);
      specs.push_back({"lqi", "sampled-data LQI on the physical plant (integral of r - angle) with "
                              "reference feedforward K_x(:,1) r",
                       std::make_unique<sim::IntegralStateFeedbackLaw>(
                           Kx, Ki, krq, s.base_signal_us,
                           s.effects.saturation ? Eigen::Vector2d(s.min_signal_us, s.max_signal_us)
                                                : Eigen::Vector2d(0.0, 0.0))});
    }
    {
      // Integral servo by pole placement: the spec poles plus a real pole at 5·ζωn (order 3).
      const design::IntegralServo& is = designs.integral;
      const Eigen::Matrix2d Kx = is.Kx;
      const Eigen::Vector2d Ki = is.Ki.col(0);
      const Eigen::Vector2d krq = is.Kx.col(0);
      specs.push_back({"integral_pole_placement",
                       "integral servo placed at the spec poles + a real pole at 5·ζωn, on the "
                       "physical plant, with reference feedforward K_x(:,1) r",
                       std::make_unique<sim::IntegralStateFeedbackLaw>(
                           Kx, Ki, krq, s.base_signal_us,
                           s.effects.saturation ? Eigen::Vector2d(s.min_signal_us, s.max_signal_us)
                                                : Eigen::Vector2d(0.0, 0.0))});
    }
    if (!tuned_what.empty()) {
      specs.push_back({"lqi_tuned", tuned_what,
                       std::make_unique<sim::IntegralStateFeedbackLaw>(
                           tuned_Kx, tuned_Ki, Eigen::Vector2d(tuned_Kx.col(0)), s.base_signal_us,
                           s.effects.saturation ? Eigen::Vector2d(s.min_signal_us, s.max_signal_us)
                                                : Eigen::Vector2d(0.0, 0.0))});
    }
    specs.push_back({"pid_firmware", "the firmware's commented-out PID (kp, ki, kd per sample)",
                     std::make_unique<sim::PidLaw>(s.pid_kp, s.pid_ki, s.pid_kd, s.base_signal_us)});
    // The same laws with every effect off: the linear sampled-data loop (small-signal metrics).
    RigSetup ideal = rig;
    ideal.plant.affine_thrust = ideal.plant.motor_lag = ideal.plant.friction = false;
    ideal.imu.enabled = false;
    ideal.loop.saturation = ideal.loop.pwm_quantization = ideal.loop.computation_delay = false;
    const double t0 = s.comparison_step_time_s;
    for (auto& ls : specs) {
      sim::RigLoopOptions lo = rig.loop;
      lo.duration_s = t0 + s.comparison_duration_s;
      const auto ref = sim::step_reference(s.comparison_step_deg, t0);
      const auto tr = sim::simulate_rig(P, rig.plant, rig.imu, *ls.law, ref, lo);
      const auto si = data_stepinfo(tr.t_s, tr.angle_deg, t0);
      const auto tz = sim::simulate_rig(P, rig.plant, rig.imu, *ls.law, sim::step_reference(0.0, 0.0), lo);
      sim::RigLoopOptions li = ideal.loop;
      li.duration_s = lo.duration_s;
      const auto tl = sim::simulate_rig(P, ideal.plant, ideal.imu, *ls.law, ref, li);
      const auto sl = data_stepinfo(tl.t_s, tl.angle_deg, t0, 0.0);
      const bool meets_linear = sl.settling_time_s && sl.overshoot_percent &&
                                *sl.settling_time_s <= s.settling_time_s * 1.05 &&
                                *sl.overshoot_percent <= s.overshoot_percent + 0.5;
      // The law meets the specs on the linear sampled loop (the claim); on the rig its signals
      // may saturate, and then that claim does not describe the rig's step.
      const double clipped = s.effects.saturation
                                 ? clipped_fraction(tr.command4_us, tr.command2_us, s.min_signal_us, s.max_signal_us)
                                 : 0.0;
      W.add("saturation",
            design::check_saturation_in_linear_spec(
                clipped, meets_linear,
                fmt::format("to meet the {:g} s settling time and {:g} % overshoot specs (on the linear sampled loop)",
                            s.settling_time_s, s.overshoot_percent)),
            ls.name, fmt::format("comparison {:g}° step", s.comparison_step_deg));
      Json row{{"name", ls.name},
               {"description", ls.description},
               {"step_time_s", t0},
               {"stepinfo", stepinfo_json(si)},
               {"stepinfo_linear", stepinfo_json(sl)},
               {"meets_specs_linear", meets_linear},
               {"saturated_fraction", clipped},
               {"final_value", tail_mean(tr.angle_deg, 0.1)},
               {"offset_deg", tail_mean(tr.angle_deg, 0.1) - s.comparison_step_deg},
               {"offset_at_zero_reference_deg", tail_mean(tz.angle_deg, 0.1)},
               {"peak_command", peak_command_us(tr, s.base_signal_us)},
               {"csv", "comparison/" + ls.name + ".csv"}};
      if (ls.name == "lqr") row["K"] = matrix(lqr.K);
      if (ls.name == "lqi") row["K"] = matrix(lqi.K);
      table.push_back(row);
      out.files.emplace_back("comparison/" + ls.name + ".csv", trace_csv(tr));
      if (D) {
        D->comparison.push_back({ls.name, ls.description, tr});
        D->comparison_linear.push_back({ls.name, ls.description, tl});
      }
    }
  }
  R["comparison"] = table;

  // ---- 10. validation against a log ----
  if (s.log) {
    const auto& L = *s.log;
    const RigLogData log = read_rig_validation_log(L);
    const io::Table& t = log.table;
    const Vector& time = log.time_s;
    const Vector& r = log.reference_deg;
    const Vector& angle = log.angle_deg;
    const Eigen::Index n = time.size();
    // The thesis's model: the Tustin closed loop at the controller's Ts driven by the logged r
    // sample by sample (lsim(sys_zoh1, r, tempo)).
    const auto dcl = lti::c2d(servo.closed_loop, s.controller_sample_time_s, lti::Discretization::kTustin);
    W.add("tustin sample time",
          design::check_tustin_sample_time(lti::poles(servo.closed_loop), s.controller_sample_time_s),
          "pole_placement_thesis", "validation: thesis model (Tustin closed loop)");
    Vector tk(n);
    for (Eigen::Index k = 0; k < n; ++k) tk(k) = static_cast<double>(k) * s.controller_sample_time_s;
    const Vector y_thesis = lti::lsim(dcl, r.transpose(), tk).y.row(0).transpose();
    const lti::FitMetrics fit_thesis = lti::fit_metrics(angle, y_thesis);
    // Our rig model (all effects, no noise) driven by the same reference.
    sim::RigReference rr;
    for (Eigen::Index k = 1; k < n; ++k) {
      if (r(k) != r(k - 1)) {
        rr.switch_times_s.push_back(0.5 * (tk(k - 1) + tk(k)));
        rr.values_deg.push_back(r(k - 1));
      }
    }
    rr.values_deg.push_back(r(n - 1));
    sim::RigLoopOptions lo = rig.loop;
    lo.duration_s = tk(n - 1);
    models::Mpu6050Options quiet = rig.imu;
    quiet.accel_noise_g = 0.0;
    quiet.gyro_noise_deg_s = 0.0;
    sim::StateFeedbackLaw law(K2, kr2, s.base_signal_us);
    const auto tr = sim::simulate_rig(P, rig.plant, quiet, law, rr, lo);
    const Vector y_rig = tr.angle_deg.head(std::min(n, tr.angle_deg.size()));
    const lti::FitMetrics fit_rig = lti::fit_metrics(angle.head(y_rig.size()), y_rig);
    // Step metrics of the measured response, per step of the schedule.
    Json steps = Json::array();
    std::vector<Eigen::Index> changes;
    for (Eigen::Index k = 1; k < n; ++k) if (r(k) != r(k - 1)) changes.push_back(k);
    for (std::size_t c = 0; c < changes.size(); ++c) {
      const Eigen::Index a = changes[c];
      const Eigen::Index b = c + 1 < changes.size() ? changes[c + 1] : n;
      const Eigen::Index pre = std::max<Eigen::Index>(0, a - static_cast<Eigen::Index>(std::llround(0.5 / s.controller_sample_time_s)));
      if (b - a < 3) continue;
      const Vector ts = time.segment(pre, b - pre);
      const Vector ys = angle.segment(pre, b - pre);
      lti::DataStepInfoOptions o;
      o.step_time_s = time(a);
      o.initial_window_s = 0.5;
      o.final_window_fraction = 0.2;
      const auto si = lti::step_info(ts, ys, o);
      steps.push_back({{"step_time_s", time(a)},
                       {"from_deg", r(a - 1)},
                       {"to_deg", r(a)},
                       {"stepinfo", stepinfo_json(si)},
                       {"settling_time_s_4tau", opt(four_tau(ts, ys, time(a), si.y_initial, si.y_final))}});
    }
    R["validation"] = {
        {"log", L.file},
        {"synthetic", L.synthetic},
        {"label", L.synthetic ? "SYNTHETIC log made by quadlab's rig simulator (the thesis's logs are "
                                "not published)" : "experiment log"},
        {"rows", n},
        {"warnings", t.warnings},
        {"fit_percent", opt(fit_thesis.fit_percent)},
        {"fit_model", "thesis: Tustin closed loop (as published) at the controller Ts, driven by the logged r"},
        {"fit_percent_rig_model", opt(fit_rig.fit_percent)},
        {"thesis_fit_percent", s.measured_fit_percent},
        {"stepinfo_measured", steps}};
    const Vector yr = y_rig.size() == n ? y_rig : Vector(Vector::Zero(n));
    if (D) {
      D->log_t_s = stdv(time);
      D->log_reference_deg = stdv(r);
      D->log_angle_deg = stdv(angle);
      D->log_model_thesis_deg = stdv(y_thesis);
      D->log_model_rig_deg = stdv(yr);
    }
    out.files.emplace_back("validation.csv", csv({"t_s", "reference_deg", "measured_deg", "model_thesis_deg", "model_rig_deg"},
                                                 {&time, &r, &angle, &y_thesis, &yr}));
  }
  R["warnings"] = W.warnings_json();
  R["guard_rails_checked"] = W.checked_json();
  return out;
}

}  // namespace

StudyWarnings check_rig_1dof_designs(const Rig1DofStudy& s) {
  StudyWarnings W;
  add_design_warnings(s, design_rig(s), W);
  return W;
}

StudyOutput run_rig_1dof_study(const Rig1DofStudy& s) { return run_study(s, nullptr); }

StudyOutput run_rig_1dof_study(const Rig1DofStudy& s, const RigRunOptions& options) {
  if (!options.report) return run_study(s, nullptr);
  RigReportData D;
  StudyOutput out = run_study(s, &D);
  add_rig_1dof_report(s, D, out);
  return out;
}

StudyOutput run_rig_1dof(const io::ConfigNode& root) {
  RigRunOptions o;
  o.report = true;
  return run_rig_1dof_study(load_rig_1dof(root), o);
}

std::string make_synthetic_log(const Rig1DofStudy& s) {
  // The design (as the study computes it) and the law that ran on the "rig".
  ident::ThrustCurveOptions o4, o2;
  o4.unit = ident::parse_thrust_unit(s.motor4.thrust_unit);
  o2.unit = ident::parse_thrust_unit(s.motor2.thrust_unit);
  const auto c4 = ident::fit_thrust_curve(s.motor4.signal_us, s.motor4.thrust, s.motor4.sigma, o4);
  const auto c2 = ident::fit_thrust_curve(s.motor2.signal_us, s.motor2.thrust, s.motor2.sigma, o2);
  models::Rig1DofParameters P;
  P.inertia_kg_m2 = s.inertia_given ? s.inertia_kg_m2
                                    : ident::sphere_and_point_masses_inertia(
                                          {s.body_mass_kg, s.body_radius_m, s.motor_mass_kg, s.arm_length_m});
  P.arm_length_m = s.arm_length_m;
  P.motor4 = {c4.fit.slope, c4.fit.intercept};
  P.motor2 = {c2.fit.slope, c2.fit.intercept};
  const auto pub = models::rig_linear_model(P, models::Rig1DofVariant::kAsPublished);
  const auto spec = design::poles_from_specs(s.settling_time_s, s.overshoot_percent);
  const auto placed = design::place(pub.A(), pub.B(), spec.poles);
  const auto servo = design::type1_servo(pub, placed.K);
  Eigen::Matrix2d K = placed.K;
  Eigen::Vector2d kr = servo.Kr.col(0);
  if (s.synthetic.law != "thesis_design") {
    bool found = false;
    for (const auto& pl : s.printed_laws) {
      if (pl.name == s.synthetic.law) {
        K = pl.K;
        kr = pl.k_r;
        found = true;
      }
    }
    if (!found) throw InputError("validation.synthetic_log.law: no printed law named '" + s.synthetic.law + "'");
  }
  RigSetup rig = rig_setup(s);
  rig.plant.viscous_friction_N_m_s_per_rad = s.synthetic.friction_N_m_s_per_rad;
  rig.plant.friction = true;
  rig.imu.enabled = true;
  rig.imu.seed = s.synthetic.seed;
  sim::RigLoopOptions lo = rig.loop;
  lo.duration_s = s.synthetic.duration_s;
  sim::StateFeedbackLaw law(K, kr, s.base_signal_us);
  const auto tr = sim::simulate_rig(with_inertia(P, s.synthetic.inertia_scale), rig.plant, rig.imu, law,
                                    sim::firmware_schedule(25.0), lo);
  std::string text;
  text += "# SYNTHETIC experiment log, NOT measured: made by quadlab's rig simulator (`quadlab rig-log`)\n";
  // The study file by its name only, so that the log is byte-identical wherever it is regenerated.
  text += fmt::format("# from {} with every effect on, sensor noise, seed {}, inertia x{}, friction {} N m s/rad,\n",
                      std::filesystem::path(s.source).filename().string(), s.synthetic.seed, s.synthetic.inertia_scale, s.synthetic.friction_N_m_s_per_rad);
  text += fmt::format("# law '{}'. The thesis's logs (impulso.txt, degrau.txt) are not published.\n", s.synthetic.law);
  text += "# Firmware serial format (Appendix B, monitor_serial): time s, r, PWM_4, PWM_2, gyro rate, angle\n";
  for (Eigen::Index k = 0; k < tr.t_s.size(); ++k) {
    // Serial.print(float) prints two decimals; r is an int.
    text += fmt::format("{:.2f}\t{}\t{:.2f}\t{:.2f}\t{:.2f}\t{:.2f}\n", tr.t_s(k),
                        static_cast<int>(tr.reference_deg(k)), tr.pwm4_us(k), tr.pwm2_us(k),
                        tr.measured_rate_deg_s(k), tr.measured_angle_deg(k));
  }
  return text;
}

}  // namespace quadlab::studies
