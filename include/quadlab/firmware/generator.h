// The sketch generator behind `quadlab firmware`: a complete Arduino sketch for the rig from a
// FirmwareDesign — the .ino, the ESC/Timer1 header and the embedded control law are copied
// verbatim, and quadlab_gains.h holds every number of the design, written here (never typed in).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "quadlab/firmware/design.h"

namespace quadlab::firmware {

/// One file of the generated Arduino sketch.
struct SketchFile {
  std::string path;     ///< relative to the sketch folder
  std::string content;  ///< the file's text
};

/// quadlab_gains.h for a design: namespace quadlab_gen with kSampleTicks, kFrameTicks,
/// kPulseOffsetTicks, kArmTicks, kArmPulseTicks, kSerialBaud and kParams (the
/// embedded::ControllerParams of controller_params(design), floats printed to round-trip).
/// Throws InputError from plan_timing.
std::string gains_header(const FirmwareDesign& design);

/// All files of the sketch: quadlab_rig.ino, esc_timer1.h, quadlab_gains.h and
/// src/quadlab_embedded/*.h. Throws InputError from plan_timing.
std::vector<SketchFile> generate_sketch(const FirmwareDesign& design);

/// Writes the files under `dir` (created if needed) with io::write_file_atomic.
/// Throws InputError if the directory cannot be created.
void write_sketch(const std::vector<SketchFile>& files, const std::filesystem::path& dir);

}  // namespace quadlab::firmware
