// The thesis-001 study "hover-6dof" (issue 5): nonlinear quadrotor, linearization at hover, the
// three LQR-with-integral loops (attitude, altitude, XY) from Bryson's rule, step/ramp/sine
// scenarios on the linear loops and on the nonlinear plant, the Table 3.1 requirements, the
// cascade analysis with a stable time-scale-separated redesign, the trajectories of eqs. 4.1–4.3
// and the linearization-validity sweep. Study file: examples/hover-6dof/study.yaml, documented in
// docs/study-hover-6dof.md.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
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
/// Every channel, in results order.
constexpr std::array<Channel, 6> kAllChannels = {Channel::kPhi, Channel::kTheta, Channel::kPsi,
                                                 Channel::kX,   Channel::kY,     Channel::kZ};
/// The channel's name as parse_channel() reads it.
const char* to_string(Channel c);
/// "phi", "theta", "psi", "x", "y", "z"; InputError otherwise (with a suggestion).
Channel parse_channel(const std::string& name);

/// Bryson maxima of one loop: augmented states (plant states then integrators) and inputs, SI.
struct BrysonSpec {
  Vector max_states;  ///< largest acceptable excursion of each augmented state (SI)
  Vector max_inputs;  ///< largest acceptable value of each input (SI)
};

/// Everything the study file holds, in SI units.
struct Hover6dofStudy {
  models::QuadrotorParams vehicle;  ///< Table 4.1 with the script's Iyy
  models::RotorLimits rotor_limits;  ///< rotor speed limits [rad/s]
  models::MotorLag motor_lag;        ///< motor lag of the nonlinear simulations
  BrysonSpec attitude;  ///< 11 states vx vy φ θ ψ p q r dφ dθ dψ, 3 inputs L M N
  BrysonSpec altitude;  ///< 3 states z vz dz, 1 input U1
  BrysonSpec xy;        ///< 6 states x y vx vy dx dy, 2 inputs φ θ
  std::vector<Channel> channels = {kAllChannels.begin(), kAllChannels.end()};  ///< channels simulated
  double dt_s = 1e-3;  ///< RK4 step and control period of the nonlinear simulations [s]
  // Scenarios.
  double step_duration_s = 10.0;  ///< length of the step scenarios [s]
  double ramp_duration_s = 20.0;  ///< length of the ramp scenarios [s]
  double ramp_lag_time_s = 12.0;  ///< time at which the ramp lag is read (SPEC: φ, θ not constant)
  double sine_omega_rad_s = 1.0;  ///< frequency of the sine scenarios [rad/s]
  double sine_periods = 20.0;      ///< simulated periods; the fit uses the last 5
  double nonlinear_angle_amplitude_rad = 0.1;   ///< step size / ramp slope / sine amplitude
  double nonlinear_position_amplitude_m = 1.0;  ///< same for the position channels [m]
  // Requirements (Table 3.1).
  std::array<double, 6> max_overshoot_percent = {5, 5, 5, 5, 5, 5};  ///< per channel, φ θ ψ x y z [%]
  std::array<double, 6> max_rise_time_s = {2, 2, 4, 2, 2, 4};        ///< per channel, φ θ ψ x y z [s]
  bool rise_time_0to100 = false;  ///< false: 10–90 % (MATLAB RiseTime); true: 0–100 % (Table 4.2)
  // Cascade and trajectories.
  double cascade_bandwidth_ratio = 5.0;  ///< inner (attitude) / outer (XY) bandwidth
  std::vector<sim::Trajectory> trajectories = {sim::Trajectory::kCircle, sim::Trajectory::kHelix,
                                               sim::Trajectory::kComplexHelix};  ///< trajectories flown
  std::array<double, 3> trajectory_duration_s = {120.0, 120.0, 250.0};  ///< circle, helix, complex
  sim::TrajectoryOptions trajectory_options;  ///< trajectory parameters (circle climb rate)
  bool saturate_rotors = true;  ///< trajectories allocate through the rotor limits
  long trace_every = 100;  ///< record every N-th step of the trajectories in the CSV traces
  /// A trajectory counts as followed when its largest tracking error on every axis stays below
  /// this [m] and the state stays finite (`trajectories.max_tracking_error_m`). An infeasible
  /// reference — eq. 4.1's printed 20 m/s climb — is reported as not followed.
  double max_tracking_error_m = 1.0;
  // Validity sweep.
  std::vector<double> validity_angles_rad;   ///< attitude step sizes of the validity sweep [rad]
  std::vector<double> validity_positions_m;  ///< position step sizes of the validity sweep [m]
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
/// The three loops of the thesis (or of a redesign).
struct ThesisLoops {
  LoopDesign attitude;  ///< φ θ ψ loop (11 states, inputs L M N)
  LoopDesign altitude;  ///< z loop (3 states, input U1)
  LoopDesign xy;        ///< x y loop (6 states, inputs φ θ references)
  HoverGains gains() const { return {attitude.K, altitude.K, xy.K}; }  ///< the three gains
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

/// A simulated vehicle that differs from the controller's design model (e.g. one Monte Carlo
/// draw, montecarlo/uncertainty.h): rigid body, per-rotor thrust and moment slopes, thrust
/// offsets and motor lag. The plant turns the (lagged) rotor speeds Ω_i [rad/s] into its inputs
/// with eq. 3.3 generalized to per-rotor coefficients (l = body.arm_length_m):
/// ~~~
///   F_i = Kf_i Ω_i² + b_i,   U1 = F1 + F2 + F3 + F4,   U2 = l (F4 − F2),   U3 = l (F1 − F3),
///   U4 = Km_1 Ω1² − Km_2 Ω2² + Km_3 Ω3² − Km_4 Ω4²
/// ~~~
/// and integrates eq. 2.33 with body's mass, inertias, Jr, Ω and kinematics.
struct HoverPlant {
  models::QuadrotorParams body;             ///< mass, inertias, arm, Jr, Ω (its Kf/Km are not used)
  std::array<double, 4> Kf{};               ///< thrust slope Kf_i of rotors 1–4 [N/(rad/s)²]
  std::array<double, 4> Km{};               ///< moment slope Km_i of rotors 1–4 [N·m/(rad/s)²]
  std::array<double, 4> thrust_offset_N{};  ///< thrust offset b_i of rotors 1–4 [N]
  models::MotorLag motor_lag;               ///< first-order rotor lag (τ = 0: none)
};

/// The design model `P` as a HoverPlant: every rotor with P's Kf and Km, no thrust offsets, and
/// the motor lag `lag`.
HoverPlant nominal_hover_plant(const models::QuadrotorParams& P, const models::MotorLag& lag);

/// White Gaussian measurement noise: standard deviations of the noise added to the 12 plant
/// states the controller measures (its state feedback and its integrators), drawn once per
/// control step and held over the step. 0 = none. The plant itself is not affected.
struct SensorNoise {
  double position_m = 0.0;    ///< σ of x, y, z [m]
  double velocity_m_s = 0.0;  ///< σ of vx, vy, vz [m/s]
  double angle_rad = 0.0;     ///< σ of φ, θ, ψ [rad]
  double rate_rad_s = 0.0;    ///< σ of p, q, r [rad/s]
  /// Whether any standard deviation is positive.
  bool any() const { return position_m > 0 || velocity_m_s > 0 || angle_rad > 0 || rate_rad_s > 0; }
};

/// Closed-loop configuration of the simulator (plant, gains, which loops, actuators, and
/// optionally a plant that differs from the design model, measurement noise and a stop rule).
struct HoverLoopConfig {
  models::QuadrotorParams params;  ///< the controller's design model (hover feed-forward m·g, mixer)
  HoverGains gains;                ///< gains of the three loops
  PlantKind plant = PlantKind::kNonlinear;  ///< plant integrated
  bool xy_loop = false;        ///< true: the XY loop feeds φ, θ references (cascade)
  bool saturate = false;       ///< allocate through the mixer with rotor_limits
  models::RotorLimits rotor_limits;  ///< used when `saturate`
  models::MotorLag motor_lag;        ///< motor lag of the plant when `actual_plant` is not set (off by default)
  double dt_s = 1e-3;                ///< RK4 step and control period [s]
  /// The simulated vehicle when it differs from `params` (nonlinear plant only). The controller
  /// keeps `params` and `gains`: it allocates U to rotor speeds with the mixer of `params` (and
  /// rotor_limits when `saturate`), and the plant turns those speeds into forces with its own
  /// coefficients (HoverPlant) and integrates its own body; `motor_lag` is then ignored (the
  /// plant's own lag applies). nullopt: the plant is `params` with `motor_lag`.
  std::optional<HoverPlant> actual_plant;
  SensorNoise noise;             ///< measurement noise (none by default)
  /// Seed of the noise generator (quadlab::Rng, core/random.h; portable): a given seed gives the same noise
  /// sequence on every run, thread and machine. The σ > 0 states draw one standard normal each per
  /// control step, in state order x y z vx vy vz φ θ ψ p q r.
  std::uint64_t noise_seed = 0;
  /// When finite: the run stops after the first step whose state is not finite or has |φ| or |θ|
  /// above this [rad] (HoverRun::stopped); the samples end before that step. +∞: never stops.
  double stop_tilt_rad = std::numeric_limits<double>::infinity();
};

/// References at one time: attitude references are used when the XY loop is off.
struct HoverReferences {
  double phi = 0;    ///< roll reference [rad]
  double theta = 0;  ///< pitch reference [rad]
  double psi = 0;    ///< yaw reference [rad]
  double x = 0;      ///< x reference [m] (world, NED)
  double y = 0;      ///< y reference [m]
  double z = 0;      ///< z reference [m] (down)
};

/// Simulated closed-loop run: samples every `record_every` steps (and t = 0).
struct HoverRun {
  Vector t;       ///< sample times [s]
  Matrix states;  ///< 12 × N plant states
  bool saturated = false;  ///< a rotor hit a limit at least once
  bool finite = true;      ///< the state stayed finite
  bool stopped = false;    ///< stopped early by HoverLoopConfig::stop_tilt_rad (tilt or not finite)
  double max_tilt_rad = 0.0;  ///< largest |φ|, |θ| after any simulated step (only with a finite stop_tilt_rad)
};

/// Runs the closed loop from hover at the origin (rotors at the hover speed of `params`) for `steps` steps (sim/sampled_loop.h engine). Throws
/// InputError if `actual_plant` is set with the linear plant.
HoverRun simulate_hover_loop(const HoverLoopConfig& cfg, const std::function<HoverReferences(double)>& refs,
                             long steps, long record_every = 1);

/// The closed loop with the XY loop feeding the attitude references, linearized at hover
/// (18 states: 12 plant, dφ dθ dψ dz dx dy), and its poles.
Matrix cascade_closed_loop_matrix(const models::QuadrotorParams& P, const HoverGains& g);

/// Time-scale-separated redesign of the XY loop: R_xy scaled by ρ (found by bisection on log ρ)
/// so that the x-reference → x bandwidth of the outer loop is the attitude loop's φ bandwidth
/// divided by `ratio`.
struct CascadeDesign {
  Matrix K_xy;                         ///< redesigned XY gain (2×6)
  double rho = 1.0;                    ///< factor applied to R_xy
  double inner_bandwidth_rad_s = 0.0;  ///< attitude loop φ bandwidth [rad/s]
  double outer_bandwidth_rad_s = 0.0;  ///< achieved XY loop x bandwidth [rad/s]
  ComplexVector poles;  ///< of the full cascade (cascade_closed_loop_matrix)
  bool stable = false;                 ///< the full cascade is stable
};
/// Computes the CascadeDesign for bandwidth ratio `ratio` from the XY maxima `xy` (see the struct).
CascadeDesign design_cascade(const models::QuadrotorParams& P, const ThesisLoops& loops,
                             const BrysonSpec& xy, double ratio);

/// The redesign that meets Table 3.1 (results.json `redesign`): the thesis attitude loop
/// unchanged, the altitude loop designed from `altitude_redesign`, and the XY loop of the
/// time-scale-separated cascade (design_cascade) from `xy_redesign` at `cascade_bandwidth_ratio`.
struct HoverRedesign {
  LoopDesign altitude;    ///< redesigned altitude loop (3 states z vz dz, input U1)
  CascadeDesign cascade;  ///< redesigned XY loop and the poles of the full cascade
  HoverGains gains;       ///< thesis K_att, redesigned K_alt, the cascade's K_xy
};
/// Computes the HoverRedesign of study `s` around its thesis loops `loops`
/// (design_thesis_loops of the same study). Throws NumericalError if a design fails; an unstable
/// cascade is returned with cascade.stable = false.
HoverRedesign design_redesign(const Hover6dofStudy& s, const ThesisLoops& loops);

/// −3 dB bandwidth [rad/s] of input → output of a stable system with DC gain ≈ 1.
double bandwidth_rad_s(const lti::StateSpace& sys, Eigen::Index input, Eigen::Index output);

/// The series the report plots, collected while the study runs (all in SI; responses normalized
/// by the reference amplitude, so 1 = the reference).
struct HoverReportData {
  /// One channel's response in one scenario, linear and nonlinear.
  struct Response {
    std::string channel;                ///< "phi", …, "z"
    std::vector<double> t_s;            ///< times of the linear response [s]
    std::vector<double> linear;         ///< linear single loop on its grid
    std::vector<double> nl_t_s;         ///< times of the nonlinear response [s]
    std::vector<double> nonlinear;      ///< nonlinear plant (empty if it diverged)
    lti::StepInfo linear_info;          ///< step metrics of the linear response (steps only)
  };
  std::vector<Response> steps;  ///< step responses
  std::vector<Response> ramps;  ///< ramp responses
  std::vector<Response> sines;  ///< sine responses
  double sine_omega_rad_s = 1.0;  ///< frequency of the sines [rad/s]
  ComplexVector attitude_poles;  ///< thesis attitude loop, closed loop
  ComplexVector altitude_poles;  ///< thesis altitude loop, closed loop
  ComplexVector xy_poles;        ///< thesis XY loop, closed loop
  ComplexVector cascade_thesis_poles;    ///< the thesis loops in cascade
  ComplexVector cascade_designed_poles;  ///< the redesigned cascade
  /// One flown trajectory and its reference.
  struct Path {
    std::string name;          ///< trajectory name
    std::vector<double> x;     ///< x [m] (NED)
    std::vector<double> y;     ///< y [m]
    std::vector<double> z;     ///< z [m] (down)
    std::vector<double> x_ref; ///< reference x [m]
    std::vector<double> y_ref; ///< reference y [m]
    std::vector<double> z_ref; ///< reference z [m]
  };
  std::vector<Path> trajectories;  ///< the trajectories flown
  /// One point of the validity sweep (nonlinear vs linear, per step size).
  struct ValidityPoint {
    std::string channel;  ///< channel name
    double amplitude;   ///< [rad] or [m]
    double max_error;   ///< normalized; may be +inf (diverged)
  };
  std::vector<ValidityPoint> validity;  ///< the validity sweep
  /// One response of the cascade step comparison (figure cascade_steps).
  struct Comparison {
    std::string label;           ///< legend text (which loops, which plant)
    std::vector<double> t_s;     ///< time [s]
    std::vector<double> y;       ///< response divided by the step size [-]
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
