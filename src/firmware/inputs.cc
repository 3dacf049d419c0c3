#include "quadlab/firmware/inputs.h"

#include <numbers>

#include <fmt/format.h>

#include "quadlab/core/error.h"
#include "quadlab/io/config.h"

namespace quadlab::firmware {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

const io::Json& member(const io::Json& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) {
    throw NumericalError("rig study results: no '" + path + key + "'");
  }
  return j[key];
}

Matrix sized(const io::Json& j, const std::string& what, Eigen::Index rows, Eigen::Index cols) {
  Matrix m;
  try {
    m = io::matrix_from_json(j, what);
  } catch (const InputError& e) {
    throw NumericalError(std::string("rig study results: ") + e.what());
  }
  if (m.rows() != rows || m.cols() != cols) {
    throw NumericalError(fmt::format("rig study results: {} is {}×{}, expected {}×{}", what,
                                     m.rows(), m.cols(), rows, cols));
  }
  return m;
}

double number(const io::Json& j, const std::string& what) {
  if (!j.is_number()) throw NumericalError("rig study results: " + what + " is not a number");
  return j.get<double>();
}

}  // namespace

void take_from_rig_results(const io::Json& R, RigStudyLaw law, RigStudyDesign& d) {
  const io::Json& design = member(R, "design", "");
  d.k_int_deg.setZero();
  switch (law) {
    case RigStudyLaw::kPolePlacement: {
      d.K_deg = sized(member(design, "K", "design."), "design.K", 2, 2);
      d.k_ref_deg = sized(member(design, "K_r", "design."), "design.K_r", 2, 1);
      break;
    }
    case RigStudyLaw::kPolePlacementPhysical: {
      const io::Json& g = member(design, "physical_plant_gain", "design.");
      d.K_deg = sized(member(g, "K", "design.physical_plant_gain."), "design.physical_plant_gain.K", 2, 2);
      d.k_ref_deg = sized(member(g, "K_r", "design.physical_plant_gain."),
                          "design.physical_plant_gain.K_r", 2, 1);
      break;
    }
    case RigStudyLaw::kLqi: {
      const io::Json& rows = member(R, "comparison", "");
      const io::Json* row = nullptr;
      for (const auto& r : rows) {
        if (r.is_object() && r.value("name", "") == "lqi") row = &r;
      }
      if (!row) throw NumericalError("rig study results: no 'lqi' row in 'comparison'");
      const Matrix K = sized(member(*row, "K", "comparison[lqi]."), "comparison[lqi].K", 2, 3);
      // The study's law (sim::IntegralStateFeedbackLaw): δ = base − K_x·x − K_i·z + K_x(:,1)·r.
      d.K_deg = K.leftCols(2);
      d.k_int_deg = K.col(2);
      d.k_ref_deg = K.col(0);
      break;
    }
  }
  d.rig.inertia_kg_m2 = number(member(member(R, "inertia", ""), "Jx", "inertia."), "inertia.Jx");
  const io::Json& motors = member(member(R, "identification", ""), "motors", "identification.");
  if (!motors.is_array() || motors.size() != 2) {
    throw NumericalError("rig study results: identification.motors must hold motor4 and motor2");
  }
  for (const auto& m : motors) {
    const std::string name = m.value("name", "");
    models::ThrustLine line{number(member(m, "slope", "identification.motors[]."), name + ".slope"),
                            number(member(m, "intercept", "identification.motors[]."), name + ".intercept")};
    if (name == "motor4") {
      d.rig.motor4 = line;
    } else if (name == "motor2") {
      d.rig.motor2 = line;
    } else {
      throw NumericalError("rig study results: unknown motor '" + name + "'");
    }
  }
  const io::Json& pub = member(member(R, "model", ""), "as_published", "model.");
  d.A_as_published = sized(member(pub, "A", "model.as_published."), "model.as_published.A", 2, 2);
  d.B_as_published = sized(member(pub, "B", "model.as_published."), "model.as_published.B", 2, 2);
}

FirmwareInputs inputs_from_rig_study(const RigStudyDesign& s, RigStudyPlant plant) {
  FirmwareInputs in;
  FirmwareDesign& d = in.design;
  d.origin = s.origin;
  d.sample_time_s = s.sample_time_s;
  d.K = s.K_deg * kDegPerRad;  // µs/° → µs/rad (the rate column: µs/(°/s) → µs/(rad/s))
  d.k_ref = s.k_ref_deg * kDegPerRad;
  d.k_int = s.k_int_deg * kDegPerRad;
  d.base_us = Eigen::Vector2d::Constant(s.base_signal_us);
  d.min_us = s.min_signal_us;
  d.max_us = s.max_signal_us;
  try {
    plan_timing(d);
  } catch (const InputError& e) {
    throw with_context(e, s.origin);
  }
  if (plant == RigStudyPlant::kNonlinear) {
    models::RigPlantOptions o = s.plant_options;
    o.base_signal_us = s.base_signal_us;
    in.plant = std::make_shared<NonlinearRigPlant>(s.rig, o);
  } else {
    if (!s.A_as_published || !s.B_as_published) {
      throw InputError(s.origin + ": the as-published linear model is not available");
    }
    in.plant = std::make_shared<LinearRigPlant>(*s.A_as_published,
                                                *s.B_as_published * (std::numbers::pi / 180.0),
                                                d.base_us, 0.0);
  }
  return in;
}

FirmwareInputs load_inputs(const std::string& path) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
  if (root.has("study")) {
    root.at("study").fail(
        "this is a study file: its design is read by the study (the `firmware` and `pil` "
        "commands do that), not by firmware::load_inputs");
  }
  root.check_keys({"design", "plant"});
  FirmwareInputs in;
  in.design = design_from_config(root.at("design"));
  const io::ConfigNode p = root.at("plant");
  p.check_keys({"A", "B", "angle_unit", "base_signal_us", "disturbance_s2"});
  // θ in degrees: ẋ = A·x + B·u has the same A, and B, d scale by π/180 to radians.
  const double to_rad =
      p.choice<double>("angle_unit", {{"rad", 1.0}, {"deg", std::numbers::pi / 180.0}});
  const Eigen::Matrix2d A = p.matrix("A", 2, 2);
  const Eigen::Matrix2d B = p.matrix("B", 2, 2) * to_rad;
  const Eigen::Vector2d u0 = p.vector("base_signal_us", 2);
  const double d = p.number("disturbance_s2", 0.0) * to_rad;
  in.plant = std::make_shared<LinearRigPlant>(A, B, u0, d);
  return in;
}

}  // namespace quadlab::firmware
