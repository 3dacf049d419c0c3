// Cross-tool goldens: quadlab's lqr, dlqr and place against GNU Octave 7.3 / control 3.4.0
// (SLICOT) on seeded random systems up to 12 states and 4 inputs. Data and the script that made
// it: tests/golden/design/{design_golden.json, make_golden.m}. Octave is not needed to run this.
#include <gtest/gtest.h>

#include <string>

#include "quadlab/design/lqr.h"
#include "quadlab/design/pole_placement.h"
#include "quadlab/io/json.h"
#include "test_helpers.h"

namespace quadlab::design {
namespace {

using testing::rel_diff;

const io::Json& golden() {
  static const io::Json j =
      io::read_json_file(std::string(QUADLAB_SOURCE_DIR) + "/tests/golden/design/design_golden.json");
  return j;
}

// Octave's jsonencode writes an n×1 column as a flat array, which reads as a 1×n row: columns
// (B, N with one input) are turned back using the number of rows of A.
Matrix M(const io::Json& c, const char* f) {
  Matrix m = io::matrix_from_json(c.at(f), f, true);
  const std::string name = f;
  if ((name == "B" || name == "N") && m.rows() == 1) {
    const auto n = io::matrix_from_json(c.at("A"), "A").rows();
    if (n > 1) m.transposeInPlace();
  }
  return m;
}

ComplexVector poles_of(const io::Json& c) {
  const Matrix p = M(c, "poles");
  ComplexVector z(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) z(i) = Complex(p(i, 0), p(i, 1));
  return z;
}

// Tolerance 1e-8 relative (Frobenius) for K and S: both tools compute the stabilizing solution
// to near machine precision on these well-conditioned random problems; 1e-8 leaves room for
// their different algorithms (Schur vs. SLICOT's generalized Schur; doubling vs. QZ) times the
// problems' condition numbers (up to ~1e4 here).
constexpr double kRel = 1e-8;

TEST(GoldenOctave, Lqr) {
  const auto& cases = golden().at("lqr");
  ASSERT_GE(cases.size(), 10u);
  for (const auto& c : cases) {
    const Matrix A = M(c, "A");
    const auto r = lqr(A, M(c, "B"), M(c, "Q"), M(c, "R"), M(c, "N"));
    const std::string id = "seed " + std::to_string(c.at("seed").get<int>()) + ", n " +
                           std::to_string(A.rows());
    EXPECT_LT(rel_diff(r.K, M(c, "K")), kRel) << id;
    EXPECT_LT(rel_diff(r.S, M(c, "S")), kRel) << id;
    EXPECT_LT(r.residual, 1e-10) << id;  // relative residual; ≈ 1e-15…1e-12 observed
  }
}

TEST(GoldenOctave, Dlqr) {
  const auto& cases = golden().at("dlqr");
  ASSERT_GE(cases.size(), 8u);
  for (const auto& c : cases) {
    const Matrix A = M(c, "A");
    const auto r = dlqr(A, M(c, "B"), M(c, "Q"), M(c, "R"), M(c, "N"));
    const std::string id = "seed " + std::to_string(c.at("seed").get<int>());
    EXPECT_LT(rel_diff(r.K, M(c, "K")), kRel) << id;
    EXPECT_LT(rel_diff(r.S, M(c, "S")), kRel) << id;
  }
}

TEST(GoldenOctave, Place) {
  const auto& cases = golden().at("place");
  ASSERT_GE(cases.size(), 10u);
  int multi = 0;
  for (const auto& c : cases) {
    const Matrix A = M(c, "A"), B = M(c, "B");
    const ComplexVector p = poles_of(c);
    const auto r = place(A, B, p);
    const std::string id = "seed " + std::to_string(c.at("seed").get<int>()) + ", n " +
                           std::to_string(A.rows()) + ", m " + std::to_string(B.cols());
    if (B.cols() == 1) {
      // Single input: the gain is unique, so K itself must agree. The tolerance is the
      // problem's own: the sensitivity of K to rounding grows with ‖K‖·cond(eigenvectors),
      // which reaches 1e3·1e2 here; 1e-8 relative still holds for all cases.
      EXPECT_LT(rel_diff(r.K, M(c, "K")), kRel) << id;
    } else {
      // Several inputs: K is not unique (Octave uses SLICOT SB01BD, quadlab KNV); compare the
      // achieved closed-loop poles with the requested ones, for both tools.
      ++multi;
      EXPECT_LT(r.max_relative_error, kRel) << id;
      ComplexVector octave(A.rows());
      const Vector re = io::vector_from_json(c.at("achieved_re"), "achieved_re");
      const Vector im = io::vector_from_json(c.at("achieved_im"), "achieved_im");
      for (Eigen::Index i = 0; i < A.rows(); ++i) octave(i) = Complex(re(i), im(i));
      EXPECT_LT(max_pole_error(r.requested, r.poles),
                std::max(kRel, 10 * max_pole_error(r.requested, octave)))
          << id;
    }
  }
  EXPECT_GE(multi, 5);
}

TEST(GoldenOctave, RigRedundantInputsMatchOctavesPlace) {
  const auto& c = golden().at("rig_place");
  const auto r = place(M(c, "A"), M(c, "B"), poles_of(c));
  EXPECT_LT(rel_diff(r.K, M(c, "K")), 1e-6);  // Octave was given the 7-digit rounded B and poles
  EXPECT_EQ(r.rank_B, 1);
}

TEST(GoldenOctave, AttitudeGainEqualsTheLimitOfShiftedOctaveDesigns) {
  const auto& c = golden().at("attitude_limit");
  const auto r = lqr(M(c, "A"), M(c, "B"), M(c, "Q"), M(c, "R"));
  // Richardson extrapolation leaves O(ε₁ε₂) ≈ 1e-7 relative; 1e-6 is the stated tolerance.
  EXPECT_LT(rel_diff(r.K, M(c, "K_extrapolated")), 1e-6);
  // And the unextrapolated shifted gains are first-order close (sanity of the golden itself).
  EXPECT_GT(rel_diff(M(c, "K_eps_1e-3"), r.K), 10 * rel_diff(M(c, "K_extrapolated"), r.K));
}

}  // namespace
}  // namespace quadlab::design
