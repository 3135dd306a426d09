// Properties every correct rigid-body dynamics must have, on every test robot
// at 100 random states: M symmetric positive definite, RNEA = M qdd + C qd + g,
// M-dot - 2C skew, Christoffel symmetry, kinetic energy link by link, gravity
// as the gradient of the potential energy, forward/inverse consistency and
// energy conservation of a free motion.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

constexpr int kSamples = 100;

double relErr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(1);
    for (int s = 0; s < kSamples; ++s) {
      ASSERT_EQ(crba(m, d, test::randomConfiguration(m, rng)), Status::Ok);
      EXPECT_LT((d.M - d.M.transpose()).cwiseAbs().maxCoeff(), 1e-12) << label;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << label;
    }
  }
}

TEST(Dynamics, InverseDynamicsIsMqddPlusCqdPlusG) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(2);
    double worst = 0, worst_bias = 0;
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng),
                            qdd = test::randomVelocity(m, rng, 3.0);
      ASSERT_EQ(rnea(m, d, q, qd, qdd), Status::Ok);
      const Eigen::VectorXd tau = d.tau;
      EXPECT_EQ(crba(m, d, q), Status::Ok);
      const Eigen::MatrixXd M = d.M;
      EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      EXPECT_EQ(gravityTorques(m, d, q), Status::Ok);
      EXPECT_EQ(nonLinearEffects(m, d, q, qd), Status::Ok);
      worst = std::max(worst, relErr(M * qdd + d.C * qd + d.gravity, tau));
      worst_bias = std::max(worst_bias, relErr(d.C * qd + d.gravity, d.bias));
    }
    EXPECT_LT(worst, 1e-12) << label;
    EXPECT_LT(worst_bias, 1e-12) << label;
  }
}

TEST(Dynamics, MdotMinus2CIsSkewSymmetric) {
  constexpr double h = 1e-6;
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(3);
    double worst = 0;
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
      EXPECT_EQ(crba(m, d, q + h * qd), Status::Ok);
      const Eigen::MatrixXd Mp = d.M;
      EXPECT_EQ(crba(m, d, q - h * qd), Status::Ok);
      const Eigen::MatrixXd Mdot = (Mp - d.M) / (2 * h);
      EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      const Eigen::MatrixXd K = Mdot - 2 * d.C;
      worst = std::max(worst, (K + K.transpose()).cwiseAbs().maxCoeff() / std::max(1.0, Mdot.cwiseAbs().maxCoeff()));
    }
    EXPECT_LT(worst, 1e-7) << label;
  }
}

TEST(Dynamics, CoriolisMatrixHasChristoffelSymmetry) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(4);
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), x = test::randomVelocity(m, rng),
                            y = test::randomVelocity(m, rng);
      EXPECT_EQ(coriolisMatrix(m, d, q, x), Status::Ok);
      const Eigen::VectorXd Cxy = d.C * y;
      EXPECT_EQ(coriolisMatrix(m, d, q, y), Status::Ok);
      EXPECT_LT(relErr(Cxy, d.C * x), 1e-12) << label;
    }
  }
}

TEST(Dynamics, KineticEnergyIsTheSumOverLinks) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(5);
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
      EXPECT_EQ(crba(m, d, q), Status::Ok);
      const double T = 0.5 * qd.dot(d.M * qd);
      EXPECT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);
      EXPECT_NEAR(T, kineticEnergy(m, d), 1e-11 * std::max(1.0, T)) << label;
    }
  }
}

double potentialEnergy(const Model& m, Data& d, const Eigen::VectorXd& q) {
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  double U = 0;
  for (int i = 0; i < m.nv; ++i) U -= m.body_inertia[i].mass * m.gravity.dot(d.oMi[i].act(m.body_inertia[i].com));
  return U;
}

TEST(Dynamics, GravityIsTheGradientOfThePotentialEnergy) {
  constexpr double h = 1e-6;
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(6);
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      Eigen::VectorXd grad(m.nv);
      for (int k = 0; k < m.nv; ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        grad[k] = (potentialEnergy(m, d, qp) - potentialEnergy(m, d, qm)) / (2 * h);
      }
      EXPECT_EQ(gravityTorques(m, d, q), Status::Ok);
      EXPECT_LT((d.gravity - grad).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, grad.cwiseAbs().maxCoeff()))
          << label;
    }
  }
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(7);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng),
                            tau = test::randomVelocity(m, rng, 20.0), tau_ext = test::randomVelocity(m, rng, 5.0);
      ASSERT_EQ(forwardDynamics(m, d, q, qd, tau, tau_ext), Status::Ok);
      const Eigen::VectorXd qdd = d.qdd;
      EXPECT_EQ(rnea(m, d, q, qd, qdd), Status::Ok);
      EXPECT_LT(relErr(d.tau, tau + tau_ext), 1e-9) << label;
    }
  }
}

// A free motion (tau = 0) under gravity conserves T + U; RK4 at 0.5 ms for 1 s.
TEST(Dynamics, FreeMotionConservesEnergy) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(8);
    Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    auto energy = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& xd) {
      EXPECT_EQ(forwardKinematics(m, d, x, xd), Status::Ok);
      return kineticEnergy(m, d) + potentialEnergy(m, d, x);
    };
    auto acc = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& xd) {
      EXPECT_EQ(forwardDynamics(m, d, x, xd, zero, zero), Status::Ok);
      return Eigen::VectorXd(d.qdd);
    };
    const double E0 = energy(q, qd);
    double scale = 0;
    const double dt = 5e-4;
    for (int k = 0; k < 2000; ++k) {
      const Eigen::VectorXd k1v = qd, k1a = acc(q, qd);
      const Eigen::VectorXd k2v = qd + 0.5 * dt * k1a, k2a = acc(q + 0.5 * dt * k1v, k2v);
      const Eigen::VectorXd k3v = qd + 0.5 * dt * k2a, k3a = acc(q + 0.5 * dt * k2v, k3v);
      const Eigen::VectorXd k4v = qd + dt * k3a, k4a = acc(q + dt * k3v, k4v);
      q += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      qd += dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
      EXPECT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);
      scale = std::max(scale, kineticEnergy(m, d));
    }
    EXPECT_NEAR(energy(q, qd), E0, 1e-6 * std::max(1.0, scale)) << label;
  }
}

TEST(Dynamics, AllTermsAgreeWithTheSeparateAlgorithms) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m), e(m);
    std::mt19937 rng(9);
    Matrix6X J(6, m.nv);
    for (int s = 0; s < kSamples; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
      const int f = static_cast<int>(rng() % m.frames.size());
      ASSERT_EQ(computeAllTerms(m, d, q, qd, f), Status::Ok);
      EXPECT_EQ(forwardKinematics(m, e, q, qd), Status::Ok);
      EXPECT_EQ(frameJacobian(m, e, f, J), Status::Ok);
      Vec6 jdqd;
      EXPECT_EQ(frameJdotQd(m, e, f, qd, jdqd), Status::Ok);
      EXPECT_LT((d.J - J).cwiseAbs().maxCoeff(), 1e-12) << label;
      EXPECT_LT((d.jdot_qd - jdqd).norm(), 1e-10 * std::max(1.0, jdqd.norm())) << label;
      EXPECT_LT((d.oMf[f].p - e.oMf[f].p).norm(), 1e-14) << label;
      EXPECT_EQ(crba(m, e, q), Status::Ok);
      EXPECT_EQ(nonLinearEffects(m, e, q, qd), Status::Ok);
      EXPECT_EQ(gravityTorques(m, e, q), Status::Ok);
      EXPECT_LT(relErr(d.M, e.M), 1e-14) << label;
      EXPECT_LT(relErr(d.bias, e.bias), 1e-14) << label;
      EXPECT_LT(relErr(d.gravity, e.gravity), 1e-12) << label;
    }
  }
}

TEST(Dynamics, BadStateGivesAStatus) {
  const Model m = test::allTestRobots().front().model;
  Data d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), bad = q;
  bad[5] = NAN;
  EXPECT_EQ(crba(m, d, bad), Status::NonFinite);
  EXPECT_EQ(rnea(m, d, q, bad, q), Status::NonFinite);
  EXPECT_EQ(rnea(m, d, q, q, Eigen::VectorXd::Zero(3)), Status::InvalidSize);
  EXPECT_EQ(forwardDynamics(m, d, q, q, bad, q), Status::NonFinite);
  EXPECT_EQ(coriolisMatrix(m, d, q, bad), Status::NonFinite);
}

}  // namespace
}  // namespace omniwbc
