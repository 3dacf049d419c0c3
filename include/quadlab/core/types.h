// Common numeric types. Dynamic-size Eigen types for generic design code; fixed-size types live
// beside the models that need them (models/quadrotor_6dof.h).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace quadlab {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Complex = std::complex<double>;
using ComplexVector = Eigen::VectorXcd;

/// Throws InputError naming `what` if any entry of `m` is NaN or infinite.
void require_finite(const Eigen::Ref<const Matrix>& m, const std::string& what);

/// Throws InputError "`what` must be RxC but is rxc" unless `m` has the given shape.
void require_shape(const Eigen::Ref<const Matrix>& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& what);

}  // namespace quadlab
