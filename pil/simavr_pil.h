// Processor-in-the-loop: the rig firmware's ELF running on a simulated ATmega328P (libsimavr),
// with an MPU6050 on its I2C bus fed by the rig plant, the ESC pulses on D3/D5 measured with the
// simulator's cycle counter and fed back into the plant, the serial log captured.
//
// Measurements (all from avr->cycle, 16 MHz):
//   * control step: cycles while D8 is high (the firmware raises it around its control step:
//     filter, schedule, law, saturation — not the I2C transfer or the log);
//   * busy time: cycles while D9 is high (sensor read + step + log of one period);
//   * loop period and jitter: intervals between D9 rising edges;
//   * ESC widths: D3/D5 high time, taken by the modelled ESC at the falling edge and rounded to
//     the firmware's 0.5 µs timer tick (an ESC measures the width with its own timer).
// The MPU6050 model answers at 0x68: writes set the register pointer (0x6B PWR_MGMT_1 is
// accepted), reads return 0x3B…0x48 from a snapshot of the plant's state, taken when the pointer
// is set and the last snapshot is at least 1 ms old (the sensor's 1 kHz sample rate).
// The plant is held at rest during arming and released at the first control step (t = 0: the
// first rising edge of D9), with both ESCs at the base signal until their first pulse.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "quadlab/firmware/design.h"
#include "quadlab/firmware/plant.h"
#include "quadlab/firmware/sil.h"

namespace quadlab::pil {

struct PilOptions {
  double duration_s = 60.0;   ///< simulated time after arming [s]
  double max_step_s = 5e-4;   ///< plant RK4 substep [s]
};

struct PilResult {
  firmware::LoopResponse response;     ///< parsed serial log + the plant's angle at each sample
  std::string serial_log;              ///< the bytes the firmware sent
  std::vector<std::uint64_t> step_cycles;  ///< D8 high time per step [cycles]
  std::vector<std::uint64_t> busy_cycles;  ///< D9 high time per period [cycles]
  std::vector<double> period_s;        ///< D9 rise-to-rise intervals [s]
  std::vector<double> pulse4_us, pulse2_us;  ///< measured ESC widths after release [µs]
  double sensor_delay_s = 0.0;         ///< mean time from D9 rise to the accelerometer snapshot
  std::uint64_t flash_bytes = 0;       ///< .text + .data of the ELF
  std::uint64_t ram_bytes = 0;         ///< .data + .bss of the ELF (static RAM, without stack)
  std::uint64_t cycles_run = 0;
  double wall_time_s = 0.0;
};

/// Runs the ELF for arm_time + duration. Throws InputError if the ELF is missing or unreadable,
/// or if the firmware never starts a control step or prints no parsable log.
PilResult run_pil(const std::string& elf_path, const firmware::FirmwareDesign& design,
                  const firmware::RigPlant& plant, const PilOptions& options = {});

/// Parses the firmware's serial log ("t\tr\tPWM_4\tPWM_2\trate\tangle" lines). Throws InputError
/// "serial log line N: ..." on a malformed line.
firmware::LoopResponse parse_log(const std::string& log);

}  // namespace quadlab::pil
