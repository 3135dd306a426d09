// Every kind of bad robot file gets an error naming the file, the field and the problem.
#include <gtest/gtest.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the default robot";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Loads the mutated default robot; expects an Error whose message holds every fragment.
void expectError(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    loadRobotYaml(text, "bad.yaml");
    ADD_FAILURE() << "no error for a bad file";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.yaml", 0), 0u) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

const std::string& robot() { return defaultRobotYaml(); }

TEST(YamlErrors, TheShippedFilesLoad) {
  EXPECT_NO_THROW(loadRobotYaml(robot(), "ok.yaml"));
  EXPECT_NO_THROW(loadRobot(test::sourcePath("robots/rbkairos_ur5e.yaml")));
}

TEST(YamlErrors, MissingField) {
  expectError(replaced(robot(), "  height: 0.345\n", ""), {"base.height", "is missing"});
}

TEST(YamlErrors, MistypedFieldName) {
  expectError(replaced(robot(), "      radius: 0.127\n", "      raduis: 0.127\n"),
              {"base.wheels[0].raduis", "unknown key"});
}

TEST(YamlErrors, ValueOfTheWrongType) {
  expectError(replaced(robot(), "mass: 4.970684", "mass: heavy"),
              {"arm.joints[0].inertial.mass", "'heavy' is not a number"});
}

TEST(YamlErrors, NegativeMass) {
  expectError(replaced(robot(), "mass: 0.646926", "mass: -0.646926"), {"arm.joints[1].inertial", "negative mass"});
}

TEST(YamlErrors, InertiaNotPositiveDefinite) {
  expectError(replaced(robot(), "inertia: [7.962e-3, -3.925e-3, 1.0254e-2, 2.811e-2, 7.04e-4, 2.5995e-2]",
                       "inertia: [-0.01, 0, 0, 0.02, 0, 0.02]"),
              {"arm.joints[1].inertial", "not positive definite"});
}

TEST(YamlErrors, InertiaViolatesTriangleInequality) {
  expectError(replaced(robot(), "inertia: [7.962e-3, -3.925e-3, 1.0254e-2, 2.811e-2, 7.04e-4, 2.5995e-2]",
                       "inertia: [0.01, 0, 0, 0.01, 0, 0.05]"),
              {"arm.joints[1].inertial", "triangle inequality"});
}

TEST(YamlErrors, JointLowerLimitAboveUpper) {
  expectError(replaced(robot(), "q_min: -1.7628, q_max: 1.7628", "q_min: 1.7628, q_max: -1.7628"),
              {"arm.joints[1].limits", "q_min > q_max"});
}

TEST(YamlErrors, UnknownParentLink) {
  expectError(replaced(robot(), "      link: panda_link3\n", "      link: panda_link3\n      parent: panda_link9\n"),
              {"arm.joints[2].parent", "unknown parent link 'panda_link9'"});
}

TEST(YamlErrors, KinematicLoop) {
  // link1's parent becomes link2, whose parent (by default) is link1.
  expectError(replaced(robot(), "      link: panda_link1\n", "      link: panda_link1\n      parent: panda_link2\n"),
              {"kinematic loop", "panda_link1", "panda_link2"});
}

TEST(YamlErrors, UnknownFrameParent) {
  expectError(replaced(robot(), "parent: panda_flange", "parent: panda_flang"),
              {"frames[0].parent", "unknown link or frame 'panda_flang'"});
}

TEST(YamlErrors, DuplicateFrameName) {
  expectError(replaced(robot(), "  - name: panda_hand\n", "  - name: panda_link3\n"),
              {"frames[0].name", "duplicate frame name 'panda_link3'"});
}

TEST(YamlErrors, UnknownConvention) {
  expectError(replaced(robot(), "convention: modified_dh", "convention: craig"),
              {"arm.convention", "'craig'"});
}

TEST(YamlErrors, NonFiniteValue) {
  expectError(replaced(robot(), "d: 0.384", "d: .nan"), {"arm.joints[4].dh.d", "finite"});
}

TEST(YamlErrors, SyntaxErrorNamesTheLine) {
  expectError(replaced(robot(), "  height: 0.345\n", "  height: [0.345\n"), {"YAML syntax"});
}

TEST(YamlErrors, WheelLayoutThatCannotMoveSideways) {
  std::string t = robot();
  for (const char* a : {"roller_angle: pi/4", "roller_angle: -pi/4"})
    for (std::size_t at; (at = t.find(a)) != std::string::npos;) t.replace(at, std::string(a).size(), "roller_angle: 0");
  expectError(t, {"base.wheels", "rank < 3"});
}

TEST(YamlErrors, MissingFile) {
  try {
    loadRobot("/nonexistent/robot.yaml");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace omniwbc
