// Loading and validating the hover-6dof study file (docs/study-hover-6dof.md).
#include <fmt/format.h>

#include <cmath>

#include "quadlab/core/error.h"
#include "quadlab/studies/hover_6dof.h"

namespace quadlab::studies {
namespace {

// Eq. 4.1 prints z = −20t for the circle; read as −0.2t (0.2 m/s, docs/thesis-slips.md).
constexpr double kCircleClimbRate_m_s = 0.2;

Vector positive_vector(const io::ConfigNode& n, const std::string& key, std::size_t size) {
  const io::ConfigNode v = n.at(key);
  const Vector x = v.as_vector(size);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0)) v[static_cast<std::size_t>(i)].fail(fmt::format("must be a positive number, got {}", x[i]));
  }
  return x;
}

BrysonSpec load_bryson(const io::ConfigNode& loops, const std::string& name, std::size_t nx, std::size_t nu) {
  const io::ConfigNode l = loops.at(name);
  l.check_keys({"max_states", "max_inputs"});
  return {positive_vector(l, "max_states", nx), positive_vector(l, "max_inputs", nu)};
}

}  // namespace

const char* to_string(Channel c) {
  static const char* const names[] = {"phi", "theta", "psi", "x", "y", "z"};
  return names[static_cast<int>(c)];
}

Channel parse_channel(const std::string& name) {
  for (Channel c : kAllChannels)
    if (name == to_string(c)) return c;
  std::vector<std::string> names;
  for (Channel c : kAllChannels) names.emplace_back(to_string(c));
  const auto close = io::closest_match(name, names);
  throw InputError(fmt::format("unknown channel '{}' (expected one of phi, theta, psi, x, y, z){}", name,
                               close ? fmt::format("; did you mean '{}'?", *close) : ""));
}

Hover6dofStudy thesis_study() {
  Hover6dofStudy s;
  const double pi = M_PI;
  s.attitude.max_states.resize(11);
  s.attitude.max_states << 10 / 3.6, 10 / 3.6, pi * 10 / 180, pi * 10 / 180, pi * 360 / 180, pi, pi, pi,
      pi * 10 * 0.1 / 180, pi * 10 * 0.1 / 180, pi * 360 * 0.1 / 180;
  s.attitude.max_inputs = Eigen::Vector3d(2, 10, 1);
  s.altitude.max_states = Eigen::Vector3d(1000, 10 / 3.6, 1 * 0.1);
  s.altitude.max_inputs = Vector::Constant(1, 10.0);
  s.xy.max_states.resize(6);
  s.xy.max_states << 100, 100, pi * 10 / 180, pi * 10 / 180, 1 * 0.01, 1 * 0.01;
  s.xy.max_inputs = Eigen::Vector2d(10, 10);
  s.rotor_limits = {0.0, 750.0};
  s.altitude_redesign = {Eigen::Vector3d(1000, 1.0, 0.2), Vector::Constant(1, 10.0)};
  s.xy_redesign = s.xy;
  s.xy_redesign.max_states[4] = s.xy_redesign.max_states[5] = 0.05;
  s.trajectory_options.circle_climb_rate_m_s = kCircleClimbRate_m_s;
  return s;
}

Hover6dofStudy load_hover_6dof(const io::ConfigNode& root) {
  root.check_keys({"study", "description", "vehicle", "rotors", "loops", "redesign", "simulation", "scenarios",
                   "requirements", "cascade", "trajectories", "validity",
                   "uncertainty"});  // read by `quadlab montecarlo` (montecarlo/uncertainty.h)
  Hover6dofStudy s;

  // Vehicle (Table 4.1, SI).
  const io::ConfigNode v = root.at("vehicle");
  v.check_keys({"mass_kg", "gravity", "arm_length_m", "Ixx_kg_m2", "Iyy_kg_m2", "Izz_kg_m2", "frame", "kinematics"});
  auto& P = s.vehicle;
  P.mass_kg = v.positive_quantity("mass_kg", "kg");
  P.gravity_m_s2 = v.positive_number("gravity", 9.81);
  P.arm_length_m = v.positive_quantity("arm_length_m", "m");
  P.Ixx_kg_m2 = v.positive_quantity("Ixx_kg_m2", "kg_m2");
  P.Iyy_kg_m2 = v.positive_quantity("Iyy_kg_m2", "kg_m2");
  P.Izz_kg_m2 = v.positive_quantity("Izz_kg_m2", "kg_m2");
  v.choice<int>("frame", {{"z-down", 0}}, 0);  // the only frame (NED); anything else is an error
  P.kinematics = v.choice<models::Kinematics>(
      "kinematics", {{"small-angle", models::Kinematics::kSmallAngle}, {"full-euler", models::Kinematics::kFullEuler}},
      models::Kinematics::kSmallAngle);

  // Rotors.
  const io::ConfigNode r = root.at("rotors");
  r.check_keys({"Kf", "Km", "Jr_kg_m2", "gyro_speed_rad_s", "min_speed_rad_s", "max_speed_rad_s",
                "motor_time_constant_s"});
  P.thrust_coeff_N_s2 = r.positive_number("Kf");
  P.moment_coeff_N_m_s2 = r.positive_number("Km");
  P.rotor_inertia_kg_m2 = r.nonnegative_quantity("Jr_kg_m2", "kg_m2", 5e-5);
  P.gyro_rotor_speed_rad_s = r.nonnegative_quantity("gyro_speed_rad_s", "rad_s", 250.0);
  s.rotor_limits.min_rad_s = r.nonnegative_quantity("min_speed_rad_s", "rad_s", 0.0);
  s.rotor_limits.max_rad_s = r.positive_quantity("max_speed_rad_s", "rad_s");
  s.motor_lag.time_constant_s = r.nonnegative_quantity("motor_time_constant_s", "s", 0.0);
  try {
    P.validate("vehicle/rotors: ");
    s.rotor_limits.validate();
  } catch (const InputError& e) {
    r.fail(e.what());
  }
  const double hover = P.hover_rotor_speed_rad_s();
  if (s.rotor_limits.max_rad_s <= hover) {
    r.at("max_speed_rad_s").fail(fmt::format(
        "({} rad/s) must be above the hover rotor speed sqrt(m g / (4 Kf)) = {:.4f} rad/s, or the "
        "vehicle cannot hover", s.rotor_limits.max_rad_s, hover));
  }
  if (s.rotor_limits.min_rad_s >= hover) {
    r.at("min_speed_rad_s").fail(fmt::format("must be below the hover rotor speed {:.4f} rad/s", hover));
  }

  // Loops: Bryson maxima (SI, in the state order of each loop).
  const io::ConfigNode loops = root.at("loops");
  loops.check_keys({"attitude", "altitude", "xy"});
  s.attitude = load_bryson(loops, "attitude", 11, 3);
  s.altitude = load_bryson(loops, "altitude", 3, 1);
  s.xy = load_bryson(loops, "xy", 6, 2);
  s.altitude_redesign = s.altitude;
  s.xy_redesign = s.xy;
  if (const auto rd = root.find("redesign")) {
    rd->check_keys({"altitude", "xy"});
    if (rd->has("altitude")) s.altitude_redesign = load_bryson(*rd, "altitude", 3, 1);
    if (rd->has("xy")) s.xy_redesign = load_bryson(*rd, "xy", 6, 2);
  }

  if (const auto sim = root.find("simulation")) {
    sim->check_keys({"dt_s"});
    s.dt_s = sim->positive_quantity("dt_s", "s", 1e-3);
    if (s.dt_s > 0.01) sim->at("dt_s").fail("must be at most 0.01 s (the attitude loop has a pole near −193 rad/s)");
  }

  if (const auto sc = root.find("scenarios")) {
    sc->check_keys({"channels", "step_duration_s", "ramp_duration_s", "ramp_lag_time_s", "sine_omega_rad_s",
                    "sine_periods", "nonlinear_angle_amplitude_deg", "nonlinear_position_amplitude_m"});
    if (const auto ch = sc->find("channels")) {
      s.channels.clear();
      for (const auto& e : ch->elements()) {
        try {
          s.channels.push_back(parse_channel(e.as_string()));
        } catch (const InputError& err) {
          e.fail(err.what());
        }
      }
      if (s.channels.empty()) ch->fail("must list at least one channel");
    }
    s.step_duration_s = sc->positive_quantity("step_duration_s", "s", s.step_duration_s);
    s.ramp_duration_s = sc->positive_quantity("ramp_duration_s", "s", s.ramp_duration_s);
    s.ramp_lag_time_s = sc->positive_quantity("ramp_lag_time_s", "s", s.ramp_lag_time_s);
    if (s.ramp_lag_time_s > s.ramp_duration_s) sc->at("ramp_lag_time_s").fail("must not exceed ramp_duration_s");
    s.sine_omega_rad_s = sc->positive_number("sine_omega_rad_s", s.sine_omega_rad_s);
    s.sine_periods = sc->positive_number("sine_periods", s.sine_periods);
    if (s.sine_periods < 6) sc->at("sine_periods").fail("must be at least 6 (the fit uses the last 5 periods)");
    s.nonlinear_angle_amplitude_rad = sc->positive_quantity("nonlinear_angle_amplitude_deg", "rad", 0.1);
    s.nonlinear_position_amplitude_m = sc->positive_quantity("nonlinear_position_amplitude_m", "m", 1.0);
  }

  if (const auto rq = root.find("requirements")) {
    std::vector<std::string> keys = {"rise_time_definition"};
    for (Channel c : kAllChannels) keys.emplace_back(to_string(c));
    rq->check_keys(keys);
    s.rise_time_0to100 = rq->choice<bool>("rise_time_definition", {{"10-90", false}, {"0-100", true}}, false);
    for (Channel c : kAllChannels) {
      if (const auto n = rq->find(to_string(c))) {
        n->check_keys({"max_overshoot_percent", "max_rise_time_s"});
        const int i = static_cast<int>(c);
        s.max_overshoot_percent[i] = n->positive_number("max_overshoot_percent", s.max_overshoot_percent[i]);
        s.max_rise_time_s[i] = n->positive_quantity("max_rise_time_s", "s", s.max_rise_time_s[i]);
      }
    }
  }

  if (const auto c = root.find("cascade")) {
    c->check_keys({"bandwidth_ratio"});
    s.cascade_bandwidth_ratio = c->positive_number("bandwidth_ratio", 5.0);
    if (s.cascade_bandwidth_ratio < 1.0) c->at("bandwidth_ratio").fail("must be ≥ 1 (outer loop slower than inner)");
  }

  s.trajectory_options.circle_climb_rate_m_s = kCircleClimbRate_m_s;
  if (const auto t = root.find("trajectories")) {
    t->check_keys({"names", "circle_duration_s", "helix_duration_s", "complex_helix_duration_s",
                   "circle_climb_rate_m_s", "saturate_rotors", "trace_every", "max_tracking_error_m"});
    if (const auto names = t->find("names")) {
      s.trajectories.clear();
      for (const auto& e : names->elements()) {
        try {
          s.trajectories.push_back(sim::parse_trajectory(e.as_string()));
        } catch (const InputError& err) {
          e.fail(err.what());
        }
      }
    }
    s.trajectory_duration_s[0] = t->positive_quantity("circle_duration_s", "s", s.trajectory_duration_s[0]);
    s.trajectory_duration_s[1] = t->positive_quantity("helix_duration_s", "s", s.trajectory_duration_s[1]);
    s.trajectory_duration_s[2] = t->positive_quantity("complex_helix_duration_s", "s", s.trajectory_duration_s[2]);
    s.trajectory_options.circle_climb_rate_m_s = t->number("circle_climb_rate_m_s", kCircleClimbRate_m_s);
    s.max_tracking_error_m = t->positive_quantity("max_tracking_error_m", "m", s.max_tracking_error_m);
    s.saturate_rotors = t->boolean("saturate_rotors", true);
    s.trace_every = t->integer("trace_every", 1, 1000000, 100);
  }

  s.validity_angles_rad = {1, 5, 10, 20, 30, 45, 60};
  for (double& a : s.validity_angles_rad) a *= M_PI / 180.0;
  s.validity_positions_m = {0.1, 0.5, 1, 2, 5, 10};
  if (const auto va = root.find("validity")) {
    va->check_keys({"angles_deg", "positions_m"});
    if (va->has("angles_deg")) {
      const Vector a = positive_vector(*va, "angles_deg", 0);
      s.validity_angles_rad.assign(a.data(), a.data() + a.size());
      for (double& x : s.validity_angles_rad) x *= M_PI / 180.0;
    }
    if (va->has("positions_m")) {
      const Vector p = positive_vector(*va, "positions_m", 0);
      s.validity_positions_m.assign(p.data(), p.data() + p.size());
    }
  }
  return s;
}

}  // namespace quadlab::studies
