// Damping designs (eqs. 2.64-2.67): the modes of Lambda x'' + D x' + K x = 0.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "omniwbc/control/damping_design.hpp"
#include "omniwbc/spatial/jacobi_eigen.hpp"

namespace omniwbc {
namespace {

Mat6 randomSpd(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  Mat6 A;
  for (int i = 0; i < 36; ++i) A(i) = u(rng);
  return scale * (A * A.transpose() + 0.5 * Mat6::Identity());
}

/// Damping ratios -Re(s)/|s| of the 12 closed-loop eigenvalues, sorted.
std::vector<double> dampingRatios(const Mat6& L, const Mat6& D, const Mat6& K) {
  Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
  A.topRightCorner<6, 6>().setIdentity();
  A.bottomLeftCorner<6, 6>() = -L.inverse() * K;
  A.bottomRightCorner<6, 6>() = -L.inverse() * D;
  const Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> es(A);
  std::vector<double> r;
  for (int i = 0; i < 12; ++i) r.push_back(-es.eigenvalues()[i].real() / std::abs(es.eigenvalues()[i]));
  std::sort(r.begin(), r.end());
  return r;
}

TEST(DampingDesign, DoubleDiagonalizationGivesEveryModeItsRatio) {
  std::mt19937 rng(1);
  for (int s = 0; s < 50; ++s) {
    const Mat6 L = randomSpd(rng, 5.0), K = randomSpd(rng, 1000.0);
    for (double xi : {0.2, 0.7}) {
      const Mat6 D = doubleDiagonalizationDamping(L, K, Vec6::Constant(xi));
      for (double r : dampingRatios(L, D, K)) EXPECT_NEAR(r, xi, 1e-6);
    }
  }
}

TEST(DampingDesign, FactorizationIsExactWhenInertiaAndStiffnessCommute) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.5, 5);
  for (int s = 0; s < 50; ++s) {
    Vec6 l, k;
    for (int i = 0; i < 6; ++i) l[i] = u(rng), k[i] = 200 * u(rng);
    const Mat6 L = l.asDiagonal(), K = k.asDiagonal();
    Vec6 xi;
    xi << 0.1, 0.3, 0.5, 0.7, 0.9, 1.0;
    const Mat6 D = factorizationDamping(L, K, xi);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(D(i, i), 2 * xi[i] * std::sqrt(l[i] * k[i]), 1e-9);
    EXPECT_LT((D - Mat6(D.diagonal().asDiagonal())).norm(), 1e-12);
    // xi = 0: undamped (purely imaginary eigenvalues).
    for (double r : dampingRatios(L, factorizationDamping(L, K, Vec6::Zero()), K)) EXPECT_NEAR(r, 0.0, 1e-9);
  }
}

TEST(DampingDesign, FactorizationIsSymmetricPositiveDefiniteForFullMatrices) {
  std::mt19937 rng(3);
  for (int s = 0; s < 50; ++s) {
    const Mat6 L = randomSpd(rng, 5.0), K = randomSpd(rng, 1000.0);
    const Mat6 D = factorizationDamping(L, K, Vec6::Constant(1.0));
    EXPECT_LT((D - D.transpose()).norm(), 1e-9 * D.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6>(D).eigenvalues().minCoeff(), 0.0);
    for (double r : dampingRatios(L, D, K)) EXPECT_GT(r, 0.0);  // every mode damped
  }
}

TEST(WarmSymmetricEigen6, MatchesEigensDecompositionColdAndWarmWithBoundedSweeps) {
  std::mt19937 rng(4);
  WarmSymmetricEigen6 jacobi;
  for (int s = 0; s < 50; ++s) {
    const Mat6 A = randomSpd(rng, 5.0);
    jacobi.reset();
    const int cold = jacobi.compute(A);
    EXPECT_LE(cold, WarmSymmetricEigen6::kMaxSweeps - 2);  // converged, not cut off
    const Mat6& V = jacobi.eigenvectors();
    EXPECT_LT((V * jacobi.eigenvalues().asDiagonal() * V.transpose() - A).norm(), 1e-12 * A.norm());
    EXPECT_LT((V.transpose() * V - Mat6::Identity()).norm(), 1e-13);
    EXPECT_LT((jacobi.sqrtMatrix() - symmetricSqrt(A)).norm(), 1e-10 * std::sqrt(A.norm()));
    // A small change (one control cycle): the warm start needs far fewer sweeps.
    const Mat6 dA = 1e-4 * randomSpd(rng, 1.0);
    const int warm = jacobi.compute(A + dA);
    EXPECT_LE(warm, 3);
    EXPECT_LT(warm, cold);
    EXPECT_LT((jacobi.sqrtMatrix() - symmetricSqrt(A + dA)).norm(), 1e-10 * std::sqrt(A.norm()));
  }
  // A NaN restarts it instead of poisoning the warm start.
  Mat6 bad = Mat6::Identity();
  bad(2, 3) = NAN;
  jacobi.compute(bad);
  EXPECT_TRUE(jacobi.eigenvectors().isIdentity());
  jacobi.compute(2.0 * Mat6::Identity());
  EXPECT_NEAR(jacobi.eigenvalues().sum(), 12.0, 1e-12);
}

// A loose tolerance (the controller's) stops after about one sweep; the root is
// still exact to third order in the residual, which V diag(sqrt e) V^T alone
// is not.
TEST(WarmSymmetricEigen6, LooseToleranceRootIsCorrectedForTheResidual) {
  std::mt19937 rng(6);
  WarmSymmetricEigen6 jacobi;
  const Mat6 A0 = randomSpd(rng, 5.0), dA = randomSpd(rng, 1.0);
  double worst = 0, worst_uncorrected = 0;
  int sweeps = 0;
  for (int k = 0; k < 200; ++k) {
    // A smooth path, like Lambda over 1 ms cycles, with eigenvalues 1e3 apart.
    Mat6 A = A0 + 0.05 * std::sin(1e-2 * k) * dA;
    A.diagonal().head<3>() *= 1e3;
    const int used = jacobi.compute(A, 1e-5);
    if (k < 5) continue;  // the cold start
    sweeps += used;
    const Mat6 exact = symmetricSqrt(A);
    const Mat6& V = jacobi.eigenvectors();
    const Mat6 plain = V * jacobi.eigenvalues().cwiseSqrt().asDiagonal() * V.transpose();
    worst = std::max(worst, (jacobi.sqrtMatrix() - exact).norm() / exact.norm());
    worst_uncorrected = std::max(worst_uncorrected, (plain - exact).norm() / exact.norm());
  }
  EXPECT_LE(sweeps, 195 * 2);       // about one sweep a call
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(worst_uncorrected, 1e3 * worst);  // the correction is what makes it exact
}

TEST(DampingDesign, FactorizationFromRootsEqualsTheDesign) {
  std::mt19937 rng(5);
  for (int s = 0; s < 20; ++s) {
    const Mat6 L = randomSpd(rng, 5.0), K = randomSpd(rng, 1000.0);
    const Vec6 xi = Vec6::Constant(0.7);
    EXPECT_LT((factorizationDampingFromRoots(symmetricSqrt(L), symmetricSqrt(K), xi) - factorizationDamping(L, K, xi))
                  .norm(),
              1e-12 * factorizationDamping(L, K, xi).norm());
  }
}

}  // namespace
}  // namespace omniwbc
