// Damping designs (eqs. 2.64-2.67): the modes of Lambda x'' + D x' + K x = 0.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <random>

#include "omniwbc/control/controller_config.hpp"
#include "omniwbc/control/damping_design.hpp"
#include "omniwbc/control/impedance_law.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/spatial/jacobi_eigen.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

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

// ---- Per-axis ratios (issue 15, item 2) -------------------------------------
//
// The ground truth is the closed loop itself: the eigenvalues s of the state
// matrix [[0, I], [-L^-1 K, -L^-1 D]] of L x'' + D x' + K x = 0, each with its
// damping ratio -Re(s)/|s| (xi <= 1 here) and its eigenvector's position part
// phi. A mode is translational when most of its potential energy
// sum_j K_jj |phi_j|^2 (K diagonal) is in x, y, z.

struct ClosedLoopMode {
  double ratio;              ///< -Re(s) / |s|
  double translational;      ///< share of the potential energy in x, y, z
};

std::vector<ClosedLoopMode> closedLoopModes(const Mat6& L, const Mat6& D, const Mat6& K) {
  Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
  A.topRightCorner<6, 6>().setIdentity();
  A.bottomLeftCorner<6, 6>() = -L.inverse() * K;
  A.bottomRightCorner<6, 6>() = -L.inverse() * D;
  const Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> es(A);
  std::vector<ClosedLoopMode> modes;
  for (int i = 0; i < 12; ++i) {
    const std::complex<double> s = es.eigenvalues()[i];
    double e_t = 0, e_r = 0;
    for (int j = 0; j < 6; ++j) (j < 3 ? e_t : e_r) += K(j, j) * std::norm(es.eigenvectors()(j, i));
    modes.push_back({-s.real() / std::abs(s), e_t / (e_t + e_r)});
  }
  return modes;
}

/// Every closed-loop eigenvalue of a translational mode has the ratio xi_t, of a
/// rotational one xi_r. A mode counts as one or the other when at least
/// kClearModeShare of its energy is there; a mode shared more evenly (near a
/// crossing of a translational and a rotational frequency) may take either
/// ratio, but takes one of them. Returns the number of such shared eigenvalues.
int expectTranslationalAndRotationalRatios(const Mat6& L, const Mat6& D, const Mat6& K, double xi_t, double xi_r,
                                           const std::string& where) {
  int shared = 0, translational = 0, rotational = 0;
  for (const ClosedLoopMode& m : closedLoopModes(L, D, K)) {
    if (m.translational >= kClearModeShare || m.translational <= 1 - kClearModeShare) {
      const bool t = m.translational > 0.5;
      (t ? translational : rotational) += 1;
      EXPECT_NEAR(m.ratio, t ? xi_t : xi_r, 1e-6) << where << (t ? ": translational" : ": rotational")
                                                  << " mode, energy share in x, y, z " << m.translational;
    } else {
      ++shared;
      EXPECT_NEAR(std::min(std::abs(m.ratio - xi_t), std::abs(m.ratio - xi_r)), 0.0, 1e-6) << where;
    }
  }
  EXPECT_LE(translational, 6) << where;  // at most 3 modes of each
  EXPECT_LE(rotational, 6) << where;
  return shared;
}

/// The design of the code before issue 15: xi_i by the order of the sorted
/// generalized eigenvalues (kept here only to show that the test catches it).
Mat6 sortedOrderDesign(const Mat6& L, const Mat6& K, const Vec6& xi) {
  const Mat6 Lc = Eigen::LLT<Mat6>(L).matrixL();
  const Mat6 Li = Lc.inverse();
  const Eigen::SelfAdjointEigenSolver<Mat6> es(Li * K * Li.transpose());
  const Mat6 Q = Lc * es.eigenvectors();
  return Q * (2.0 * xi.cwiseProduct(es.eigenvalues().cwiseSqrt())).asDiagonal() * Q.transpose();
}

Mat6 stiffness(double k_t, double k_r) {
  Mat6 K = Mat6::Zero();
  K.diagonal() << k_t, k_t, k_t, k_r, k_r, k_r;
  return K;
}

Vec6 ratios(double xi_t, double xi_r) {
  Vec6 xi;
  xi << xi_t, xi_t, xi_t, xi_r, xi_r, xi_r;
  return xi;
}

// Lambda and K diagonal: every axis is a mode, and its damping is known in
// closed form, D_jj = 2 xi_j sqrt(K_jj Lambda_jj), D_ij = 0. The masses are
// chosen so that the sorted frequencies interleave translation and rotation
// (omega^2 = 26.7, 66.7, 17.8 | 100, 25, 4 with K_t = 800, K_r = 2).
TEST(DampingDesign, DoubleDiagonalizationOfDiagonalInertiaIsThePerAxisDesign) {
  Vec6 l;
  l << 30, 12, 45, 0.02, 0.08, 0.5;
  const Mat6 L = l.asDiagonal(), K = stiffness(800, 2);
  Vec6 distinct;
  distinct << 0.3, 0.45, 0.6, 0.75, 0.9, 1.0;
  for (const Vec6& xi : {ratios(0.7, 1.0), ratios(1.0, 0.7), distinct}) {
    ModalDamping info;
    const Mat6 D = doubleDiagonalizationDamping(L, K, xi, &info);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        EXPECT_NEAR(D(i, j), i == j ? 2 * xi[j] * std::sqrt(K(j, j) * l[j]) : 0.0, 1e-9 * D.norm())
            << i << "," << j << " xi " << xi.transpose();
    EXPECT_NEAR(info.share.minCoeff(), 1.0, 1e-12);  // every mode lies in one axis
    if (xi == distinct) continue;
    EXPECT_EQ(expectTranslationalAndRotationalRatios(L, D, K, xi[0], xi[3], "diagonal Lambda"), 0);
    // The sorted-order design gives the 3 slowest modes (z, rz, ry: 17.8, 4, 25)
    // the translational ratio: a rotational mode gets xi_t.
    const Mat6 D_sorted = sortedOrderDesign(L, K, xi);
    EXPECT_GT(std::abs(D_sorted(5, 5) - D(5, 5)), 0.1 * D(5, 5));
  }
}

// The robots' own task-space inertia (tool frame, in the tool's axes, as the
// controller sees it) at random configurations, whole body and arm alone, with
// the thesis' Gazebo rotational stiffness: K_t = 800 N/m, K_r = 2 Nm/rad.
TEST(DampingDesign, DoubleDiagonalizationGivesTranslationalAndRotationalModesTheirOwnRatioOnTheRobots) {
  std::mt19937 rng(15);
  const Mat6 K = stiffness(800, 2);
  int checked = 0, sorted_wrong = 0, shared = 0;
  double worst_sorted = 0.0;
  for (const test::NamedRobot& robot : test::allTestRobots()) {
    const Model& m = robot.model;
    Data data(m);
    for (Bodies bodies : {Bodies::Whole, Bodies::Arm}) {
      TaskSpace ts(m, bodies);
      TaskSpaceOptions options;
      options.with_mu = false;
      options.with_nullspace = false;
      for (int c = 0; c < 25; ++c) {
        const Eigen::VectorXd q = test::randomConfiguration(m, rng);
        ASSERT_EQ(computeAllTerms(m, data, q, Eigen::VectorXd::Zero(m.nv), m.tool_frame), Status::Ok);
        if (computeTaskSpace(m, data, m.tool_frame, ts, options) != Status::Ok) continue;  // singular
        const Mat6 L = taskMatrixInD(data.oMf[m.tool_frame].R, ts.Lambda);
        for (const auto& [xi_t, xi_r] : {std::pair{0.7, 1.0}, std::pair{1.0, 0.7}}) {
          const std::string where = robot.label + (bodies == Bodies::Whole ? " whole" : " arm") + " #" +
                                    std::to_string(c) + " xi_t " + std::to_string(xi_t);
          ModalDamping info;
          const Mat6 D = doubleDiagonalizationDamping(L, K, ratios(xi_t, xi_r), &info);
          ASSERT_FALSE(info.factorization_fallback);
          shared += expectTranslationalAndRotationalRatios(L, D, K, xi_t, xi_r, where);
          EXPECT_EQ((info.xi.array() == xi_t).count(), 3) << where;  // one mode per axis
          // The same check on the sorted-order design.
          double worst = 0;
          for (const ClosedLoopMode& mode : closedLoopModes(L, sortedOrderDesign(L, K, ratios(xi_t, xi_r)), K))
            if (mode.translational >= kClearModeShare || mode.translational <= 1 - kClearModeShare)
              worst = std::max(worst, std::abs(mode.ratio - (mode.translational > 0.5 ? xi_t : xi_r)));
          worst_sorted = std::max(worst_sorted, worst);
          sorted_wrong += worst > 0.05;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 300);
  // Shared modes are the exception (measured: see docs/control.md).
  EXPECT_LT(shared, checked * 12 / 20) << shared << " of " << 12 * checked << " eigenvalues";  // < 5 %
  // The sorted order gives clear modes the wrong ratio on most of these.
  EXPECT_GT(sorted_wrong, checked / 2);
  RecordProperty("shared_eigenvalues", std::to_string(shared) + " of " + std::to_string(12 * checked));
  RecordProperty("sorted_order_wrong", std::to_string(sorted_wrong) + " of " + std::to_string(checked));
  RecordProperty("sorted_order_worst_ratio_error", std::to_string(worst_sorted));
}

// The thesis' whole-body start posture (scenarios/thesis/whole_body.yaml), the
// Panda on the base: the closed-loop ratios per mode, before and after.
TEST(DampingDesign, DoubleDiagonalizationAtTheThesisPostureBeforeAndAfter) {
  const Model m = loadDefaultRobot();
  Data data(m);
  Eigen::VectorXd q(m.nv);
  q << 0, 0, 0, 0, 0, 0, -2.3, 0, 2.4, 0.8;
  ASSERT_EQ(computeAllTerms(m, data, q, Eigen::VectorXd::Zero(m.nv), m.tool_frame), Status::Ok);
  const Mat6 K = stiffness(800, 2);
  for (Bodies bodies : {Bodies::Whole, Bodies::Arm}) {
    TaskSpace ts(m, bodies);
    ASSERT_EQ(computeTaskSpace(m, data, m.tool_frame, ts), Status::Ok);
    const Mat6 L = taskMatrixInD(data.oMf[m.tool_frame].R, ts.Lambda);
    for (const auto& [xi_t, xi_r] : {std::pair{0.7, 1.0}, std::pair{1.0, 0.7}}) {
      const std::string where = std::string(bodies == Bodies::Whole ? "whole" : "arm") + " xi_t " + std::to_string(xi_t);
      const Mat6 D = doubleDiagonalizationDamping(L, K, ratios(xi_t, xi_r));
      EXPECT_EQ(expectTranslationalAndRotationalRatios(L, D, K, xi_t, xi_r, where), 0) << where;
      std::string before, after;
      int wrong = 0;
      for (const ClosedLoopMode& c : closedLoopModes(L, sortedOrderDesign(L, K, ratios(xi_t, xi_r)), K)) {
        before += (c.translational > 0.5 ? " t:" : " r:") + std::to_string(c.ratio).substr(0, 5);
        wrong += std::abs(c.ratio - (c.translational > 0.5 ? xi_t : xi_r)) > 0.05;
      }
      for (const ClosedLoopMode& c : closedLoopModes(L, D, K))
        after += (c.translational > 0.5 ? " t:" : " r:") + std::to_string(c.ratio).substr(0, 5);
      EXPECT_GT(wrong, 0) << where << ": the sorted order was right here:" << before;
      RecordProperty(where + " before", before);
      RecordProperty(where + " after", after);
    }
  }
}

// Where a mode is shared between axes of different ratios the rule still gives
// one ratio per mode, exact in closed loop, with as many modes per ratio as
// axes: here Lambda couples x with ry strongly (a tool far from the wrist).
TEST(DampingDesign, DoubleDiagonalizationOfCoupledModesKeepsOneRatioPerModeAndTheCounts) {
  std::mt19937 rng(16);
  for (int s = 0; s < 50; ++s) {
    const Mat6 L = randomSpd(rng, 2.0), K = randomSpd(rng, 500.0);
    Vec6 xi;
    xi << 0.2, 0.4, 0.4, 0.7, 0.7, 1.0;
    ModalDamping info;
    const Mat6 D = doubleDiagonalizationDamping(L, K, xi, &info);
    // Closed loop: the 12 ratios are those given to the modes, each twice.
    std::vector<double> given;
    for (int i = 0; i < 6; ++i) given.insert(given.end(), 2, info.xi[i]);
    std::sort(given.begin(), given.end());
    const std::vector<double> measured = dampingRatios(L, D, K);
    for (int i = 0; i < 12; ++i) EXPECT_NEAR(measured[i], given[i], 1e-6);
    // The multiset of ratios is xi's: one mode per axis.
    std::vector<double> a(info.xi.data(), info.xi.data() + 6), b(xi.data(), xi.data() + 6);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
    // Participation: columns and rows sum to 1; shares are group sums of it.
    EXPECT_LT((info.participation.colwise().sum() - Eigen::RowVectorXd::Ones(6)).norm(), 1e-9);
    EXPECT_LT((info.participation.rowwise().sum() - Eigen::VectorXd::Ones(6)).norm(), 1e-9);
    // The split is the best one: no swap of two modes' ratios raises the total share.
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) {
        if (info.xi[i] == info.xi[j]) continue;
        double in_i_of_j = 0, in_j_of_i = 0;
        for (int r = 0; r < 6; ++r) {
          if (xi[r] == info.xi[j]) in_i_of_j += info.participation(r, i);
          if (xi[r] == info.xi[i]) in_j_of_i += info.participation(r, j);
        }
        EXPECT_LE(in_i_of_j + in_j_of_i, info.share[i] + info.share[j] + 1e-12);
      }
  }
}

TEST(DampingDesign, DoubleDiagonalizationIsAllocationFree) {
  std::mt19937 rng(17);
  const Mat6 L = randomSpd(rng, 2.0), K = randomSpd(rng, 500.0);
  Vec6 xi;
  xi << 0.3, 0.45, 0.6, 0.75, 0.9, 1.0;  // 720 splits
  ModalDamping info;
  Mat6 D = Mat6::Zero();
  test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) D += doubleDiagonalizationDamping(L, K, xi, &info);
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(D.allFinite());
}

ControllerConfig doubleDiagonalizationConfig(const Vec6& xi) {
  ControllerConfig c;
  c.mode = Bodies::Arm;
  c.impedance.design = DampingDesign::DoubleDiagonalization;
  c.impedance.K = stiffness(800, 2);
  c.impedance.xi = xi;
  return c;
}

std::string configError(const Model& m, const ControllerConfig& c) {
  try {
    (void)completeConfig(m, c);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// What cannot be mapped is refused when the controller is configured.
TEST(DampingDesign, ConfigurationRefusesRatiosTheModesCannotTake) {
  const Model m = loadDefaultRobot();
  EXPECT_EQ(configError(m, doubleDiagonalizationConfig(ratios(0.7, 1.0))), "");
  // K couples x and ry, which have different ratios.
  ControllerConfig c = doubleDiagonalizationConfig(ratios(0.7, 1.0));
  c.impedance.K(0, 4) = c.impedance.K(4, 0) = 20;
  const std::string e = configError(m, c);
  EXPECT_NE(e.find("controller.impedance.xi"), std::string::npos) << e;
  EXPECT_NE(e.find("axes x and ry"), std::string::npos) << e;
  c.impedance.xi = Vec6::Constant(0.7);  // the same ratio: fine
  EXPECT_EQ(configError(m, c), "");
  c.impedance.xi = ratios(0.7, 1.0);
  c.impedance.design = DampingDesign::Factorization;  // eq. 2.67 takes any xi
  EXPECT_EQ(configError(m, c), "");
  // Inertia shaping: Lambda_d is constant, so its modes are checked.
  c = doubleDiagonalizationConfig(ratios(0.7, 1.0));
  c.shaping.enabled = true;
  c.shaping.Lambda_d = Vec6(4, 5, 6, 0.02, 0.012, 0.03).asDiagonal();
  EXPECT_EQ(configError(m, c), "");
  // x and ry with equal frequencies on their own (800/4 = 2/0.01) and a small
  // coupling: the modes are x +- ry (scaled), each half translation, half rotation.
  c.shaping.Lambda_d(4, 4) = 0.01;
  c.shaping.Lambda_d(0, 4) = c.shaping.Lambda_d(4, 0) = 0.02;
  ModalDamping info;
  (void)doubleDiagonalizationDamping(c.shaping.Lambda_d, c.impedance.K, c.impedance.xi, &info);
  EXPECT_NEAR(info.share.minCoeff(), 0.5, 1e-6);
  const std::string e2 = configError(m, c);
  EXPECT_NE(e2.find("shaping.Lambda_d"), std::string::npos) << e2;
  EXPECT_NE(e2.find("shared between axes"), std::string::npos) << e2;
  c.impedance.xi = Vec6::Constant(1.0);
  EXPECT_EQ(configError(m, c), "");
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
