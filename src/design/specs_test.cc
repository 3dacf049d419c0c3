#include "quadlab/design/specs.h"

#include <gtest/gtest.h>

#include "quadlab/core/error.h"
#include "test_helpers.h"

namespace quadlab::design {
namespace {

using testing::expect_printed;

TEST(Specs, RigThesisValues) {
  // Thesis 000: Ts = 0.3 s, Mp = 1 % → ζ 0.8260851, ωn 16.140388, poles −13.333333 ± 9.095842j.
  const auto r = poles_from_specs(0.3, 1.0);
  expect_printed(r.zeta, "0.8260851", "zeta");
  expect_printed(r.wn_rad_s, "16.140388", "wn");
  expect_printed(r.poles(0).real(), "-13.333333", "re");
  expect_printed(r.poles(0).imag(), "9.095842", "im");
  EXPECT_EQ(r.poles(1), std::conj(r.poles(0)));
  // The closed loop is exactly this second-order system; SPEC.md's step settling time (2 %) is
  // 0.246086 s — far from the 0.3 s the 4/(ζωn) rule promises.
  expect_printed(r.exact_settling_time_s, "0.246086", "exact settling time");
  // SPEC.md's peak time was read off a sampled step response; π/ω_d is exact: 5e-6 s apart.
  EXPECT_NEAR(r.peak_time_s, 0.345390, 5e-6);
}

TEST(Specs, ExactSettlingTimeIsWhereTheResponseLastLeavesTheBand) {
  // Check against a dense evaluation of the analytic step response (ζ = 0.3, ωn = 2).
  const double z = 0.3, wn = 2.0;
  const double ts = exact_settling_time(z, wn, 0.02);
  const double wd = wn * std::sqrt(1 - z * z);
  const auto y = [&](double t) {
    return 1 - std::exp(-z * wn * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
  };
  double last = 0;
  for (double t = 0; t < 40; t += 1e-5)
    if (std::abs(y(t) - 1) > 0.02) last = t;
  EXPECT_NEAR(ts, last, 2e-5);
  EXPECT_NEAR(std::abs(y(ts) - 1), 0.02, 1e-12);
  // Critically damped (0 % overshoot): ζ = 1, monotone.
  const auto c = poles_from_specs(1.0, 0.0);
  EXPECT_DOUBLE_EQ(c.zeta, 1.0);
  EXPECT_NEAR((1 + c.wn_rad_s * c.exact_settling_time_s) * std::exp(-c.wn_rad_s * c.exact_settling_time_s),
              0.02, 1e-12);
}

TEST(Specs, HigherOrderAddsDistinctFastRealPoles) {
  SpecsOptions o;
  o.order = 4;
  const auto r = poles_from_specs(0.3, 1.0, o);
  ASSERT_EQ(r.poles.size(), 4);
  EXPECT_NEAR(r.poles(2).real(), -5 * 13.333333333, 1e-6);
  EXPECT_NEAR(r.poles(3).real(), -5.5 * 13.333333333, 1e-6);
  EXPECT_EQ(r.poles(2).imag(), 0.0);
}

TEST(Specs, RejectsBadSpecs) {
  EXPECT_THROW(poles_from_specs(0.0, 1.0), InputError);
  EXPECT_THROW(poles_from_specs(-1.0, 1.0), InputError);
  EXPECT_THROW(poles_from_specs(1.0, 100.0), InputError);
  EXPECT_THROW(poles_from_specs(1.0, -1.0), InputError);
  SpecsOptions o;
  o.band = 1.5;
  EXPECT_THROW(poles_from_specs(1.0, 5.0, o), InputError);
  o = {};
  o.order = 1;
  EXPECT_THROW(poles_from_specs(1.0, 5.0, o), InputError);
}

}  // namespace
}  // namespace quadlab::design
