// Bryson's rule for LQR weights (thesis 001, eq. 3.42): Q = diag(1/x_i,max²),
// R = diag(1/u_j,max²), from the largest acceptable deviation of each state and input, in the
// states' and inputs' own units (m, m/s, rad, N, N·m …). An infinite maximum leaves that
// state/input unweighted (0).
#pragma once

#include "quadlab/core/types.h"

namespace quadlab::design {

/// Bryson's-rule LQR weights: Q and R diagonal with the inverse squared maximum of each state/input.
struct BrysonWeights {
  Matrix Q;  ///< n×n diagonal, 1/x_max² [1/unit²]
  Matrix R;  ///< m×m diagonal, 1/u_max² [1/unit²]
};

/// Throws InputError naming the entry if a maximum is ≤ 0 or NaN, or if every input maximum is
/// infinite (R would not be positive definite).
BrysonWeights bryson(const Eigen::Ref<const Vector>& max_states,
                     const Eigen::Ref<const Vector>& max_inputs);

}  // namespace quadlab::design
