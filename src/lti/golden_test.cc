// Agreement with GNU Octave's control package on seeded random stable systems (up to 12 states,
// 4 inputs): c2d ZOH matrices, c2d Tustin transfer-function invariants, step responses and step
// metrics. Golden data: tests/golden/lti/lti_golden.json, produced by
// tests/golden/lti/make_golden.m (tool versions are in the JSON's "tool" field).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "quadlab/lti/analysis.h"
#include "quadlab/lti/c2d.h"
#include "quadlab/lti/response.h"
#include "quadlab/lti/step_info.h"

namespace quadlab::lti {
namespace {

using nlohmann::json;

const json& golden() {
  static const json j = [] {
    std::ifstream in(std::string(QUADLAB_SOURCE_DIR) + "/tests/golden/lti/lti_golden.json");
    return json::parse(in);
  }();
  return j;
}

void flatten(const json& j, std::vector<double>& out) {
  if (j.is_array()) {
    for (const auto& e : j) flatten(e, out);
  } else {
    out.push_back(j.get<double>());
  }
}

// Octave's jsonencode writes vectors (n×1 or 1×n) and scalars without nesting: read the numbers
// in row-major order and shape them as rows × cols.
Matrix mat(const json& j, Eigen::Index rows, Eigen::Index cols) {
  std::vector<double> v;
  flatten(j, v);
  EXPECT_EQ(static_cast<Eigen::Index>(v.size()), rows * cols);
  Matrix M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index k = 0; k < cols; ++k) M(i, k) = v[static_cast<std::size_t>(i * cols + k)];
  return M;
}

double rel(const Matrix& X, const Matrix& Y) { return (X - Y).norm() / std::max(Y.norm(), 1e-300); }

StateSpace system_of(const json& c) {
  const auto nx = c["nx"].get<Eigen::Index>(), nu = c["nu"].get<Eigen::Index>(),
             ny = c["ny"].get<Eigen::Index>();
  return StateSpace(mat(c["A"], nx, nx), mat(c["B"], nx, nu), mat(c["C"], ny, nx),
                    mat(c["D"], ny, nu));
}

// 1e-8 relative for matrices (issue 2). Both sides use Padé scaling and squaring; observed
// differences are ~1e-14.
constexpr double kMatrixRel = 1e-8;
// Times to 1e-5 s (issue 2). Octave's metrics interpolate linearly on 100001 samples (error
// < 1e-6 s); quadlab root-finds on the exact response.
constexpr double kTimeAbs = 1e-5;

TEST(GoldenOctave, HasCasesUpTo12StatesAnd4Inputs) {
  const auto& g = golden();
  EXPECT_NE(g["tool"].get<std::string>().find("Octave"), std::string::npos);
  int max_nx = 0, max_nu = 0;
  for (const auto& c : g["cases"]) {
    max_nx = std::max(max_nx, c["nx"].get<int>());
    max_nu = std::max(max_nu, c["nu"].get<int>());
  }
  EXPECT_EQ(max_nx, 12);
  EXPECT_EQ(max_nu, 4);
}

TEST(GoldenOctave, C2dZohMatrices) {
  for (const auto& c : golden()["cases"]) {
    const auto sys = system_of(c);
    const auto d = c2d(sys, c["Ts"].get<double>(), Discretization::kZoh);
    EXPECT_LT(rel(d.A(), mat(c["zoh_A"], sys.nx(), sys.nx())), kMatrixRel) << "nx " << sys.nx();
    EXPECT_LT(rel(d.B(), mat(c["zoh_B"], sys.nx(), sys.nu())), kMatrixRel) << "nx " << sys.nx();
  }
}

TEST(GoldenOctave, C2dTustinTransferFunctionInvariants) {
  // Octave's realisation differs (√T-scaled B, C); the Markov parameters h0 = D,
  // hk = C A^{k−1} B, the DC gain and the poles are realisation-independent.
  for (const auto& c : golden()["cases"]) {
    const auto sys = system_of(c);
    const auto d = c2d(sys, c["Ts"].get<double>(), Discretization::kTustin);
    const auto ny = sys.ny(), nu = sys.nu();
    const Matrix markov = mat(c["tustin_markov"], 7, ny * nu);
    Matrix P = Matrix::Identity(sys.nx(), sys.nx());
    for (int k = 0; k <= 6; ++k) {
      Matrix h = k == 0 ? d.D() : Matrix(d.C() * P * d.B());
      if (k > 0) P = P * d.A();
      const Matrix hk = Eigen::Map<const Matrix>(h.data(), 1, ny * nu);  // column-major vec
      EXPECT_LT(rel(hk, markov.row(k)), kMatrixRel) << "nx " << sys.nx() << " k " << k;
    }
    EXPECT_LT(rel(dc_gain(d), mat(c["tustin_dcgain"], ny, nu)), kMatrixRel);
    Vector re = sorted_eigenvalues(d.A()).real();
    std::sort(re.begin(), re.end());
    EXPECT_LT(rel(re, mat(c["tustin_poles_re"], sys.nx(), 1)), kMatrixRel);
  }
}

TEST(GoldenOctave, StepResponses) {
  for (const auto& c : golden()["cases"]) {
    const auto sys = system_of(c);
    std::vector<double> tv;
    flatten(c["step_t"], tv);
    const Vector t = Eigen::Map<const Vector>(tv.data(), static_cast<Eigen::Index>(tv.size()));
    const auto r = step(sys, 0, t);
    const Matrix ref = mat(c["step_y"], sys.ny(), t.size());
    EXPECT_LT(rel(r.y, ref), kMatrixRel) << "nx " << sys.nx();
  }
}

void expect_metric(const json& ref, const std::optional<double>& got, double tol,
                   const std::string& what) {
  if (ref.is_null()) {
    EXPECT_FALSE(got.has_value()) << what << " should be null, got " << got.value_or(0);
  } else {
    ASSERT_TRUE(got.has_value()) << what << " is null, Octave has " << ref;
    EXPECT_NEAR(*got, ref.get<double>(), tol) << what;
  }
}

TEST(GoldenOctave, StepMetricsOfFirstChannel) {
  for (const auto& c : golden()["cases"]) {
    const auto sys = system_of(c);
    const auto& m = c["metrics"];
    const auto r = step_info(sys, 0, 0);
    const std::string id = "nx " + std::to_string(sys.nx()) + ": ";
    EXPECT_NEAR(r.y_final, m["y_final"].get<double>(), 1e-10 * std::abs(r.y_final)) << id;
    expect_metric(m["RiseTime"], r.rise_time_s, kTimeAbs, id + "RiseTime");
    expect_metric(m["SettlingTime"], r.settling_time_s, kTimeAbs, id + "SettlingTime");
    expect_metric(m["DelayTime"], r.delay_time_s, kTimeAbs, id + "DelayTime");
    expect_metric(m["RiseTime0to100"], r.rise_time_0to100_s, kTimeAbs, id + "RiseTime0to100");
    expect_metric(m["PeakTime"], r.peak_time_s, kTimeAbs, id + "PeakTime");
    // Percent and peak values: Octave's Hermite-interpolated extrema are accurate to ~1e-9
    // relative; 1e-6 leaves margin.
    expect_metric(m["Overshoot"], r.overshoot_percent, 1e-6 * 100, id + "Overshoot");
    expect_metric(m["Undershoot"], r.undershoot_percent, 1e-6 * 100, id + "Undershoot");
    expect_metric(m["Peak"], r.peak, 1e-6 * std::abs(r.y_final) + 1e-12, id + "Peak");
  }
}

}  // namespace
}  // namespace quadlab::lti
