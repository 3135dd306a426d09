// The wheel-angle variant (eqs. 2.49-2.51): projected through rolling without
// slip it is the 3-dof model plus the wheels' spin inertia, and it matches MuJoCo.
#include <gtest/gtest.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "omniwbc/model/wheel_joints.hpp"
#include "peers/peers.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

TEST(WheelJoints, StructureOfEq249) {
  const Model m3 = loadDefaultRobot();
  const Model mw = withWheelJoints(m3);
  EXPECT_EQ(mw.nv, 14);
  EXPECT_EQ(mw.n_base, 7);
  Data d(mw);
  std::mt19937 rng(1);
  Eigen::VectorXd q = test::randomConfiguration(mw, rng);
  EXPECT_EQ(crba(mw, d, q), Status::Ok);
  // No direct arm-wheel coupling (the zero blocks of eq. 2.49).
  EXPECT_LT(d.M.block(3, 7, 4, 7).cwiseAbs().maxCoeff(), 1e-12);
  // Total mass unchanged: the wheels moved out of the chassis lump.
  double a = 0, b = 0;
  for (const auto& in : m3.body_inertia) a += in.mass;
  for (const auto& in : mw.body_inertia) b += in.mass;
  EXPECT_NEAR(a, b, 1e-12);
}

TEST(WheelJoints, ProjectedModelIsThe3DofModelPlusSpinInertia) {
  const Model m3 = loadDefaultRobot();
  const Model mw = withWheelJoints(m3);
  Data d3(m3), dw(mw);
  Eigen::MatrixXd T(mw.nv, m3.nv);
  std::mt19937 rng(2);
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q3 = test::randomConfiguration(m3, rng);
    Eigen::VectorXd qw(mw.nv);
    qw << q3.head<3>(), test::randomVelocity(mw, rng, 3.0).head<4>(), q3.tail(7);
    EXPECT_EQ(crba(m3, d3, q3), Status::Ok);
    EXPECT_EQ(crba(mw, dw, qw), Status::Ok);
    ASSERT_EQ(wheelConstraintMatrix(mw, q3[2], T), Status::Ok);
    const Eigen::MatrixXd Mr = T.transpose() * dw.M * T;
    Eigen::MatrixXd expected = d3.M;
    const Eigen::MatrixXd Hq = T.block(3, 0, 4, 3);
    expected.topLeftCorner(3, 3) += m3.wheels[0].inertia.I_com(1, 1) * Hq.transpose() * Hq;
    EXPECT_LT((Mr - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.norm());
    EXPECT_EQ(gravityTorques(m3, d3, q3), Status::Ok);
    EXPECT_EQ(gravityTorques(mw, dw, qw), Status::Ok);
    EXPECT_LT((T.transpose() * dw.gravity - d3.gravity).norm(), 1e-9);
  }
}

TEST(WheelJoints, MatchesMuJoCo) {
  const Model mw = withWheelJoints(loadDefaultRobot());
  peers::MujocoPeer mj(mw);
  Data d(mw);
  std::mt19937 rng(3);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(mw, rng), qd = test::randomVelocity(mw, rng);
    mj.setState(q, qd);
    mj.forwardPositionVelocity();
    EXPECT_EQ(crba(mw, d, q), Status::Ok);
    EXPECT_EQ(nonLinearEffects(mw, d, q, qd), Status::Ok);
    EXPECT_LT((d.M - mj.massMatrix()).norm() / d.M.norm(), 1e-7);
    EXPECT_LT((d.bias - mj.bias()).norm() / std::max(1.0, d.bias.norm()), 1e-7);
  }
}

TEST(WheelJoints, RefusesARobotWithoutWheels) {
  const Model urdf = loadRobot(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  EXPECT_THROW(withWheelJoints(urdf), Error);
}

}  // namespace
}  // namespace omniwbc
