// omniwbc sim --engine mujoco as a user runs it: the thesis'
// whole-body push is stable on the MuJoCo model with rollers, the two engines
// side by side in one report with MuJoCo's pictures, the Gazebo-instability
// study shows each cause, and a diverging MuJoCo run ends with status 3.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

namespace fs = std::filesystem;

/// DIR/NAME.yaml: a shipped scenario with `extra` appended (top-level keys); returns its path.
std::string scenarioWith(const std::string& dir, const std::string& name, const std::string& shipped,
                         const std::string& extra) {
  fs::create_directories(dir);
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << test::readFile(test::sourcePath(shipped)) + extra;
  return path;
}

nlohmann::json metrics(const std::string& dir) { return nlohmann::json::parse(test::readFile(dir + "/metrics.json")); }

/// The K = 5000 variant of the thesis' whole-body push on MuJoCo, with `extra`
/// appended to the scenario (a `mujoco:` section), into OUT (metrics.json there).
CliResult runMujocoPushK5000(const std::string& out, const std::string& name, const std::string& extra) {
  const std::string file = scenarioWith(out, name, "scenarios/thesis/whole_body_push.yaml", extra);
  return run("sim " + file + " --engine mujoco --variant K=5000 --no-plots --no-frames --out " + out);
}

// The whole-body push on MuJoCo: K_t = 500 and 5000 N/m with 100 Nm/rad on the 3 m
// path, a 100 N push from 3 to 7 s, the base at 100 Hz through the rollers;
// then the same K = 5000 run with the Euler integrator against it.
TEST(CliMujoco, WholeBodyPushIsStableAndRecovers) {
  const std::string out = freshDir("mujoco_push");
  const CliResult r = run("sim " + test::sourcePath("scenarios/thesis/whole_body_push.yaml") +
                          " --engine mujoco --variant K=500 --variant K=5000 --no-plots --no-frames --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = metrics(out);
  EXPECT_EQ(m.at("engine"), "mujoco");
  for (const auto& [label, k] : {std::pair{"K=500", 500.0}, std::pair{"K=5000", 5000.0}}) {
    const auto& v = m.at("variants").at(label);
    EXPECT_TRUE(v.at("stable").get<bool>()) << label;
    EXPECT_TRUE(v.at("completed").get<bool>()) << label;
    // The push deflects the tool by F/K (10 % for the rollers' ripple), and it comes back.
    EXPECT_NEAR(v.at("disturbance_deflection_m").get<double>(), 100.0 / k, 0.1 * 100.0 / k) << label;
    EXPECT_LT(v.at("final_position_error_m").get<double>(), 2e-3) << label;
    EXPECT_LT(v.at("final_orientation_error_rad").get<double>(), 5e-3) << label;
    EXPECT_GT(v.at("base_travel_m").get<double>(), 3.0) << label;
    // The wheels deliver what the admittance commands.
    EXPECT_LT(v.at("base_velocity_tracking_rms").get<double>(), 0.05) << label;
  }
  // The wheel servos are joint damping plus a motor, so semi-implicit Euler
  // (which treats joint damping implicitly) is stable too and gives the same
  // run as the implicit integrator above.
  const std::string out_euler = freshDir("mujoco_euler");
  const CliResult e = runMujocoPushK5000(out_euler, "euler", "mujoco: {integrator: euler}\n");
  ASSERT_EQ(e.status, 0) << e.err;
  const auto euler = metrics(out_euler).at("variants").at("K=5000");
  const auto& implicit = m.at("variants").at("K=5000");
  EXPECT_TRUE(euler.at("stable").get<bool>());
  for (const char* k : {"disturbance_deflection_m", "max_position_error_m", "base_travel_m"})
    EXPECT_NEAR(euler.at(k).get<double>(), implicit.at(k).get<double>(), 0.01 * implicit.at(k).get<double>()) << k;
}

// Issue 15, item 6: the whole-body push on MuJoCo for the second shipped robot
// too (the UR5e on the RB-KAIROS+, scenarios/mujoco/ur5e_whole_body_push.yaml,
// with no posture block: whole-body mode's defaults): stable, F/K within 10 %
// (measured 0.0499 m against 0.05), back on the set point, the base carried
// the 3 m. On the built-in engine as well, as a second opinion.
TEST(CliMujoco, Ur5eWholeBodyPushIsStableAndDeflectsByFOverK) {
  for (const char* engine : {"mujoco", "builtin"}) {
    const std::string out = freshDir(std::string("ur5e_push_") + engine);
    const CliResult r = run("sim " + test::sourcePath("scenarios/mujoco/ur5e_whole_body_push.yaml") + " --engine " +
                            engine + " --no-plots --no-frames --quiet --out " + out);
    ASSERT_EQ(r.status, 0) << engine << ": " << r.err;
    const nlohmann::json m = metrics(out);
    const auto& v = m.at("variants").at("ur5e_whole_body_push");
    EXPECT_TRUE(v.at("stable").get<bool>()) << engine;
    EXPECT_NEAR(v.at("disturbance_deflection_m").get<double>(), 60.0 / 1200.0, 0.1 * 60.0 / 1200.0) << engine;
    EXPECT_LT(v.at("final_position_error_m").get<double>(), 2e-3) << engine;
    EXPECT_GT(v.at("base_travel_m").get<double>(), 3.0) << engine;
  }
}

// Issue 20, item 2, on MuJoCo: with the momentum observer feeding the base
// admittance the whole body yields F/K within 1 % on both robots (measured
// 0.2001 m for the Panda at K = 500, 0.04989 m for the UR5e; without it 0.198 m).
TEST(CliMujoco, ObserverMakesTheWholeBodyYieldFOverKOnBothRobots) {
  struct Case {
    const char* file;
    const char* variant;
    const char* label;
    double F, K;
  };
  for (const Case& c : {Case{"scenarios/thesis/whole_body_push.yaml", " --variant K=500", "K=500", 100, 500},
                        Case{"scenarios/mujoco/ur5e_whole_body_push.yaml", "", "observer", 60, 1200}}) {
    const std::string out = freshDir(std::string("observer_") + c.label);
    fs::create_directories(out);
    std::string text = test::readFile(test::sourcePath(c.file));
    text.replace(text.find("  damping_ratio: 1\n"), 18, "  damping_ratio: 1\n  observer: {enabled: true}\n");
    const std::string ur5e = "../../robots/rbkairos_ur5e.yaml";
    if (const auto at = text.find(ur5e); at != std::string::npos)
      text.replace(at, ur5e.size(), test::sourcePath("robots/rbkairos_ur5e.yaml"));
    std::ofstream(out + "/observer.yaml") << text;
    const CliResult r = run("sim " + out + "/observer.yaml --engine mujoco" + c.variant +
                            " --no-plots --no-frames --quiet --out " + out);
    ASSERT_EQ(r.status, 0) << c.file << ": " << r.err;
    const nlohmann::json m = metrics(out);
    const auto& v = m.at("variants").at(c.label);
    EXPECT_TRUE(v.at("stable").get<bool>()) << c.file;
    EXPECT_NEAR(v.at("disturbance_deflection_m").get<double>(), c.F / c.K, 0.01 * c.F / c.K) << c.file;
  }
}

// From 50 to 1000 Nm/rad: stable, the push deflects by F/K and the tool comes back.
TEST(CliMujoco, RotationalStiffnessFrom50To1000IsStable) {
  const std::string out = freshDir("mujoco_rotational");
  const CliResult r = run("sim " + test::sourcePath("scenarios/mujoco/rotational_stiffness.yaml") +
                          " --engine mujoco --no-plots --no-frames --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto v = metrics(out).at("variants");
  for (const auto& [label, k] : {std::pair{"K=500, 50 Nm/rad", 500.0}, std::pair{"K=5000, 50 Nm/rad", 5000.0},
                                 std::pair{"K=5000, 1000 Nm/rad", 5000.0}}) {
    EXPECT_TRUE(v.at(label).at("stable").get<bool>()) << label;
    EXPECT_NEAR(v.at(label).at("disturbance_deflection_m").get<double>(), 100.0 / k, 0.1 * 100.0 / k) << label;
    EXPECT_LT(v.at(label).at("final_position_error_m").get<double>(), 2e-3) << label;
  }
}

// The base commanded at 50 Hz and localised by wheel odometry, as on the real
// robot: still stable; the tool ends off by the odometry's drift only.
TEST(CliMujoco, BaseAt50HzWithWheelOdometryIsStable) {
  const std::string out = freshDir("mujoco_odometry");
  const CliResult r = runMujocoPushK5000(out, "odometry", "mujoco: {base_rate_hz: 50, base_pose: odometry}\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto v = metrics(out).at("variants").at("K=5000");
  EXPECT_TRUE(v.at("stable").get<bool>());
  // The error is measured on the true pose; the controller sees the odometry's.
  EXPECT_LT(v.at("final_position_error_m").get<double>(), 0.02 * v.at("base_travel_m").get<double>());
  EXPECT_LT(v.at("max_position_error_m").get<double>(), 0.06);
}

// A short run on both engines: one report, side by side, with MuJoCo's frames.
TEST(CliMujoco, BothEnginesSideBySideWithFrames) {
  const std::string out = freshDir("mujoco_both");
  fs::create_directories(out);
  std::string text = test::readFile(test::sourcePath("scenarios/thesis/whole_body.yaml"));
  text = text.substr(0, text.find("variants:"));
  text.replace(text.find("duration: 14"), 12, "duration: 2");
  text += "mujoco: {frames_fps: 4, image_size: [320, 240]}\n";
  std::ofstream(out + "/short.yaml") << text;
  const CliResult r = run("sim " + out + "/short.yaml --engine both --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto m = metrics(out);
  ASSERT_TRUE(m.at("engine").is_array());
  const auto& b = m.at("variants").at("short [builtin]");
  const auto& j = m.at("variants").at("short [mujoco]");
  EXPECT_EQ(b.at("engine"), "builtin");
  EXPECT_EQ(j.at("engine"), "mujoco");
  ASSERT_TRUE(j.contains("frames"));
  EXPECT_GE(j.at("frames").size(), 8u);
  for (const auto& f : j.at("frames")) {
    const fs::path p = fs::path(out) / f.get<std::string>();
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_EQ(test::readFile(p.string()).substr(1, 3), "PNG");
    EXPECT_GT(fs::file_size(p), 5000u) << "a blank frame compresses to almost nothing: " << p;
  }
  const std::string html = test::readFile(out + "/report.html");
  EXPECT_NE(html.find("side by side"), std::string::npos);
  EXPECT_NE(html.find("short_mujoco_frames/frame_0000.png"), std::string::npos);
  if (std::system("ffmpeg -version > /dev/null 2>&1") == 0) {
    ASSERT_TRUE(j.contains("video"));
    EXPECT_GT(fs::file_size(fs::path(out) / j.at("video").get<std::string>()), 1000u);
    EXPECT_NE(html.find("<video"), std::string::npos);
  }
  // The two engines agree while nothing disturbs them: the same path to a few mm.
  EXPECT_NEAR(b.at("base_travel_m").get<double>(), j.at("base_travel_m").get<double>(), 0.01);
  EXPECT_LT(j.at("max_position_error_m").get<double>(), 0.01);
}

// docs/mujoco.md's study: each cause of the thesis' instability shows, each fix works.
TEST(CliMujoco, GazeboInstabilityStudyShowsEachCause) {
  const std::string out = freshDir("mujoco_study");
  const std::string file = out + "/study.yaml";
  fs::create_directories(out);
  std::string text = test::readFile(test::sourcePath("scenarios/mujoco/gazebo_instability.yaml"));
  text.replace(text.find("  frames_fps: 5"), 15, "  frames: false");
  std::ofstream(file) << text;
  const CliResult r = run("sim " + file + " --engine mujoco --no-plots --quiet --out " + out);
  // The two unstable variants are chaotic: whether their joint speeds cross
  // plant.divergence_speed (exit 3) depends on rounding, so only their errors are asserted.
  EXPECT_TRUE(r.status == 0 || r.status == 3) << r.err;
  const auto v = metrics(out).at("variants");
  auto speed = [&](const char* k) { return v.at(k).at("final_speed").get<double>(); };
  // Each cause against the design (docs/mujoco.md): the design settles, each
  // cause leaves the robot moving at least 30x faster at the end, the virtual
  // damping cuts the slow wheel loop's residual motion at least 10x.
  EXPECT_TRUE(v.at("omniwbc design").at("stable").get<bool>());
  const double design = speed("omniwbc design");
  EXPECT_LT(design, 1e-3);
  EXPECT_GT(speed("base commands at 5 Hz"), 30 * design);
  EXPECT_GT(speed("slow wheel loop, undamped admittance"), 0.05);
  EXPECT_LT(speed("slow wheel loop, virtual damping"), 0.1 * speed("slow wheel loop, undamped admittance"));
  EXPECT_GT(speed("differentiated joint velocities"), 0.05);
  EXPECT_GT(v.at("10 ms loop latency").at("max_position_error_m").get<double>(), 0.3);
  // Chaotic: it winds up to an error over 0.5 m or crosses the divergence speed first.
  const auto& thesis = v.at("thesis secondary gains");
  EXPECT_FALSE(thesis.at("stable").get<bool>());
  EXPECT_TRUE(thesis.at("max_position_error_m").get<double>() > 0.5 || speed("thesis secondary gains") > 50)
      << thesis.dump();
}

// A run that blows up (stiff gains behind 20 ms of latency): detected inside
// MuJoCo's loop, reported with the time and the state, exit status 3, and the
// files say so.
TEST(CliMujoco, DivergingRunExitsThreeWithTheTimeAndState) {
  const std::string out = freshDir("mujoco_diverge");
  fs::create_directories(out);
  std::string text = test::readFile(test::sourcePath("scenarios/thesis/whole_body.yaml"));
  text = text.substr(0, text.find("variants:"));
  const std::string soft = "stiffness: [1500, 1500, 1500, 100, 100, 100]";
  text.replace(text.find(soft), soft.size(), "stiffness: [5000, 5000, 5000, 1000, 1000, 1000]");
  text += "sensors: {delay: 0.02}\n";
  std::ofstream(out + "/diverge.yaml") << text;
  const CliResult r = run("sim " + out + "/diverge.yaml --engine mujoco --no-plots --no-frames --quiet --out " + out);
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("diverged at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("q = ["), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("qd = ["), std::string::npos) << r.err;
  const auto v = metrics(out).at("variants").at("diverge");
  EXPECT_FALSE(v.at("completed").get<bool>());
  EXPECT_FALSE(v.at("stable").get<bool>());
  EXPECT_LT(v.at("end_time_s").get<double>(), 14.0);
  EXPECT_NE(test::readFile(out + "/report.html").find("did not complete"), std::string::npos);
}

TEST(CliMujoco, BadEngineAndBadMujocoSectionAreRefused) {
  const CliResult a = run("sim " + test::sourcePath("scenarios/thesis/base_only.yaml") + " --engine gazebo --out " +
                          freshDir("mujoco_bad"));
  EXPECT_EQ(a.status, 2);
  EXPECT_NE(a.err.find("--engine must be builtin, mujoco or both"), std::string::npos) << a.err;
  const std::string out = freshDir("mujoco_bad2");
  const std::string file =
      scenarioWith(out, "bad", "scenarios/thesis/base_only.yaml", "mujoco: {rollers_per_wheel: 3}\n");
  const CliResult b = run("sim " + file + " --engine mujoco --out " + out);
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.err.find("mujoco.rollers_per_wheel"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(out + "/metrics.json"));
}

}  // namespace
}  // namespace omniwbc
