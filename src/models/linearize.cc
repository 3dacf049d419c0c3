#include "quadlab/models/linearize.h"

#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "quadlab/lti/analysis.h"

namespace quadlab::models {
namespace {

constexpr int kNumVars = int(kStateSize) + int(kInputSize);  // 16 seeds: 12 states then 4 inputs
using Gradient = Eigen::Matrix<double, kNumVars, 1>;
using Ad = Eigen::AutoDiffScalar<Gradient>;

Matrix select(const Matrix& M, const std::vector<int>& rows, const std::vector<int>& cols) {
  Matrix S(rows.size(), cols.size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < cols.size(); ++j) S(i, j) = M(rows[i], cols[j]);
  return S;
}

std::vector<std::string> names_of(const std::vector<int>& idx) {
  std::vector<std::string> n;
  for (int i : idx) n.emplace_back(state_name(i));
  return n;
}

// Largest |M(i, j)| with i in `rows` and j outside `cols` (coupling the selection ignores).
double outside(const Matrix& M, const std::vector<int>& rows, const std::vector<int>& cols) {
  double worst = 0.0;
  for (int i : rows)
    for (int j = 0; j < M.cols(); ++j)
      if (std::find(cols.begin(), cols.end(), j) == cols.end()) worst = std::max(worst, std::abs(M(i, j)));
  return worst;
}

}  // namespace

TrimPoint hover_trim(const QuadrotorParams& P, const Eigen::Vector3d& position_m) {
  TrimPoint t;
  t.x.segment<3>(kX) = position_m;
  t.u[kU1] = P.hover_thrust_N();
  return t;
}

Linearization linearize(const QuadrotorParams& P, const TrimPoint& trim) {
  P.validate();
  State6T<Ad> x;
  Input6T<Ad> u;
  for (int i = 0; i < kStateSize; ++i) x[i] = Ad(trim.x[i], kNumVars, i);
  for (int j = 0; j < kInputSize; ++j) u[j] = Ad(trim.u[j], kNumVars, kStateSize + j);
  const State6T<Ad> f = quadrotor_derivative<Ad>(P, x, u);

  Linearization lin;
  lin.trim = trim;
  lin.A.resize(kStateSize, kStateSize);
  lin.B.resize(kStateSize, kInputSize);
  for (int i = 0; i < kStateSize; ++i) {
    lin.f_at_trim[i] = f[i].value();
    // An output that does not depend on any variable has an empty derivative vector.
    const Gradient g = f[i].derivatives().size() == kNumVars ? Gradient(f[i].derivatives()) : Gradient::Zero();
    lin.A.row(i) = g.head<kStateSize>().transpose();
    lin.B.row(i) = g.tail<kInputSize>().transpose();
  }
  lin.equilibrium_residual = lin.f_at_trim.cwiseAbs().maxCoeff();
  lin.controllability_rank = lti::numerical_rank(lti::ctrb(lin.A, lin.B)).rank;
  return lin;
}

Linearization linearize_hover(const QuadrotorParams& P) { return linearize(P, hover_trim(P)); }

HoverSubsystems hover_subsystems(const QuadrotorParams& P) {
  const Linearization lin = linearize_hover(P);
  const std::vector<int> alt = {kZ, kVz};
  const std::vector<int> att = {kVx, kVy, kPhi, kTheta, kPsi, kP, kQ, kR};
  const std::vector<int> xy = {kX, kY, kVx, kVy};
  const std::vector<int> alt_in = {kU1}, att_in = {kU2, kU3, kU4};
  const std::vector<int> xy_in_states = {kPhi, kTheta};  // angles drive the xy subsystem

  Matrix C_alt = Matrix::Zero(1, 2);
  C_alt(0, 0) = 1.0;
  Matrix C_att = Matrix::Zero(3, 8);
  C_att(0, 2) = C_att(1, 3) = C_att(2, 4) = 1.0;
  Matrix C_xy = Matrix::Zero(2, 4);
  C_xy(0, 0) = C_xy(1, 1) = 1.0;

  HoverSubsystems s{
      lti::StateSpace(select(lin.A, alt, alt), select(lin.B, alt, alt_in), C_alt, Matrix::Zero(1, 1)),
      lti::StateSpace(select(lin.A, att, att), select(lin.B, att, att_in), C_att, Matrix::Zero(3, 3)),
      lti::StateSpace(select(lin.A, xy, xy), select(lin.A, xy, xy_in_states), C_xy, Matrix::Zero(2, 2)),
      names_of(alt), names_of(att), names_of(xy),
      {"U1"}, {"L", "M", "N"}, {"phi", "theta"}, 0.0};

  // Coupling that the split neglects: altitude rows to other states/inputs, attitude rows (the
  // angular part; vx, vy are also driven by φ, θ which are in the set) to other states/inputs.
  std::vector<int> xy_cols = xy;
  xy_cols.insert(xy_cols.end(), xy_in_states.begin(), xy_in_states.end());
  double c = 0.0;
  c = std::max(c, outside(lin.A, alt, alt));
  c = std::max(c, outside(lin.B, alt, {kU1}));
  c = std::max(c, outside(lin.A, att, att));
  c = std::max(c, outside(lin.B, att, {kU2, kU3, kU4}));
  c = std::max(c, outside(lin.A, xy, xy_cols));
  c = std::max(c, outside(lin.B, xy, {}));
  s.neglected_coupling = c;
  return s;
}

std::vector<DoubleIntegratorTf> open_loop_transfer_functions(const QuadrotorParams& P) {
  const Linearization lin = linearize_hover(P);
  const Matrix& A = lin.A;
  const Matrix& B = lin.B;
  // gain = (∂ position_dot/∂ velocity) · (∂ velocity_dot/∂ input) for each double integrator.
  return {
      {"x", "theta", A(kX, kVx) * A(kVx, kTheta)},
      {"y", "phi", A(kY, kVy) * A(kVy, kPhi)},
      {"z", "U1", A(kZ, kVz) * B(kVz, kU1)},
      {"phi", "U2", A(kPhi, kP) * B(kP, kU2)},
      {"theta", "U3", A(kTheta, kQ) * B(kQ, kU3)},
      {"psi", "U4", A(kPsi, kR) * B(kR, kU4)},
  };
}

}  // namespace quadlab::models
