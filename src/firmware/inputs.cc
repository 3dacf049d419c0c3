#include "quadlab/firmware/inputs.h"

#include <numbers>

#include "quadlab/io/config.h"

namespace quadlab::firmware {

FirmwareInputs load_inputs(const std::string& path) {
  const io::ConfigNode root = io::ConfigNode::load_file(path);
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
