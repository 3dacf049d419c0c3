// Kalman controllability decomposition by the orthogonal staircase algorithm, and the
// uncontrollable modes named as eigenvalues and left eigenvectors.
//
// With x = T·z, z = [z_c; z_u] (T orthogonal):
//   Tᵀ A T = [A_c  A_cu;  0  A_u],   Tᵀ B = [B_c; 0],
// (A_c, B_c) controllable. Each step of the staircase takes an SVD of the part of the
// current block that lies outside the subspace found so far (Van Dooren 1981; as SLICOT's
// AB01ND / MATLAB's ctrbf, which use QR with column pivoting) — never the controllability
// matrix itself, whose columns grow like ‖A‖ᵏ.
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"

namespace quadlab::design {

/// The staircase form Tᵀ A T = [A_c A_cu; 0 A_u], Tᵀ B = [B_c; 0] of (A, B) (see the file comment).
struct ControllabilityDecomposition {
  Eigen::Index n_controllable = 0;  ///< dimension of the controllable subspace
  Matrix T;                         ///< n×n orthogonal; first n_controllable columns span it
  Matrix Ac;   ///< controllable block of TᵀAT (n_controllable × n_controllable)
  Matrix Acu;  ///< coupling block of TᵀAT (n_controllable × uncontrollable; lower-left is zero)
  Matrix Au;   ///< uncontrollable block of TᵀAT
  Matrix Bc;                        ///< n_controllable × m block of TᵀB
  double tolerance = 0.0;           ///< singular values ≤ tolerance count as zero
};

/// Staircase decomposition of (A, B). `tol` ≤ 0 selects 1e-10·max(‖A‖_F, ‖B‖_F)·max(n, m)
/// (far above rounding, far below the weakest genuine coupling of the plants in this project).
/// Throws InputError on inconsistent sizes or non-finite entries.
ControllabilityDecomposition controllability_decomposition(const Eigen::Ref<const Matrix>& A,
                                                           const Eigen::Ref<const Matrix>& B,
                                                           double tol = 0.0);

/// An uncontrollable mode: a linear combination m(t) = wᵀx(t) of the states that obeys
/// ṁ = λ·m (continuous) or m[k+1] = λ·m[k] (discrete) whatever the input (wᵀB = 0,
/// wᵀA = λwᵀ). For an eigenvalue of geometric multiplicity k the k vectors are given in reduced
/// row echelon form (first nonzero entry 1), so that e.g. the attitude model's constant modes
/// read vx − g·dθ and vy + g·dφ.
struct UncontrollableMode {
  Complex eigenvalue;       ///< λ: the mode's eigenvalue (continuous: rate; discrete: multiplier)
  ComplexVector direction;  ///< w (n entries); real for a real eigenvalue
};

/// The uncontrollable modes of a decomposition (empty if (A, B) is controllable), sorted by
/// eigenvalue real part.
std::vector<UncontrollableMode> uncontrollable_modes(const ControllabilityDecomposition& d);

/// A one-line description "λ = 0: 1·vx − 9.81·dθ" of a mode; `names` may be empty (then x1, x2…).
std::string describe_mode(const UncontrollableMode& mode, const std::vector<std::string>& names = {});

}  // namespace quadlab::design
