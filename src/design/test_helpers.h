// Helpers for the design tests (tests only).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "quadlab/core/types.h"

namespace quadlab::design::testing {

/// Checks `actual` against a value printed in a thesis or SPEC.md (`printed`, as written): the
/// theses truncate, so the tolerance is one unit of the last printed digit.
inline void expect_printed(double actual, const std::string& printed, const std::string& what) {
  const double v = std::stod(printed);
  const auto e = printed.find_first_of("eE");
  const std::string mant = printed.substr(0, e);
  const int exp10 = e == std::string::npos ? 0 : std::stoi(printed.substr(e + 1));
  const auto dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
  const double unit = std::pow(10.0, exp10 - decimals);
  EXPECT_NEAR(actual, v, unit) << what << " (printed " << printed << ")";
}

/// r × c matrix of independent standard normal entries drawn from g.
inline Matrix random_matrix(std::mt19937& g, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> d;
  Matrix M(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index j = 0; j < c; ++j) M(i, j) = d(g);
  }
  return M;
}

/// Random symmetric positive definite n × n matrix X Xᵀ + shift·I (X from random_matrix).
inline Matrix random_pd(std::mt19937& g, Eigen::Index n, double shift) {
  const Matrix X = random_matrix(g, n, n);
  return X * X.transpose() + shift * Matrix::Identity(n, n);
}

/// Integrates ẋ = f(x) by classical RK4 with step h for `steps` steps.
inline Vector rk4(const std::function<Vector(const Vector&)>& f, Vector x, double h, int steps) {
  for (int i = 0; i < steps; ++i) {
    const Vector k1 = f(x);
    const Vector k2 = f(x + 0.5 * h * k1);
    const Vector k3 = f(x + 0.5 * h * k2);
    const Vector k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

/// ‖a − b‖_F / max(‖b‖_F, tiny).
inline double rel_diff(const Matrix& a, const Matrix& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

}  // namespace quadlab::design::testing
