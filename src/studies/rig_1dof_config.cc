// Loading and validating the rig-1dof study file (docs/study-rig-1dof.md).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include <Eigen/Eigenvalues>

#include "quadlab/core/error.h"
#include "quadlab/io/table.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::studies {
namespace {

namespace fs = std::filesystem;

std::string resolve(const io::ConfigNode& n, const std::string& file) {
  const fs::path p(file);
  if (p.is_absolute() || n.directory().empty()) return p.string();
  return (fs::path(n.directory()) / p).string();
}

// Reruns `f`, prefixing an InputError with the study-file position and field.
template <class F>
auto at_field(const io::ConfigNode& n, F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}: {}", n.where(), n.path(), e.what()));
  }
}

RigMotorData load_motor(const io::ConfigNode& m, const std::string& name) {
  m.check_keys({"data", "signal_column", "thrust_column", "sigma_column", "thrust_unit"});
  RigMotorData d;
  d.name = name;
  d.where = m.where();
  const io::ConfigNode data = m.at("data");
  d.file = resolve(m, data.as_string());
  d.thrust_unit = m.choice<std::string>("thrust_unit", {{"N", "N"}, {"mN", "mN"}, {"g", "g"}, {"gf", "gf"}});
  const std::string sc = m.string("signal_column");
  const std::string tc = m.string("thrust_column");
  const std::string sg = m.string("sigma_column", "");
  at_field(data, [&] {
    const io::Table t = io::read_table(d.file);
    d.signal_us = t.column(sc);
    d.thrust = t.column(tc);
    if (!sg.empty()) d.sigma = t.column(sg);
    return 0;
  });
  return d;
}

sim::RigReference load_reference(const io::ConfigNode& r, std::string& kind) {
  kind = r.choice<std::string>("type", {{"step", "step"}, {"impulse", "impulse"}, {"schedule", "schedule"}});
  if (kind == "step") {
    r.check_keys({"type", "amplitude_deg", "time_s"});
    return sim::step_reference(r.quantity("amplitude_deg", "deg"), r.nonnegative_quantity("time_s", "s", 0.0));
  }
  if (kind == "impulse") {
    r.check_keys({"type", "amplitude_deg", "time_s"});
    return sim::impulse_reference(r.quantity("amplitude_deg", "deg"),
                                  r.nonnegative_quantity("time_s", "s", 0.0));
  }
  r.check_keys({"type", "amplitude_deg"});
  return sim::firmware_schedule(r.quantity("amplitude_deg", "deg", 25.0));
}

Eigen::Matrix2d matrix2(const io::ConfigNode& n, const std::string& key) {
  return n.matrix(key, 2, 2);
}

// A weight matrix of the comparison designs: a list of `size` diagonal entries or a size×size
// matrix. Checked here, at its position in the study file, before anything runs: symmetric, and
// positive semi-definite (`definite` false: a state weight Q) or positive definite (`definite`
// true: an input weight R). Tolerances relative to the largest |entry| (1e-12: a symmetric
// matrix written with the same decimals on both sides passes, a typo does not).
Matrix weight(const io::ConfigNode& n, const std::string& key, Eigen::Index size, bool definite) {
  const io::ConfigNode w = n.at(key);
  const char* kind = definite ? "positive definite" : "positive semi-definite";
  const char* expected = definite ? "positive" : "zero or positive";
  if (w.is_sequence() && w.size() > 0 && !w[0].is_sequence()) {
    const Vector d = w.as_vector(static_cast<std::size_t>(size));  // a diagonal
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      if (!std::isfinite(d(i)) || (definite ? !(d(i) > 0.0) : !(d(i) >= 0.0))) {
        w[static_cast<std::size_t>(i)].fail(fmt::format(
            "must be {} ({} must be {}: its diagonal entries are the weights), got {}", expected, key,
            kind, w[static_cast<std::size_t>(i)].as_string()));
      }
    }
    return d.asDiagonal();
  }
  const Matrix M = w.as_matrix(size, size);
  if (!M.allFinite()) w.fail(fmt::format("must have finite entries (a {}×{} {} matrix)", size, size, kind));
  const double scale = std::max(1e-300, M.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < size; ++i) {
    for (Eigen::Index j = i + 1; j < size; ++j) {
      if (std::abs(M(i, j) - M(j, i)) > 1e-12 * scale) {
        w.fail(fmt::format("must be symmetric, but {0}[{1}][{2}] = {3} and {0}[{2}][{1}] = {4}; expected a "
                           "symmetric {5}×{5} {6} matrix or a list of {5} diagonal entries",
                           key, i, j, M(i, j), M(j, i), size, kind));
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(0.5 * (M + M.transpose()));
  const double lmin = eig.eigenvalues().minCoeff();
  if (definite ? !(lmin > 1e-12 * scale) : !(lmin >= -1e-12 * scale)) {
    w.fail(fmt::format("must be {}, but its smallest eigenvalue is {:.6g}; expected a symmetric {}×{} matrix "
                       "with {} eigenvalues",
                       kind, lmin, size, size, expected));
  }
  return M;
}

}  // namespace

Rig1DofStudy load_rig_1dof(const io::ConfigNode& root) {
  root.check_keys({"study", "title", "rig", "motors", "actuation", "design", "discretization",
                   "controller", "simulation", "comparison", "experiment", "validation"});
  Rig1DofStudy s;
  s.source = root.source();
  s.title = root.string("title", "1-DOF quadrotor rig");

  // ---- rig ----
  const io::ConfigNode rig = root.at("rig");
  rig.check_keys({"arm_length_m", "inertia_kg_m2", "body_mass_kg", "body_radius_m", "motor_mass_kg"});
  s.arm_length_m = rig.positive_quantity("arm_length_m", "m");
  if (rig.has("inertia_kg_m2")) {
    s.inertia_given = true;
    s.inertia_kg_m2 = rig.positive_quantity("inertia_kg_m2", "kg_m2");
    for (const char* k : {"body_mass_kg", "body_radius_m", "motor_mass_kg"}) {
      if (rig.has(k)) rig.at(k).fail("cannot be given together with rig.inertia_kg_m2");
    }
  } else {
    s.body_mass_kg = rig.positive_quantity("body_mass_kg", "kg");
    s.body_radius_m = rig.positive_quantity("body_radius_m", "m");
    s.motor_mass_kg = rig.positive_quantity("motor_mass_kg", "kg");
  }

  // ---- motors ----
  const io::ConfigNode motors = root.at("motors");
  motors.check_keys({"motor4", "motor2"});
  s.motor4 = load_motor(motors.at("motor4"), "motor4");
  s.motor2 = load_motor(motors.at("motor2"), "motor2");

  // ---- actuation ----
  const io::ConfigNode act = root.at("actuation");
  act.check_keys({"base_signal_us", "min_signal_us", "max_signal_us"});
  s.base_signal_us = act.positive_quantity("base_signal_us", "us");
  s.min_signal_us = act.positive_quantity("min_signal_us", "us");
  s.max_signal_us = act.positive_quantity("max_signal_us", "us");
  if (!(s.min_signal_us < s.base_signal_us && s.base_signal_us < s.max_signal_us)) {
    act.fail(fmt::format("must satisfy min_signal_us < base_signal_us < max_signal_us, got {} < {} < {}",
                         s.min_signal_us, s.base_signal_us, s.max_signal_us));
  }

  // ---- design ----
  const io::ConfigNode des = root.at("design");
  des.check_keys({"settling_time_s", "overshoot_percent"});
  s.settling_time_s = des.positive_quantity("settling_time_s", "s");
  s.overshoot_percent = des.positive_quantity("overshoot_percent", "percent");
  if (s.overshoot_percent >= 100.0) des.at("overshoot_percent").fail("must be below 100 %");

  // ---- discretization ----
  const io::ConfigNode dis = root.at("discretization");
  dis.check_keys({"sample_times_s", "methods", "step_deg", "horizon_s", "continuous_grid_s"});
  const io::ConfigNode ts = dis.at("sample_times_s");
  for (const auto& e : ts.elements()) {
    const double v = e.as_number();
    if (!(v > 0.0)) e.fail(fmt::format("must be a positive number of seconds, got {}", e.as_string()));
    s.sample_times_s.push_back(v);
  }
  if (s.sample_times_s.empty()) ts.fail("must list at least one sample time");
  for (const auto& e : dis.at("methods").elements()) {
    s.methods.push_back(lti::Discretization(
        std::array{lti::Discretization::kTustin, lti::Discretization::kZoh, lti::Discretization::kFoh}
            [e.choice_index({"tustin", "zoh", "foh"})]));
  }
  s.discretization_step_deg = dis.quantity("step_deg", "deg", 25.0);
  s.discretization_horizon_s = dis.positive_quantity("horizon_s", "s", 2.0);
  s.continuous_grid_s = dis.positive_quantity("continuous_grid_s", "s", 0.001);

  // ---- controller ----
  const io::ConfigNode ctl = root.at("controller");
  ctl.check_keys({"sample_time_s", "printed_laws"});
  s.controller_sample_time_s = ctl.positive_quantity("sample_time_s", "s");
  if (const auto pl = ctl.find("printed_laws")) {
    for (const auto& e : pl->elements()) {
      e.check_keys({"name", "description", "K", "k_r", "intended_settling_time_s",
                    "intended_overshoot_percent"});
      RigFirmwareLaw law;
      law.name = e.string("name");
      law.description = e.string("description", "");
      law.K = matrix2(e, "K");
      law.k_r = e.vector("k_r", 2);
      if (e.has("intended_settling_time_s")) {
        law.intended_settling_time_s = e.positive_quantity("intended_settling_time_s", "s");
        law.intended_overshoot_percent = e.positive_quantity("intended_overshoot_percent", "percent");
      }
      s.printed_laws.push_back(law);
    }
  }

  // ---- simulation ----
  const io::ConfigNode sim = root.at("simulation");
  sim.check_keys({"plant_step_s", "effects", "motor_time_constant_s", "viscous_friction_N_m_s_per_rad",
                  "imu", "scenarios"});
  s.plant_step_s = sim.positive_quantity("plant_step_s", "s", 0.001);
  {
    const double ratio = s.controller_sample_time_s / s.plant_step_s;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1) {
      sim.at("plant_step_s").fail(fmt::format("must divide controller.sample_time_s = {} s",
                                              s.controller_sample_time_s));
    }
  }
  if (const auto ef = sim.find("effects")) {
    ef->check_keys({"affine_thrust", "motor_lag", "friction", "pwm_quantization",
                    "computation_delay", "saturation", "imu"});
    s.effects.affine_thrust = ef->boolean("affine_thrust", true);
    s.effects.motor_lag = ef->boolean("motor_lag", true);
    s.effects.friction = ef->boolean("friction", true);
    s.effects.pwm_quantization = ef->boolean("pwm_quantization", true);
    s.effects.computation_delay = ef->boolean("computation_delay", true);
    s.effects.saturation = ef->boolean("saturation", true);
    s.effects.imu = ef->boolean("imu", true);
  }
  s.plant.base_signal_us = s.base_signal_us;
  s.plant.motor_time_constant_s = sim.positive_quantity("motor_time_constant_s", "s", 0.05);
  {
    const auto f = sim.find("viscous_friction_N_m_s_per_rad");
    s.plant.viscous_friction_N_m_s_per_rad = f ? f->as_number() : 0.002;
    if (s.plant.viscous_friction_N_m_s_per_rad < 0.0) f->fail("must be zero or positive");
  }
  if (const auto imu = sim.find("imu")) {
    imu->check_keys({"accel_noise_g", "accel_bias_g", "gyro_noise_deg_s", "gyro_bias_deg_s",
                     "quantize", "gyro_weight", "seed"});
    // accel_* are in units of standard gravity; "g" here is not grams, so read plain numbers.
    s.imu.accel_noise_g = imu->number("accel_noise_g", 0.02);
    s.imu.accel_bias_g = imu->number("accel_bias_g", 0.0);
    if (s.imu.accel_noise_g < 0.0) imu->at("accel_noise_g").fail("must be zero or positive");
    s.imu.gyro_noise_deg_s = imu->nonnegative_quantity("gyro_noise_deg_s", "deg_s", 0.1);
    s.imu.gyro_bias_deg_s = imu->quantity("gyro_bias_deg_s", "deg_s", 0.0);
    s.imu.quantize = imu->boolean("quantize", true);
    s.imu.gyro_weight = imu->number("gyro_weight", 0.98);
    if (!(s.imu.gyro_weight > 0.0 && s.imu.gyro_weight < 1.0)) {
      imu->at("gyro_weight").fail("must be between 0 and 1 (exclusive)");
    }
    s.imu.seed = static_cast<unsigned>(imu->integer("seed", 0, 4294967295LL, 1));
  }
  for (const auto& e : sim.at("scenarios").elements()) {
    e.check_keys({"name", "reference", "duration_s", "disturbances"});
    RigScenario sc;
    sc.name = e.string("name");
    sc.reference = load_reference(e.at("reference"), sc.reference_kind);
    sc.duration_s = e.positive_quantity("duration_s", "s");
    if (const auto ds = e.find("disturbances")) {
      for (const auto& d : ds->elements()) {
        d.check_keys({"start_s", "duration_s", "torque_N_m"});
        sc.disturbances.push_back({d.nonnegative_quantity("start_s", "s", 0.0),
                                   d.positive_quantity("duration_s", "s"),
                                   d.quantity("torque_N_m", "N_m")});
      }
    }
    s.scenarios.push_back(sc);
  }

  // ---- comparison ----
  const io::ConfigNode cmp = root.at("comparison");
  cmp.check_keys({"step_deg", "step_time_s", "duration_s", "lqr", "lqi", "lqi_search", "pid"});
  s.comparison_step_time_s = cmp.nonnegative_quantity("step_time_s", "s", 3.0);
  s.comparison_step_deg = cmp.quantity("step_deg", "deg", 25.0);
  s.comparison_duration_s = cmp.positive_quantity("duration_s", "s", 5.0);
  {
    const io::ConfigNode lqr = cmp.at("lqr");
    lqr.check_keys({"Q", "R"});
    s.lqr_Q = weight(lqr, "Q", 2, false);
    s.lqr_R = weight(lqr, "R", 2, true);
    const io::ConfigNode lqi = cmp.at("lqi");
    lqi.check_keys({"Q", "R"});
    s.lqi_Q = weight(lqi, "Q", 3, false);
    s.lqi_R = weight(lqi, "R", 2, true);
    if (const auto srch = cmp.find("lqi_search")) {
      srch->check_keys({"angle_max_deg", "rate_max_deg_s", "integral_max_deg_s"});
      auto list = [&](const char* key, std::vector<double>& out, const char* unit) {
        const auto node = srch->find(key);
        if (!node) return;
        out.clear();
        for (const auto& e : node->elements()) {
          const double v = e.as_number();
          if (!(v > 0.0) || !std::isfinite(v)) e.fail(fmt::format("must be a positive number of {}, got {}", unit, e.as_string()));
          out.push_back(v);
        }
        if (out.empty()) node->fail("must list at least one value");
      };
      list("angle_max_deg", s.lqi_search.angle_max_deg, "degrees");
      list("rate_max_deg_s", s.lqi_search.rate_max_deg_s, "deg/s");
      list("integral_max_deg_s", s.lqi_search.integral_max_deg_s, "deg s");
    }
    const io::ConfigNode pid = cmp.at("pid");
    pid.check_keys({"kp", "ki", "kd"});
    s.pid_kp = pid.number("kp");
    s.pid_ki = pid.number("ki");
    s.pid_kd = pid.number("kd");
  }

  // ---- experiment (what the thesis measured) ----
  if (const auto ex = root.find("experiment")) {
    ex->check_keys({"settling_time_s", "peak_time_s", "overshoot_percent", "offset_deg",
                    "fit_percent"});
    s.measured_settling_s = ex->positive_quantity("settling_time_s", "s", s.measured_settling_s);
    s.measured_peak_time_s = ex->positive_quantity("peak_time_s", "s", s.measured_peak_time_s);
    s.measured_overshoot_percent = ex->number("overshoot_percent", s.measured_overshoot_percent);
    s.measured_offset_deg = ex->quantity("offset_deg", "deg", s.measured_offset_deg);
    s.measured_fit_percent = ex->number("fit_percent", s.measured_fit_percent);
  }

  // ---- validation ----
  if (const auto v = root.find("validation")) {
    v->check_keys({"log", "format", "synthetic", "columns", "max_gap_factor", "synthetic_log"});
    if (v->has("log")) {
      RigValidationLog log;
      const io::ConfigNode f = v->at("log");
      log.file = resolve(*v, f.as_string());
      log.where = f.where();
      log.format = v->choice<std::string>("format", {{"firmware", "firmware"}, {"csv", "csv"}}, "firmware");
      log.synthetic = v->boolean("synthetic", false);
      log.max_gap_factor = v->positive_number("max_gap_factor", 3.0);
      if (const auto c = v->find("columns")) {
        c->check_keys({"time", "reference", "pwm4", "pwm2", "rate", "angle"});
        log.time_column = c->string("time", log.time_column);
        log.reference_column = c->string("reference", log.reference_column);
        log.pwm4_column = c->string("pwm4", log.pwm4_column);
        log.pwm2_column = c->string("pwm2", log.pwm2_column);
        log.rate_column = c->string("rate", log.rate_column);
        log.angle_column = c->string("angle", log.angle_column);
      }
      s.log = log;
    }
    if (const auto g = v->find("synthetic_log")) {
      g->check_keys({"seed", "inertia_scale", "friction_N_m_s_per_rad", "duration_s", "law"});
      s.synthetic.seed = static_cast<unsigned>(g->integer("seed", 0, 4294967295LL, 7));
      s.synthetic.inertia_scale = g->positive_number("inertia_scale", 1.1);
      s.synthetic.friction_N_m_s_per_rad = g->number("friction_N_m_s_per_rad", 0.004);
      s.synthetic.duration_s = g->positive_quantity("duration_s", "s", 60.0);
      s.synthetic.law = g->string("law", "thesis_design");
    }
  }
  return s;
}

RigLogData read_rig_validation_log(const RigValidationLog& L) {
  io::TableReadOptions ro;
  if (L.format == "firmware") ro.delimiter = '\t';
  RigLogData d;
  try {
    d.table = io::read_table(L.file, ro);
    const io::Table& t = d.table;
    const Eigen::Index tc = t.column_index(L.time_column);
    io::require_increasing_time(t, tc);
    d.time_s = t.column(L.time_column);
    d.reference_deg = t.column(L.reference_column);
    d.angle_deg = t.column(L.angle_column);
    t.column(L.pwm4_column);
    t.column(L.pwm2_column);
    t.column(L.rate_column);
    const Vector& time = d.time_s;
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
  return d;
}

}  // namespace quadlab::studies
