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


// ---- Strict numbers (issue 17, item 1): every number urdfdom reads is one plain
// decimal number, finite and in range, refused naming file:line:col, the element
// path and the attribute. ------------------------------------------------------

/// "file:line:col" of the first occurrence of `needle` in `text`, counted here from the text.
std::string lineColOf(const std::string& file, const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << needle << "' not in the text";
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t k = 0; k < at; ++k)
    if (text[k] == '\n') ++line, line_start = k + 1;
  return file + ":" + std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

std::string withValue(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the URDF";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string urdfError(const std::string& text, const std::string& file) {
  try {
    loadRobotUrdf(text, file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

double totalMass(const Model& m) {
  double s = 0;
  for (const auto& in : m.body_inertia) s += in.mass;
  return s;
}

TEST(UrdfNumbers, BadMassIsRefusedNamingFileLineColumnLinkElementAndAttribute) {
  const std::string good = test::readFile(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  // Before: each of these became a massless slider_x (94 or 95 kg instead of 97), exit 0.
  const std::pair<const char*, const char*> cases[] = {
      {"nan", "not a finite number"}, {"inf", "not a finite number"},       {"-inf", "not a finite number"},
      {"three", "not a number"},      {"1e400", "out of the range"},        {"2.0abc", "text after the number"},
      {"", "empty"},                  {" 2.0", "no spaces"},                {"2.0 ", "no spaces"},
      {"0x10", "not a number"},       {"2,0", "not a number"},              {"-1", "negative mass"},
      {"1e7", "must be in [0, 1e6] kg"}, {"&#50;", "without entities"}};
  for (const auto& [value, problem] : cases) {
    const std::string bad = withValue(good, "<mass value=\"2.0\"/>", std::string("<mass value=\"") + value + "\"/>");
    const std::string msg = urdfError(bad, "arm.urdf");
    EXPECT_EQ(msg.rfind(lineColOf("arm.urdf", bad, "value=\"" + std::string(value) + "\"") + ": ", 0), 0u)
        << value << ": " << msg;
    EXPECT_NE(msg.find("link 'slider_x' > <inertial> > <mass>, attribute 'value'"), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << value << ": " << msg;
  }
}

TEST(UrdfNumbers, EveryNumberUrdfdomReadsIsCheckedWhereItIs) {
  const std::string good = test::readFile(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  struct Case {
    const char *from, *to, *needle, *where, *problem;
  };
  const Case cases[] = {
      {"ixx=\"0.02\"", "ixx=\"nan\"", "ixx=\"nan\"", "link 'slider_x' > <inertial> > <inertia>, attribute 'ixx'",
       "not a finite number"},
      {"iyy=\"0.03\"", "iyy=\"1e9\"", "iyy=\"1e9\"", "<inertia>, attribute 'iyy'", "within +-1e6 kg m^2"},
      {"<origin xyz=\"0.01 0 0\"", "<origin xyz=\"0.01 0 1e308\"", "xyz=\"0.01 0 1e308\"",
       "link 'slider_x' > <inertial> > <origin>, attribute 'xyz'", "within +-1000 m"},
      {"<origin xyz=\"0.01 0 0\"", "<origin xyz=\"0.01 0\"", "xyz=\"0.01 0\"", "<origin>, attribute 'xyz'",
       "must be 3 numbers"},
      {"rpy=\"0.1 0.2 0.3\"", "rpy=\"0.1 0.2 inf\"", "rpy=\"0.1 0.2 inf\"", "link 'chassis' > <inertial> > <origin>",
       "not a finite number"},
      {"<origin xyz=\"0.1 -0.2 0.3\"", "<origin xyz=\"0.1 -2e4 0.3\"", "xyz=\"0.1 -2e4 0.3\"",
       "joint 'move_x' > <origin>, attribute 'xyz'", "within +-1000 m"},
      {"<axis xyz=\"0.3 0.5 0.8\"/>", "<axis xyz=\"0 0 0\"/>", "xyz=\"0 0 0\"/>", "joint 'j2' > <axis>",
       "must not be zero"},
      {"effort=\"80\" velocity=\"2\"", "effort=\"-80\" velocity=\"2\"", "effort=\"-80\"",
       "<limit>, attribute 'effort'", "in [0, 1e10]"},
      {"<origin xyz=\"0.01 0 0\"", "<origin xyz=\"0.01\t0 0\"", "xyz=\"0.01\t0 0\"", "<origin>, attribute 'xyz'",
       "must be 3 numbers"},
      {"effort=\"80\" velocity=\"2\"", "effort=\"80\" velocity=\"two\"", "velocity=\"two\"",
       "<limit>, attribute 'velocity'", "not a number"},
      {"lower=\"-2.5\" upper=\"2.5\"", "lower=\"2.5\" upper=\"-2.5\"", "upper=\"-2.5\"", "joint 'j1' > <limit>",
       "lower > upper"},
  };
  for (const Case& c : cases) {
    const std::string bad = withValue(good, c.from, c.to);
    const std::string msg = urdfError(bad, "arm.urdf");
    EXPECT_EQ(msg.rfind(lineColOf("arm.urdf", bad, c.needle) + ": ", 0), 0u) << c.to << ": " << msg;
    EXPECT_NE(msg.find(c.where), std::string::npos) << c.to << ": " << msg;
    EXPECT_NE(msg.find(c.problem), std::string::npos) << c.to << ": " << msg;
  }
}

TEST(UrdfNumbers, EquivalentSpellingsOfValidNumbersLoadTheSameModel) {
  const std::string good = test::readFile(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  const Model reference = loadRobotUrdf(good, "arm.urdf");
  EXPECT_NEAR(totalMass(reference), 97.0, 1e-12);
  for (const char* spelling : {"2", "+2.0", "2.000e0", "0.2E+1", "20e-1"}) {
    const Model m = loadRobotUrdf(withValue(good, "<mass value=\"2.0\"/>",
                                            std::string("<mass value=\"") + spelling + "\"/>"), "arm.urdf");
    ASSERT_EQ(m.nv, reference.nv);
    for (int i = 0; i < m.nv; ++i) {
      EXPECT_EQ(m.body_inertia[i].mass, reference.body_inertia[i].mass) << spelling << " body " << i;
      EXPECT_EQ(m.body_inertia[i].com, reference.body_inertia[i].com) << spelling << " body " << i;
    }
  }
  // Vector components may be separated by several spaces, as urdfdom reads them.
  const Model spaced = loadRobotUrdf(withValue(good, "<origin xyz=\"0.01 0 0\"", "<origin xyz=\"  0.01   0 0 \""),
                                     "arm.urdf");
  EXPECT_EQ(spaced.body_inertia[0].com, reference.body_inertia[0].com);
}

TEST(UrdfNumbers, ElementsUrdfdomReadsOnceAreRefusedWhenRepeated) {
  const std::string good = test::readFile(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  const std::string bad = withValue(good, "<mass value=\"2.0\"/>", "<mass value=\"2.0\"/><mass value=\"5\"/>");
  const std::string msg = urdfError(bad, "arm.urdf");
  EXPECT_EQ(msg.rfind(lineColOf("arm.urdf", bad, "<mass value=\"5\"/>") + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("link 'slider_x' > <inertial> > <mass>: a second <mass>"), std::string::npos) << msg;
}

TEST(UrdfNumbers, ErrorsUrdfdomReportsAndCarriesOnFromAreRefused) {
  // An <inertial> without <mass>: urdfdom reports it and drops the inertial (a massless link).
  const std::string good = test::readFile(test::sourcePath("tests/data/test_mobile_arm.urdf"));
  const std::string msg = urdfError(withValue(good, "<mass value=\"2.0\"/>", ""), "arm.urdf");
  EXPECT_EQ(msg.rfind("arm.urdf: invalid URDF", 0), 0u) << msg;
  EXPECT_NE(msg.find("mass"), std::string::npos) << msg;
  EXPECT_NE(msg.find("slider_x"), std::string::npos) << msg;
}

TEST(UrdfNumbers, SizeLimitsAreRefusedWithTheLimit) {
  std::string chain = std::string(kHead) + kBase;
  for (int k = 0; k < 1001; ++k)
    chain += "<link name=\"x" + std::to_string(k) + "\"/>";
  const std::string msg = urdfError(chain + "</robot>", "big.urdf");
  EXPECT_EQ(msg.rfind(lineColOf("big.urdf", chain, "<link name=\"x995\"/>") + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("more than 1000 links"), std::string::npos) << msg;
  std::string deep = std::string(kHead) + kBase + kArm;
  for (int k = 0; k < 70; ++k) deep += "<x>";
  const std::string deep_msg = urdfError(deep, "deep.urdf");
  EXPECT_NE(deep_msg.find("nested more than 64 deep"), std::string::npos) << deep_msg;
  EXPECT_EQ(deep_msg.rfind("deep.urdf:", 0), 0u) << deep_msg;
}

}  // namespace
}  // namespace omniwbc
