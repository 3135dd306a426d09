#pragma once
// Eigen-decomposition of a symmetric 6 x 6 matrix by cyclic Jacobi rotations,
// warm-started from the previous call's eigenvectors: in a control loop the
// matrix (the task inertia Lambda) changes little from one cycle to the next,
// so V^T A V is already nearly diagonal and one or two sweeps finish it. The
// sweep count is bounded, so the time is too. Allocation-free.
#include "omniwbc/spatial/se3.hpp"

namespace omniwbc {

class WarmSymmetricEigen6 {
 public:
  static constexpr int kMaxSweeps = 12;  ///< a cold 6 x 6 start needs about 6-8
  /// Off-diagonal residual (relative, Frobenius) at which compute() stops by default:
  /// the decomposition is then exact to rounding.
  static constexpr double kExact = 5e-13;
  /// Decomposes A (symmetric); returns the number of sweeps used. It stops when
  /// the off-diagonal part of V^T A V is below `tolerance` of the whole
  /// (Frobenius); eigenvalues() and eigenvectors() are then exact to about that,
  /// sqrtMatrix() to its cube (it corrects for the residual to second order).
  int compute(const Mat6& A, double tolerance = kExact) noexcept;
  /// A = V diag(e) V^T (unsorted).
  const Vec6& eigenvalues() const noexcept { return e_; }
  const Mat6& eigenvectors() const noexcept { return V_; }
  /// A^1/2 of the last decomposition: V (diag(sqrt(max(e, 0))) + X) V^T, with X
  /// the second-order correction for the residual compute() left (see the .cpp).
  Mat6 sqrtMatrix() const noexcept;
  /// Forget the warm start (the next call starts from the identity).
  void reset() noexcept {
    V_.setIdentity();
    calls_ = 0;
  }

 private:
  Mat6 V_ = Mat6::Identity();
  Vec6 e_ = Vec6::Zero();
  Mat6 R_ = Mat6::Zero();  ///< off-diagonal residual of V^T A V
  unsigned calls_ = 0;
};

}  // namespace omniwbc
