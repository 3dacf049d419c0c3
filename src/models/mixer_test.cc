#include "quadlab/models/mixer.h"

#include <gtest/gtest.h>

#include "quadlab/core/error.h"
#include "quadlab/models/motor.h"

namespace quadlab::models {
namespace {

TEST(Mixer, MatchesEquation3_3) {
  const QuadrotorParams P;
  const Mixer mixer(P);
  const RotorSpeeds w(400, 410, 420, 430);
  const Input6 u = mixer.mix(w);
  const double kf = P.thrust_coeff_N_s2, l = P.arm_length_m, km = P.moment_coeff_N_m_s2;
  const auto sq = [](double v) { return v * v; };
  EXPECT_NEAR(u[kU1], kf * (sq(400) + sq(410) + sq(420) + sq(430)), 1e-12);
  EXPECT_NEAR(u[kU2], kf * l * (sq(430) - sq(410)), 1e-14);
  EXPECT_NEAR(u[kU3], kf * l * (sq(400) - sq(420)), 1e-14);
  EXPECT_NEAR(u[kU4], km * (sq(400) - sq(410) + sq(420) - sq(430)), 1e-15);
}

TEST(Mixer, MixOfAllocationIsIdentity) {
  const QuadrotorParams P;
  const Mixer mixer(P);
  // M·M⁻¹ = I to rounding (entries of M are 1e-7..1e-5, of M⁻¹ up to 1e6).
  EXPECT_LT((mixer.matrix() * mixer.inverse() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  const Input6 u(P.hover_thrust_N() * 1.1, 0.05, -0.03, 0.002);
  const Allocation a = mixer.allocate(u, {});
  EXPECT_FALSE(a.saturated);
  EXPECT_LT((a.achieved - u).cwiseAbs().maxCoeff(), 1e-12);
  // And allocation∘mix = identity on rotor speeds.
  const RotorSpeeds w(380, 455, 401, 430);
  const Allocation b = mixer.allocate(mixer.mix(w), {});
  EXPECT_LT((b.rotor_speeds_rad_s - w).cwiseAbs().maxCoeff(), 1e-9);
  // Hover: four equal rotors at the hover speed.
  const Allocation h = mixer.allocate(Input6(P.hover_thrust_N(), 0, 0, 0), {});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(h.rotor_speeds_rad_s[i], P.hover_rotor_speed_rad_s(), 1e-9);
}

TEST(Mixer, SaturationClipsRotorSpeeds) {
  const QuadrotorParams P;
  const Mixer mixer(P);
  const RotorLimits limits{100.0, 450.0};
  // A large roll moment asks rotor 4 for more than 450 rad/s and rotor 2 for less.
  const Allocation a = mixer.allocate(Input6(P.hover_thrust_N(), 2.0, 0, 0), limits);
  EXPECT_TRUE(a.saturated);
  EXPECT_DOUBLE_EQ(a.rotor_speeds_rad_s[3], 450.0);
  EXPECT_LT(a.achieved[kU2], 2.0);
  // A negative thrust request: rotors at the lower limit.
  const Allocation b = mixer.allocate(Input6(-1.0, 0, 0, 0), limits);
  EXPECT_TRUE(b.saturated);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(b.rotor_speeds_rad_s[i], 100.0);
  EXPECT_THROW((RotorLimits{500.0, 400.0}.validate()), InputError);
  EXPECT_THROW((RotorLimits{-1.0, 400.0}.validate()), InputError);
  EXPECT_NO_THROW((RotorLimits{0.0, 800.0}.validate()));
}

TEST(MotorLag, FirstOrderResponse) {
  const MotorLag lag{0.02};
  EXPECT_TRUE(lag.enabled());
  const RotorSpeeds d = lag.derivative(RotorSpeeds::Constant(400), RotorSpeeds::Constant(420));
  EXPECT_DOUBLE_EQ(d[0], 1000.0);
  EXPECT_THROW((MotorLag{-0.1}.validate()), InputError);
  EXPECT_FALSE(MotorLag{}.enabled());
}

}  // namespace
}  // namespace quadlab::models
