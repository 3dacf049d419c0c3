// The hover-6dof study against independent reference values (tests/golden/hover/hover_golden.json,
// made by tests/golden/hover/make_golden.py with numpy/scipy; the versions are in the JSON).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "quadlab/io/json.h"
#include "quadlab/lti/analysis.h"
#include "quadlab/lti/step_info.h"
#include "quadlab/models/linearize.h"
#include "quadlab/studies/hover_6dof.h"

namespace quadlab::studies {
namespace {

const std::string kStudy = std::string(QUADLAB_SOURCE_DIR) + "/examples/hover-6dof/study.yaml";

const io::Json& golden() {
  static const io::Json j = io::read_json_file(std::string(QUADLAB_SOURCE_DIR) + "/tests/golden/hover/hover_golden.json");
  return j;
}
const Hover6dofStudy& study() {
  static const Hover6dofStudy s = load_hover_6dof(io::ConfigNode::load_file(kStudy));
  return s;
}
const ThesisLoops& loops() {
  static const ThesisLoops l = design_thesis_loops(study().vehicle, study().attitude, study().altitude, study().xy);
  return l;
}

// |a − b| ≤ rel·|b| + abs_floor, entry by entry.
void expect_matrix(const Matrix& a, const io::Json& b, double rel, double abs_floor, const std::string& what) {
  const Matrix g = io::matrix_from_json(b, what);
  ASSERT_EQ(a.rows(), g.rows()) << what;
  ASSERT_EQ(a.cols(), g.cols()) << what;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      EXPECT_NEAR(a(i, j), g(i, j), rel * std::abs(g(i, j)) + abs_floor) << what << "(" << i << "," << j << ")";
}

// Poles as sets: both sorted by (real, imag) after rounding the real part to `rel` of the largest
// modulus, so that conjugate pairs and repeated poles line up.
void expect_poles(const ComplexVector& p, const io::Json& gj, double rel, const std::string& what) {
  std::vector<Complex> a(p.data(), p.data() + p.size()), g;
  for (const auto& z : gj) g.emplace_back(z[0].get<double>(), z[1].get<double>());
  ASSERT_EQ(a.size(), g.size()) << what;
  double scale = 1.0;
  for (const auto& z : g) scale = std::max(scale, std::abs(z));
  const auto less = [&](const Complex& x, const Complex& y) {
    if (std::abs(x.real() - y.real()) > 1e3 * rel * scale) return x.real() < y.real();
    return x.imag() < y.imag();
  };
  std::sort(a.begin(), a.end(), less);
  std::sort(g.begin(), g.end(), less);
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_LE(std::abs(a[k] - g[k]), rel * std::max(1.0, std::abs(g[k])) + 1e-9) << what << " pole " << k
                                                                                    << ": " << a[k] << " vs " << g[k];
}

// Jacobians: the reference writes eq. 3.16 out by hand; AD is exact to rounding.
TEST(Hover6dofGolden, HoverJacobians) {
  const models::Linearization lin = models::linearize_hover(study().vehicle);
  expect_matrix(lin.A, golden()["linearization"]["A"], 1e-14, 1e-15, "A");
  expect_matrix(lin.B, golden()["linearization"]["B"], 1e-14, 1e-15, "B");
}

// Gains: two Riccati solvers (and, for the attitude loop, two ways to the ε → 0 limit) agree to
// about 1e-10 relative; the brief's 1e-8 relative, with a floor of 1e-9 for the exact zeros.
TEST(Hover6dofGolden, ThesisLoopGainsAndPoles) {
  const io::Json& L = golden()["loops"];
  expect_matrix(loops().attitude.K, L["attitude"]["K"], 1e-8, 1e-9, "K_att");
  expect_matrix(loops().altitude.K, L["altitude"]["K"], 1e-8, 1e-9, "K_alt");
  expect_matrix(loops().xy.K, L["xy"]["K"], 1e-8, 1e-9, "K_xy");
  // Poles: the attitude loop's two marginal poles are exact zeros in the reference; the xy
  // loop's pole pairs are double (−562.07 ×2, −2.954 ± 2.954j ×2), whose eigenvalues are only
  // conditioned to √eps ≈ 1e-8: 1e-7 relative.
  expect_poles(loops().attitude.poles, L["attitude"]["poles"], 1e-8, "attitude");
  expect_poles(loops().altitude.poles, L["altitude"]["poles"], 1e-8, "altitude");
  expect_poles(loops().xy.poles, L["xy"]["poles"], 1e-7, "xy");
}

TEST(Hover6dofGolden, ThesisCascadePoles) {
  const ComplexVector p = lti::sorted_eigenvalues(cascade_closed_loop_matrix(study().vehicle, loops().gains()));
  // Double poles of the 18-state matrix (x and y are symmetric up to Ixx ≠ Iyy): 1e-7.
  expect_poles(p, golden()["cascade"]["thesis_poles"], 1e-7, "thesis cascade");
}

// The cascade redesign: the study's bisection stops when log10 ρ is known to 1e-6 (ρ to 2.3e-6
// relative); the reference bisects to 1e-13. Gains scale like ρ^(−1/2) or slower: 1e-5 relative.
TEST(Hover6dofGolden, CascadeRedesign) {
  const io::Json& c = golden()["cascade"];
  const CascadeDesign d = design_cascade(study().vehicle, loops(), study().xy_redesign, study().cascade_bandwidth_ratio);
  EXPECT_NEAR(d.inner_bandwidth_rad_s, c["inner_bandwidth_rad_s"].get<double>(), 1e-8 * d.inner_bandwidth_rad_s);
  EXPECT_NEAR(d.rho, c["rho"].get<double>(), 1e-5 * d.rho);
  expect_matrix(d.K_xy, c["K_xy"], 1e-5, 1e-9, "cascade K_xy");
  ASSERT_TRUE(d.stable);
  HoverGains g = loops().gains();
  g.K_xy = d.K_xy;
  const LoopDesign alt = design_loop(models::hover_subsystems(study().vehicle).altitude, study().altitude_redesign);
  g.K_alt = alt.K;
  expect_poles(lti::sorted_eigenvalues(cascade_closed_loop_matrix(study().vehicle, g)), c["poles"], 1e-5, "cascade");
}

TEST(Hover6dofGolden, RedesignedAltitudeLoop) {
  const io::Json& r = golden()["redesign_altitude"];
  const LoopDesign alt = design_loop(models::hover_subsystems(study().vehicle).altitude, study().altitude_redesign);
  expect_matrix(alt.K, r["K"], 1e-8, 1e-9, "K_alt redesign");
  expect_poles(alt.poles, r["poles"], 1e-8, "altitude redesign");
  const lti::StepInfo s = lti::step_info(alt.closed_loop, 0, 0);
  // step_info locates crossings and extrema to ~1e-12 s; the reference by root finding on the
  // exact response: 1e-7.
  EXPECT_NEAR(*s.overshoot_percent, r["step"]["overshoot_percent"].get<double>(), 1e-7);
  EXPECT_NEAR(*s.rise_time_s, r["step"]["rise_time_s"].get<double>(), 1e-7);
  EXPECT_LE(*s.overshoot_percent, 5.0);  // Table 3.1
}

// The study's results (full scenario lengths: ramp 20 s read at 12 s, sine over 20 periods; short
// trajectories and validity sweep) against the reference's exact step metrics, ramp lags C A⁻² B
// and frequency response G(jω).
TEST(Hover6dofGolden, StudyScenarioMetrics) {
  std::ifstream f(kStudy);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string y = ss.str();
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"names: [circle, helix, complex-helix]", "names: [helix]"},
           {"helix_duration_s: 120", "helix_duration_s: 1"},
           {"angles_deg: [1, 5, 10, 20, 30, 45, 60]", "angles_deg: [1]"},
           {"positions_m: [0.1, 0.5, 1, 2, 5, 10]", "positions_m: [0.1]"}}) {
    const auto p = y.find(a);
    ASSERT_NE(p, std::string::npos) << a;
    y.replace(p, a.size(), b);
  }
  const io::Json r = run_hover_6dof(io::ConfigNode::load_string(y, "golden.yaml")).results;
  const io::Json& G = golden();
  for (const char* ch : {"psi", "x", "y", "z"}) {
    const io::Json& gs = G["step"][ch];
    const io::Json& s = r["step"][ch];
    // Exact step responses on both sides: 1e-7 (percent and seconds).
    EXPECT_NEAR(s["Overshoot"].get<double>(), gs["overshoot_percent"].get<double>(), 1e-7) << ch;
    EXPECT_NEAR(s["RiseTime"].get<double>(), gs["rise_time_s"].get<double>(), 1e-7) << ch;
    EXPECT_NEAR(s["RiseTime0to100"].get<double>(), gs["rise_time_0to100_s"].get<double>(), 1e-7) << ch;
    EXPECT_NEAR(s["PeakTime"].get<double>(), gs["peak_time_s"].get<double>(), 1e-6) << ch;
    // Ramp: FOH lsim is exact for a ramp; at 12 s the slowest transient (e^{−1.585·12}) is < 1e-8.
    EXPECT_NEAR(r["ramp"][ch]["lag"].get<double>(), G["ramp_lag"][ch].get<double>(), 1e-7) << ch;
  }
  for (const char* ch : {"phi", "theta", "psi", "x", "y", "z"}) {
    // Sine: FOH interpolation error O(dt²ω²) ≈ 1e-7 and the decayed transient: 1e-6.
    EXPECT_NEAR(r["sine"][ch]["phase_lag"].get<double>(), G["sine"][ch]["phase_lag"].get<double>(), 1e-6) << ch;
    EXPECT_NEAR(r["sine"][ch]["amplitude_ratio"].get<double>(), G["sine"][ch]["amplitude_ratio"].get<double>(), 1e-6)
        << ch;
  }
  // The redesigned cascade's x step (linear) against the reference cascade (ρ to 2.3e-6: 1e-4).
  EXPECT_NEAR(r["redesign"]["xy"]["step"]["x"]["Overshoot"].get<double>(),
              G["cascade"]["step_x"]["overshoot_percent"].get<double>(), 1e-4);
  EXPECT_NEAR(r["redesign"]["xy"]["step"]["x"]["RiseTime"].get<double>(), G["cascade"]["step_x"]["rise_time_s"].get<double>(),
              1e-4);
}

}  // namespace
}  // namespace quadlab::studies
