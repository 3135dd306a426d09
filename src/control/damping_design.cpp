#include "omniwbc/control/damping_design.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>

namespace omniwbc {

Mat6 symmetricSqrt(const Mat6& A) noexcept {
  const Eigen::SelfAdjointEigenSolver<Mat6> es(A);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() * es.eigenvectors().transpose();
}

Mat6 factorizationDamping(const Mat6& Lambda, const Mat6& K, const Vec6& xi) noexcept {
  return factorizationDampingSqrtK(Lambda, symmetricSqrt(K), xi);
}

Mat6 factorizationDampingSqrtK(const Mat6& Lambda, const Mat6& Ks, const Vec6& xi) noexcept {
  return factorizationDampingFromRoots(symmetricSqrt(Lambda), Ks, xi);
}

Mat6 factorizationDampingFromRoots(const Mat6& L, const Mat6& Ks, const Vec6& xi) noexcept {
  const Mat6 A = L * xi.asDiagonal() * Ks;
  return A + A.transpose();  // eq. 2.67 (K^1/2 D_xi L^1/2 = A^T)
}

namespace {

/// Axes with the same xi (to 1e-9 relative) form a group; returns the number of
/// groups, the group of every axis and each group's xi.
int groupAxes(const Vec6& xi, std::array<int, 6>& group, std::array<double, 6>& group_xi) noexcept {
  int n = 0;
  for (int j = 0; j < 6; ++j) {
    int g = 0;
    while (g < n && !(std::abs(xi[j] - group_xi[g]) <= 1e-9 * std::max(std::abs(xi[j]), std::abs(group_xi[g])))) ++g;
    if (g == n) group_xi[n++] = xi[j];
    group[j] = g;
  }
  return n;
}

}  // namespace

Mat6 doubleDiagonalizationDamping(const Mat6& Lambda, const Mat6& K, const Vec6& xi, ModalDamping* info) noexcept {
  const Eigen::LLT<Mat6> llt(Lambda);
  if (llt.info() != Eigen::Success) {
    if (info != nullptr) {
      *info = ModalDamping{};
      info->xi = xi;
      info->factorization_fallback = true;
    }
    return factorizationDamping(Lambda, K, xi);
  }
  // Eq. 2.64 (corrected, docs/control.md): Lambda = Lc Lc^T, Lc^-1 K Lc^-T = V diag(k) V^T,
  // Q = Lc V, so Lambda = Q Q^T and K = Q diag(k) Q^T.
  const Mat6 Lc = llt.matrixL();
  const Mat6 Li = Lc.triangularView<Eigen::Lower>().solve(Mat6::Identity());
  const Eigen::SelfAdjointEigenSolver<Mat6> es(Li * K * Li.transpose());
  const Mat6& V = es.eigenvectors();
  const Vec6 k = es.eigenvalues().cwiseMax(0.0);
  const Mat6 Q = Lc * V;
  // Mode shapes: x = Q^-T z, Q^-T = Lc^-T V (V orthogonal). Lambda phi_i = q_i and
  // K phi_i = k_i q_i, so the participation of axis j in mode i is phi_ji q_ji.
  const Mat6 Phi = Li.transpose() * V;
  const Mat6 P = Phi.cwiseProduct(Q);

  std::array<int, 6> group{};
  std::array<double, 6> group_xi{};
  const int groups = groupAxes(xi, group, group_xi);
  // labels[i]: the group whose ratio mode i gets.
  std::array<int, 6> labels{};
  if (groups > 1) {
    // S(g, i): participation of mode i in group g.
    Mat6 S = Mat6::Zero();
    for (int j = 0; j < 6; ++j) S.row(group[j]) += P.row(j);
    // Every split of the modes with n_g modes for a group of n_g axes: the
    // distinct permutations of the multiset of axis groups (<= 720).
    std::array<int, 6> trial = group;
    std::sort(trial.begin(), trial.end());
    double best = -1e300;
    do {
      double sum = 0;
      for (int i = 0; i < 6; ++i) sum += S(trial[i], i);
      if (sum > best) {
        best = sum;
        labels = trial;
      }
    } while (std::next_permutation(trial.begin(), trial.end()));
    if (info != nullptr)
      for (int i = 0; i < 6; ++i) info->share[i] = S(labels[i], i);
  } else if (info != nullptr) {
    info->share.setOnes();
  }
  Vec6 xi_mode;
  for (int i = 0; i < 6; ++i) xi_mode[i] = group_xi[labels[i]];
  if (info != nullptr) {
    info->stiffness = k;
    info->shapes = Phi;
    info->participation = P;
    info->xi = xi_mode;
    info->factorization_fallback = false;
  }
  const Vec6 d = 2.0 * xi_mode.cwiseProduct(k.cwiseSqrt());  // eq. 2.65: z'' + 2 xi_i sqrt(k_i) z' + k_i z = ...
  return Q * d.asDiagonal() * Q.transpose();
}

}  // namespace omniwbc
