// Numerical guard rails of a controller design (issue 9, "Numerical guard rails"): checks that
// flag a numerically doubtful design instead of letting it be printed with confidence. Each check
// returns a (possibly empty) list of warnings with a machine-readable code, a message, the
// measured value and the threshold it crossed; the caller (a study, the CLI) puts them into
// results.json and the report.
//
// The checks and their quantities:
//  * nearly uncontrollable plant — σ_min/σ_max of the controllability matrix of the scaled pair
//    (A/‖A‖₂, B/‖B‖₂) (scaling makes the ratio independent of the time unit and of the input
//    units), below `min_controllability_ratio`;
//  * ill-conditioned Riccati solution — the relative residual of the CARE above
//    `max_riccati_residual`, or the first-order relative condition estimate (Kenney & Hewer 1990;
//    Byers' bound)
//        κ = ‖Ω⁻¹‖₂ (‖Q̄‖ + 2‖Ā‖‖X‖ + ‖G‖‖X‖²) / ‖X‖,   Ω(Z) = A_clᵀZ + Z·A_cl,
//    A_cl = Ā − GX, above `max_riccati_condition` (κ·ε is the relative accuracy to expect);
//  * Tustin sample time near the Nyquist limit — max |pᵢ|·Ts/π (the fastest closed-loop pole's
//    frequency as a fraction of the Nyquist frequency π/Ts) above `max_tustin_nyquist_fraction`:
//    Tustin's frequency warping tan(ωTs/2)/(ωTs/2) − 1 is 5 % at a quarter of Nyquist;
//  * controller sample time too slow — the sampling frequency 2π/Ts over the fastest designed
//    pole's frequency max |pᵢ| below `min_sampling_ratio` (digital control's rule of thumb of
//    sampling at 20 or more times the closed-loop bandwidth; Franklin, Powell & Workman, Digital
//    Control of Dynamic Systems, ch. 11);
//  * saturation active in a scenario that claims to meet a linear spec — the fraction of control
//    samples in which an actuator limit clipped the command, above `max_saturated_fraction`
//    (0: any clipping), in a simulated scenario whose results claim a spec that was designed and
//    verified on the linear model (settling time, overshoot): the loop left the linear regime, so
//    the linear claim does not describe it;
//  * for a discrete (DARE) design only the Riccati residual is checked (check_riccati_residual):
//    the condition estimate above is the continuous equation's.
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"

namespace quadlab::design {

/// What a guard-rail warning is about.
enum class GuardRailCode {
  kNearlyUncontrollable,    ///< σ_min/σ_max of the (scaled) controllability matrix is tiny
  kRiccatiIllConditioned,   ///< large Riccati residual or condition estimate
  kTustinNearNyquist,       ///< closed-loop poles close to the Nyquist frequency of a Tustin map
  kSampleTimeTooSlow,       ///< the controller samples too slowly for the designed poles
  kSaturationInLinearSpec,  ///< actuators saturated in a scenario that claims a linear spec
};

/// Stable snake_case name of a code, as written into results.json ("nearly_uncontrollable",
/// "riccati_ill_conditioned", "tustin_near_nyquist", "sample_time_too_slow",
/// "saturation_in_linear_spec").
std::string to_string(GuardRailCode code);

/// One guard-rail finding.
struct GuardRailWarning {
  GuardRailCode code;     ///< what is wrong
  std::string message;    ///< a sentence for the report, with the value and the threshold
  double value = 0.0;     ///< the measured quantity (dimensionless, see the file comment)
  double threshold = 0.0; ///< the threshold it crossed
};

/// Thresholds of the checks (all dimensionless).
struct GuardRailOptions {
  /// kNearlyUncontrollable when σ_min/σ_max of the scaled controllability matrix is below this.
  double min_controllability_ratio = 1e-8;
  /// kRiccatiIllConditioned when the relative CARE residual exceeds this.
  double max_riccati_residual = 1e-10;
  /// kRiccatiIllConditioned when the condition estimate κ exceeds this (κ·ε ≈ 2e-8: the 1e-8
  /// relative accuracy quadlab's goldens check is then no longer assured).
  double max_riccati_condition = 1e8;
  /// kTustinNearNyquist when max |p|·Ts/π exceeds this.
  double max_tustin_nyquist_fraction = 0.25;
  /// kSampleTimeTooSlow when (2π/Ts)/max |p| is below this.
  double min_sampling_ratio = 20.0;
  /// kSaturationInLinearSpec when the fraction of saturated control samples exceeds this.
  double max_saturated_fraction = 0.0;
};

/// Nearly-uncontrollable check of (A, B): A n×n, B n×m. Returns one kNearlyUncontrollable warning
/// or none. An exactly uncontrollable pair gives a ratio of (numerically) zero and also warns.
/// Throws InputError on inconsistent sizes or non-finite entries.
std::vector<GuardRailWarning> check_controllability(const Eigen::Ref<const Matrix>& A,
                                                    const Eigen::Ref<const Matrix>& B,
                                                    const GuardRailOptions& options = {});

/// Conditioning of a continuous Riccati solution X of AᵀX + XA − (XB + N)R⁻¹(BᵀX + Nᵀ) + Q = 0
/// (sizes as solve_care; N may be 0×0). Warns (kRiccatiIllConditioned, at most one warning per
/// cause) when the relative residual or the condition estimate exceeds its threshold; a
/// non-stabilizing X (A_cl with eigenvalues λᵢ + λⱼ = 0) gives an infinite estimate.
/// Throws InputError on bad sizes, non-finite entries, or R not positive definite.
std::vector<GuardRailWarning> check_riccati(const Eigen::Ref<const Matrix>& A,
                                            const Eigen::Ref<const Matrix>& B,
                                            const Eigen::Ref<const Matrix>& Q,
                                            const Eigen::Ref<const Matrix>& R,
                                            const Eigen::Ref<const Matrix>& N,
                                            const Eigen::Ref<const Matrix>& X,
                                            const GuardRailOptions& options = {});

/// Relative condition estimate κ of the CARE at X (see the file comment); +∞ when the Lyapunov
/// operator of A_cl is singular. Same arguments and throws as check_riccati.
double riccati_condition_estimate(const Eigen::Ref<const Matrix>& A,
                                  const Eigen::Ref<const Matrix>& B,
                                  const Eigen::Ref<const Matrix>& Q,
                                  const Eigen::Ref<const Matrix>& R,
                                  const Eigen::Ref<const Matrix>& N,
                                  const Eigen::Ref<const Matrix>& X);

/// Tustin check: `poles` are the continuous closed-loop poles [rad/s], `Ts_s` the sample time of
/// the Tustin (bilinear) discretization [s]. Throws InputError if Ts_s is not finite and > 0 or a
/// pole is not finite.
std::vector<GuardRailWarning> check_tustin_sample_time(const ComplexVector& poles, double Ts_s,
                                                       const GuardRailOptions& options = {});

/// Controller sample-time check: `poles` are the designed continuous closed-loop poles [rad/s],
/// `Ts_s` the controller's sample time [s]. Throws InputError as check_tustin_sample_time.
std::vector<GuardRailWarning> check_controller_sample_time(const ComplexVector& poles, double Ts_s,
                                                           const GuardRailOptions& options = {});

/// Residual-only Riccati check of a design whose condition cannot be estimated here (a discrete
/// DARE design, see the file comment): `relative_residual` as LqrResult::residual. Returns one
/// kRiccatiIllConditioned warning when it exceeds `max_riccati_residual` (or is not a number).
std::vector<GuardRailWarning> check_riccati_residual(double relative_residual,
                                                     const GuardRailOptions& options = {});

/// Saturation check of one simulated scenario: `saturated_fraction` ∈ [0, 1] is the fraction of
/// its control samples in which an actuator limit clipped the command; `claims_linear_spec` says
/// whether the results claim that the scenario meets a spec of the linear design (e.g. "settles
/// within 0.3 s with at most 1 % overshoot"), described by `claim` (a phrase for the message).
/// Returns one kSaturationInLinearSpec warning (value: the fraction) when the claim is made and
/// the fraction exceeds `max_saturated_fraction`; none otherwise. Throws InputError if the
/// fraction is not in [0, 1].
std::vector<GuardRailWarning> check_saturation_in_linear_spec(double saturated_fraction,
                                                              bool claims_linear_spec,
                                                              const std::string& claim,
                                                              const GuardRailOptions& options = {});

}  // namespace quadlab::design
