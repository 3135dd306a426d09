// Every kind of bad robot file gets an error naming the file, the field and the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/safety_files.hpp"
#include "omniwbc/io/wheel_load_file.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/sim/scenario_trajectory.hpp"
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

// ---- Scenario segments: a given duration against the segment's limits -------
// (issue 15, item 3; docs/scenario-format.md)

const char* kScenario = R"(
duration: 1
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 100, 100, 100]
)";

std::vector<Scenario> loadScenarioText(const std::string& trajectory) {
  return loadScenariosYaml(std::string(kScenario) + trajectory, "scenario.yaml", ".");
}

std::string scenarioError(const std::string& trajectory) {
  try {
    loadScenarioText(trajectory);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// Peak |v|, |a|, |w|, |alpha| of the scenario's set point, sampled every 0.1 ms.
Eigen::Vector4d sampledPeaks(const Scenario& s) {
  const ScenarioTrajectory traj(s, Vec3(0.3, 0, 0.6), Eigen::Quaterniond::Identity());
  Eigen::Vector4d peak = Eigen::Vector4d::Zero();
  for (double t = 0; t <= traj.endTime() + 1e-3; t += 1e-4) {
    const DesiredPose d = traj.at(t);
    peak = peak.cwiseMax(Eigen::Vector4d(d.v.norm(), d.a.norm(), d.w.norm(), d.alpha.norm()));
  }
  return peak;
}

const std::string kTwoSegments = R"(
trajectory:
  segments:
    - {offset: [0.1, 0, 0], law: quintic, duration: 2}
    - {offset: [0.6, 0.8, 0], rotation: {axis: [0, 0, 1], angle: 1.2}, law: LAW, duration: 1.5,
       limits: {v_max: 0.4, a_max: 2, w_max: 0.5, alpha_max: 3}POLICY}
)";

std::string twoSegments(const std::string& law, const std::string& policy = "") {
  return replaced(replaced(kTwoSegments, "LAW", law), "POLICY", policy);
}

TEST(ScenarioDuration, TooShortForTheSegmentsLimitsIsRefusedNamingSegmentLimitAndShortestDuration) {
  for (const std::string law : {"trapezoid", "quintic"}) {
    const std::string msg = scenarioError(twoSegments(law));
    EXPECT_EQ(msg.rfind("scenario.yaml:", 0), 0u) << msg;  // file:line:col
    EXPECT_NE(msg.find("trajectory.segments[1].duration"), std::string::npos) << msg;
    EXPECT_NE(msg.find("1.5 s is too short"), std::string::npos) << msg;
    EXPECT_NE(msg.find("duration_policy: stretch"), std::string::npos) << msg;  // the way out
    // Which limits: the ground truth is the set point with the duration as given
    // (stretch with limits that never bind keeps it), sampled.
    const Eigen::Vector4d kept = sampledPeaks(loadScenarioText(replaced(
        twoSegments(law, ", duration_policy: stretch"), "v_max: 0.4, a_max: 2, w_max: 0.5, alpha_max: 3",
        "v_max: 100"))[0]);
    const Eigen::Vector4d limits(0.4, 2, 0.5, 3);
    const char* names[4] = {"v_max", "a_max", "w_max", "alpha_max"};
    std::string longest;
    double longest_s = 0;
    for (int k = 0; k < 4; ++k) {
      const bool exceeded = kept[k] > limits[k] * (1 + 1e-6);
      const auto at = msg.find(std::string(names[k]) + " = ");
      EXPECT_EQ(at != std::string::npos && (msg[at - 1] == ' ' && (msg[at - 2] == ':' || msg[at - 2] == ';')),
                exceeded)
          << law << " " << names[k] << " peak " << kept[k] << ": " << msg;
      if (!exceeded || at == std::string::npos) continue;
      const double needed = std::stod(msg.substr(msg.find("needs at least ", at) + 15));
      if (needed > longest_s) longest_s = needed, longest = names[k];
    }
    ASSERT_GT(longest_s, 1.5) << msg;
    // The duration the message asks for loads and keeps every limit; the binding
    // one is reached.
    const std::string fixed = replaced(twoSegments(law), "duration: 1.5", "duration: " + std::to_string(longest_s));
    const Eigen::Vector4d peak = sampledPeaks(loadScenarioText(fixed)[0]);
    EXPECT_LE((peak.array() / limits.array()).maxCoeff(), 1 + 1e-6) << law << " " << peak.transpose();
    EXPECT_GT((peak.array() / limits.array()).maxCoeff(), 1 - 1e-3) << law << " " << peak.transpose();
  }
}

TEST(ScenarioDuration, StretchGivesTheShortestDurationWithinTheSegmentsLimits) {
  for (const std::string law : {"trapezoid", "quintic"}) {
    for (const bool per_segment : {true, false}) {
      std::string text = twoSegments(law, per_segment ? ", duration_policy: stretch" : "");
      if (!per_segment) text = replaced(text, "trajectory:\n", "trajectory:\n  duration_policy: stretch\n");
      const Scenario s = loadScenarioText(text)[0];
      ASSERT_EQ(s.trajectory.size(), 2u);
      EXPECT_EQ(s.trajectory[0].duration, 2.0);  // no limits given: not checked, kept
      EXPECT_GT(s.trajectory[1].duration, 1.5);
      Scenario second = s;
      second.trajectory.erase(second.trajectory.begin());
      const Eigen::Vector4d peak = sampledPeaks(second);
      const Eigen::Vector4d limits(0.4, 2, 0.5, 3);
      EXPECT_LE((peak.array() / limits.array()).maxCoeff(), 1 + 1e-6) << law << " " << peak.transpose();
      EXPECT_GT((peak.array() / limits.array()).maxCoeff(), 1 - 1e-3) << law << " " << peak.transpose();
    }
  }
  // A duration long enough is kept as given, by either policy.
  for (const std::string policy : {"", ", duration_policy: stretch", ", duration_policy: refuse"})
    EXPECT_EQ(loadScenarioText(replaced(twoSegments("quintic", policy), "duration: 1.5", "duration: 30"))[0]
                  .trajectory[1]
                  .duration,
              30.0);
}

TEST(ScenarioDuration, UnknownPolicyIsRefused) {
  const std::string msg = scenarioError(twoSegments("quintic", ", duration_policy: keep"));
  EXPECT_NE(msg.find("trajectory.segments[1].duration_policy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("refuse, stretch"), std::string::npos) << msg;
}


// ---- The structure of YAML files (issue 17, item 1): duplicate keys, merge keys,
// aliases, documents. Checked once in the shared parse, so every reader has it. ----

/// "file:line:col" of the `nth` (0-based) occurrence of `needle`, counted here from the text.
std::string lineColOfNth(const std::string& file, const std::string& text, const std::string& needle, int nth) {
  std::size_t at = text.find(needle);
  for (int k = 0; k < nth && at != std::string::npos; ++k) at = text.find(needle, at + 1);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << needle << "' (" << nth << ") not in the text";
  if (at == std::string::npos) return "?";
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t k = 0; k < at; ++k)
    if (text[k] == '\n') ++line, line_start = k + 1;
  return file + ":" + std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

template <class Load>
std::string errorOf(Load&& load) {
  try {
    load();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// The message starts with file:line:col of the needle's nth occurrence and holds every fragment.
void expectAt(const std::string& msg, const std::string& where, std::initializer_list<std::string> fragments) {
  EXPECT_EQ(msg.rfind(where + ": ", 0), 0u) << "expected at " << where << ": " << msg;
  for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
}

std::vector<std::string> shippedYamlFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::sourcePath(dir)))
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(YamlStructure, EveryShippedFileStillLoads) {
  int n = 0;
  for (const std::string& f : shippedYamlFiles("robots")) {
    EXPECT_NO_THROW(loadRobot(f)) << f;
    ++n;
  }
  for (const std::string& f : shippedYamlFiles("scenarios")) {
    EXPECT_NO_THROW({
      const std::vector<Scenario> s = loadScenarios(f);
      EXPECT_FALSE(s.empty()) << f;
    }) << f;
    ++n;
  }
  for (const std::string& f : shippedYamlFiles("examples/identification")) {
    EXPECT_NO_THROW(loadWheelLoadExperiment(f)) << f;
    ++n;
  }
  for (const std::string& f : shippedYamlFiles("examples/safety")) {
    EXPECT_NO_THROW(loadSafetyCheck(f)) << f;
    ++n;
  }
  EXPECT_GE(n, 19);  // 2 robots, 15 scenarios, 2 examples today
}

TEST(YamlStructure, DuplicateKeysAreRefusedAtTheSecondWithTheField) {
  // Robot: the name, an inertial's mass, the whole arm block (yaml-cpp kept the first, silently).
  {
    const std::string t = replaced(robot(), "name: rbkairos_panda\n", "name: rbkairos_panda\nname: other\n");
    expectAt(errorOf([&] { loadRobotYaml(t, "r.yaml"); }), lineColOfNth("r.yaml", t, "name: other", 0),
             {"field 'name'", "duplicate key 'name'",
              "(first at line " + replaced(lineColOfNth("r", t, "name: rbkairos_panda", 0), "r:", "") + ")"});
  }
  {
    const std::string t = replaced(robot(), "mass: 4.970684", "mass: 4.970684, mass: 40");
    expectAt(errorOf([&] { loadRobotYaml(t, "r.yaml"); }), lineColOfNth("r.yaml", t, "mass: 40", 0),
             {"field 'arm.joints[0].inertial.mass'", "duplicate key 'mass'"});
  }
  {
    const std::string t = robot() + "arm:\n  name: second\n";
    expectAt(errorOf([&] { loadRobotYaml(t, "r.yaml"); }), lineColOfNth("r.yaml", t, "arm:", 1),
             {"field 'arm'", "duplicate key 'arm'"});
  }
  // Scenario: the duration.
  {
    const std::string t = std::string(kScenario) + "duration: 100\n";
    expectAt(errorOf([&] { loadScenariosYaml(t, "s.yaml", "."); }), lineColOfNth("s.yaml", t, "duration:", 1),
             {"field 'duration'", "duplicate key 'duration'"});
  }
  // Safety request: moving; a point of interest's key in the robot's list.
  {
    const std::string t = test::readFile(test::sourcePath("examples/safety/person_near_tool.yaml")) + "moving: arm\n";
    expectAt(errorOf([&] { loadSafetyCheckYaml(t, "q.yaml", test::sourcePath("examples/safety")); }),
             lineColOfNth("q.yaml", t, "moving:", 1), {"field 'moving'", "duplicate key 'moving'"});
  }
  {
    const std::string t = replaced(robot(), "{name: elbow, frame: panda_link4,", "{name: elbow, frame: panda_link4, frame: panda_link3,");
    expectAt(errorOf([&] { loadRobotYaml(t, "r.yaml"); }), lineColOfNth("r.yaml", t, "frame: panda_link3", 0),
             {"field 'points_of_interest[2].frame'", "duplicate key 'frame'"});
  }
  // Wheel loads: a wheel's load in a phase.
  {
    const std::string path = test::sourcePath("examples/identification/thesis_wheel_loads.yaml");
    const std::string t = replaced(test::readFile(path), "contact_model: round_wheel\n",
                                   "contact_model: round_wheel\ncontact_model: fixed_contact\n");
    expectAt(errorOf([&] { parseWheelLoadExperiment(t, "w.yaml"); }), lineColOfNth("w.yaml", t, "contact_model: fixed", 0),
             {"field 'contact_model'", "duplicate key 'contact_model'"});
  }
  // Safety curves.
  {
    const std::string t = "curves:\n  - {name: a, region: chest, points: [[1, 1], [2, 0.5]], name: b}\n";
    expectAt(errorOf([&] { loadSafetyCurvesYaml(t, "c.yaml"); }), lineColOfNth("c.yaml", t, "name: b", 0),
             {"field 'curves[0].name'", "duplicate key 'name'"});
  }
}

TEST(YamlStructure, AliasesExpandAsIfWrittenOut) {
  // The shipped oscillation scenario reuses two segments by alias; written out it is the same run.
  const std::string path = test::sourcePath("scenarios/safety/thesis_5_3_base_oscillation.yaml");
  const std::string text = test::readFile(path);
  const std::string forth = "{offset: [1.5, 0, 0], law: trapezoid, limits: {v_max: 0.5, a_max: 0.5}, pause: 0.3}";
  const std::string back = "{offset: [-1.5, 0, 0], law: trapezoid, limits: {v_max: 0.5, a_max: 0.5}, pause: 0.3}";
  std::string out = replaced(replaced(text, "&forth " + forth, forth), "&back " + back, back);
  for (std::size_t at; (at = out.find("*forth")) != std::string::npos;) out.replace(at, 6, forth);
  for (std::size_t at; (at = out.find("*back")) != std::string::npos;) out.replace(at, 5, back);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const Scenario a = loadScenariosYaml(text, "a.yaml", dir)[0], b = loadScenariosYaml(out, "b.yaml", dir)[0];
  ASSERT_EQ(a.trajectory.size(), 8u);
  ASSERT_EQ(b.trajectory.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(a.trajectory[k].offset, b.trajectory[k].offset) << k;
    EXPECT_EQ(a.trajectory[k].pause, b.trajectory[k].pause) << k;
  }
}

TEST(YamlStructure, MergeKeysSelfAliasesAliasKeysAndExpansionBombsAreRefused) {
  {
    const std::string t = std::string(kScenario) +
                          "trajectory:\n  segments:\n    - &s {offset: [0.1, 0, 0], duration: 1}\n    - {<<: *s, pause: 1}\n";
    expectAt(errorOf([&] { loadScenariosYaml(t, "m.yaml", "."); }), lineColOfNth("m.yaml", t, "<<", 0),
             {"field 'trajectory.segments[1].<<'", "merge keys (<<) are not supported"});
  }
  {
    const std::string t = std::string(kScenario) + "trajectory: &t {segments: [*t]}\n";
    expectAt(errorOf([&] { loadScenariosYaml(t, "self.yaml", "."); }), lineColOfNth("self.yaml", t, "*t", 0),
             {"field 'trajectory.segments[0]'", "alias *t inside its own anchor &t"});
  }
  {
    const std::string t = std::string(kScenario) + "k: &k duration\n*k : 3\n";
    expectAt(errorOf([&] { loadScenariosYaml(t, "key.yaml", "."); }), lineColOfNth("key.yaml", t, "*k", 0),
             {"a key must be a plain name, not an alias"});
  }
  {
    // Ten levels of ten aliases each: 10^10 values if expanded (fits in kilobytes).
    std::string t = std::string(kScenario) + "l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
    for (int k = 1; k <= 9; ++k) {
      const std::string prev = "*l" + std::to_string(k - 1);
      t += "l" + std::to_string(k) + ": &l" + std::to_string(k) + " [" + prev;
      for (int j = 1; j < 10; ++j) t += ", " + prev;
      t += "]\n";
    }
    const std::string msg = errorOf([&] { loadScenariosYaml(t, "bomb.yaml", "."); });
    EXPECT_EQ(msg.rfind("bomb.yaml:", 0), 0u) << msg;
    EXPECT_NE(msg.find("more than 1000000 values"), std::string::npos) << msg;
    EXPECT_NE(msg.find("field 'l"), std::string::npos) << msg;
  }
  {
    const std::string t = std::string(kScenario) + "---\nduration: 5\n";
    expectAt(errorOf([&] { loadScenariosYaml(t, "two.yaml", "."); }), lineColOfNth("two.yaml", t, "---", 0),
             {"a second YAML document"});
  }
}


// ---- Ranges (issue 17, item 1): every number finite and within its documented
// range, refused naming file:line:col and the field. Before, 1e308 loaded and
// `info`/`dyn` printed NaN or null with exit 0. ---------------------------------

struct RangeCase {
  std::string from, to, value, field, problem;
};

TEST(YamlRanges, RobotNumbersOutOfRangeAreRefusedAtTheValue) {
  const RangeCase cases[] = {
      {"gravity: [0, 0, -9.81]", "gravity: [0, 0, -1e308]", "-1e308", "gravity[2]", "within +-1000 m/s^2"},
      {"height: 0.345", "height: 1e308", "1e308", "base.height", "within +-1000 m"},
      {"position: [0.21528, 0.2690, -0.218]", "position: [0.21528, 2e3, -0.218]", "2e3", "base.wheels[0].position[1]",
       "within +-1000 m"},
      {"radius: 0.127", "radius: 1e308", "1e308", "base.wheels[0].radius", "within +-1000 m"},
      {"roller_angle: -pi/4", "roller_angle: -1e300*pi", "-1e300*pi", "base.wheels[0].roller_angle",
       "within +-1000 rad"},
      {"mass: 4.970684", "mass: 1e308", "1e308", "arm.joints[0].inertial.mass", "at most 1e6 kg"},
      {"mass: 4.970684", "mass: 2e6", "2e6", "arm.joints[0].inertial.mass", "at most 1e6 kg"},
      {"d: 0.333", "d: 1e308", "1e308", "arm.joints[0].dh.d", "within +-1000 m"},
      {"q_max: 2.8973, qd_max: 2.1750, qdd_max: 15", "q_max: 1e308, qd_max: 2.1750, qdd_max: 15", "1e308",
       "arm.joints[0].limits.q_max", "within +-1e9 (or .inf)"},
      {"qd_max: 2.1750, qdd_max: 15", "qd_max: 1e12, qdd_max: 15", "1e12", "arm.joints[0].limits.qd_max",
       "within +-1e9"},
      {"mount: {xyz: [-0.2731, 0, 0.34362]", "mount: {xyz: [-0.2731, 0, 1e308]", "1e308", "arm.mount.xyz[2]",
       "within +-1000 m"},
      {"rpy: [0, 0, -pi]}", "rpy: [0, 0, 1e300]}", "1e300", "arm.mount.rpy[2]", "within +-1000 rad"},
      {"inertia: [7.962e-3, -3.925e-3, 1.0254e-2, 2.811e-2, 7.04e-4, 2.5995e-2]",
       "inertia: [7.962e-3, -3.925e-3, 1.0254e-2, 2e7, 7.04e-4, 2.5995e-2]", "2e7", "arm.joints[1].inertial.inertia[3]",
       "within +-1e6 kg m^2"},
      {"point: [0, 0, 0.05]", "point: [0, 0, 1e308]", "1e308", "points_of_interest[1].point[2]", "within +-1000 m"},
  };
  for (const RangeCase& c : cases) {
    const std::string t = replaced(robot(), c.from, c.to);
    // The value's own line and column, found in the mutated text.
    const auto line_at = t.find(c.to);
    const std::string where = lineColOfNth("r.yaml", t, c.value, 0);
    ASSERT_NE(line_at, std::string::npos);
    ASSERT_GE(t.find(c.value), line_at) << "test setup: the value must first occur in the replaced text";
    expectAt(errorOf([&] { loadRobotYaml(t, "r.yaml"); }), where,
             {"field '" + c.field + "'", c.value + " is out of range", c.problem});
  }
}

TEST(YamlRanges, ValuesAtTheBoundsStillLoad) {
  std::string t = replaced(robot(), "gravity: [0, 0, -9.81]", "gravity: [0, 0, -1000]");
  t = replaced(t, "mass: 4.970684", "mass: 1e6");
  t = replaced(t, "d: 0.333", "d: 1000");
  t = replaced(t, "q_max: 2.8973, qd_max: 2.1750", "q_max: 1e9, qd_max: .inf");
  const Model m = loadRobotYaml(t, "edge.yaml");
  EXPECT_EQ(m.gravity[2], -1000.0);
  EXPECT_EQ(m.limits[Model::kBaseDofs].q_max, 1e9);
  EXPECT_TRUE(std::isinf(m.limits[Model::kBaseDofs].qd_max));
  const Model reference = loadDefaultRobot();
  EXPECT_EQ(m.nv, reference.nv);
  double mass = 0, reference_mass = 0;
  for (int i = 0; i < m.nv; ++i) mass += m.body_inertia[i].mass, reference_mass += reference.body_inertia[i].mass;
  EXPECT_NEAR(mass - reference_mass, 1e6 - 4.970684, 1e-6);
}

TEST(YamlRanges, ScenarioRequestAndWheelLoadNumbersOutOfRangeAreRefused) {
  {
    const std::string t = replaced(kScenario, "duration: 1", "duration: 1e308");
    expectAt(errorOf([&] { loadScenariosYaml(t, "s.yaml", "."); }), lineColOfNth("s.yaml", t, "1e308", 0),
             {"field 'duration'", "1e308 is out of range", "within +-1e9"});
  }
  {
    const std::string t = std::string(kScenario) + "trajectory:\n  segments:\n    - {offset: [1e300, 0, 0], duration: 2}\n";
    expectAt(errorOf([&] { loadScenariosYaml(t, "s.yaml", "."); }), lineColOfNth("s.yaml", t, "1e300", 0),
             {"field 'trajectory.segments[0].offset[0]'", "out of range"});
  }
  {
    const std::string t = replaced(test::readFile(test::sourcePath("examples/safety/person_near_tool.yaml")),
                                   "twist: [0.5, 0, 0,", "twist: [1e155, 0, 0,");
    expectAt(errorOf([&] { loadSafetyCheckYaml(t, "q.yaml", test::sourcePath("examples/safety")); }),
             lineColOfNth("q.yaml", t, "1e155", 0), {"field 'twist[0]'", "out of range"});
  }
  {
    const std::string path = test::sourcePath("examples/identification/thesis_wheel_loads.yaml");
    const std::string text = test::readFile(path);
    const auto at = text.find("loads:");
    ASSERT_NE(at, std::string::npos);
    const auto num = text.find_first_of("0123456789", text.find('[', at));
    const auto end = text.find_first_of(",]", num);
    std::string t = text;
    t.replace(num, end - num, "1e308");
    expectAt(errorOf([&] { parseWheelLoadExperiment(t, "w.yaml"); }), lineColOfNth("w.yaml", t, "1e308", 0),
             {"field 'phases[0].loads.", "1e308 is out of range"});
  }
}


// ---- Required sections (issue 17, item 1): a truncated request is not "nobody
// near"; a rate change of 0 (an infinite look-ahead) is refused. --------------

TEST(YamlRequired, SafetyRequestWithoutHumansIsRefusedAndAnEmptyListIsNobody) {
  const std::string dir = test::sourcePath("examples/safety");
  const std::string text = test::readFile(dir + "/person_near_tool.yaml");
  const std::string humans_line = text.substr(text.find("humans:"), text.find('\n', text.find("humans:")) - text.find("humans:") + 1);
  const SafetyCheck full = loadSafetyCheckYaml(text, "q.yaml", dir);
  EXPECT_EQ(full.request.humans.cols(), 1);
  const std::string msg = errorOf([&] { loadSafetyCheckYaml(replaced(text, humans_line, ""), "q.yaml", dir); });
  EXPECT_EQ(msg.rfind("q.yaml:", 0), 0u) << msg;  // before: s = 1, nobody near
  EXPECT_NE(msg.find("field 'humans': is missing"), std::string::npos) << msg;
  const SafetyCheck nobody = loadSafetyCheckYaml(replaced(text, humans_line, "humans: []\n"), "q.yaml", dir);
  EXPECT_EQ(nobody.request.humans.cols(), 0);
  EXPECT_EQ(nobody.request.q, full.request.q);
  EXPECT_EQ(nobody.request.twist, full.request.twist);
}

TEST(YamlRequired, ZeroMaxRateChangeIsRefusedInRequestsAndScenarios) {
  const std::string dir = test::sourcePath("examples/safety");
  const std::string request = test::readFile(dir + "/person_near_tool.yaml") + "max_rate_change: 0\n";
  // The value's line and column: the key's, moved past "max_rate_change: ".
  auto valueAt = [](const std::string& file, const std::string& text) {
    const std::string key = lineColOfNth(file, text, "max_rate_change: 0", 0);
    const auto colon = key.rfind(':');
    return key.substr(0, colon + 1) + std::to_string(std::stoi(key.substr(colon + 1)) + 17);
  };
  expectAt(errorOf([&] { loadSafetyCheckYaml(request, "q.yaml", dir); }), valueAt("q.yaml", request),
           {"field 'max_rate_change'", "must be > 0"});
  const std::string path = test::sourcePath("scenarios/safety/thesis_5_3_base_oscillation.yaml");
  const std::string scenario = replaced(test::readFile(path), "max_rate_change: 2.0", "max_rate_change: 0");
  expectAt(errorOf([&] { loadScenariosYaml(scenario, "s.yaml", std::filesystem::path(path).parent_path().string()); }),
           valueAt("s.yaml", scenario), {"field 'safety.max_rate_change'", "must be > 0"});
}

}  // namespace
}  // namespace omniwbc
