// Running the rig-1dof study (see include/quadlab/studies/rig_1dof.h and docs/study-rig-1dof.md).
#include "quadlab/studies/rig_1dof.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "quadlab/core/error.h"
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

StudyOutput run_rig_1dof_study(const Rig1DofStudy& s) {
  StudyOutput out;
  Json& R = out.results;
  R["study"] = "rig-1dof";
  R["title"] = s.title;
  R["source"] = s.source;

  // ---- 1. identification ----
  auto fit_motor = [&](const RigMotorData& m) {
    ident::ThrustCurveOptions o;
    o.unit = ident::parse_thrust_unit(m.thrust_unit);
    try {
      return ident::fit_thrust_curve(m.signal_us, m.thrust, m.sigma, o);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: motors.{}.data: {}: {}", m.where, m.name, m.file, e.what()));
    }
  };
  const ident::ThrustCurve c4 = fit_motor(s.motor4), c2 = fit_motor(s.motor2);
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

  // ---- 2. inertia ----
  double Jx = s.inertia_kg_m2;
  if (!s.inertia_given) {
    Jx = ident::sphere_and_point_masses_inertia(
        {s.body_mass_kg, s.body_radius_m, s.motor_mass_kg, s.arm_length_m});
  }
  R["inertia"] = {{"Jx", Jx},
                  {"unit", "kg m^2"},
                  {"source", s.inertia_given ? "given" : "eq. 2.29: 2/5 m R^2 + 2 l^2 M"}};

  models::Rig1DofParameters P;
  P.inertia_kg_m2 = Jx;
  P.arm_length_m = s.arm_length_m;
  P.motor4 = {c4.fit.slope, c4.fit.intercept};
  P.motor2 = {c2.fit.slope, c2.fit.intercept};

  // ---- 3. model ----
  const auto pub = models::rig_linear_model(P, models::Rig1DofVariant::kAsPublished);
  const auto phys = models::rig_linear_model(P, models::Rig1DofVariant::kPhysical);
  const auto physdeg = models::rig_linear_model(P, models::Rig1DofVariant::kPhysicalDegrees);
  const auto appA = models::rig_linear_model(P, models::Rig1DofVariant::kAppendixA);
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
  const design::SpecsResult spec = design::poles_from_specs(s.settling_time_s, s.overshoot_percent);
  const design::PlaceResult placed = design::place(pub.A(), pub.B(), spec.poles);
  const Matrix K = placed.K;
  const design::Type1Servo servo = design::type1_servo(pub, K);
  const lti::StepInfo design_si = lti::step_info(servo.closed_loop);
  // The same specs placed on the physical plant (firmware units): the gain the rig needed.
  const design::PlaceResult placed_phys = design::place(physdeg.A(), physdeg.B(), spec.poles);
  const design::Type1Servo servo_phys = design::type1_servo(physdeg, placed_phys.K);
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
  }

  // ---- 5. discretization ----
  Json disc = Json::array();
  {
    const double h = s.continuous_grid_s;
    const auto nc = static_cast<Eigen::Index>(std::llround(s.discretization_horizon_s / h)) + 1;
    const Vector tc = Vector::LinSpaced(nc, 0.0, h * static_cast<double>(nc - 1));
    const Matrix uc = Matrix::Constant(1, nc, s.discretization_step_deg);
    const Vector yc = lti::lsim(servo.closed_loop, uc, tc).y.row(0).transpose();
    for (const auto method : s.methods) {
      for (const double Ts : s.sample_times_s) {
        const auto d = lti::c2d(servo.closed_loop, Ts, method);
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
    } else {
      j["stepinfo"] = nullptr;
    }
    sims.push_back(j);
    out.files.emplace_back("simulations/" + sc.name + ".csv", trace_csv(tr));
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
    out.files.emplace_back("explaining/thesis_gain_zero_reference.csv", trace_csv(tz));
  }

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
    const auto lqr = design::lqr(physdeg.A(), physdeg.B(), s.lqr_Q, s.lqr_R);
    {
      const design::Type1Servo sv = design::type1_servo(physdeg, lqr.K);
      const Eigen::Matrix2d Kl = lqr.K;
      const Eigen::Vector2d krl = sv.Kr.col(0);
      specs.push_back({"lqr", "LQR on the physical plant (deg), type-1 servo reference gain",
                       std::make_unique<sim::StateFeedbackLaw>(Kl, krl, s.base_signal_us)});
    }
    const auto lqi = design::lqi_sampled(physdeg, s.controller_sample_time_s, s.lqi_Q, s.lqi_R);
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
      design::SpecsOptions so;
      so.order = 3;
      const auto sp3 = design::poles_from_specs(s.settling_time_s, s.overshoot_percent, so);
      const auto is = design::integral_servo(physdeg, sp3.poles);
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
      Json row{{"name", ls.name},
               {"description", ls.description},
               {"step_time_s", t0},
               {"stepinfo", stepinfo_json(si)},
               {"stepinfo_linear", stepinfo_json(sl)},
               {"meets_specs_linear", sl.settling_time_s && sl.overshoot_percent &&
                                          *sl.settling_time_s <= s.settling_time_s * 1.05 &&
                                          *sl.overshoot_percent <= s.overshoot_percent + 0.5},
               {"final_value", tail_mean(tr.angle_deg, 0.1)},
               {"offset_deg", tail_mean(tr.angle_deg, 0.1) - s.comparison_step_deg},
               {"offset_at_zero_reference_deg", tail_mean(tz.angle_deg, 0.1)},
               {"peak_command", peak_command_us(tr, s.base_signal_us)},
               {"csv", "comparison/" + ls.name + ".csv"}};
      if (ls.name == "lqr") row["K"] = matrix(lqr.K);
      if (ls.name == "lqi") row["K"] = matrix(lqi.K);
      table.push_back(row);
      out.files.emplace_back("comparison/" + ls.name + ".csv", trace_csv(tr));
    }
  }
  R["comparison"] = table;

  // ---- 10. validation against a log ----
  if (s.log) {
    const auto& L = *s.log;
    io::TableReadOptions ro;
    if (L.format == "firmware") ro.delimiter = '\t';
    io::Table t;
    Vector time, r, angle;
    try {
      t = io::read_table(L.file, ro);
      const Eigen::Index tc = t.column_index(L.time_column);
      io::require_increasing_time(t, tc);
      time = t.column(L.time_column);
      r = t.column(L.reference_column);
      angle = t.column(L.angle_column);
      t.column(L.pwm4_column);
      t.column(L.pwm2_column);
      t.column(L.rate_column);
      if (time.size() < 3) throw InputError(fmt::format("{}: a log needs at least 3 rows, got {}", L.file, time.size()));
      Vector dt = time.tail(time.size() - 1) - time.head(time.size() - 1);
      Vector sorted = dt;
      std::sort(sorted.data(), sorted.data() + sorted.size());
      const double median = sorted(sorted.size() / 2);
      for (Eigen::Index i = 0; i < dt.size(); ++i) {
        if (dt(i) > L.max_gap_factor * median) {
          throw InputError(fmt::format(
              "{}:{}: time column '{}': gap of {} s after t = {} s (the median step is {} s; "
              "validation.max_gap_factor = {})",
              L.file, t.line_of_row[static_cast<std::size_t>(i + 1)], L.time_column, dt(i), time(i),
              median, L.max_gap_factor));
        }
      }
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: validation.log: {}", L.where, e.what()));
    }
    const Eigen::Index n = time.size();
    // The thesis's model: the Tustin closed loop at the controller's Ts driven by the logged r
    // sample by sample (lsim(sys_zoh1, r, tempo)).
    const auto dcl = lti::c2d(servo.closed_loop, s.controller_sample_time_s, lti::Discretization::kTustin);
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
    out.files.emplace_back("validation.csv", csv({"t_s", "reference_deg", "measured_deg", "model_thesis_deg", "model_rig_deg"},
                                                 {&time, &r, &angle, &y_thesis, &yr}));
  }
  return out;
}

StudyOutput run_rig_1dof(const io::ConfigNode& root) { return run_rig_1dof_study(load_rig_1dof(root)); }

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
  text += fmt::format("# from {} with every effect on, sensor noise, seed {}, inertia x{}, friction {} N m s/rad,\n",
                      s.source, s.synthetic.seed, s.synthetic.inertia_scale, s.synthetic.friction_N_m_s_per_rad);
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
