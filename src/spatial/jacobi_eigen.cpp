#include "omniwbc/spatial/jacobi_eigen.hpp"

#include <algorithm>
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
constexpr int kRounds[5][3][2] = {{{0, 1}, {2, 3}, {4, 5}},
                                  {{0, 2}, {1, 4}, {3, 5}},
                                  {{0, 3}, {1, 5}, {2, 4}},
                                  {{0, 4}, {1, 3}, {2, 5}},
                                  {{0, 5}, {1, 2}, {3, 4}}};

struct Rotation {
  double c = 1, s = 0, t = 0, bpq = 0;
  bool active = false;
};

/// The rotation that zeroes B(p, q): t = tan of its angle, the smaller root of
/// t^2 + 2 theta t - 1 = 0 with theta = (B_qq - B_pp) / (2 B_pq), written
/// without theta so that a tiny B_pq cannot overflow it. Inactive when B_pq is
/// negligible beside its diagonal, B_pq^2 <= tol2 |B_pp B_qq| (the relative
/// criterion that keeps the small eigenvalues accurate too), or below `floor`.
Rotation rotationFor(const Mat6& B, int p, int q, double tol2, double floor) {
  Rotation r;
  r.bpq = B(p, q);
  if (r.bpq * r.bpq <= std::max(tol2 * std::abs(B(p, p) * B(q, q)), floor)) return r;
  // With a = B_qq - B_pp, b = 2 B_pq, rho = sqrt(a^2 + b^2) and u = |a| + rho:
  // t = sgn(a) b / u, and since u^2 + b^2 = 2 rho u, c = 1 / sqrt(1 + t^2) =
  // u / sqrt(2 rho u), s = t c = sgn(a) b / sqrt(2 rho u): one division and two
  // square roots on the critical path.
  const double a = B(q, q) - B(p, p), b = a >= 0 ? 2.0 * r.bpq : -2.0 * r.bpq;
  const double rho = std::sqrt(a * a + b * b), u = std::abs(a) + rho;
  const double k = 1.0 / std::sqrt(2.0 * rho * u);
  r.c = u * k;
  r.s = b * k;
  r.t = b / u;
  r.active = true;
  return r;
}

/// B <- G^T B G on the symmetric B: rows and columns p, q of the other entries,
/// then the 2 x 2 block in closed form (B(p, q) becomes 0); V <- V G.
void rotate(Mat6& B, Mat6& V, int p, int q, const Rotation& r) {
  const double c = r.c, s = r.s;
  for (int k = 0; k < 6; ++k) {
    if (k == p || k == q) continue;
    const double bkp = B(k, p), bkq = B(k, q);
    B(k, p) = B(p, k) = c * bkp - s * bkq;
    B(k, q) = B(q, k) = s * bkp + c * bkq;
  }
  B(p, p) -= r.t * r.bpq;
  B(q, q) += r.t * r.bpq;
  B(p, q) = B(q, p) = 0.0;
  for (int k = 0; k < 6; ++k) {
    const double vkp = V(k, p), vkq = V(k, q);
    V(k, p) = c * vkp - s * vkq;
    V(k, q) = s * vkp + c * vkq;
  }
}
}  // namespace

int WarmSymmetricEigen6::compute(const Mat6& A, double tolerance) noexcept {
  if (!A.allFinite()) {
    V_.setIdentity();
    e_.setZero();
    R_.setZero();
    return 0;
  }
  // The rotations keep V orthonormal to rounding; re-orthonormalise now and
  // then (every 16 calls) so the drift cannot build up.
  if ((calls_++ & 15) == 0) orthonormalize(V_);
  Mat6 B = V_.transpose() * A * V_;
  B = 0.5 * (B + B.transpose());
  const double scale = B.squaredNorm();
  // Never asked for more than kExact: beyond it the rotations only churn rounding.
  const double tol2 = std::max(tolerance * tolerance, kExact * kExact);
  int sweep = 0;
  for (; sweep < kMaxSweeps; ++sweep) {
    bool active = false;
    double off = 0;
    for (int p = 0; p < 6; ++p)
      for (int q = p + 1; q < 6; ++q) off += B(p, q) * B(p, q);
    // Converged when the off-diagonal part is below `tolerance` of the whole
    // (Frobenius), or when no pair is left above it beside its diagonal (below).
    if (off <= tol2 * scale || scale == 0.0) break;
    // One sweep: the 15 pairs in 5 rounds of 3 disjoint pairs (a round-robin
    // ordering). Rotations on disjoint pairs commute and none changes another's
    // 2 x 2 block, so the three angles of a round are computed together (their
    // square roots and divisions overlap) and then applied one after another.
    for (const auto& round : kRounds) {
      Rotation r[3];
      for (int m = 0; m < 3; ++m) r[m] = rotationFor(B, round[m][0], round[m][1], tol2, 1e-34 * scale);
      for (int m = 0; m < 3; ++m)
        if (r[m].active) {
          rotate(B, V_, round[m][0], round[m][1], r[m]);
          active = true;
        }
    }
    if (!active) break;
  }
  e_ = B.diagonal();
  R_ = B;
  R_.diagonal().setZero();
  return sweep;
}

Mat6 WarmSymmetricEigen6::sqrtMatrix() const noexcept {
  // In the eigenbasis, A = diag(e) + R with the small off-diagonal residual R
  // the sweeps left. With s = sqrt(e) and the Sylvester operator
  // L(X) = diag(s) X + X diag(s), whose inverse is X_pq = Y_pq / (s_p + s_q):
  //   sqrt(diag(e) + R) = diag(s) + X1 + X2 + O(|R|^3),
  //   X1 = L^-1(R), X2 = -L^-1(X1^2)
  // (square the sum and match the orders). The denominators are sums, so close
  // eigenvalues do no harm; a loose tolerance in compute() costs no accuracy.
  const Vec6 s = e_.cwiseMax(0.0).cwiseSqrt();
  Mat6 W;  // 1 / (s_p + s_q), 0 where that is 0
  for (int p = 0; p < 6; ++p)
    for (int q = 0; q < 6; ++q) {
      const double den = s[p] + s[q];
      W(p, q) = den > 0 ? 1.0 / den : 0.0;
    }
  const Mat6 X1 = R_.cwiseProduct(W);
  Mat6 S = X1 - (X1 * X1).cwiseProduct(W);
  S.diagonal() += s;
  return V_ * S * V_.transpose();
}

}  // namespace omniwbc
