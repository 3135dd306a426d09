// omniwbc safety as a user runs it: reflected mass against the library, a
// request file, and clear messages for bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

const std::string kQ = "0.3 -0.2 0.7  0.2 -0.5 0.1 -2.0 0.3 1.7 0.5";

TEST(CliSafety, ReflectedMassMatchesTheLibraryForEveryMovingSet) {
  const Model m = loadDefaultRobot();
  Eigen::VectorXd q(m.nv);
  q << 0.3, -0.2, 0.7, 0.2, -0.5, 0.1, -2.0, 0.3, 1.7, 0.5;
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  EXPECT_EQ(crba(m, d, q), Status::Ok);
  const Frame& f = m.frames[m.frameId("panda_link4")];
  const Vec3 p = f.placement.act(Vec3(0.05, 0, 0)), u = d.oMi[f.body].R * (f.placement.R * Vec3(0, 1, 0));
  for (const auto& [moving, sel, row] : {std::tuple{"both", Bodies::Whole, "arm POI, arm + vehicle move: M, J_b"},
                                         std::tuple{"arm", Bodies::Arm, "arm POI, arm moves: M_a, J_a"},
                                         std::tuple{"base", Bodies::Base, "arm POI, vehicle moves: M_v + M_a,up, J_v"}}) {
    const CliResult r = run("safety reflected-mass --q \"" + kQ +
                            "\" --link panda_link4 --point \"0.05 0 0\" --direction \"0 1 0\" --moving " + moving +
                            " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    TaskSpace ts(m, sel);
    double expected = 0;
    ASSERT_EQ(reflectedMass(m, d, f.body, p, u, ts, expected), Status::Ok);
    EXPECT_NEAR(j.at("reflected_mass_kg").get<double>(), expected, 1e-9 * expected) << moving;
    EXPECT_EQ(j.at("table_2_1_row").get<std::string>(), row);
  }
  const CliResult none = run("safety reflected-mass --q \"" + kQ +
                             "\" --link rbkairos_chassis --point \"0.3 0.3 0\" --direction \"1 0 0\" --moving arm --json");
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_TRUE(nlohmann::json::parse(none.out).at("reflected_mass_kg").is_null());  // no SMU
}

TEST(CliSafety, CheckEvaluatesARequestFile) {
  const CliResult r = run("safety check " + test::sourcePath("examples/safety/person_near_tool.yaml") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j.at("scaling").get<double>(), 0.0);
  EXPECT_LT(j.at("scaling").get<double>(), 1.0);
  EXPECT_EQ(j.at("pois").size(), 8u);
  EXPECT_FALSE(j.at("limiting_poi").is_null());
}

TEST(CliSafety, BadInputGivesAClearMessage) {
  auto expectError = [](const std::string& args, const std::string& fragment) {
    const CliResult r = run(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  };
  const std::string base = "safety reflected-mass --q \"" + kQ + "\" ";
  expectError(base + "--link nolink --direction \"1 0 0\"", "--link: unknown link or frame 'nolink'");
  expectError(base + "--link panda_tcp --direction \"0 0 0\"", "--direction: must not be the zero vector");
  expectError(base + "--link panda_tcp --direction \"1 0 nan\"", "must be finite");
  expectError(base + "--link panda_tcp --direction \"1 0 0\" --moving legs", "--moving: 'legs' is not one of");
  expectError("safety check /no/such/request.yaml", "cannot open safety request file");
}

}  // namespace
}  // namespace omniwbc
