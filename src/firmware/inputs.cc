#include "quadlab/firmware/inputs.h"

#include <numbers>

#include <fmt/format.h>

#include "quadlab/core/error.h"
#include "quadlab/io/config.h"
#include "quadlab/studies/rig_1dof.h"

namespace quadlab::firmware {

namespace {

Eigen::Matrix2d matrix2(const io::Json& j, const std::string& what) {
  const Matrix m = io::matrix_from_json(j, what);
  if (m.rows() != 2 || m.cols() != 2) throw NumericalError("rig study: " + what + " is not 2×2");
  return m;
}

// The rig study's design as the firmware runs it: the study computes the gains (pole placement on
// the model as published, θ in degrees; results.json "design") and we take its actuation limits,
// base signal and controller sample time; the plant is the same as-published model.
FirmwareInputs from_rig_study(const io::ConfigNode& root, const std::string& path) {
  const studies::Rig1DofStudy study = studies::load_rig_1dof(root);
  const studies::StudyOutput out = studies::run_rig_1dof_study(study);
  const io::Json& R = out.results;
  if (!R.contains("design") || !R.contains("model")) {
    throw NumericalError(path + ": the rig study produced no design");
  }
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  const Eigen::Matrix2d K_deg = matrix2(R["design"]["K"], "design.K");
  const Matrix kr_deg = io::matrix_from_json(R["design"]["K_r"], "design.K_r");
  if (kr_deg.size() != 2) throw NumericalError(path + ": design.K_r is not 2×1");
  FirmwareInputs in;
  FirmwareDesign& d = in.design;
  d.origin = path + " (rig-1dof study: pole placement on the model as published)";
  d.sample_time_s = study.controller_sample_time_s;
  d.K = K_deg * kDegPerRad;  // µs/° → µs/rad
  d.k_ref = Eigen::Vector2d(kr_deg(0), kr_deg(1)) * kDegPerRad;
  d.base_us = Eigen::Vector2d::Constant(study.base_signal_us);
  d.min_us = study.min_signal_us;
  d.max_us = study.max_signal_us;
  try {
    plan_timing(d);
  } catch (const InputError& e) {
    throw with_context(e, path);
  }
  const Eigen::Matrix2d A = matrix2(R["model"]["as_published"]["A"], "model.as_published.A");
  const Eigen::Matrix2d B = matrix2(R["model"]["as_published"]["B"], "model.as_published.B");
  in.plant = std::make_shared<LinearRigPlant>(A, B * (std::numbers::pi / 180.0), d.base_us, 0.0);
  return in;
}

}  // namespace

FirmwareInputs load_inputs(const std::string& path) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
  if (root.has("study")) {
    const std::string kind = root.string("study");
    if (kind != "rig-1dof") {
      root.at("study").fail(fmt::format("the firmware is for the rig-1dof study, not '{}'", kind));
    }
    return from_rig_study(root, path);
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
