// CI check of the firmware on the simulated ATmega328P: the ELF built by the ctest fixture
// `firmware_build` (firmware/test/short_design.yaml → build/<preset>/firmware_test) runs a few
// simulated seconds processor-in-the-loop.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pil_report.h"
#include "quadlab/core/error.h"
#include "quadlab/firmware/inputs.h"
#include "simavr_pil.h"

namespace {

using namespace quadlab;

const std::string kDesign = std::string(QUADLAB_SOURCE_DIR) + "/firmware/test/short_design.yaml";
const std::string kElf = std::string(QUADLAB_FIRMWARE_TEST_DIR) + "/build/quadlab_rig.elf";

struct Run {
  firmware::FirmwareInputs in;
  pil::PilResult result;
  pil::PilReport report;
};

// One 3.5 s run shared by the tests (about 5 s of host time).
const Run& short_run() {
  static const Run run = [] {
    Run r{firmware::load_inputs(kDesign), {}, {}};
    pil::PilOptions o;
    o.duration_s = 3.5;
    r.result = pil::run_pil(kElf, r.in.design, *r.in.plant, o);
    r.report = pil::evaluate(r.result, r.in.design, *r.in.plant);
    return r;
  }();
  return run;
}

TEST(Pil, SerialLogHasTheFirmwareFormat) {
  const auto& r = short_run();
  const auto& log = r.result.response;
  ASSERT_GE(log.size(), 340u);  // 3.5 s at 10 ms
  for (std::size_t i = 0; i < log.size(); ++i) {
    ASSERT_NEAR(log.time_s[i], 0.01 * static_cast<double>(i), 1e-9) << i;  // printed with 3 decimals
    const double r_expected = log.time_s[i] <= 0.5 + 1e-9 ? 0.0 : (log.time_s[i] <= 3.0 + 1e-9 ? 25.0 : 0.0);
    ASSERT_EQ(log.reference_deg[i], r_expected) << i;
    ASSERT_GE(log.pwm4_us[i], 1200.0);
    ASSERT_LE(log.pwm4_us[i], 1400.0);
    ASSERT_GE(log.pwm2_us[i], 1200.0);
    ASSERT_LE(log.pwm2_us[i], 1400.0);
  }
  // Every line is "t\tr\tPWM_4\tPWM_2\trate\tangle\r\n".
  EXPECT_EQ(r.result.serial_log.substr(0, 40).find("0.000\t0.00\t1300.00\t1300.00\t0.00\t0.00\r\n"), 0u);
}

TEST(Pil, StepResponseIsTheDesignsAndMatchesTheHostSimulation) {
  const auto& rep = short_run().report;
  ASSERT_TRUE(rep.stepinfo.has_value());
  // Design: Ts = 0.3 s, Mp = 1 % continuous (rise 0.159 s, settling 0.246 s, SPEC.md); the 10 ms
  // sampled loop with the complementary filter and the 50 Hz ESC frames stays close to it.
  EXPECT_LT(rep.stepinfo->overshoot_percent, 3.0);
  EXPECT_GT(rep.stepinfo->rise_time_s, 0.10);
  EXPECT_LT(rep.stepinfo->rise_time_s, 0.20);
  EXPECT_LT(rep.stepinfo->settling_time_s, 0.5);
  // PIL vs host float SIL over the run (issue: ≤ 0.2° over the schedule without sensor noise).
  EXPECT_LT(rep.rms_vs_sil_deg, 0.2);
  // ... and the float SIL vs the double reference law.
  EXPECT_LT(rep.rms_sil_vs_double_deg, 0.2);
}

TEST(Pil, TimingAndBudgets) {
  const auto& r = short_run();
  const auto& rep = r.report;
  EXPECT_NEAR(rep.loop_period_s, 0.01, 1e-6);
  EXPECT_LT(rep.loop_jitter_s, 20e-6);
  // Cycle budget of the control step: the target, ≤ 4000 cycles (250 µs at 16 MHz), for
  // every step, not only on average. Measured on this scenario (general two-row law: this
  // design's six-decimal gains are not proportional to 1e-6) 3490 mean / 3870 max with the table
  // arctangent (docs/PERFORMANCE.md; 5025 / 5483 before). simavr counts cycles
  // deterministically, so the margin is the code's, not the machine's.
  EXPECT_LE(rep.cycles_per_step_mean, 4000.0);
  EXPECT_LE(rep.cycles_per_step_max, 4000.0);
  EXPECT_LE(rep.flash_bytes, 16u * 1024u);
  EXPECT_LE(rep.ram_bytes, 1024u);
  // The ESC widths the modelled ESC measured are the law's 0.5 µs ticks inside the limits.
  ASSERT_FALSE(r.result.pulse4_us.empty());
  for (double w : r.result.pulse4_us) {
    ASSERT_GE(w, 1200.0);
    ASSERT_LE(w, 1400.0);
    ASSERT_EQ(std::fmod(w * 2.0, 1.0), 0.0);
  }
  // 50 Hz frames: about half as many pulses as steps.
  EXPECT_NEAR(static_cast<double>(r.result.pulse2_us.size()), 0.5 * static_cast<double>(rep.steps), 2.0);
}

TEST(Pil, MissingOrInvalidElfIsAnInputError) {
  const auto in = firmware::load_inputs(kDesign);
  EXPECT_THROW(pil::run_pil("/nonexistent/quadlab_rig.elf", in.design, *in.plant), InputError);
  EXPECT_THROW(pil::run_pil(kDesign, in.design, *in.plant), InputError);  // a YAML file, not an ELF
}

TEST(Pil, PeriodNotMetIsAnInputError) {
  const auto in = firmware::load_inputs(kDesign);
  pil::PilResult run = short_run().result;
  run.busy_cycles.push_back(170000);  // 10.6 ms of work in a 10 ms period
  try {
    pil::evaluate(run, in.design, *in.plant);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample time not met"), std::string::npos) << e.what();
  }
  run.busy_cycles.back() = 120000;  // 7.5 ms: past the ESC pulse start at 7.1 ms
  EXPECT_THROW(pil::evaluate(run, in.design, *in.plant), InputError);
}

TEST(Pil, ParseLogRejectsMalformedLines) {
  EXPECT_EQ(pil::parse_log("0.000\t0.00\t1300.00\t1300.00\t0.00\t0.00\r\n").size(), 1u);
  EXPECT_THROW(pil::parse_log("0.000\t0.00\t1300.00\t1300.00\t0.00\r\n"), InputError);
  EXPECT_THROW(pil::parse_log("0.000\t0.00\tabc\t1300.00\t0.00\t0.00\n"), InputError);
  EXPECT_THROW(pil::parse_log("0\t0\t0\t0\t0\t0\t0\n"), InputError);
}

}  // namespace
