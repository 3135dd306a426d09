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

/// Double diagonalization (eq. 2.64, corrected): Lambda = Q Q^T, K = Q diag(k) Q^T,
/// D = Q diag(2 xi_i sqrt(k_i)) Q^T, so every mode of Lambda x'' + D x' + K x = 0
/// has damping ratio xi_i. (The thesis prints Q^T diag Q, which only holds for
/// its z = Q x with Lambda = Q^T Q.) Falls back to the factorization design if
/// Lambda is not positive definite.
Mat6 doubleDiagonalizationDamping(const Mat6& Lambda, const Mat6& K, const Vec6& xi) noexcept;

}  // namespace omniwbc
