// Position references for the 6-DOF studies: the thesis-001 trajectories (eqs. 4.1–4.3) and the
// helix of the issue-8 benchmark workload. Each gives position [m] and velocity [m/s] in the
// world frame (z down: z = −0.3 t climbs at 0.3 m/s).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace quadlab::sim {

/// Position and velocity of a reference at one time.
struct PositionReference {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    ///< [x, y, z] [m], world frame, z down
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();  ///< its time derivative [m/s]
};

/// The position trajectories of thesis 001 (section 4) and of the issue-8 benchmark.
enum class Trajectory {
  kCircle,        ///< eq. 4.1: x = sin(0.1t), y = sin(0.1t + π/2), z = −20t (sic, as printed)
  kHelix,         ///< eq. 4.2: x = sin(0.1t), y = sin(0.1t + π/2), z = −0.3t
  kComplexHelix,  ///< eq. 4.3: x = s(0.05t + π/2), y = s(0.05t), z = −0.3t, s(a) = sin a − sin³ a
  kBenchHelix,    ///< issue 8: x = sin(0.1t), y = cos(0.1t), z = −0.3t (= kHelix, written with cos)
};

/// Parses "circle", "helix", "complex-helix" (also "complex_helix"); InputError otherwise,
/// listing the names.
Trajectory parse_trajectory(const std::string& name);
/// The name parse_trajectory() reads for `t` ("circle", "helix", ...).
const char* to_string(Trajectory t);

/// Climb rate of the circle's z = −c·t [m/s]. Eq. 4.1 prints c = 20 m/s (a typo for a circle;
/// the tool keeps the thesis value by default and lets the study override it).
struct TrajectoryOptions {
  double circle_climb_rate_m_s = 20.0;  ///< c in z = −c·t [m/s] (the hover study sets 0.2 by default)
};

/// Reference of trajectory `traj` at time t [s].
inline PositionReference trajectory_reference(Trajectory traj, double t, const TrajectoryOptions& o = {}) {
  PositionReference r;
  switch (traj) {
    case Trajectory::kCircle:
    case Trajectory::kHelix:
    case Trajectory::kBenchHelix: {
      const double s = std::sin(0.1 * t), c = std::cos(0.1 * t);
      const double climb = traj == Trajectory::kCircle ? o.circle_climb_rate_m_s : 0.3;
      r.position_m = {s, c, -climb * t};  // sin(a + π/2) = cos a
      r.velocity_m_s = {0.1 * c, -0.1 * s, -climb};
      break;
    }
    case Trajectory::kComplexHelix: {
      // s(a) = sin a − sin³ a = sin a · cos² a, s'(a) = cos a (1 − 3 sin² a).
      const double a = 0.05 * t;
      const double sa = std::sin(a), ca = std::cos(a);
      // x uses a + π/2: sin → cos, cos → −sin.
      r.position_m = {ca * sa * sa, sa * ca * ca, -0.3 * t};
      r.velocity_m_s = {0.05 * (-sa) * (1.0 - 3.0 * ca * ca), 0.05 * ca * (1.0 - 3.0 * sa * sa), -0.3};
      break;
    }
  }
  return r;
}

}  // namespace quadlab::sim
