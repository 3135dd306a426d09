// omniwbc sim and omniwbc demo as a user runs them: the files they write, the
// exit status of a diverging run, and the messages for bad scenario files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

namespace fs = std::filesystem;

std::string scenario(const std::string& name) { return test::sourcePath("scenarios/thesis/" + name); }

void expectNoTemporaryFiles(const std::string& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(CliSim, WritesTheLogMetricsPlotsAndReport) {
  const std::string out = freshDir("sim_base");
  const CliResult r = run("sim " + scenario("base_only.yaml") + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("report: "), std::string::npos);
  const auto metrics = nlohmann::json::parse(test::readFile(out + "/metrics.json"));
  const auto& v = metrics.at("variants").at("base_only");
  for (const char* key : {"final_position_error_m", "final_orientation_error_rad", "max_position_error_m",
                          "rms_position_error_m", "overshoot_ratio", "settling_time_s", "max_abs_joint_torque_nm",
                          "stable"})
    EXPECT_TRUE(v.contains(key)) << key;
  EXPECT_TRUE(v.at("stable").get<bool>());
  // The CSV: a header naming the columns, then rows at 200 Hz over 10 s.
  const std::string csv = test::readFile(out + "/base_only.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  for (const char* col : {"t,", "q_base_x", "qd_panda_joint7", "tau_panda_joint1", "base_cmd_x", "wheel_cmd_0",
                          "pose_x", "desired_qw", "error_rz", "wrench_fy"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2001);
  for (const char* png : {"error_position.png", "error_orientation.png", "base_velocity.png", "base_path.png"}) {
    const fs::path p = fs::path(out) / "plots" / png;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 10000u) << p;
    EXPECT_EQ(test::readFile(p.string()).substr(1, 3), "PNG");
  }
  const std::string html = test::readFile(out + "/report.html");
  EXPECT_NE(html.find("plots/error_position.png"), std::string::npos);
  EXPECT_NE(html.find("animation-data"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);  // nothing to fetch: works offline
  EXPECT_EQ(html.find("https://"), std::string::npos);
  expectNoTemporaryFiles(out);
}

TEST(CliSim, ADivergingRunIsReportedWritesWhatItHasAndExitsNonZero) {
  const std::string out = freshDir("sim_k50");
  const CliResult r = run("sim " + scenario("whole_body_push_k50.yaml") + " --out " + out + " --no-plots");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("diverged at t = "), std::string::npos) << r.err;
  const auto metrics = nlohmann::json::parse(test::readFile(out + "/metrics.json"));
  const auto& v = metrics.at("variants").begin().value();
  EXPECT_FALSE(v.at("stable").get<bool>());
  EXPECT_FALSE(v.at("completed").get<bool>());
  EXPECT_NE(v.at("message").get<std::string>().find("diverged"), std::string::npos);
  EXPECT_LT(v.at("end_time_s").get<double>(), 14.0);
  EXPECT_NE(test::readFile(out + "/report.html").find("did not complete"), std::string::npos);
  expectNoTemporaryFiles(out);
}

TEST(CliSim, BadScenarioFilesGiveAClearMessageAndStatus2) {
  const std::string dir = freshDir("sim_bad");
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    std::ofstream(p) << text;
    return p;
  };
  std::string base = test::readFile(scenario("base_only.yaml"));
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  struct Case {
    std::string file, expected;
  };
  const std::vector<Case> cases = {
      {write("negative.yaml", with("duration: 10", "duration: -2")), "field 'duration': must be positive"},
      {write("frame.yaml", with("mode: base", "mode: base\n  frame: nowhere")), "unknown frame 'nowhere'"},
      {write("link.yaml", base + "disturbances:\n  - {shape: impulse, link: nolink, force: [1, 0, 0], width: 0.1}\n"),
       "unknown link 'nolink'"},
      {write("malformed.yaml", "controller: {mode: base\n"), "malformed.yaml:"},
      {dir + "/missing.yaml", "cannot open scenario file"},
  };
  for (const Case& c : cases) {
    const std::string out = dir + "/out_" + fs::path(c.file).stem().string();
    const CliResult r = run("sim " + c.file + " --out " + out);
    EXPECT_EQ(r.status, 2) << c.file;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out + "/metrics.json")) << c.file;  // nothing that looks like a result
  }
  const CliResult v = run("sim " + scenario("base_stiffness_sweep.yaml") + " --variant K=7 --out " + dir + "/v");
  EXPECT_EQ(v.status, 2);
  EXPECT_NE(v.err.find("no variant 'K=7' (the file has: K=500, K=1000, K=5000, K=20000)"), std::string::npos) << v.err;
}

TEST(CliDemo, RunsTheWholeBodyPushAndPrintsTheSummary) {
  const std::string out = freshDir("sim_demo");
  const CliResult r = run("demo --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("K=5000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("K=50 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("report: "), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/report.html"));
  EXPECT_TRUE(fs::exists(out + "/plots/external_force.png"));
  const auto metrics = nlohmann::json::parse(test::readFile(out + "/metrics.json"));
  for (const auto& [label, v] : metrics.at("variants").items()) EXPECT_TRUE(v.at("stable").get<bool>()) << label;
}


// Issue 17 (a run's size): the log is kept in memory, one row per plant step; a
// duration of 1e5 s or a dt of 1e-12 s ended in "internal error: std::bad_alloc".
// Now refused before the run, exit 2, naming the file and the limit.
TEST(CliSim, RunsBeyondTheStepAndLogLimitsAreRefusedBeforeTheyStart) {
  const std::string dir = freshDir("sim_limits");
  fs::create_directories(dir);
  const std::string base = R"(start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 100, 100, 100]
)";
  struct Case {
    std::string extra, fragment;
  };
  const Case cases[] = {
      {"duration: 1e5\n", "more than the limit of 2 GiB: at plant.dt 0.001 s this robot can run at most"},
      {"duration: 1\nplant: {dt: 1e-12}\n", "= 1e+12 steps, more than the limit of 1e8"},
  };
  for (const Case& c : cases) {
    const std::string file = dir + "/big.yaml";
    std::ofstream(file) << base << c.extra;
    const CliResult r = run("sim " + file + " --out " + dir + "/out --no-plots");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
  }
  // The longest duration the message states is the 2 GiB of 8-byte values of its
  // rows ("steps of W values") at 1 kHz; a short run of the same file still runs.
  std::ofstream(dir + "/big.yaml") << base << "duration: 1e5\n";
  const CliResult r = run("sim " + dir + "/big.yaml --out " + dir + "/out --no-plots");
  const auto at = r.err.find("can run at most ");
  const auto w = r.err.find(" steps of ");
  ASSERT_NE(at, std::string::npos) << r.err;
  ASSERT_NE(w, std::string::npos) << r.err;
  const double longest = std::stod(r.err.substr(at + 16));
  const double width = std::stod(r.err.substr(w + 10));
  EXPECT_NEAR(longest, (2.0 * 1024 * 1024 * 1024 / (8 * width) - 1) * 1e-3, 1.0) << r.err;
  EXPECT_GT(longest, 600.0) << r.err;
  std::ofstream(dir + "/short.yaml") << base << "duration: 0.01\n";
  const CliResult ok = run("sim " + dir + "/short.yaml --out " + dir + "/out_ok --no-plots");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

}  // namespace
}  // namespace omniwbc
