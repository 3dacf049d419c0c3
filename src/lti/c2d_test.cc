#include "quadlab/lti/c2d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "quadlab/core/error.h"

namespace quadlab::lti {
namespace {

// Relative matrix distance ‖X − Y‖_F / max(‖Y‖_F, 1e-300).
double rel_err(const Matrix& X, const Matrix& Y) {
  return (X - Y).norm() / std::max(Y.norm(), 1e-300);
}

Matrix mat(int r, int c, std::initializer_list<double> v) {
  Matrix M(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) M(i, j) = *it++;
  return M;
}

TEST(Expm, ZeroNilpotentAndDiagonal) {
  EXPECT_LT(rel_err(expm(Matrix::Zero(3, 3)), Matrix::Identity(3, 3)), 1e-16);
  // e^{[0 t; 0 0]} = [1 t; 0 1] exactly (nilpotent), for every Padé degree branch.
  for (double t : {1e-3, 0.1, 0.9, 2.0, 5.0, 100.0}) {
    const Matrix E = expm(mat(2, 2, {0, t, 0, 0}));
    EXPECT_LT(rel_err(E, mat(2, 2, {1, t, 0, 1})), 1e-14) << t;
  }
  // Diagonal: e^d elementwise; the norms cover degrees 3 … 13 and scaling (s > 0).
  for (double d : {-0.01, 0.2, -0.9, 2.0, -4.0, 30.0, -200.0}) {
    const Matrix E = expm(mat(2, 2, {d, 0, 0, d / 2}));
    EXPECT_NEAR(E(0, 0) / std::exp(d), 1.0, 1e-13) << d;
    EXPECT_NEAR(E(1, 1) / std::exp(d / 2), 1.0, 1e-13) << d;
    EXPECT_EQ(E(0, 1), 0.0);
  }
}

TEST(Expm, RotationGeneratorGivesRotation) {
  // e^{[0 w; −w 0]} = [cos w, sin w; −sin w, cos w].
  for (double w : {0.005, 0.2, 0.8, 1.9, 4.0, 25.0}) {
    const Matrix E = expm(mat(2, 2, {0, w, -w, 0}));
    EXPECT_LT(rel_err(E, mat(2, 2, {std::cos(w), std::sin(w), -std::sin(w), std::cos(w)})),
              1e-13 * std::max(1.0, w))
        << w;
  }
}

TEST(Expm, NonNormalMatchesEigendecomposition) {
  // A = V Λ V⁻¹ with real distinct eigenvalues: e^A = V e^Λ V⁻¹.
  const Matrix V = mat(3, 3, {1, 2, 0, 0, 1, 3, 1, 0, 1});
  const Vector lam = (Vector(3) << -7.0, -0.5, 1.5).finished();
  const Matrix A = V * lam.asDiagonal() * V.inverse();
  const Matrix expected = V * lam.array().exp().matrix().asDiagonal() * V.inverse();
  // Tolerance: cond(V)·eps-level error amplified by the scaling/squaring (‖A‖₁ ≈ 20, s = 2).
  EXPECT_LT(rel_err(expm(A), expected), 1e-12);
}

TEST(Expm, RejectsNonSquareAndNonFinite) {
  EXPECT_THROW(expm(Matrix::Zero(2, 3)), InputError);
  Matrix A = Matrix::Zero(2, 2);
  A(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(expm(A), InputError);
  EXPECT_EQ(expm(Matrix(0, 0)).size(), 0);
}

TEST(C2d, ZohOfDoubleIntegratorClosedForm) {
  // ẍ = u: Ad = [1 T; 0 1], Bd = [T²/2; T] (A singular: must not be inverted).
  const StateSpace di(mat(2, 2, {0, 1, 0, 0}), mat(2, 1, {0, 1}), mat(1, 2, {1, 0}),
                      Matrix::Zero(1, 1));
  for (double T : {1e-4, 0.01, 0.5, 3.0, 40.0}) {
    const auto d = c2d(di, T, Discretization::kZoh);
    EXPECT_DOUBLE_EQ(d.Ts(), T);
    EXPECT_LT(rel_err(d.A(), mat(2, 2, {1, T, 0, 1})), 1e-14) << T;
    EXPECT_LT(rel_err(d.B(), mat(2, 1, {T * T / 2, T})), 1e-14) << T;
    EXPECT_EQ(d.C(), di.C());
    EXPECT_EQ(d.D(), di.D());
  }
}

TEST(C2d, ZohOfTripleIntegratorChainClosedForm) {
  const StateSpace chain(mat(3, 3, {0, 1, 0, 0, 0, 1, 0, 0, 0}), mat(3, 1, {0, 0, 1}),
                         mat(1, 3, {1, 0, 0}), Matrix::Zero(1, 1));
  const double T = 0.25;
  const auto d = c2d(chain, T, Discretization::kZoh);
  EXPECT_LT(rel_err(d.A(), mat(3, 3, {1, T, T * T / 2, 0, 1, T, 0, 0, 1})), 1e-14);
  EXPECT_LT(rel_err(d.B(), mat(3, 1, {T * T * T / 6, T * T / 2, T})), 1e-14);
}

const StateSpace& rig() {
  static const StateSpace sys(mat(2, 2, {0, 1, -260.51213, -26.66667}), mat(2, 1, {0, 260.51213}),
                              mat(1, 2, {1, 0}), Matrix::Zero(1, 1));
  return sys;
}

TEST(C2d, TustinReproducesThesisRealisation) {
  // Thesis 000 (printed truncated to 6 digits): Ad = [0.988572 0.008773; −2.285503 0.754623],
  // Bd = [0.011428; 2.285503], Cd = [0.994286 0.004387], Dd = 0.0057138.
  const auto d = c2d(rig(), 0.01, Discretization::kTustin);
  EXPECT_NEAR(d.A()(0, 0), 0.988572, 1e-6);
  EXPECT_NEAR(d.A()(0, 1), 0.008773, 1e-6);
  EXPECT_NEAR(d.A()(1, 0), -2.285503, 1e-6);
  EXPECT_NEAR(d.A()(1, 1), 0.754623, 1e-6);
  EXPECT_NEAR(d.B()(0, 0), 0.011428, 1e-6);
  EXPECT_NEAR(d.B()(1, 0), 2.285503, 1e-6);
  EXPECT_NEAR(d.C()(0, 0), 0.994286, 1e-6);
  EXPECT_NEAR(d.C()(0, 1), 0.004387, 1e-6);
  EXPECT_NEAR(d.D()(0, 0), 0.0057138, 1e-7);
  // Full precision against scipy 1.10.1 cont2discrete(method='bilinear') (1e-12: both are one
  // 2×2 solve, rounding only).
  EXPECT_LT(rel_err(d.A(), mat(2, 2, {0.9885724872055229, 0.00877311378512553, -2.285502558895441,
                                      0.7546227570251267})),
            1e-12);
  EXPECT_LT(rel_err(d.B(), mat(2, 1, {0.0114275127944771, 2.285502558895441})), 1e-12);
  EXPECT_LT(rel_err(d.C(), mat(1, 2, {0.9942862436027614, 0.00438655689256282})), 1e-12);
  EXPECT_NEAR(d.D()(0, 0), 0.00571375639723855, 1e-14);
}

TEST(C2d, TustinAtOtherThesisSampleTimes) {
  const auto d5 = c2d(rig(), 0.005, Discretization::kTustin);
  EXPECT_LT(rel_err(d5.A(), mat(2, 2, {0.996952, 0.004680, -1.219289, 0.872142})), 2e-6);
  const auto d100 = c2d(rig(), 0.1, Discretization::kTustin);
  EXPECT_LT(rel_err(d100.A(), mat(2, 2, {0.563575, 0.033505, -8.728504, -0.329897})), 2e-6);
}

TEST(C2d, ZohAndFohMatchScipy) {
  // Reference: scipy 1.10.1 scipy.signal.cont2discrete((A, B, C, D), 0.01, method=...).
  // 1e-12 relative: both use Padé-13 scaling and squaring on the same block matrix.
  const auto z = c2d(rig(), 0.01, Discretization::kZoh);
  const Matrix Ad = mat(2, 2, {0.9880844078608381, 0.00873967022610505, -2.2767901061002083,
                               0.7550265060324695});
  EXPECT_LT(rel_err(z.A(), Ad), 1e-12);
  EXPECT_LT(rel_err(z.B(), mat(2, 1, {0.01191559213916189, 2.2767901061002083})), 1e-12);
  const auto f = c2d(rig(), 0.01, Discretization::kFoh);
  EXPECT_LT(rel_err(f.A(), Ad), 1e-12);
  EXPECT_LT(rel_err(f.B(), mat(2, 1, {0.02228102546147302, 1.9756413365347698})), 1e-12);
  EXPECT_EQ(f.C(), rig().C());
  EXPECT_NEAR(f.D()(0, 0), 0.00406201065192902, 1e-15);
}

TEST(C2d, FohOfMimoSystemWithFeedthroughMatchesScipy) {
  const StateSpace sys(mat(3, 3, {-1, 2, 0, 0, -3, 1, 1, 0, -0.5}), mat(3, 2, {1, 0, 0, 2, 1, 1}),
                       mat(2, 3, {1, 0, 1, 0, 1, 0}), mat(2, 2, {0, 0.1, 0, 0}));
  const auto f = c2d(sys, 0.2, Discretization::kFoh);
  EXPECT_LT(rel_err(f.A(), mat(3, 3, {0.8207638709903802, 0.2701096673869709, 0.02981094567314529,
                                      0.01490547283657265, 0.5506542036034092, 0.1425075701117718,
                                      0.17231851578491708, 0.02981094567314529,
                                      0.9069231288828388})),
            1e-12);
  EXPECT_LT(rel_err(f.B(), mat(3, 2, {0.1712925789784362, 0.10897790651779732, 0.03046749853148312,
                                      0.254405684264457, 0.215382315824644, 0.19458388299926233})),
            1e-12);
  EXPECT_LT(rel_err(f.D(), mat(2, 2, {0.19719611250348407, 0.22041248698688454,
                                      0.00591037144807838, 0.17101879562131309})),
            1e-12);
}

// G(z) = C (zI − A)⁻¹ B + D, or G(s) likewise.
Complex freq_response(const StateSpace& s, Complex at) {
  const auto n = s.nx();
  const Eigen::MatrixXcd M = at * Eigen::MatrixXcd::Identity(n, n) - s.A().cast<Complex>();
  const Eigen::MatrixXcd X = M.partialPivLu().solve(s.B().cast<Complex>());
  return (s.C().cast<Complex>() * X)(0, 0) + s.D()(0, 0);
}

TEST(C2d, TustinPrewarpMatchesFrequencyResponseAtPrewarpFrequency) {
  const double T = 0.05, w = 12.0;  // rad/s, below π/T = 62.8
  const auto d = c2d(rig(), T, Discretization::kTustin, {.prewarp_rad_s = w});
  const Complex gc = freq_response(rig(), Complex(0, w));
  const Complex gd = freq_response(d, std::exp(Complex(0, w * T)));
  EXPECT_LT(std::abs(gd - gc) / std::abs(gc), 1e-12);
  // Without prewarp the match is only approximate at this frequency.
  const auto d0 = c2d(rig(), T, Discretization::kTustin);
  EXPECT_GT(std::abs(freq_response(d0, std::exp(Complex(0, w * T))) - gc) / std::abs(gc), 1e-3);
  // Both keep the DC gain: G(1) = G(0).
  EXPECT_NEAR(freq_response(d, 1.0).real(), 1.0, 1e-12);
}

TEST(C2d, RejectsBadSampleTimeDiscreteSystemAndBadPrewarp) {
  for (double T : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(c2d(rig(), T, Discretization::kZoh), InputError) << T;
  }
  const auto d = c2d(rig(), 0.01, Discretization::kZoh);
  try {
    c2d(d, 0.01, Discretization::kZoh);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("already discrete"), std::string::npos);
  }
  EXPECT_THROW(c2d(rig(), 0.1, Discretization::kTustin, {.prewarp_rad_s = std::numbers::pi / 0.1}),
               InputError);
  EXPECT_THROW(c2d(rig(), 0.1, Discretization::kTustin, {.prewarp_rad_s = -1.0}), InputError);
  EXPECT_THROW(parse_discretization("matched"), InputError);
  EXPECT_EQ(parse_discretization("bilinear"), Discretization::kTustin);
}

TEST(C2d, TustinSingularWhenEigenvalueAtTwoOverT) {
  // A = 2/T: I − AT/2 = 0.
  const StateSpace s(Matrix::Constant(1, 1, 20.0), Matrix::Ones(1, 1), Matrix::Ones(1, 1),
                     Matrix::Zero(1, 1));
  EXPECT_THROW(c2d(s, 0.1, Discretization::kTustin), NumericalError);
}

TEST(C2d, StaticGainHasNoStates) {
  const StateSpace g(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, 3.0));
  for (auto m : {Discretization::kZoh, Discretization::kTustin, Discretization::kFoh}) {
    const auto d = c2d(g, 0.1, m);
    EXPECT_EQ(d.nx(), 0);
    EXPECT_DOUBLE_EQ(d.D()(0, 0), 3.0);
  }
}


TEST(ZohMaps, MatchesExpmOfBlockMatrixForEveryPadeDegree) {
  // The structured algorithm must equal expm([A B; 0 0]T) (same Padé degree and scaling, so up
  // to rounding: 1e-13 relative) for step sizes covering degrees 3, 5, 7, 9 and 13 with s > 0.
  std::srand(5);
  const Matrix A = Matrix::Random(6, 6) - 2.0 * Matrix::Identity(6, 6);
  const Matrix B = Matrix::Random(6, 3);
  for (double T : {1e-4, 0.02, 0.08, 0.2, 0.5, 3.0, 40.0}) {
    Matrix M = Matrix::Zero(9, 9);
    M.topLeftCorner(6, 6) = A * T;
    M.topRightCorner(6, 3) = B * T;
    const Matrix E = expm(M);
    const auto z = zoh_maps(A, B, T);
    EXPECT_LT(rel_err(z.Phi, E.topLeftCorner(6, 6)), 1e-13) << T;
    EXPECT_LT(rel_err(z.Gamma, E.topRightCorner(6, 3)), 1e-13) << T;
  }
  EXPECT_THROW(zoh_maps(A, B, 0.0), InputError);
  EXPECT_THROW(zoh_maps(A, Matrix::Zero(5, 1), 0.1), InputError);
}

}  // namespace
}  // namespace quadlab::lti
