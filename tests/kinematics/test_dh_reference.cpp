// The arm kinematics against an independent implementation of the DH tables:
// eq. 2.21 (modified DH) for the Panda and the standard DH matrix for the UR5e,
// retyped here from ../shared/reference/robot-facts.md.
#include <gtest/gtest.h>

#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

struct DhRow {
  double a, d, alpha;
};
const DhRow kPanda[] = {{0, 0.333, 0},           {0, 0, -M_PI / 2},    {0, 0.316, M_PI / 2}, {0.0825, 0, M_PI / 2},
                        {-0.0825, 0.384, -M_PI / 2}, {0, 0, M_PI / 2}, {0.088, 0, M_PI / 2}};
const DhRow kUr5e[] = {{0, 0.1625, M_PI / 2}, {-0.425, 0, 0},        {-0.3922, 0, 0},
                       {0, 0.1333, M_PI / 2}, {0, 0.0997, -M_PI / 2}, {0, 0.0996, 0}};

// Eq. 2.21, written out element by element.
Eigen::Matrix4d mdh(double a_prev, double alpha_prev, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha_prev), sa = std::sin(alpha_prev);
  Eigen::Matrix4d T;
  T << ct, -st, 0, a_prev, st * ca, ct * ca, -sa, -d * sa, st * sa, ct * sa, ca, d * ca, 0, 0, 0, 1;
  return T;
}

Eigen::Matrix4d sdh(double a, double alpha, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d T;
  T << ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1;
  return T;
}

Eigen::Matrix4d relative(const Data& d, int from, int to) {
  return (d.oMf[from].inverse() * d.oMf[to]).matrix();
}

TEST(DhReference, PandaFlangeAtZeroIsAtThePublishedPosition) {
  const Model m = loadDefaultRobot();
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  const Eigen::Matrix4d A_T_F = relative(d, m.arm_base_frame, m.flange_frame);
  EXPECT_NEAR(A_T_F(0, 3), 0.088, 1e-12);
  EXPECT_NEAR(A_T_F(1, 3), 0.0, 1e-12);
  EXPECT_NEAR(A_T_F(2, 3), 0.926, 1e-12);
}

TEST(DhReference, PandaLinkFramesAndArmJacobianFollowEq221And223) {
  const Model m = loadDefaultRobot();
  Data d(m);
  std::mt19937 rng(21);
  Matrix6X Ja(6, m.armDofs());
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    std::vector<Eigen::Matrix4d> frames;
    for (int i = 0; i < 7; ++i) {
      T = T * mdh(kPanda[i].a, kPanda[i].alpha, kPanda[i].d, q[3 + i]);
      frames.push_back(T);
      const int f = m.frameId("panda_link" + std::to_string(i + 1));
      ASSERT_LT((relative(d, m.arm_base_frame, f) - T).cwiseAbs().maxCoeff(), 1e-12) << "link " << i + 1;
    }
    Eigen::Matrix4d Tf = Eigen::Matrix4d::Identity();
    Tf(2, 3) = 0.107;
    const Vec3 pe = (T * Tf).block<3, 1>(0, 3);
    ASSERT_EQ(armJacobian(m, d, m.flange_frame, Ja), Status::Ok);
    for (int i = 0; i < 7; ++i) {  // eq. 2.23, in A
      const Vec3 z = frames[i].block<3, 1>(0, 2), p = frames[i].block<3, 1>(0, 3);
      EXPECT_LT((Ja.block<3, 1>(0, i) - z.cross(pe - p)).norm(), 1e-12);
      EXPECT_LT((Ja.block<3, 1>(3, i) - z).norm(), 1e-12);
    }
  }
}

TEST(DhReference, Ur5eFollowsTheStandardDhTable) {
  const Model m = loadRobot(test::sourcePath("robots/rbkairos_ur5e.yaml"));
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  // Known UR geometry at q = 0: x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
  const Eigen::Matrix4d T0 = relative(d, m.arm_base_frame, m.flange_frame);
  EXPECT_NEAR(T0(0, 3), -0.8172, 1e-12);
  EXPECT_NEAR(T0(1, 3), -0.2329, 1e-12);
  EXPECT_NEAR(T0(2, 3), 0.0628, 1e-12);
  std::mt19937 rng(4);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 6; ++i) {
      T = T * sdh(kUr5e[i].a, kUr5e[i].alpha, kUr5e[i].d, q[3 + i]);
      const int f = m.frameId("ur5e_link" + std::to_string(i + 1));
      ASSERT_LT((relative(d, m.arm_base_frame, f) - T).cwiseAbs().maxCoeff(), 1e-12) << "link " << i + 1;
    }
  }
}

TEST(DhReference, VehicleFrameFollowsEq232) {
  const Model m = loadDefaultRobot();
  Data d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q.head<3>() << 1.5, -0.7, 2.1;
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  const SE3& V = d.oMf[m.vehicle_frame];
  EXPECT_LT((V.R - rotZ(2.1)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((V.p - Vec3(1.5, -0.7, 0.345)).norm(), 1e-15);
}

}  // namespace
}  // namespace omniwbc
