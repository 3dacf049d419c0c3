// What `quadlab firmware` and `quadlab pil` read: a design for the firmware and the rig plant that
// closes the loop around it.
//
// The firmware module depends on the design and model modules only, never on the studies: a rig
// study hands its design over as a RigStudyDesign (the CLI fills one from the study's typed
// settings and its results.json; studies may use the firmware, not the other way round), and
// inputs_from_rig_study turns it into FirmwareInputs with the nonlinear rig model as the plant.
//
// A plain design file (YAML, docs/firmware.md) has
//   design: {...}   the FirmwareDesign fields (design_from_config, design.h)
//   plant:          the linear rig model ẋ = A·x + B·(u − u0) + [0; d]
//     A: [[0, 1], [0, 0]]
//     B: [[0, 0], [61.78827, -71.70997]]   # angular acceleration per µs of each ESC
//     angle_unit: deg                      # deg: A, B, d read with θ in degrees (thesis as
//                                          # published); rad: SI
//     base_signal_us: [1300, 1300]         # u0
//     disturbance_s2: 0                    # d, in angle_unit/s² (optional)
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "quadlab/firmware/design.h"
#include "quadlab/firmware/plant.h"
#include "quadlab/io/json.h"
#include "quadlab/models/rig_1dof.h"

namespace quadlab::firmware {

/// A design and the plant the loop is closed through.
struct FirmwareInputs {
  FirmwareDesign design;                  ///< what the firmware runs
  std::shared_ptr<const RigPlant> plant;  ///< what SIL and PIL close the loop through
};

/// Reads a plain design file (design + linear plant, see above). Throws InputError
/// "FILE:LINE:COL: key ..." on any problem; a file with a `study:` key is an InputError too (a
/// study is read by its own loader, and the CLI passes its design in: inputs_from_rig_study).
FirmwareInputs load_inputs(const std::string& path);

/// Which of a rig study's laws the firmware runs.
enum class RigStudyLaw {
  kPolePlacement,          ///< results "design": K, K_r (the thesis's design, as-published model)
  kPolePlacementPhysical,  ///< results "design.physical_plant_gain": the same poles, physical plant
  kLqi,                    ///< results "comparison" row "lqi": K = [K_x K_i], k_r = K_x(:, 1)
};

/// Which plant SIL and PIL use for a rig study.
enum class RigStudyPlant {
  kNonlinear,          ///< models/rig_1dof.h with the study's effects (thrust curves, lag, friction)
  kLinearAsPublished,  ///< eq. 3.8 as published (results "model.as_published", θ in degrees)
};

/// What a rig study hands the firmware. Gains in the firmware's units (θ in degrees):
///   δ = base − K·[θ; ω] − k_int·z + k_ref·r,   z = ∫(r − θ)dt.
struct RigStudyDesign {
  std::string origin;                                   ///< for the generated header
  double sample_time_s = 0.01;                          ///< controller Ts [s]
  double base_signal_us = 1300.0;                       ///< both motors [µs]
  double min_signal_us = 1200.0;                        ///< saturation [µs]
  double max_signal_us = 1400.0;                        ///< saturation [µs]
  Eigen::Matrix2d K_deg = Eigen::Matrix2d::Zero();      ///< [µs/°, µs/(°/s)]
  Eigen::Vector2d k_ref_deg = Eigen::Vector2d::Zero();  ///< [µs/°]
  Eigen::Vector2d k_int_deg = Eigen::Vector2d::Zero();  ///< [µs/(°·s)], enters as −k_int·z
  models::Rig1DofParameters rig;                        ///< identified rig (SI)
  models::RigPlantOptions plant_options;                ///< effects as the study configures them
  std::optional<Eigen::Matrix2d> A_as_published;        ///< for kLinearAsPublished
  std::optional<Eigen::Matrix2d> B_as_published;        ///< [°/s² per µs]
};

/// Fills `d.K_deg`, `d.k_ref_deg`, `d.k_int_deg` from a rig study's results.json (the fields named
/// in RigStudyLaw), `d.rig`'s inertia and thrust lines from "inertia" and "identification", and
/// the as-published A, B from "model". `d.rig.arm_length_m` must be set by the caller (the study
/// file has it). Throws NumericalError if a field is missing or has the wrong size.
void take_from_rig_results(const io::Json& results, RigStudyLaw law, RigStudyDesign& d);

/// The firmware design (the thesis's 60 s schedule, 5 s arming) and the plant of `d`. Throws
/// InputError as plan_timing (the message names `d.origin`) or the plant's constructor.
FirmwareInputs inputs_from_rig_study(const RigStudyDesign& d,
                                     RigStudyPlant plant = RigStudyPlant::kNonlinear);

}  // namespace quadlab::firmware
