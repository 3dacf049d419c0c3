// What `quadlab firmware` and `quadlab pil` read: a design for the firmware and the rig plant that
// closes the loop around it.
//
// Either a rig study file (`study: rig-1dof`): the study is run and its design taken from its
// results ("design": K, K_r — pole placement on the model as published, θ in degrees), with its
// base signal, limits and controller sample time and the as-published model as the plant; or a
// plain file (YAML, docs/firmware.md):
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
#include <string>

#include "quadlab/firmware/design.h"
#include "quadlab/firmware/plant.h"

namespace quadlab::firmware {

struct FirmwareInputs {
  FirmwareDesign design;
  std::shared_ptr<const RigPlant> plant;
};

/// Reads the file. Throws InputError "FILE:LINE:COL: key ..." on any problem (for a study, the
/// study's own errors), NumericalError if the study's design fails.
FirmwareInputs load_inputs(const std::string& path);

}  // namespace quadlab::firmware
