/// \file
/// Common numeric types. Dynamic-size Eigen types for generic design code; fixed-size types live
/// beside the models that need them (models/quadrotor_6dof.h).
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace quadlab {

/// Dense real matrix of dynamic size (column-major), the type of A, B, C, D, K, Q, R, ... .
using Matrix = Eigen::MatrixXd;
/// Dense real column vector of dynamic size (states, inputs, samples of one signal).
using Vector = Eigen::VectorXd;
/// Complex scalar (poles, eigenvalues).
using Complex = std::complex<double>;
/// Dense complex column vector of dynamic size (lists of poles or eigenvalues).
using ComplexVector = Eigen::VectorXcd;

/// Throws InputError naming `what` if any entry of `m` is NaN or infinite.
void require_finite(const Eigen::Ref<const Matrix>& m, const std::string& what);

/// Throws InputError "`what` must be RxC but is rxc" unless `m` has the given shape.
void require_shape(const Eigen::Ref<const Matrix>& m, Eigen::Index rows, Eigen::Index cols,
                   const std::string& what);

}  // namespace quadlab
