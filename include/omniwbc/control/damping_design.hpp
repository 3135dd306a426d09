#pragma once
// Damping designs for the Cartesian impedance (section 2.5.1).
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

/// Factorization design (eqs. 2.66, 2.67): D = L^1/2 diag(xi) K^1/2 + K^1/2 diag(xi) L^1/2
/// with the symmetric square roots of Lambda and K. Exact per-axis damping ratios
/// when Lambda and K share eigenvectors; robust near singularities.
Mat6 factorizationDamping(const Mat6& Lambda, const Mat6& K, const Vec6& xi) noexcept;
/// The same with K^1/2 given (it changes only with K: compute it once).
Mat6 factorizationDampingSqrtK(const Mat6& Lambda, const Mat6& K_sqrt, const Vec6& xi) noexcept;
/// The same from both roots: D = L_sqrt diag(xi) K_sqrt + (...)^T (the controller
/// keeps L_sqrt from a warm-started WarmSymmetricEigen6).
Mat6 factorizationDampingFromRoots(const Mat6& Lambda_sqrt, const Mat6& K_sqrt, const Vec6& xi) noexcept;
/// Symmetric positive semi-definite square root (negative eigenvalues clipped to 0).
Mat6 symmetricSqrt(const Mat6& A) noexcept;

/// What the double diagonalization did: its modes and the ratio each was given.
struct ModalDamping {
  /// k_i, the generalized eigenvalues of K with respect to Lambda (omega_i^2), ascending.
  Vec6 stiffness = Vec6::Zero();
  /// Mode shapes phi_i (columns, in the axes of Lambda and K), Lambda-normalised:
  /// phi_i^T Lambda phi_i = 1, K phi_i = k_i Lambda phi_i.
  Mat6 shapes = Mat6::Identity();
  /// Participation of axis j in mode i (row j, column i): phi_ji (Lambda phi_i)_j
  /// = phi_ji (K phi_i)_j / k_i. Every column and every row sums to 1; for a
  /// diagonal K an entry is the share of the mode's potential energy stored in
  /// that axis, in [0, 1].
  Mat6 participation = Mat6::Identity();
  /// The damping ratio each mode was given (the xi of the axes it was assigned to).
  Vec6 xi = Vec6::Zero();
  /// Each mode's participation in the group of axes whose ratio it was given
  /// (1: the mode lies in those axes alone; below 1/2: it mostly lies elsewhere).
  Vec6 share = Vec6::Ones();
  /// Lambda was not positive definite: D is the factorization design instead.
  bool factorization_fallback = false;
};

/// The share of a mode that must lie in the axes whose ratio it gets for the
/// configuration check to accept a constant Lambda_d (inertia shaping) with
/// per-axis ratios: a clear majority.
inline constexpr double kClearModeShare = 2.0 / 3.0;

/// Double diagonalization (eq. 2.64, corrected): Lambda = Q Q^T, K = Q diag(k) Q^T,
/// D = Q diag(2 xi_i sqrt(k_i)) Q^T, so mode i of Lambda x'' + D x' + K x = 0 has
/// damping ratio xi_i. (The thesis prints Q^T diag Q, which only holds for its
/// z = Q x with Lambda = Q^T Q.)
///
/// xi is given per task axis; each mode gets the ratio of the axes it belongs
/// to (docs/control.md): axes with equal xi form a group, a group of n axes
/// receives exactly n modes, and the modes are split among the groups so that
/// the sum of each mode's participation in its group (ModalDamping::participation)
/// is largest (an exhaustive search over at most 720 splits; ties go to the
/// first in lexicographic order). With one xi for all axes nothing is assigned.
/// When Lambda and K share their principal axes this is exactly the per-axis
/// design. Falls back to the factorization design if Lambda is not positive
/// definite. Allocation-free; `info`, if given, receives the modes.
Mat6 doubleDiagonalizationDamping(const Mat6& Lambda, const Mat6& K, const Vec6& xi,
                                  ModalDamping* info = nullptr) noexcept;

}  // namespace omniwbc
