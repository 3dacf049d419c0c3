// The 1-DOF rig study (thesis 000), end to end from one YAML file (examples/rig-1dof/study.yaml,
// every field documented in docs/study-rig-1dof.md):
//   1 identification of the two thrust curves, 2 inertia (eq. 2.29 or given), 3 the model (eq. 3.8)
//   as published and physical, 4 design (specs → poles, redundant-input pole placement, type-1
//   servo, step metrics), 5 discretization table with the thesis's error metric, 6 the embedded
//   law generated from the design and the thesis's printed law, 7 sampled-data simulations of the
//   rig with every effect switchable, 8 the experiment explained, 9 controllers compared on the
//   same rig, 10 validation against a log (firmware serial format or CSV).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "quadlab/core/types.h"
#include "quadlab/io/config.h"
#include "quadlab/io/table.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/models/rig_1dof.h"
#include "quadlab/sim/rig_sampled_loop.h"
#include "quadlab/studies/registry.h"
#include "quadlab/studies/study_warnings.h"

namespace quadlab::studies {

/// One motor's thrust-stand data as the study file names it (thesis Figures 12–13).
struct RigMotorData {
  std::string name;  ///< "motor4" / "motor2"
  std::string file;  ///< resolved path of the data file
  std::string where; ///< "study.yaml:L:C" of the entry, for messages
  Vector signal_us;                     ///< PWM signals of the points [µs], as read
  Vector thrust;                        ///< thrust of the points, in `thrust_unit`, as read
  std::optional<Vector> sigma;          ///< per-point σ, same unit as thrust
  std::string thrust_unit = "N";        ///< N, mN, g, gf
};

/// A law as the firmware runs it: δ = base − K·[angle; rate] + k_r·r (deg, deg/s, µs).
struct RigFirmwareLaw {
  std::string name;         ///< key of the law in the study and results
  std::string description;  ///< one line for tables and legends
  Eigen::Matrix2d K = Eigen::Matrix2d::Zero();    ///< state gain [µs/deg, µs/(deg/s)]
  Eigen::Vector2d k_r = Eigen::Vector2d::Zero();  ///< reference gain [µs/deg]
  /// For a printed law: the settling time [s] of the design it was meant to implement.
  std::optional<double> intended_settling_time_s;
  /// For a printed law: the overshoot [%] of the design it was meant to implement.
  std::optional<double> intended_overshoot_percent;
};

/// A simulated scenario of the study (`simulation.scenarios`).
struct RigScenario {
  std::string name;                            ///< scenario name (results key, figure legend)
  sim::RigReference reference;                 ///< the reference it applies [deg]
  std::string reference_kind;  ///< "step", "impulse", "schedule"
  double duration_s = 2.0;                     ///< simulated time [s]
  std::vector<sim::TorquePulse> disturbances;  ///< external torque pulses
};

/// Which physical effects the simulated rig includes (`simulation.effects`; all on by default).
struct RigEffects {
  bool affine_thrust = true;      ///< fitted affine thrust curves (else deviations k·(δ − base) only)
  bool motor_lag = true;          ///< first-order motor/ESC lag
  bool friction = true;           ///< viscous friction at the pivot
  bool pwm_quantization = true;   ///< signals truncated to whole µs
  bool computation_delay = true;  ///< command applied one control period late
  bool saturation = true;         ///< signals clamped to the limits
  bool imu = true;                ///< MPU6050 model (noise, bias, quantization, filter) in the loop
};

/// The logged experiment the study compares with (`validation.log`).
struct RigValidationLog {
  std::string file;        ///< resolved path
  std::string where;       ///< study file position of `validation.log`
  bool synthetic = false;  ///< the study file says the log was made by the simulator
  std::string format = "firmware";  ///< "firmware" (tab-separated, no header) or "csv"
  std::string time_column = "1";       ///< time [s] column (name or 1-based number)
  std::string reference_column = "2";  ///< reference [deg] column
  std::string pwm4_column = "3";       ///< motor 4 signal [µs] column
  std::string pwm2_column = "4";       ///< motor 2 signal [µs] column
  std::string rate_column = "5";       ///< gyro rate [deg/s] column
  std::string angle_column = "6";      ///< filtered angle [deg] column
  double max_gap_factor = 3.0;  ///< a time step above factor × median is a gap (InputError)
};

/// The validation log as read for the study: the table and its time, reference and angle columns.
struct RigLogData {
  io::Table table;         ///< every column, with the reader's warnings and line numbers
  Vector time_s;           ///< time column [s], strictly increasing, no gaps
  Vector reference_deg;    ///< reference column [deg]
  Vector angle_deg;        ///< angle column [deg]
};

/// Reads `log` through the table reader (tab-separated for the firmware format) and checks it as
/// the study needs it: the six columns exist, time strictly increases, at least 3 rows, and no
/// time step above max_gap_factor × the median step. Used by the run and by `quadlab check`.
/// Throws InputError "STUDY:L:C: validation.log: LOG:LINE: …".
RigLogData read_rig_validation_log(const RigValidationLog& log);

/// Parameters of the simulator that makes the shipped synthetic log (`quadlab rig-log`).
struct RigSyntheticLogSpec {
  unsigned seed = 7;            ///< sensor-noise seed
  double inertia_scale = 1.1;   ///< the "real" rig differs from the model
  double friction_N_m_s_per_rad = 0.004;  ///< pivot friction of the "real" rig [N·m·s/rad]
  double duration_s = 60.0;     ///< log length [s]
  std::string law = "thesis_design";  ///< which law ran on the "rig"
};

/// The whole rig-1dof study file, validated, in SI units unless a name says otherwise.
struct Rig1DofStudy {
  std::string source;  ///< study file
  std::string title;   ///< title of the results and report
  // rig
  double body_mass_kg = 0;   ///< central body mass for the inertia estimate, ident/inertia.h [kg] (0 if the inertia is given)
  double body_radius_m = 0;  ///< its radius, ident/inertia.h [m] (0 if the inertia is given)
  double motor_mass_kg = 0;  ///< mass of each motor (point masses) [kg] (0 if the inertia is given)
  bool inertia_given = false;  ///< the file gives the inertia instead of the masses
  double inertia_kg_m2 = 0;    ///< moment of inertia about the pivot [kg·m²]
  double arm_length_m = 0;     ///< pivot to motor axis [m]
  RigMotorData motor4;         ///< motor 4 thrust data
  RigMotorData motor2;         ///< motor 2 thrust data
  // actuation
  double base_signal_us = 1300;  ///< base PWM signal [µs]
  double min_signal_us = 1200;   ///< lowest PWM signal [µs]
  double max_signal_us = 1400;   ///< highest PWM signal [µs]
  // design
  double settling_time_s = 0.3;    ///< specified 2 % settling time [s]
  double overshoot_percent = 1.0;  ///< specified overshoot [%]
  // discretization
  std::vector<double> sample_times_s;        ///< sample times compared [s]
  std::vector<lti::Discretization> methods;  ///< discretization methods compared
  double discretization_step_deg = 25.0;     ///< step of the comparison [deg]
  double discretization_horizon_s = 2.0;     ///< horizon of the comparison [s]
  double continuous_grid_s = 0.001;          ///< grid of the continuous reference response [s]
  // controller
  double controller_sample_time_s = 0.01;    ///< control period of the firmware [s]
  std::vector<RigFirmwareLaw> printed_laws;  ///< the laws printed in the thesis
  // simulation
  double plant_step_s = 0.001;        ///< RK4 step of the simulated rig [s]
  RigEffects effects;                 ///< effects on in the simulated rig
  models::RigPlantOptions plant;      ///< plant parameters beyond the identified ones
  models::Mpu6050Options imu;         ///< sensor model
  std::vector<RigScenario> scenarios; ///< scenarios simulated
  // comparison
  Matrix lqr_Q;  ///< LQR state weight (2×2)
  Matrix lqr_R;  ///< LQR input weight (2×2)
  Matrix lqi_Q;  ///< LQI weight on [angle, rate, integral] (3×3)
  Matrix lqi_R;  ///< LQI input weight (2×2)
  double pid_kp = 3.5;    ///< PID proportional gain (firmware units)
  double pid_ki = 0.001;  ///< PID integral gain
  double pid_kd = 2.3;    ///< PID derivative gain
  /// The LQI weightings tried against the specs on the simulated rig (results "spec_check"):
  /// every combination of these Bryson maxima (Q = diag(1/max²)) with R = lqi_R.
  struct LqiSearch {
    std::vector<double> angle_max_deg = {0.5, 1, 2, 5};         ///< angle error [deg]
    std::vector<double> rate_max_deg_s = {10, 20, 50, 100};     ///< rate [deg/s]
    std::vector<double> integral_max_deg_s = {0.02, 0.05, 0.1, 0.2, 0.5, 1, 2};  ///< ∫(r − φ) [deg·s]
  };
  LqiSearch lqi_search;  ///< comparison.lqi_search in the study file
  double comparison_step_deg = 25.0;     ///< step of the controller comparison [deg]
  double comparison_duration_s = 5.0;    ///< length of the comparison runs [s]
  double comparison_step_time_s = 3.0;   ///< time of the step in those runs [s]
  // experiment (Quadro 7, practice)
  double measured_settling_s = 1.36;     ///< settling time measured on the rig [s] (Quadro 7)
  double measured_peak_time_s = 0.61;    ///< peak time measured on the rig [s]
  double measured_overshoot_percent = 50.0456;  ///< overshoot measured on the rig [%]
  double measured_offset_deg = 5.0;      ///< steady-state offset measured on the rig [deg]
  double measured_fit_percent = 61.75;   ///< the thesis's fit between model and experiment [%]
  // validation
  std::optional<RigValidationLog> log;   ///< the logged experiment, if any
  RigSyntheticLogSpec synthetic;         ///< how `quadlab rig-log` makes the synthetic log
};

/// The series the study's figures plot, gathered while the study runs (angles [deg], rates
/// [deg/s], PWM signals [µs], times [s], thrust [N]). Filled by run_rig_1dof_study when a report
/// is requested; add_rig_1dof_report draws it.
struct RigReportData {
  /// One motor's thrust-stand points and its least-squares line (Figures 12–13).
  struct Motor {
    std::string name;                ///< "motor4" / "motor2"
    std::vector<double> signal_us;   ///< fitted points (rows, or group means when grouped)
    std::vector<double> thrust_N;    ///< thrust of those points [N]
    std::vector<double> residual_N;  ///< residual of each point against the line [N]
    double slope_N_per_us = 0.0;     ///< fitted slope [N/µs]
    double intercept_N = 0.0;        ///< fitted intercept [N]
    double r2 = 0.0;                 ///< coefficient of determination
  };
  std::vector<Motor> motors;  ///< motor4, motor2
  /// Open-loop (as published) responses to each input (Figure 14): time, impulse and step
  /// responses of the angle [deg] to δ4 and δ2 (unit pulse / 1 µs step).
  std::vector<double> open_t_s;       ///< times [s]
  std::vector<double> open_impulse4;  ///< impulse response to δ4 [deg]
  std::vector<double> open_impulse2;  ///< impulse response to δ2 [deg]
  std::vector<double> open_step4;     ///< step response to δ4 [deg]
  std::vector<double> open_step2;     ///< step response to δ2 [deg]
  ComplexVector open_loop_poles;          ///< as-published plant (double integrator)
  ComplexVector closed_loop_poles;        ///< A − BK of the design, as published
  ComplexVector physical_closed_loop_poles;  ///< the thesis K on the physical plant [deg]
  /// Continuous closed-loop responses of the design (Figure 15): time, unit step, impulse.
  std::vector<double> closed_t_s;      ///< times [s]
  std::vector<double> closed_step;     ///< unit step response
  std::vector<double> closed_impulse;  ///< impulse response
  lti::StepInfo closed_step_info;  ///< metrics of closed_step (markers)
  /// The thesis K as published against the same K on the physical plant (linear, unit step).
  std::vector<double> physical_step;
  /// One discretization of the closed loop (Figure 16): its 25° step against the continuous one.
  struct Discrete {
    std::string method;                 ///< "tustin", "zoh"
    double Ts = 0.0;                    ///< sample time [s]
    std::vector<double> t_s;            ///< sample times [s]
    std::vector<double> y_deg;          ///< discrete response at the samples [deg]
    std::vector<double> continuous_deg; ///< continuous response interpolated at the samples
    double mae = 0.0;                   ///< the thesis's error metric [deg]
    std::optional<double> percent_error;  ///< MAE / mean |y| [%]
    ComplexVector poles;                ///< z-plane poles
  };
  std::vector<Discrete> discrete;  ///< in study order (method, then sample time)
  /// The continuous 25° step on the fine grid (Figure 16's reference curve).
  std::vector<double> continuous_t_s;  ///< times [s]
  std::vector<double> continuous_deg;  ///< response [deg]
  /// A simulated run of the rig with the name of the scenario or law that produced it.
  struct Run {
    std::string name;         ///< scenario or law name
    std::string description;  ///< one line for legends and captions
    sim::RigTrace trace;      ///< the sampled-data loop's log
  };
  std::vector<Run> scenarios;          ///< the study's scenarios (Figures 17–18)
  std::vector<Run> comparison;         ///< each law on the simulated rig, step at step_time_s
  std::vector<Run> comparison_linear;  ///< each law on the ideal (effects off) sampled loop
  sim::RigTrace thesis_gain_step;      ///< the thesis law on the rig, step (explaining)
  sim::RigTrace thesis_gain_zero;      ///< the thesis law on the rig at zero reference
  /// Validation against the log (Figure 19); empty when the study has no log.
  std::vector<double> log_t_s;               ///< log times [s]
  std::vector<double> log_reference_deg;     ///< logged reference [deg]
  std::vector<double> log_angle_deg;         ///< logged angle [deg]
  std::vector<double> log_model_thesis_deg;  ///< the thesis model (Tustin closed loop) driven by the logged r [deg]
  std::vector<double> log_model_rig_deg;     ///< the simulated rig (all effects) driven by the logged r [deg]
};

/// What run_rig_1dof_study produces besides results.json and the CSV series.
struct RigRunOptions {
  /// Render the figures (figures/*.svg|png|csv through gnuplot) and report.html. Off by
  /// default: the firmware generator runs the study for its design only.
  bool report = false;
};

/// Parses and validates the whole study file, reading the data files it names (paths relative to
/// the study file). Throws InputError "FILE:LINE:COL: field ..." on any problem.
Rig1DofStudy load_rig_1dof(const io::ConfigNode& root);

/// The design-time part of the study without any simulation (what `quadlab check` runs): the
/// thrust-curve fits, the model, every design (pole placement as published and physical, LQR,
/// sampled-data LQI, integral servo) and their design-time guard rails (controllability,
/// Riccati conditioning, controller sample time against the designed poles). Throws InputError
/// for thrust data that cannot be fitted, NumericalError for a design that fails (e.g. a plant
/// that is not stabilizable).
StudyWarnings check_rig_1dof_designs(const Rig1DofStudy& study);

/// Runs every step and returns results.json plus the time-series CSV files (no figures).
/// results.json gets `warnings` (the numerical guard rails of every design and scenario, see
/// study_warnings.h) and `guard_rails_checked`.
StudyOutput run_rig_1dof_study(const Rig1DofStudy& study);

/// Runs every step; with `options.report` also the figures and report.html
/// (add_rig_1dof_report). Throws as load_rig_1dof for bad data, NumericalError if gnuplot fails.
StudyOutput run_rig_1dof_study(const Rig1DofStudy& study, const RigRunOptions& options);

/// Renders the study's figures from `data` (SVG + PNG + CSV under figures/, named fig12_… as the
/// thesis numbers them, see docs/study-rig-1dof.md) and report.html from `out.results`, and
/// appends them to `out.files`. Rendering happens in a private temporary directory, so nothing is
/// written until the whole study has succeeded. The study file `study.source` is echoed in the
/// report. Throws NumericalError if gnuplot fails (report::render_figure).
void add_rig_1dof_report(const Rig1DofStudy& study, const RigReportData& data, StudyOutput& out);

/// The registry entry: load_rig_1dof + run_rig_1dof_study with the report.
StudyOutput run_rig_1dof(const io::ConfigNode& root);

/// A synthetic experiment log in the firmware's serial format (tab-separated, no header: time s,
/// r, PWM_4, PWM_2, gyro rate, angle), made by the simulator with every effect on, sensor noise
/// and the plant mismatch of `study.synthetic`, preceded by '#' comment lines that say so.
std::string make_synthetic_log(const Rig1DofStudy& study);

}  // namespace quadlab::studies
