// The thesis-001 study "hover-6dof" (issue 5): nonlinear quadrotor, linearization at hover, the
// three LQR-with-integral loops (attitude, altitude, XY) from Bryson's rule, step/ramp/sine
// scenarios on the linear loops and on the nonlinear plant, the Table 3.1 requirements, the
// cascade analysis with a stable time-scale-separated redesign, the trajectories of eqs. 4.1–4.3
// and the linearization-validity sweep. Study file: examples/hover-6dof/study.yaml, documented in
// docs/study-hover-6dof.md.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/io/config.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/models/linearize.h"
#include "quadlab/models/mixer.h"
#include "quadlab/models/motor.h"
#include "quadlab/sim/references.h"
#include "quadlab/studies/registry.h"

namespace quadlab::studies {

/// The six controlled channels, in results order.
enum class Channel { kPhi, kTheta, kPsi, kX, kY, kZ };
constexpr std::array<Channel, 6> kAllChannels = {Channel::kPhi, Channel::kTheta, Channel::kPsi,
                                                 Channel::kX,   Channel::kY,     Channel::kZ};
const char* to_string(Channel c);
/// "phi", "theta", "psi", "x", "y", "z"; InputError otherwise (with a suggestion).
Channel parse_channel(const std::string& name);

/// Bryson maxima of one loop: augmented states (plant states then integrators) and inputs, SI.
struct BrysonSpec {
  Vector max_states;
  Vector max_inputs;
};

/// Everything the study file holds, in SI units.
struct Hover6dofStudy {
  models::QuadrotorParams vehicle;  ///< Table 4.1 with the script's Iyy
  models::RotorLimits rotor_limits;
  models::MotorLag motor_lag;
  BrysonSpec attitude;  ///< 11 states vx vy φ θ ψ p q r dφ dθ dψ, 3 inputs L M N
  BrysonSpec altitude;  ///< 3 states z vz dz, 1 input U1
  BrysonSpec xy;        ///< 6 states x y vx vy dx dy, 2 inputs φ θ
  std::vector<Channel> channels = {kAllChannels.begin(), kAllChannels.end()};
  double dt_s = 1e-3;  ///< RK4 step and control period of the nonlinear simulations [s]
  // Scenarios.
  double step_duration_s = 10.0;
  double ramp_duration_s = 20.0;
  double ramp_lag_time_s = 12.0;  ///< time at which the ramp lag is read (SPEC: φ, θ not constant)
  double sine_omega_rad_s = 1.0;
  double sine_periods = 20.0;      ///< simulated periods; the fit uses the last 5
  double nonlinear_angle_amplitude_rad = 0.1;   ///< step size / ramp slope / sine amplitude
  double nonlinear_position_amplitude_m = 1.0;
  // Requirements (Table 3.1).
  std::array<double, 6> max_overshoot_percent = {5, 5, 5, 5, 5, 5};
  std::array<double, 6> max_rise_time_s = {2, 2, 4, 2, 2, 4};
  bool rise_time_0to100 = false;  ///< false: 10–90 % (MATLAB RiseTime); true: 0–100 % (Table 4.2)
  // Cascade and trajectories.
  double cascade_bandwidth_ratio = 5.0;  ///< inner (attitude) / outer (XY) bandwidth
  std::vector<sim::Trajectory> trajectories = {sim::Trajectory::kCircle, sim::Trajectory::kHelix,
                                               sim::Trajectory::kComplexHelix};
  std::array<double, 3> trajectory_duration_s = {120.0, 120.0, 250.0};  ///< circle, helix, complex
  sim::TrajectoryOptions trajectory_options;
  bool saturate_rotors = true;
  long trace_every = 100;  ///< record every N-th step of the trajectories in the CSV traces
  /// A trajectory counts as followed when its largest tracking error on every axis stays below
  /// this [m] and the state stays finite (`trajectories.max_tracking_error_m`). An infeasible
  /// reference — eq. 4.1's printed 20 m/s climb — is reported as not followed.
  double max_tracking_error_m = 1.0;
  // Validity sweep.
  std::vector<double> validity_angles_rad;
  std::vector<double> validity_positions_m;
  /// Bryson maxima of the redesigned altitude loop (`redesign.altitude`, 3 states z vz dz, input
  /// U1): the thesis's loop overshoots 6.78 % against Table 3.1's 5 %. Defaults to `altitude`.
  BrysonSpec altitude_redesign;
  /// Bryson maxima the cascade redesign starts from before scaling R by ρ (`redesign.xy`, 6 states
  /// x y vx vy dx dy, inputs φ θ). Defaults to `xy`.
  BrysonSpec xy_redesign;
};

/// The bundled study's settings without a file: Table 4.1 vehicle (script Iyy), the script's
/// Bryson maxima, rotor limits [0, 750] rad/s (used by bench/hover_bench.cc), and the bundled
/// redesign maxima (`altitude_redesign`, `xy_redesign`) and 0.2 m/s circle climb rate.
Hover6dofStudy thesis_study();

/// Reads and validates a study file (InputError with file:line:col and key; unknown keys are
/// rejected with a suggestion). Checks: positive mass/inertia, known channel and trajectory names,
/// rotor max speed above the hover speed.
Hover6dofStudy load_hover_6dof(const io::ConfigNode& root);

/// Gains of the three loops (u = −K·[x; d], d = ∫(r − y)).
struct HoverGains {
  Matrix K_att;  ///< 3×11
  Matrix K_alt;  ///< 1×3
  Matrix K_xy;   ///< 2×6
};

/// One designed loop: gain, closed-loop poles, warnings (the attitude loop's non-stabilizable
/// notice), and the closed loop from the references (into the integrator rows) to the outputs.
struct LoopDesign {
  Matrix K;                           ///< u = −K·[x; d], nu × (nx + ny)
  ComplexVector poles;                ///< closed-loop poles, sorted (lti::sorted_eigenvalues)
  std::vector<std::string> warnings;  ///< e.g. the attitude loop's non-stabilizable notice
  lti::StateSpace closed_loop;  ///< inputs: references; outputs: controlled variables
};
struct ThesisLoops {
  LoopDesign attitude, altitude, xy;
  HoverGains gains() const { return {attitude.K, altitude.K, xy.K}; }
};

/// One LQR-with-integral loop on `plant` (design::lqi with design::bryson(b) weights; sizes of b
/// as `plant`'s states + outputs and inputs) and its closed loop from the references (into the
/// integrator rows) to the outputs. Throws NumericalError if the design fails.
LoopDesign design_loop(const lti::StateSpace& plant, const BrysonSpec& b);

/// Designs the three loops on the hover subsystems (models::hover_subsystems) with design::lqi
/// and design::bryson. Throws NumericalError if a design fails.
ThesisLoops design_thesis_loops(const models::QuadrotorParams& P, const BrysonSpec& attitude,
                                const BrysonSpec& altitude, const BrysonSpec& xy);

/// Which plant the closed-loop simulator integrates.
enum class PlantKind { kLinear, kNonlinear };

/// Closed-loop configuration of the simulator (plant, gains, which loops, actuators).
struct HoverLoopConfig {
  models::QuadrotorParams params;
  HoverGains gains;
  PlantKind plant = PlantKind::kNonlinear;
  bool xy_loop = false;        ///< true: the XY loop feeds φ, θ references (cascade)
  bool saturate = false;       ///< allocate through the mixer with rotor_limits
  models::RotorLimits rotor_limits;
  models::MotorLag motor_lag;
  double dt_s = 1e-3;
};

/// References at one time: attitude references are used when the XY loop is off.
struct HoverReferences {
  double phi = 0, theta = 0, psi = 0, x = 0, y = 0, z = 0;
};

/// Simulated closed-loop run: samples every `record_every` steps (and t = 0).
struct HoverRun {
  Vector t;
  Matrix states;  ///< 12 × N plant states
  bool saturated = false;  ///< a rotor hit a limit at least once
  bool finite = true;      ///< the state stayed finite
};

/// Runs the closed loop from hover at the origin for `steps` steps (sim/sampled_loop.h engine).
HoverRun simulate_hover_loop(const HoverLoopConfig& cfg, const std::function<HoverReferences(double)>& refs,
                             long steps, long record_every = 1);

/// The closed loop with the XY loop feeding the attitude references, linearized at hover
/// (18 states: 12 plant, dφ dθ dψ dz dx dy), and its poles.
Matrix cascade_closed_loop_matrix(const models::QuadrotorParams& P, const HoverGains& g);

/// Time-scale-separated redesign of the XY loop: R_xy scaled by ρ (found by bisection on log ρ)
/// so that the x-reference → x bandwidth of the outer loop is the attitude loop's φ bandwidth
/// divided by `ratio`.
struct CascadeDesign {
  Matrix K_xy;
  double rho = 1.0;
  double inner_bandwidth_rad_s = 0.0;
  double outer_bandwidth_rad_s = 0.0;
  ComplexVector poles;  ///< of the full cascade (cascade_closed_loop_matrix)
  bool stable = false;
};
CascadeDesign design_cascade(const models::QuadrotorParams& P, const ThesisLoops& loops,
                             const BrysonSpec& xy, double ratio);

/// −3 dB bandwidth [rad/s] of input → output of a stable system with DC gain ≈ 1.
double bandwidth_rad_s(const lti::StateSpace& sys, Eigen::Index input, Eigen::Index output);

/// The series the report plots, collected while the study runs (all in SI; responses normalized
/// by the reference amplitude, so 1 = the reference).
struct HoverReportData {
  struct Response {
    std::string channel;                ///< "phi", …, "z"
    std::vector<double> t_s, linear;    ///< linear single loop on its grid
    std::vector<double> nl_t_s, nonlinear;  ///< nonlinear plant (empty if it diverged)
    lti::StepInfo linear_info;          ///< step metrics of the linear response (steps only)
  };
  std::vector<Response> steps, ramps, sines;
  double sine_omega_rad_s = 1.0;
  ComplexVector attitude_poles, altitude_poles, xy_poles;  ///< thesis loops, closed loop
  ComplexVector cascade_thesis_poles, cascade_designed_poles;
  struct Path {
    std::string name;
    std::vector<double> x, y, z, x_ref, y_ref, z_ref;  ///< NED [m]
  };
  std::vector<Path> trajectories;
  struct ValidityPoint {
    std::string channel;
    double amplitude;   ///< [rad] or [m]
    double max_error;   ///< normalized; may be +inf (diverged)
  };
  std::vector<ValidityPoint> validity;
  /// One response of the cascade step comparison (figure cascade_steps).
  struct Comparison {
    std::string label;           ///< legend text (which loops, which plant)
    std::vector<double> t_s, y;  ///< time [s]; response divided by the step size [-]
  };
  /// x step: the thesis XY loop with ideal attitude, the thesis loops in cascade (diverging; cut
  /// where |x| leaves the plotted range), the redesigned cascade (linear and nonlinear plant).
  std::vector<Comparison> cascade_x_steps;
  /// z step: the thesis altitude loop and the redesigned one (linear).
  std::vector<Comparison> altitude_steps;
};

/// Renders the study's figures (SVG + PNG + CSV under figures/) and report.html from
/// `d` and the results in `out.results`, and appends them to `out.files` (rendered in a private
/// temporary directory, so nothing is written under the output directory until the study has
/// succeeded). `root` gives the study file (echoed in the report). Throws NumericalError if
/// gnuplot fails (see report::render_figure).
void add_hover_6dof_report(const io::ConfigNode& root, const HoverReportData& d, StudyOutput& out);

/// Runs the whole study (the registry's runner for "hover-6dof").
StudyOutput run_hover_6dof(const io::ConfigNode& root);

}  // namespace quadlab::studies
