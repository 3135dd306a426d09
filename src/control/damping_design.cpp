#include "omniwbc/control/damping_design.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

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

Mat6 doubleDiagonalizationDamping(const Mat6& Lambda, const Mat6& K, const Vec6& xi) noexcept {
  const Eigen::LLT<Mat6> llt(Lambda);
  if (llt.info() != Eigen::Success) return factorizationDamping(Lambda, K, xi);
  const Mat6 Lc = llt.matrixL();                            // Lambda = Lc Lc^T
  const Mat6 Li = Lc.triangularView<Eigen::Lower>().solve(Mat6::Identity());
  const Eigen::SelfAdjointEigenSolver<Mat6> es(Li * K * Li.transpose());  // = V diag(k) V^T
  const Mat6 Q = Lc * es.eigenvectors();                    // Lambda = Q Q^T, K = Q diag(k) Q^T
  const Vec6 d = 2.0 * xi.cwiseProduct(es.eigenvalues().cwiseMax(0.0).cwiseSqrt());
  return Q * d.asDiagonal() * Q.transpose();
}

}  // namespace omniwbc
