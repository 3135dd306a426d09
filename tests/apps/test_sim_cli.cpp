// omniwbc sim and omniwbc demo as a user runs them: the files they write, the
// exit status of a diverging run, and the messages for bad scenario files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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


// Issue 17 (a run's size): a duration of 1e5 s or a dt of 1e-12 s ended in
// "internal error: std::bad_alloc" (the whole log was reserved in memory). The
// log now streams, so only the step count is bounded (1e10 steps: exact times
// in 64-bit arithmetic); beyond it the run is refused before it starts, exit 2,
// naming the file and the limit.
TEST(CliSim, RunsBeyondTheStepLimitAreRefusedBeforeTheyStart) {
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
      {"duration: 1e8\n", "= 1e+11 steps, more than the limit of 1e10"},
      {"duration: 1\nplant: {dt: 1e-12}\n", "= 1e+12 steps, more than the limit of 1e10"},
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
  std::ofstream(dir + "/short.yaml") << base << "duration: 0.01\n";
  const CliResult ok = run("sim " + dir + "/short.yaml --out " + dir + "/out_ok --no-plots");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// Issue 17 item 4: Ctrl-C stops a long run cleanly. The tool exits 130; the
// CSV written so far is closed under its final name (whole rows, the last at
// the time reached); metrics.json says "end": "interrupted" and the folder's
// marker "interrupted"; no temporary file is left. A second run into the folder
// is refused without --force (it holds a run).
TEST(CliSim, InterruptClosesTheFilesAndMarksThemIncomplete) {
  const std::string dir = freshDir("sim_interrupt");
  fs::create_directories(dir);
  const std::string file = dir + "/long.yaml";
  std::ofstream(file) << R"(description: "a long run to interrupt"
duration: 3600
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: whole
outputs: {log_rate_hz: 100}
)";
  const std::string out = dir + "/out";
  const CliResult cut = run("--help >/dev/null 2>&1; timeout --foreground --preserve-status -s INT 2 " +
                            std::string(OMNIWBC_CLI) + " sim " + file + " --out " + out + " --no-plots");
  ASSERT_EQ(cut.status, 130) << cut.err;
  EXPECT_NE(cut.err.find("interrupted at t = "), std::string::npos) << cut.err;
  expectNoTemporaryFiles(out);
  EXPECT_FALSE(fs::exists(fs::path(out) / ".omniwbc-partial"));
  const auto metrics = nlohmann::json::parse(test::readFile(out + "/metrics.json"));
  const auto& v = metrics.at("variants").begin().value();
  EXPECT_EQ(v.at("end").get<std::string>(), "interrupted");
  EXPECT_FALSE(v.at("completed").get<bool>());
  const double t_end = v.at("end_time_s").get<double>();
  EXPECT_GT(t_end, 0.1);
  EXPECT_LT(t_end, 3600.0);
  EXPECT_NE(test::readFile(out + "/.omniwbc-run").find("interrupted"), std::string::npos);
  // The CSV: whole rows at 100 Hz up to the time reached, its last row at that time.
  std::ifstream csv(out + "/long.csv");
  std::string line, last;
  long rows = -1;
  std::size_t columns = 0;
  while (std::getline(csv, line)) {
    const std::size_t c = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (rows < 0) columns = c;
    else EXPECT_EQ(c, columns) << "row " << rows;
    last = line;
    ++rows;
  }
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), t_end, 1e-9);
  EXPECT_NEAR(static_cast<double>(rows), std::floor(t_end * 100.0 + 1e-6) + 1.0, 1.5);
  const CliResult again = run("sim " + file + " --out " + out + " --no-plots");
  EXPECT_EQ(again.status, 2) << again.err;
  // SIGTERM (a batch system's time limit) ends it the same way, with 128 + 15 as the sweep does.
  const CliResult term = run("--help >/dev/null 2>&1; timeout --foreground --preserve-status -s TERM 2 " +
                             std::string(OMNIWBC_CLI) + " sim " + file + " --out " + dir + "/term --no-plots");
  EXPECT_EQ(term.status, 143) << term.err;
  EXPECT_NE(test::readFile(dir + "/term/.omniwbc-run").find("interrupted"), std::string::npos);
}

}  // namespace
}  // namespace omniwbc
