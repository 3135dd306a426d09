#include "omniwbc/spatial/jacobi_eigen.hpp"

#include <cmath>

namespace omniwbc {

namespace {
/// Re-orthonormalises the columns (modified Gram-Schmidt): rounding in the
/// accumulated rotations would otherwise drift over millions of cycles.
void orthonormalize(Mat6& V) {
  for (int j = 0; j < 6; ++j) {
    for (int k = 0; k < j; ++k) V.col(j) -= V.col(k).dot(V.col(j)) * V.col(k);
    const double n = V.col(j).norm();
    if (n > 1e-6) V.col(j) /= n;
    else {
      V.setIdentity();  // degenerate (a NaN came through): start again
      return;
    }
  }
}
}  // namespace

int WarmSymmetricEigen6::compute(const Mat6& A) noexcept {
  if (!A.allFinite()) {
    V_.setIdentity();
    e_.setZero();
    return 0;
  }
  // The rotations keep V orthonormal to rounding; re-orthonormalise now and
  // then (every 16 calls) so the drift cannot build up.
  if ((calls_++ & 15) == 0) orthonormalize(V_);
  Mat6 B = V_.transpose() * A * V_;
  B = 0.5 * (B + B.transpose());
  const double scale = B.squaredNorm();
  int sweep = 0;
  for (; sweep < kMaxSweeps; ++sweep) {
    double off = 0;
    for (int p = 0; p < 6; ++p)
      for (int q = p + 1; q < 6; ++q) off += B(p, q) * B(p, q);
    // Converged when the off-diagonal part is 7e-13 of the whole (relative):
    // the eigenvalues are then exact to about 1e-24, far below what the
    // damping design needs, and a warm start gets there in one or two sweeps.
    if (off <= 2.5e-25 * scale || scale == 0.0) break;
    for (int p = 0; p < 5; ++p) {
      for (int q = p + 1; q < 6; ++q) {
        const double bpq = B(p, q);
        if (bpq * bpq <= 1e-34 * scale) continue;  // already negligible: skip the rotation
        // The rotation that zeroes B(p, q): tan of its angle t, the smaller root.
        const double theta = (B(q, q) - B(p, p)) / (2.0 * bpq);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        // B <- G^T B G on the symmetric B: rows and columns p, q of the other
        // entries, then the 2 x 2 block in closed form (B(p, q) becomes 0).
        for (int k = 0; k < 6; ++k) {
          if (k == p || k == q) continue;
          const double bkp = B(k, p), bkq = B(k, q);
          B(k, p) = B(p, k) = c * bkp - s * bkq;
          B(k, q) = B(q, k) = s * bkp + c * bkq;
        }
        B(p, p) -= t * bpq;
        B(q, q) += t * bpq;
        B(p, q) = B(q, p) = 0.0;
        for (int k = 0; k < 6; ++k) {  // V <- V G
          const double vkp = V_(k, p), vkq = V_(k, q);
          V_(k, p) = c * vkp - s * vkq;
          V_(k, q) = s * vkp + c * vkq;
        }
      }
    }
  }
  e_ = B.diagonal();
  return sweep;
}

Mat6 WarmSymmetricEigen6::sqrtMatrix() const noexcept {
  return V_ * e_.cwiseMax(0.0).cwiseSqrt().asDiagonal() * V_.transpose();
}

}  // namespace omniwbc
