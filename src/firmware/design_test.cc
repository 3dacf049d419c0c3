// Firmware design checks, timer plan, generated gains header and the host SIL.
#include "quadlab/firmware/design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/firmware/generator.h"
#include "quadlab/firmware/inputs.h"
#include "quadlab/firmware/sil.h"

namespace {

using namespace quadlab;
using namespace quadlab::firmware;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

FirmwareDesign thesis() {
  FirmwareDesign d;
  d.K << 1.796473 * kDegPerRad, 0.183891 * kDegPerRad, -2.084943 * kDegPerRad, -0.213420 * kDegPerRad;
  d.k_ref << 1.796473 * kDegPerRad, -2.084943 * kDegPerRad;
  return d;
}

TEST(FirmwareDesign, TimerPlanOfTheThesisLoop) {
  const TimingPlan p = plan_timing(thesis());
  EXPECT_EQ(p.sample_ticks, 20000);  // 10 ms / 0.5 µs
  EXPECT_EQ(p.frame_ticks, 2);       // 50 Hz ESC frames
  EXPECT_EQ(p.pulse_offset_ticks, 20000 - 2 * 2800 - 200);
  EXPECT_EQ(p.arm_ticks, 500);
  EXPECT_EQ(p.arm_pulse_ticks, 2000);
}

TEST(FirmwareDesign, ParamsArePerDegreeFloats) {
  const auto p = controller_params(thesis());
  EXPECT_FLOAT_EQ(p.k_angle_us_per_deg[0], 1.796473f);
  EXPECT_FLOAT_EQ(p.k_rate_us_per_deg_s[1], -0.213420f);
  EXPECT_EQ(p.schedule.count, 8);
  EXPECT_FLOAT_EQ(p.schedule.segments[1].value_deg, 25.0f);
  EXPECT_EQ(p.ticks_per_us, 2.0f);
}

TEST(FirmwareDesign, BadInputsAreInputErrors) {
  auto d = thesis();
  d.base_us << 1400, 1300;  // base at the upper limit
  EXPECT_THROW(plan_timing(d), InputError);
  d = thesis();
  d.k_ref.setZero();  // at r = 25° the equilibrium output is base − K·r: 1300 − 52 fine, …
  d.K(0, 0) *= 3.0;   // … but 3·K11·25° = 135 µs pushes motor 4 below 1200 µs
  try {
    plan_timing(d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("saturate at the base signal"), std::string::npos) << e.what();
  }
  d = thesis();
  d.sample_time_s = 0.004;  // two sequential 1.4 ms pulses + 0.1 ms (2.9 ms) fit in 4 ms, not in 2 ms
  EXPECT_NO_THROW(plan_timing(d));
  d.sample_time_s = 0.002;
  EXPECT_THROW(plan_timing(d), InputError);
  d.sample_time_s = 0.04;  // beyond Timer1's 32.77 ms
  EXPECT_THROW(plan_timing(d), InputError);
  d.sample_time_s = 0.0100001;  // not whole 0.5 µs ticks
  EXPECT_THROW(plan_timing(d), InputError);
  d = thesis();
  d.K(1, 1) = std::nan("");
  EXPECT_THROW(plan_timing(d), InputError);
  d = thesis();
  d.schedule = {{5.0, 0.0}, {4.0, 0.1}};
  EXPECT_THROW(plan_timing(d), InputError);
}

TEST(Generator, GainsHeaderHoldsTheDesignsFloats) {
  const std::string h = gains_header(thesis());
  EXPECT_NE(h.find("const uint16_t kSampleTicks = 20000;"), std::string::npos);
  EXPECT_NE(h.find("{1.79647303f, -2.08494306f},  // k_angle_us_per_deg"), std::string::npos) << h;
  EXPECT_NE(h.find("{8, {{7.0f, 0.0f}, {15.0f, 25.0f}"), std::string::npos) << h;
  // Every float literal reads back as the float the law uses.
  EXPECT_EQ(std::strtof("1.79647303", nullptr), 1.796473f);
  const auto files = generate_sketch(thesis());
  bool ino = false, law = false;
  for (const auto& f : files) {
    ino |= f.path == "quadlab_rig.ino" && f.content.find("void loop()") != std::string::npos;
    law |= f.path == "src/quadlab_embedded/control_law.h";
  }
  EXPECT_TRUE(ino);
  EXPECT_TRUE(law);
}

TEST(Sil, FloatLawTracksTheDoubleReferenceOverTheSchedule) {
  const auto in = load_inputs(std::string(QUADLAB_SOURCE_DIR) + "/firmware/examples/thesis_design.yaml");
  SilOptions o;
  o.duration_s = 60.0;
  const auto f = simulate_sil(in.design, *in.plant, o);
  o.precision = LawPrecision::kDoubleReference;
  const auto d = simulate_sil(in.design, *in.plant, o);
  ASSERT_EQ(f.size(), 6001u);
  // float32 vs double: the pulses are quantized to 0.5 µs ticks, so float rounding changes the
  // plant input only when it moves a tick boundary; the angle difference stays far below 0.2°.
  EXPECT_LT(rms_difference(f.angle_deg, d.angle_deg), 0.05);
  // Tracks the 25° steps: the angle reaches the reference within 2 % before each step ends.
  for (double t_end : {15.0, 30.0, 45.0, 60.0}) {
    const auto k = static_cast<std::size_t>(std::lround(t_end / 0.01));
    EXPECT_NEAR(f.angle_deg[k], 25.0, 0.5) << t_end;
  }
  const auto m = step_metrics(f.time_s, f.angle_deg, 7.0, 15.0, 0.0, 25.0);
  EXPECT_LT(m.overshoot_percent, 3.0);
  EXPECT_LT(m.settling_time_s, 0.5);
}

}  // namespace

namespace {

// A study file is read by the study; firmware::load_inputs takes plain design files only (the CLI
// passes a study's design in: rig_study_test.cc).
TEST(FirmwareInputs, AStudyFileIsNotADesignFile) {
  try {
    quadlab::firmware::load_inputs(std::string(QUADLAB_SOURCE_DIR) + "/examples/rig-1dof/study.yaml");
    FAIL() << "expected InputError";
  } catch (const quadlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("study"), std::string::npos) << e.what();
  }
}

}  // namespace
