// omniwbc against independent libraries: MuJoCo 2.2.2 (whole body, from the
// exported MJCF) and KDL (the arm chain), at 100 random states per robot.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "peers/peers.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

TEST(MuJoCo, MassMatrixAndBiasAgreeOnEveryRobot) {
  for (const auto& [label, m] : test::allTestRobots()) {
    peers::MujocoPeer mj(m);
    Data d(m);
    std::mt19937 rng(31);
    double worst_M = 0, worst_b = 0;
    for (int s = 0; s < 100; ++s) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
      mj.setState(q, qd);
      mj.forwardPositionVelocity();
      EXPECT_EQ(crba(m, d, q), Status::Ok);
      EXPECT_EQ(nonLinearEffects(m, d, q, qd), Status::Ok);
      worst_M = std::max(worst_M, rel(d.M, mj.massMatrix()));
      worst_b = std::max(worst_b, rel(d.bias, mj.bias()));
    }
    EXPECT_LT(worst_M, 1e-7) << label;
    EXPECT_LT(worst_b, 1e-7) << label;
    RecordProperty(label + "_worst_rel_M", std::to_string(worst_M));
    std::printf("%s: worst relative difference to MuJoCo: M %.2e, bias %.2e\n", label.c_str(), worst_M, worst_b);
  }
}

TEST(KDL, ArmMassCoriolisAndGravityAgree) {
  for (const auto& [label, m] : test::allTestRobots()) {
    if (label == "test_mobile_arm_urdf") continue;  // branched: not a KDL chain
    const KDL::Chain chain = peers::kdlArmChain(m);
    KDL::ChainDynParam dyn(chain, KDL::Vector(m.gravity.x(), m.gravity.y(), m.gravity.z()));
    KDL::ChainFkSolverPos_recursive fk(chain);
    const int na = m.armDofs();
    KDL::JntArray q_k(na), qd_k(na), cor(na), grav(na);
    KDL::JntSpaceInertiaMatrix M_k(na);
    Data d(m);
    std::mt19937 rng(32);
    double worst_M = 0, worst_c = 0, worst_g = 0, worst_fk = 0;
    for (int s = 0; s < 100; ++s) {
      Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
      q.head<3>().setZero();  // the chain is rooted at the chassis, base held at the origin
      qd.head<3>().setZero();
      q_k.data = q.tail(na);
      qd_k.data = qd.tail(na);
      ASSERT_GE(dyn.JntToMass(q_k, M_k), 0);
      ASSERT_GE(dyn.JntToCoriolis(q_k, qd_k, cor), 0);
      ASSERT_GE(dyn.JntToGravity(q_k, grav), 0);
      EXPECT_EQ(crba(m, d, q), Status::Ok);
      EXPECT_EQ(gravityTorques(m, d, q), Status::Ok);
      EXPECT_EQ(nonLinearEffects(m, d, q, qd), Status::Ok);
      worst_M = std::max(worst_M, rel(d.M.bottomRightCorner(na, na), M_k.data));
      worst_g = std::max(worst_g, rel(d.gravity.tail(na), grav.data));
      worst_c = std::max(worst_c, rel((d.bias - d.gravity).tail(na), cor.data));
      KDL::Frame tip;
      fk.JntToCart(q_k, tip);
      EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
      const SE3 X = d.oMi[Model::kChassisBody].inverse() * d.oMi[m.nv - 1];
      worst_fk = std::max(worst_fk, (X.p - Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z())).norm());
    }
    EXPECT_LT(worst_M, 1e-10) << label;
    EXPECT_LT(worst_c, 1e-10) << label;
    EXPECT_LT(worst_g, 1e-10) << label;
    EXPECT_LT(worst_fk, 1e-12) << label;
    std::printf("%s: worst relative difference to KDL: M %.2e, C qd %.2e, g %.2e\n", label.c_str(), worst_M,
                worst_c, worst_g);
  }
}

}  // namespace
}  // namespace omniwbc
