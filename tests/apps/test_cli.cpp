// The omniwbc tool as a user runs it: JSON output checked against the library,
// and bad input giving exit status 2 with a one-line message.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <functional>
#include <algorithm>
#include <cmath>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/identification/inertial_identification.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "apps/cli_runner.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

const std::string kQ = "0.3 -0.2 0.7 0.1 -0.4 0.2 -1.9 0.3 1.6 0.5";
const std::string kQd = "0.1 0.2 -0.3 0.4 -0.1 0.2 0.3 -0.2 0.1 0.5";

TEST(Cli, KinJsonMatchesTheLibrary) {
  const CliResult r = run("kin --q \"" + kQ + "\" --qd \"" + kQd + "\" --frame panda_flange --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["dof"], 10);
  EXPECT_EQ(j["frame"], "panda_flange");
  ASSERT_EQ(j["jacobian"].size(), 6u);
  ASSERT_EQ(j["jacobian"][0].size(), 10u);
  ASSERT_EQ(j["rotation"].size(), 3u);
  ASSERT_EQ(j["quaternion"].size(), 4u);
  ASSERT_EQ(j["jdot_qd"].size(), 6u);

  const Model m = loadDefaultRobot();
  Data d(m);
  Eigen::VectorXd q(10), qd(10);
  std::istringstream(kQ) >> q[0] >> q[1] >> q[2] >> q[3] >> q[4] >> q[5] >> q[6] >> q[7] >> q[8] >> q[9];
  std::istringstream(kQd) >> qd[0] >> qd[1] >> qd[2] >> qd[3] >> qd[4] >> qd[5] >> qd[6] >> qd[7] >> qd[8] >> qd[9];
  EXPECT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);
  const int f = m.frameId("panda_flange");
  Matrix6X J(6, 10);
  EXPECT_EQ(frameJacobian(m, d, f, J), Status::Ok);
  Vec6 a;
  EXPECT_EQ(frameJdotQd(m, d, f, qd, a), Status::Ok);
  for (int r6 = 0; r6 < 6; ++r6) {
    for (int c = 0; c < 10; ++c) EXPECT_DOUBLE_EQ(j["jacobian"][r6][c].template get<double>(), J(r6, c));
    EXPECT_DOUBLE_EQ(j["jdot_qd"][r6].template get<double>(), a[r6]);
  }
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(j["position"][i].template get<double>(), d.oMf[f].p[i]);
  // The quaternion [w, x, y, z] is the rotation matrix's, with w >= 0.
  const Eigen::Quaterniond qu(j["quaternion"][0], j["quaternion"][1], j["quaternion"][2], j["quaternion"][3]);
  EXPECT_GE(qu.w(), 0.0);
  EXPECT_LT((qu.toRotationMatrix() - d.oMf[f].R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Cli, KinWorksOnUrdfAndDefaultsToTheToolFrame) {
  const CliResult r = run("kin --robot " + test::sourcePath("tests/data/test_mobile_arm.urdf") +
                    " --q \"0 0 0 0 0 0 0 0\" --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frame"], "tip");
  EXPECT_EQ(j["dof"], 8);
  EXPECT_FALSE(j.contains("jdot_qd"));
}

void expectUsageError(const std::string& args, const std::string& fragment) {
  const CliResult r = run(args);
  EXPECT_EQ(r.status, 2) << args;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line expected: " << r.err;
}

TEST(Cli, BadInputExitsWithStatus2AndOneLine) {
  expectUsageError("kin --q \"0 0 0\" --json", "expected 10 values, got 3");
  expectUsageError("kin --q \"0 0 0 0 0 0 nan 0 0 0\" --json", "must be finite");
  expectUsageError("kin --q \"0 0 0 0 0 0 0 0 0 0\" --qd \"0 0 0 0 0 0 0 0 0 inf\" --json", "--qd");
  expectUsageError("kin --q \"0 0 0 0 0 0 zero 0 0 0\"", "'zero' is not a number");
  expectUsageError("kin --q \"0 0 0 0 0 0 0 0 0 0\" --frame no_such_frame", "unknown frame 'no_such_frame'");
  expectUsageError("kin --robot /nonexistent.yaml --q \"0\"", "cannot open robot file");
  expectUsageError("kin --json", "--q");
}

TEST(Cli, InfoPrintsTheKinematicSummary) {
  const CliResult r = run("info");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("rbkairos_panda"), std::string::npos);
  EXPECT_NE(r.out.find("panda_tcp"), std::string::npos);
}

}  // namespace
}  // namespace omniwbc

namespace omniwbc {
namespace {

TEST(CliDyn, JsonHoldsTheDynamicsOfTheLibrary) {
  const CliResult r = run("dyn --q \"" + kQ + "\" --qd \"" + kQd + "\" --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"mass_matrix", "coriolis_matrix", "gravity", "bias", "lambda", "jbar", "nullspace", "mu",
                          "blocks", "condition", "regularised"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["mass_matrix"].size(), 10u);
  EXPECT_EQ(j["lambda"].size(), 6u);
  EXPECT_EQ(j["jbar"].size(), 10u);
  EXPECT_EQ(j["jbar"][0].size(), 6u);
  EXPECT_EQ(j["nullspace"].size(), 10u);
  // bias = C qd + g, from the printed matrices alone.
  Eigen::VectorXd qd(10);
  std::istringstream(kQd) >> qd[0] >> qd[1] >> qd[2] >> qd[3] >> qd[4] >> qd[5] >> qd[6] >> qd[7] >> qd[8] >> qd[9];
  for (int i = 0; i < 10; ++i) {
    double cq = j["gravity"][i].get<double>();
    for (int k = 0; k < 10; ++k) cq += j["coriolis_matrix"][i][k].get<double>() * qd[k];
    EXPECT_NEAR(cq, j["bias"][i].get<double>(), 1e-9);
  }
}

TEST(CliDyn, WorksOnUrdfAndSelections) {
  const CliResult r = run("dyn --robot " + test::sourcePath("tests/data/test_mobile_arm.urdf") +
                    " --q \"0.1 0 0.2 0.3 0.1 0.05 0.2 0.1\" --qd \"0 0 0 0 0 0 0 0\" --bodies base --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["jbar"].size(), 3u);  // the base alone: 3 coordinates
  EXPECT_EQ(j["bodies"], "base");
}

TEST(CliDyn, WheelJointVariantHasFourteenCoordinates) {
  const CliResult r = run("dyn --wheel-joints --q \"0 0 0 0 0 0 0 0 -0.5 0 -2 0 1.6 0.8\" --qd \"0 0 0 0 0 0 0 0 0 0 0 0 0 0\" --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["dof"], 14);
  expectUsageError("dyn --wheel-joints --robot " + test::sourcePath("tests/data/test_mobile_arm.urdf") +
                       " --q \"0 0 0 0 0 0 0 0\" --qd \"0 0 0 0 0 0 0 0\"",
                   "no mecanum wheels");
}

TEST(CliDyn, BadInputExitsWithStatus2) {
  expectUsageError("dyn --q \"" + kQ + "\" --qd \"0 0 0 0 0 0 0 0 0 nan\"", "--qd");
  expectUsageError("dyn --q \"" + kQ + "\" --qd \"" + kQd + "\" --bodies legs", "--bodies");
  expectUsageError("dyn --q \"" + kQ + "\"", "--qd");
}

TEST(CliExport, UrdfRoundTripKeepsTheKinematicsAndMasses) {
  const std::string out = ::testing::TempDir() + "omniwbc_export_" + std::to_string(getpid()) + ".urdf";
  const CliResult r = run("export urdf --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const Model a = loadDefaultRobot(), b = loadRobot(out);
  std::remove(out.c_str());
  ASSERT_EQ(a.nv, b.nv);
  Data da(a), db(b);
  std::mt19937 rng(3);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = test::randomConfiguration(a, rng);
    EXPECT_EQ(forwardKinematics(a, da, q), Status::Ok);
    EXPECT_EQ(forwardKinematics(b, db, q), Status::Ok);
    EXPECT_LT((da.oMf[a.tool_frame].p - db.oMf[b.frameId("panda_tcp")].p).norm(), 1e-12);
    for (int i = 0; i < a.nv; ++i) EXPECT_NEAR(a.body_inertia[i].mass, b.body_inertia[i].mass, 1e-12);
  }
}

TEST(CliExport, MjcfIsWrittenAndUnknownFormatsRefused) {
  const CliResult r = run("export mjcf --robot " + test::sourcePath("robots/rbkairos_ur5e.yaml"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("<joint name=\"base_x\" type=\"slide\""), std::string::npos);
  EXPECT_NE(r.out.find("<joint name=\"base_yaw\" type=\"hinge\""), std::string::npos);
  expectUsageError("export sdf", "mjcf or urdf");
}

}  // namespace
}  // namespace omniwbc

namespace omniwbc {
namespace {

TEST(CliIdentify, ComJsonHasTheDocumentedKeys) {
  const CliResult r =
      run("identify com --json --data " + test::sourcePath("examples/identification/thesis_wheel_loads.yaml"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["mass_kg"].get<double>(), 201.65, 1e-9);
  EXPECT_NEAR(j["raw_mass_kg"].get<double>(), 206.25, 1e-9);
  EXPECT_EQ(j["com_m"].size(), 3u);
  EXPECT_EQ(j["raw_com_m"].size(), 3u);
  for (const char* m : {"worst_case", "gum", "monte_carlo"}) EXPECT_TRUE(j["uncertainty"].contains(m)) << m;
  EXPECT_EQ(j["uncertainty"]["monte_carlo"]["samples"], 20000);
}

TEST(CliIdentify, BadFileExitsWithStatus2) {
  expectUsageError("identify com --data /nonexistent.yaml", "cannot open wheel-load file");
  expectUsageError("identify com", "--data");
}

}  // namespace
}  // namespace omniwbc

namespace omniwbc {
namespace {

TEST(CliIdentify, InertiaRecoversAPayloadFromACsvLog) {
  Model m = loadDefaultRobot();
  Model truth = m;
  const Frame& tool = truth.frames[truth.tool_frame];
  Inertia p;
  p.mass = 2.0;
  p.com = Vec3(0, 0, 0.04);
  p.I_com = Eigen::Vector3d(0.003, 0.004, 0.002).asDiagonal();
  truth.body_inertia[tool.body] = truth.body_inertia[tool.body] + p.expressedIn(tool.placement);
  const Trajectory tr = excitationTrajectory(truth, 10.0, 0.02, 4);
  Data d(truth);
  const std::string path = ::testing::TempDir() + "omniwbc_cli_log_" + std::to_string(getpid()) + ".csv";
  {
    std::ofstream f(path);
    f << "t";
    for (const char* c : {"q", "qd", "qdd", "tau"})
      for (int j = 0; j < m.nv; ++j) f << "," << c << j;
    f << "\n";
    f.precision(17);
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      EXPECT_EQ(rnea(truth, d, tr.q[k], tr.qd[k], tr.qdd[k]), Status::Ok);
      f << tr.t[k];
      const Eigen::VectorXd tau = d.tau;
      for (const Eigen::VectorXd* v : {&tr.q[k], &tr.qd[k], &tr.qdd[k], &tau})
        for (int j = 0; j < m.nv; ++j) f << "," << (*v)[j];
      f << "\n";
    }
  }
  const CliResult r = run("identify inertia --target payload --json --log " + path);
  std::remove(path.c_str());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["mass_kg"].get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(j["com_m"][2].get<double>(), 0.04, 1e-6);
  EXPECT_TRUE(j["physically_consistent"].get<bool>());
  EXPECT_EQ(j["parameters"].size(), 10u);
  expectUsageError("identify inertia --log /nonexistent.csv", "cannot open motion log");
  expectUsageError("identify inertia --log x.csv --target legs", "--target");
}


// Issue 17, item 1: numbers beyond the documented ranges are refused (exit 2) by
// `dyn` and `info`, and at the bounds every number printed is finite.
TEST(CliRanges, HugeOptionValuesAndRobotNumbersAreRefusedAndTheBoundsGiveFiniteOutput) {
  const CliResult qd = run("dyn --q \"" + kQ + "\" --qd \"1e200 0 0 0 0 0 0 0 0 0\" --json");
  EXPECT_EQ(qd.status, 2) << qd.out;  // before: JSON with null, exit 0
  EXPECT_NE(qd.err.find("--qd: value 1 is 1e200 (must be within +-1e6)"), std::string::npos) << qd.err;
  const std::string robot = test::readFile(test::sourcePath("robots/rbkairos_panda.yaml"));
  const std::string path = freshDir("ranges") + ".yaml";
  auto write = [&](const std::string& from, const std::string& to) {
    std::string t = robot;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(path) << t;
    return t;
  };
  const std::string t = write("gravity: [0, 0, -9.81]", "gravity: [0, 0, -1e308]");
  const auto at = t.find("-1e308");
  const int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(at), '\n'));
  const int col = static_cast<int>(at - t.rfind('\n', at));
  const CliResult info = run("info --robot " + path);
  EXPECT_EQ(info.status, 2) << info.out;
  EXPECT_NE(info.err.find(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": field 'gravity[2]'"),
            std::string::npos)
      << info.err;
  // At the bounds (gravity 1000 m/s^2, every q and qd 1e6): finite numbers, no null.
  write("gravity: [0, 0, -9.81]", "gravity: [0, 0, -1000]");
  const std::string edge = "\"1e6 1e6 1e6 1e6 1e6 1e6 1e6 1e6 1e6 1e6\"";
  const CliResult dyn = run("dyn --robot " + path + " --q " + edge + " --qd " + edge + " --json");
  std::remove(path.c_str());
  ASSERT_EQ(dyn.status, 0) << dyn.err;
  const auto j = nlohmann::json::parse(dyn.out);
  int numbers = 0;
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& v,
                                                                           const std::string& where) {
    if (v.is_array() || v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it) walk(*it, where + (v.is_object() ? "." + it.key() : "[]"));
    } else {
      EXPECT_FALSE(v.is_null()) << where;
      if (v.is_number()) {
        EXPECT_TRUE(std::isfinite(v.get<double>())) << where;
        ++numbers;
      }
    }
  };
  for (const char* k : {"mass_matrix", "coriolis_matrix", "gravity", "bias", "lambda", "mu", "jbar"}) walk(j[k], k);
  EXPECT_GT(numbers, 300);
}

}  // namespace
}  // namespace omniwbc
