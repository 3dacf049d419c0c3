/// \file
/// The nonlinear 6-DOF quadrotor model of thesis 001 (eq. 2.33, z down / NED), templated on the
/// scalar type so that the same code is evaluated in double for simulation and in a dual-number
/// type for exact linearization (models/linearize.h).
///
/// Frames and signs (docs/conventions.md, "6-DOF quadrotor"):
///   * world frame W: x north, y east, z down; gravity +g along z_W.
///   * body frame B: x forward (rotor 1), y right (rotor 2), z down; total thrust T = U1 acts
///     along −z_B.
///   * attitude: ZYX Euler angles (ψ yaw, θ pitch, φ roll), R_WB = Rz(ψ)·Ry(θ)·Rx(φ).
///   * body rates p, q, r about x_B, y_B, z_B.
///
/// State (eq. 3.1), 12 entries:  x y z vx vy vz φ θ ψ p q r   [m, m/s, rad, rad/s]
/// Input (eq. 3.2), 4 entries:   U1 = T [N], U2 = L, U3 = M, U4 = N [N·m]
///
/// ~~~
///   ẍ = −(cφ sθ cψ + sφ sψ)·U1/m          (eq. 2.33 prints z̈ for ẍ; this is ẍ)
///   ÿ = −(cφ sθ sψ − sφ cψ)·U1/m
///   z̈ = g − cφ cθ·U1/m
///   ṗ = (−q r (Izz − Iyy) − q Jr Ω + U2)/Ixx
///   q̇ = (−p r (Ixx − Izz) + p Jr Ω + U3)/Iyy
///   ṙ = (−p q (Iyy − Ixx) + U4)/Izz
/// ~~~
///
/// Euler-angle kinematics (Options::kinematics):
///   * kSmallAngle (the thesis, section 2.6): φ̇ = p, θ̇ = q, ψ̇ = r.
///   * kFullEuler (eq. 2.17 with the cos φ / cos θ of its last row corrected, cf. eq. 2.16):
///       φ̇ = p + (q sφ + r cφ) tθ,  θ̇ = q cφ − r sφ,  ψ̇ = (q sφ + r cφ)/cθ.
///     Singular at θ = ±90° (gimbal lock); the caller keeps |θ| away from it.
///
/// The gyroscopic term uses the rotor's angular momentum Jr·Ω about z_B (eq. 2.12) with the
/// constant nominal rotor speed Ω of Table 4.1 (`gyro_rotor_speed_rad_s`), as the thesis does.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>

#if defined(__GNUC__)
/// `inline` that GCC and Clang must honour (always_inline): used on the model's derivative, the
/// innermost call of every simulator stage. Plain `inline` with other compilers.
#define QUADLAB_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define QUADLAB_ALWAYS_INLINE inline
#endif

namespace quadlab::models {

/// Positions of the entries of the 12-state vector (eq. 3.1). Use as `x[kPhi]`.
enum StateIndex : int {
  kX = 0, kY, kZ,        ///< position in W [m] (z down)
  kVx, kVy, kVz,         ///< velocity in W [m/s]
  kPhi, kTheta, kPsi,    ///< ZYX Euler angles: roll, pitch, yaw [rad]
  kP, kQ, kR,            ///< body rates [rad/s]
  kStateSize             ///< = 12
};

/// Positions of the entries of the input vector (eq. 3.2).
enum InputIndex : int {
  kU1 = 0,  ///< total thrust T [N] along −z_B
  kU2,      ///< roll moment L [N·m]
  kU3,      ///< pitch moment M [N·m]
  kU4,      ///< yaw moment N [N·m]
  kInputSize  ///< = 4
};

/// The 12-state vector (StateIndex order) with scalar type S (double, or a dual number for
/// linearization).
template <class S>
using State6T = Eigen::Matrix<S, kStateSize, 1>;
/// The 4-input vector [U1 U2 U3 U4] (InputIndex order) with scalar type S.
template <class S>
using Input6T = Eigen::Matrix<S, kInputSize, 1>;
/// The 12-state vector in double: x y z [m], vx vy vz [m/s], φ θ ψ [rad], p q r [rad/s].
using State6 = State6T<double>;
/// The input vector in double: U1 [N], U2 U3 U4 [N·m].
using Input6 = Input6T<double>;

/// Which Euler-angle kinematics the model uses (see the file comment).
enum class Kinematics {
  kSmallAngle,  ///< thesis: [φ̇ θ̇ ψ̇] = [p q r]
  kFullEuler,   ///< eq. 2.17 (corrected): [φ̇ θ̇ ψ̇] = T_r(φ, θ)·[p q r]
};

/// Physical parameters of the vehicle, SI units. Defaults are thesis 001's (Table 4.1 and the
/// script in its Anexos; Iyy is the script's 0.01638 — Table 4.1's 16.83e-3 does not reproduce
/// the thesis results, see SPEC.md).
struct QuadrotorParams {
  double mass_kg = 1.03;         ///< m, total mass [kg]
  double gravity_m_s2 = 9.81;    ///< g [m/s²], along +z_W (down)
  double Ixx_kg_m2 = 0.01683;    ///< moment of inertia about x_B (roll) [kg·m²]
  double Iyy_kg_m2 = 0.01638;    ///< moment of inertia about y_B (pitch) [kg·m²], the script's value
  double Izz_kg_m2 = 0.02834;    ///< moment of inertia about z_B (yaw) [kg·m²]
  double arm_length_m = 0.26;              ///< l, rotor centre to centre of mass
  double thrust_coeff_N_s2 = 1.4351e-5;    ///< Kf [N/(rad/s)²], F_i = Kf Ω_i² (eq. 2.21)
  double moment_coeff_N_m_s2 = 2.4086e-7;  ///< Km [N·m/(rad/s)²], M_i = Km Ω_i² (eq. 2.26)
  double rotor_inertia_kg_m2 = 5e-5;       ///< Jr, rotor + shaft + propeller
  double gyro_rotor_speed_rad_s = 250.0;   ///< Ω of the gyroscopic term Jr·Ω (Table 4.1)
  Kinematics kinematics = Kinematics::kSmallAngle;  ///< Euler-angle kinematics (thesis: small-angle)

  /// Throws InputError naming the field if a mass, inertia, arm, coefficient or g is not
  /// positive and finite, or Jr/Ω is negative or non-finite. `where` prefixes the field names
  /// (e.g. "vehicle.").
  void validate(const std::string& where = "") const;

  /// Thrust that balances gravity, m·g [N] (eq. 3.10).
  double hover_thrust_N() const { return mass_kg * gravity_m_s2; }
  /// Rotor speed at which four equal rotors hover, √(m g / (4 Kf)) [rad/s] (419.5 rad/s for the
  /// thesis vehicle; the thesis's Ω = 250 rad/s is not this, see SPEC.md).
  double hover_rotor_speed_rad_s() const {
    return std::sqrt(hover_thrust_N() / (4.0 * thrust_coeff_N_s2));
  }
};

/// Parses "small-angle" / "full-euler"; throws InputError listing the accepted names.
Kinematics parse_kinematics(const std::string& name);
/// "small-angle" or "full-euler", the names parse_kinematics accepts.
const char* to_string(Kinematics k);

/// Sines and cosines of the three Euler angles, computed once and shared by the translational
/// and kinematic equations.
template <class S>
struct AttitudeTrig {
  ///@{
  /// sin and cos of roll φ, pitch θ and yaw ψ: sphi = sin φ, cphi = cos φ, stheta = sin θ, ….
  S sphi, cphi, stheta, ctheta, spsi, cpsi;
  ///@}
};

/// The sines and cosines of φ, θ, ψ [rad], by the sin and cos of namespace std or those found by
/// argument-dependent lookup for S (dual numbers).
template <class S>
AttitudeTrig<S> attitude_trig(const S& phi, const S& theta, const S& psi) {
  using std::cos;
  using std::sin;
  return {sin(phi), cos(phi), sin(theta), cos(theta), sin(psi), cos(psi)};
}

/// ẋ = f(x, u) of eq. 2.33 with precomputed trigonometric values (`trig` must be those of
/// x[kPhi], x[kTheta], x[kPsi]). Sizes fixed: x 12, u 4. Units as in the file comment.
/// Always inlined (GCC/Clang): it is the innermost call of every simulator stage.
template <class S>
QUADLAB_ALWAYS_INLINE State6T<S> quadrotor_derivative(const QuadrotorParams& P, const State6T<S>& x,
                                                      const Input6T<S>& u, const AttitudeTrig<S>& t) {
  State6T<S> dx;
  const S thrust_per_mass = u[kU1] / P.mass_kg;
  dx[kX] = x[kVx];
  dx[kY] = x[kVy];
  dx[kZ] = x[kVz];
  dx[kVx] = -(t.cphi * t.stheta * t.cpsi + t.sphi * t.spsi) * thrust_per_mass;
  dx[kVy] = -(t.cphi * t.stheta * t.spsi - t.sphi * t.cpsi) * thrust_per_mass;
  dx[kVz] = P.gravity_m_s2 - t.cphi * t.ctheta * thrust_per_mass;
  const S& p = x[kP];
  const S& q = x[kQ];
  const S& r = x[kR];
  if (P.kinematics == Kinematics::kSmallAngle) {
    dx[kPhi] = p;
    dx[kTheta] = q;
    dx[kPsi] = r;
  } else {
    const S qs_rc = q * t.sphi + r * t.cphi;
    dx[kPhi] = p + qs_rc * (t.stheta / t.ctheta);
    dx[kTheta] = q * t.cphi - r * t.sphi;
    dx[kPsi] = qs_rc / t.ctheta;
  }
  const double h = P.rotor_inertia_kg_m2 * P.gyro_rotor_speed_rad_s;  // Jr·Ω [kg·m²/s]
  // Multiplications by the inverse inertias: the reciprocals do not depend on the state, so a
  // simulator's critical path sees a multiply instead of a divide.
  dx[kP] = (-q * r * (P.Izz_kg_m2 - P.Iyy_kg_m2) - q * h + u[kU2]) * (1.0 / P.Ixx_kg_m2);
  dx[kQ] = (-p * r * (P.Ixx_kg_m2 - P.Izz_kg_m2) + p * h + u[kU3]) * (1.0 / P.Iyy_kg_m2);
  dx[kR] = (-p * q * (P.Iyy_kg_m2 - P.Ixx_kg_m2) + u[kU4]) * (1.0 / P.Izz_kg_m2);
  return dx;
}

/// ẋ = f(x, u) of eq. 2.33 (computes the trigonometric values itself).
template <class S>
State6T<S> quadrotor_derivative(const QuadrotorParams& P, const State6T<S>& x,
                                const Input6T<S>& u) {
  return quadrotor_derivative<S>(P, x, u, attitude_trig<S>(x[kPhi], x[kTheta], x[kPsi]));
}

/// Body angular momentum H = I·ω_B + [0 0 Jr Ω] [kg·m²/s] expressed in B (eq. 2.11–2.12).
Eigen::Vector3d body_angular_momentum(const QuadrotorParams& P, const State6& x);

/// Rotation matrix R_WB (ZYX: Rz(ψ) Ry(θ) Rx(φ)) mapping body-frame vectors to the world frame.
Eigen::Matrix3d rotation_world_from_body(double phi, double theta, double psi);

/// Human-readable names of the 12 states ("x", "y", "z", "vx", …, "phi", "theta", "psi", "p",
/// "q", "r"), in state order.
const char* state_name(int index);

}  // namespace quadlab::models
