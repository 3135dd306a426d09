// URDF import: general origins and axes, merged fixed joints, every inertial,
// and a cross-check of the URDF and YAML (modified DH) readers on the same robot.
#include <gtest/gtest.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

TEST(Urdf, SameRobotAsYamlGivesTheSameModel) {
  const Model yaml = loadDefaultRobot();
  const Model urdf = loadRobot(test::sourcePath("tests/data/rbkairos_panda.urdf"));
  ASSERT_EQ(yaml.nv, urdf.nv);
  // Bodies: the same inertias (wheels lumped by the YAML reader, merged over
  // fixed joints by the URDF reader; the hand merged from a frame / a link).
  for (int i = 0; i < yaml.nv; ++i) {
    const Inertia &a = yaml.body_inertia[i], &b = urdf.body_inertia[i];
    EXPECT_NEAR(a.mass, b.mass, 1e-12) << i;
    EXPECT_LT((a.com - b.com).norm(), 1e-12) << i;
    EXPECT_LT((a.I_com - b.I_com).cwiseAbs().maxCoeff(), 1e-12) << i;
    if (i >= Model::kBaseDofs) EXPECT_EQ(yaml.limits[i].q_max, urdf.limits[i].q_max) << i;
  }
  EXPECT_EQ(urdf.frames[urdf.tool_frame].name, "panda_tcp");
  EXPECT_EQ(urdf.frames[urdf.arm_base_frame].name, "panda_link0");
  EXPECT_NEAR(urdf.base_height, 0.345, 1e-15);
  Data dy(yaml), du(urdf);
  std::mt19937 rng(6);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(yaml, rng);
    EXPECT_EQ(forwardKinematics(yaml, dy, q), Status::Ok);
    EXPECT_EQ(forwardKinematics(urdf, du, q), Status::Ok);
    for (const char* f : {"panda_link1", "panda_link4", "panda_link7", "panda_flange", "panda_hand", "panda_tcp",
                          "wheel_rear_left"}) {
      const SE3 &a = dy.oMf[yaml.frameId(f)], &b = du.oMf[urdf.frameId(f)];
      ASSERT_LT((a.p - b.p).norm(), 1e-12) << f;
      ASSERT_LT((a.R - b.R).cwiseAbs().maxCoeff(), 1e-12) << f;
    }
  }
}

TEST(Urdf, GeneralRobotMergesFixedLinksAndKeepsEveryInertial) {
  const Model m = loadRobot(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  EXPECT_EQ(m.nv, 8);
  double mass = 0;
  for (const auto& in : m.body_inertia) mass += in.mass;
  // slider_x 2 + slider_y 1.5 + chassis 80 + deck 5 + l1 3 + l2 2.5 + l3 1.2 + l4 0.8 + sensor 0.3 + b1 0.7
  EXPECT_NEAR(mass, 97.0, 1e-12);
  EXPECT_NEAR(m.body_inertia[0].mass, 2.0, 1e-12);   // intermediate base links count
  EXPECT_NEAR(m.body_inertia[1].mass, 1.5, 1e-12);
  EXPECT_NEAR(m.body_inertia[2].mass, 85.0, 1e-12);  // chassis + deck over a fixed joint
  EXPECT_NEAR(m.body_inertia[6].mass, 1.1, 1e-12);   // l4 + sensor
  EXPECT_EQ(m.frames[m.tool_frame].name, "tip");
  EXPECT_EQ(m.frames[m.arm_base_frame].name, "deck");
  EXPECT_NEAR(m.base_height, 0.35, 1e-15);
  // The deck's COM, in the chassis frame: deck origin + R(0.5) (0, 0, 0.02).
  const Inertia& c = m.body_inertia[2];
  const Vec3 chassis_com = Vec3(0.05, -0.02, 0.1), deck_com = Vec3(0.2, 0.1, 0.32);
  EXPECT_LT((c.com - (80 * chassis_com + 5 * deck_com) / 85).norm(), 1e-12);
  // Tip position at q = 0 from the URDF origins, composed by hand.
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  SE3 X(Mat3::Identity(), Vec3(0.1, -0.2, 0.3));
  X = X * SE3(Mat3::Identity(), Vec3(0, 0, 0.05)) * SE3(rpyToRotation(Vec3(0, 0, 0.4)), Vec3::Zero());
  X = X * SE3(rpyToRotation(Vec3(0, 0, 0.5)), Vec3(0.2, 0.1, 0.3));
  X = X * SE3(rpyToRotation(Vec3(0.1, -0.2, 0.3)), Vec3(0, 0, 0.1));
  X = X * SE3(rpyToRotation(Vec3(1.5707963, 0, 0)), Vec3(0.02, 0, 0.2));
  X = X * SE3(rpyToRotation(Vec3(0, 1.0, 0)), Vec3(0.3, 0, 0));
  X = X * SE3(rpyToRotation(Vec3(-0.7, 0.4, 2.0)), Vec3(0.05, 0.05, 0.1));
  X = X * SE3(rpyToRotation(Vec3(0.3, 0, 0)), Vec3(0, 0, 0.08)) * SE3(Mat3::Identity(), Vec3(0.01, 0, 0.05));
  EXPECT_LT((d.oMf[m.tool_frame].p - X.p).norm(), 1e-12);
  EXPECT_LT((d.oMf[m.tool_frame].R - X.R).cwiseAbs().maxCoeff(), 1e-12);
  // The prismatic joint j3 translates the tip by q along its normalised axis (1, 0, 1)/sqrt 2.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q[5] = 0.1;
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  EXPECT_NEAR((d.oMf[m.tool_frame].p - X.p).norm(), 0.1, 1e-12);
}

const char* kHead = R"(<?xml version="1.0"?><robot name="bad">
  <link name="world"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
)";
const char* kBase = R"(
  <joint name="jx" type="prismatic"><parent link="world"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jy" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jz" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/></joint>
)";

void expectUrdfError(const std::string& body, std::initializer_list<std::string> fragments) {
  try {
    loadRobotUrdf(std::string(kHead) + body + "</robot>", "bad.urdf");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.urdf", 0), 0u) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

const char* kArm = R"(<joint name="j1" type="revolute"><parent link="c"/><child link="d"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)";

TEST(UrdfErrors, ValidMinimalRobotLoads) {
  EXPECT_NO_THROW(loadRobotUrdf(std::string(kHead) + kBase + kArm + "</robot>", "ok.urdf"));
}

TEST(UrdfErrors, UnknownParentLink) {
  expectUrdfError(std::string(kBase) + R"(<joint name="j1" type="revolute"><parent link="nope"/><child link="d"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)",
                  {"invalid URDF", "nope"});
}

TEST(UrdfErrors, KinematicLoop) {
  expectUrdfError(std::string(kBase) + kArm + R"(<joint name="j2" type="fixed"><parent link="d"/><child link="c"/></joint>)",
                  {"kinematic loop"});
}

TEST(UrdfErrors, FloatingJoint) {
  expectUrdfError(R"(<joint name="free" type="floating"><parent link="world"/><child link="a"/></joint>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="f1" type="fixed"><parent link="b"/><child link="c"/></joint>
    <joint name="f2" type="fixed"><parent link="c"/><child link="d"/></joint>)",
                  {"joint 'free'", "floating"});
}

TEST(UrdfErrors, BaseJointsInTheWrongOrder) {
  expectUrdfError(R"(<joint name="jz" type="continuous"><parent link="world"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="jx" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jy" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)" + std::string(kArm),
                  {"joint 'jz'", "must be prismatic along world x"});
}

TEST(UrdfErrors, NegativeMass) {
  expectUrdfError(std::string(kBase) + kArm + R"(<link name="e"><inertial><mass value="-1"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="fe" type="fixed"><parent link="d"/><child link="e"/></joint>)",
                  {"link 'e'", "negative mass"});
}

TEST(UrdfErrors, InertiaViolatingTriangleInequality) {
  expectUrdfError(std::string(kBase) + kArm + R"(<link name="e"><inertial><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial></link>
    <joint name="fe" type="fixed"><parent link="d"/><child link="e"/></joint>)",
                  {"link 'e'", "triangle inequality"});
}

TEST(UrdfErrors, NotXml) { expectUrdfError("<joint", {"invalid URDF"}); }

}  // namespace
}  // namespace omniwbc
