// Issue 17, item 3: the tool's output is atomic. An --out that is a file or
// cannot be written is refused (exit 2, never "internal error"); one in use by
// another run (its lock) or holding an earlier run is refused unless --force,
// which removes that run's files (no stale variant CSVs); a run that fails
// leaves no file that looks complete, and a write that fails is exit 3 naming
// the file and the system's reason (docs/cli.md "Output folders").
#include <gtest/gtest.h>

#include <csignal>

#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

namespace fs = std::filesystem;

const std::string kArm = R"(start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: arm
  stiffness: [1500, 1500, 1500, 100, 100, 100]
duration: 0.2
outputs: {log_rate_hz: 20}
)";

const std::string kStudy = test::sourcePath("tests/data/sweep_small.yaml");

/// A scenario file in dir: `base` (the short arm run) with `extra` appended.
std::string scenarioFile(const std::string& dir, const std::string& name, const std::string& extra = "",
                         const std::string& base = kArm) {
  fs::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << base << extra;
  return path;
}

/// Every entry under dir (relative, dotfiles included), sorted.
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

/// A failed run's folder: absent, or nothing in it but the lock file.
void expectNothingLooksComplete(const std::string& dir) {
  for (const std::string& n : entries(dir)) EXPECT_EQ(n, ".omniwbc-lock") << dir << " holds " << n;
}

/// The tool run with a file size limit of `blocks` (sh's ulimit -f), SIGXFSZ at its default (the tool
/// ignores it itself): a write past it fails with EFBIG, as a full disk fails with ENOSPC.
CliResult runWithFileSizeLimit(int blocks, const std::string& args) {
  std::signal(SIGXFSZ, SIG_DFL);  // an ignored signal stays ignored through sh (its trap cannot reset it)
  return run("--help >/dev/null 2>&1; ulimit -f " + std::to_string(blocks) + "; trap - XFSZ; exec " +
             std::string(OMNIWBC_CLI) + " " + args);
}

/// Holds DIR/.omniwbc-lock as a running omniwbc does.
class HeldLock {
 public:
  explicit HeldLock(const std::string& dir) {
    fs::create_directories(dir);
    fd_ = ::open((dir + "/.omniwbc-lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    EXPECT_GE(fd_, 0);
    EXPECT_EQ(::flock(fd_, LOCK_EX | LOCK_NB), 0);
  }
  ~HeldLock() { ::close(fd_); }

 private:
  int fd_ = -1;
};

void expectRefused(const CliResult& r, const std::string& fragment, const std::string& what) {
  EXPECT_EQ(r.status, 2) << what << ": " << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << what << ": " << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << what << ": " << r.err;
}

// Measured before: "internal error: filesystem error: cannot create directories: Not a directory", exit 1.
TEST(CliOutput, AnOutThatIsAFileIsRefusedWithStatus2) {
  const std::string dir = freshDir("out_file");
  const std::string file = scenarioFile(dir, "arm.yaml");
  { std::ofstream(dir + "/afile") << "mine"; }
  expectRefused(run("sim " + file + " --no-plots --quiet --out " + dir + "/afile"), "is a file, not a folder", "sim");
  expectRefused(run("sim " + file + " --no-plots --quiet --out " + dir + "/afile/sub"), "cannot create the folder",
                "sim, below a file");
  expectRefused(run("sweep " + kStudy +
                    " --quiet --no-report --out " + dir + "/afile"),
                "is a file, not a folder", "sweep");
  EXPECT_EQ(test::readFile(dir + "/afile"), "mine");
  // export --out names a file: a folder is refused, and nothing is left beside it.
  fs::create_directories(dir + "/adir");
  expectRefused(run("export urdf --out " + dir + "/adir"), "is a folder, not a file", "export");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"adir", "afile", "arm.yaml"}));
}

// Measured before: the run went to its end, then "internal error: ...csv.tmp: cannot write", exit 1.
TEST(CliOutput, AnOutThatCannotBeWrittenIsRefusedBeforeTheRun) {
  std::string out;
  if (::geteuid() != 0) {
    out = freshDir("out_readonly");
    fs::create_directories(out);
    fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
  } else {  // root writes through permissions: a folder of a read-only file system (sysfs)
    out = "/sys";
    const int fd = ::open("/sys/.omniwbc-probe", O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::close(fd);
      ::unlink("/sys/.omniwbc-probe");
      GTEST_SKIP() << "running as root and /sys can be written here: no folder this test cannot write";
    }
  }
  const std::string file = scenarioFile(freshDir("out_readonly_src"), "arm.yaml");
  expectRefused(run("sim " + file + " --no-plots --quiet --out " + out), "cannot write in the folder", "sim");
  expectRefused(run("sweep " + kStudy +
                    " --quiet --no-report --out " + out),
                "cannot write in the folder", "sweep");
  expectRefused(run("export urdf --out " + out + "/robot.urdf"), "cannot write in the folder", "export");
  if (::geteuid() != 0) fs::permissions(out, fs::perms::owner_all);
}

// Measured before: the second run wrote into the first one's folder with exit 0,
// keeping the first run's variant CSVs beside its own.
TEST(CliOutput, AnOutHoldingAnEarlierRunIsRefusedAndForceReplacesIt) {
  const std::string dir = freshDir("out_reuse");
  const std::string two = scenarioFile(dir, "two.yaml",
                                       "variants:\n  - {name: a, set: {duration: 0.1}}\n  - {name: b, set: {duration: 0.2}}\n");
  const std::string one = scenarioFile(dir, "one.yaml");
  const std::string out = dir + "/out";
  ASSERT_EQ(run("sim " + two + " --quiet --out " + out).status, 0);
  for (const char* f : {"a.csv", "b.csv", "metrics.json", "report.html", "plots/base_path.png", ".omniwbc-run"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto marker = nlohmann::json::parse(test::readFile(out + "/.omniwbc-run"));
  EXPECT_EQ(marker.at("command"), "sim");
  EXPECT_EQ(marker.at("state"), "complete");
  const std::vector<std::string> first = entries(out);

  const CliResult again = run("sim " + one + " --no-plots --quiet --out " + out);
  expectRefused(again, "holds an earlier omniwbc sim run", "second run");
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(entries(out), first);  // untouched

  // A file of the user's in the folder is not the tool's: --force keeps it.
  { std::ofstream(out + "/notes.txt") << "mine"; }
  const CliResult forced = run("sim " + one + " --no-plots --quiet --force --out " + out);
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_EQ(entries(out), (std::vector<std::string>{".omniwbc-lock", ".omniwbc-run", "metrics.json", "notes.txt",
                                                    "one.csv", "report.html"}));
  const auto metrics = nlohmann::json::parse(test::readFile(out + "/metrics.json"));
  EXPECT_EQ(metrics.at("variants").size(), 1u);
  EXPECT_TRUE(metrics.at("variants").contains("one"));
  EXPECT_EQ(test::readFile(out + "/notes.txt"), "mine");

  // A folder of the user's (no marker) takes a run beside its files; one holding a
  // file the run writes (an older omniwbc's output, say) needs --force.
  const std::string mine = dir + "/mine";
  fs::create_directories(mine);
  { std::ofstream(mine + "/data.txt") << "x"; }
  ASSERT_EQ(run("sim " + one + " --no-plots --quiet --out " + mine).status, 0);
  EXPECT_TRUE(fs::exists(mine + "/one.csv"));
  EXPECT_TRUE(fs::exists(mine + "/data.txt"));
  const std::string legacy = dir + "/legacy";
  fs::create_directories(legacy);
  { std::ofstream(legacy + "/metrics.json") << "{}"; }
  expectRefused(run("sim " + one + " --no-plots --quiet --out " + legacy), "metrics.json without a .omniwbc-run marker",
                "older output");
  EXPECT_EQ(run("sim " + one + " --no-plots --quiet --force --out " + legacy).status, 0);
  EXPECT_NE(test::readFile(legacy + "/metrics.json"), "{}");
}

// A run killed outright (SIGKILL, a power loss) leaves its staging folder and a
// marker saying "running": the folder is refused as unfinished until --force,
// which clears both. A sweep does not --resume another command's folder.
TEST(CliOutput, AKilledRunsFolderIsRefusedUntilForceClearsIt) {
  const std::string dir = freshDir("out_killed");
  const std::string file = scenarioFile(dir, "arm.yaml");
  const std::string out = dir + "/out";
  fs::create_directories(out + "/.omniwbc-partial/plots");
  { std::ofstream(out + "/.omniwbc-partial/old.csv") << "t\n"; }
  { std::ofstream(out + "/old.csv") << "t\n"; }  // moved into place before the kill
  {
    std::ofstream(out + "/.omniwbc-run") << R"({"tool": "omniwbc", "command": "sim", "state": "running",
      "started": "2026-01-01T00:00:00Z", "files": ["old.csv", "metrics.json", "plots", ".omniwbc-partial", "../escape"]})";
  }
  { std::ofstream(dir + "/escape") << "mine"; }  // a marker never reaches outside the folder
  expectRefused(run("sim " + file + " --no-plots --quiet --out " + out), "unfinished", "killed run");
  EXPECT_TRUE(fs::exists(out + "/old.csv"));
  const CliResult forced = run("sim " + file + " --no-plots --quiet --force --out " + out);
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_EQ(entries(out), (std::vector<std::string>{".omniwbc-lock", ".omniwbc-run", "arm.csv", "metrics.json",
                                                    "report.html"}));
  EXPECT_EQ(test::readFile(dir + "/escape"), "mine");
  const CliResult resume = run("sweep " + kStudy + " --resume --quiet --no-report --out " + out);
  expectRefused(resume, "holds an omniwbc sim run, not a sweep", "sweep --resume");
}

// Measured before: two runs into one --out both ran, mixing their files, exit 0.
TEST(CliOutput, AFolderInUseByAnotherRunIsRefused) {
  const std::string dir = freshDir("out_locked");
  const std::string file = scenarioFile(dir, "arm.yaml");
  const std::string& study = kStudy;
  {
    const HeldLock lock(dir + "/out");
    expectRefused(run("sim " + file + " --no-plots --quiet --force --out " + dir + "/out"), "in use by another omniwbc run",
                  "sim");
    expectRefused(run("sweep " + study + " --quiet --no-report --force --out " + dir + "/out"),
                  "in use by another omniwbc run", "sweep");
    EXPECT_EQ(entries(dir + "/out"), std::vector<std::string>{".omniwbc-lock"});
  }
  // Released: the run goes.
  const CliResult r = run("sim " + file + " --no-plots --quiet --out " + dir + "/out");
  EXPECT_EQ(r.status, 0) << r.err;
  // `sweep report` does not draw into a folder a sweep is writing.
  ASSERT_EQ(run("sweep " + study + " --quiet --no-report --jobs 2 --out " + dir + "/s").status, 0);
  const HeldLock lock(dir + "/s");
  expectRefused(run("sweep report " + dir + "/s --no-plots"), "in use by another omniwbc run", "sweep report");
}

// Measured before: the first variant's CSV stayed under its final name when the
// second was refused at its turn (exit 2).
TEST(CliOutput, ARunRefusedHalfWayLeavesNoFiles) {
  const std::string dir = freshDir("out_halfway");
  const std::string file = scenarioFile(dir, "two.yaml",
                                        "variants:\n  - {name: short, set: {duration: 0.2}}\n"
                                        "  - {name: huge, set: {duration: 1e8}}\n");
  const CliResult r = run("sim " + file + " --no-plots --quiet --out " + dir + "/out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("[huge]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));  // the run made the folder: it is gone too
  // Into a folder that was there (emptied by --force): only the lock file stays.
  ASSERT_EQ(run("sim " + scenarioFile(dir, "one.yaml") + " --no-plots --quiet --out " + dir + "/kept").status, 0);
  const CliResult f = run("sim " + file + " --no-plots --quiet --force --out " + dir + "/kept");
  EXPECT_EQ(f.status, 2) << f.err;
  expectNothingLooksComplete(dir + "/kept");
}

// A write that fails (a file size limit here, as a full disk does; measured on a
// 1.2 MB tmpfs too): before, a PNG cut short was renamed to its final name and the
// run ended with exit 0 (or "internal error", exit 1, leaving .tmp files).
TEST(CliOutput, AWriteThatFailsIsExit3NamingTheFileAndLeavesNoFiles) {
  const std::string dir = freshDir("out_full");
  const std::string file = scenarioFile(dir, "arm.yaml");
  // The CSV (4 kB) fits, the plots (10-50 kB) do not.
  const CliResult plots = runWithFileSizeLimit(16, "sim " + file + " --quiet --out " + dir + "/plots");
  EXPECT_EQ(plots.status, 3) << plots.err;
  EXPECT_NE(plots.err.find(dir + "/plots/plots/"), std::string::npos) << plots.err;  // the figure, by its final name
  EXPECT_NE(plots.err.find(".png"), std::string::npos) << plots.err;
  EXPECT_EQ(plots.err.find(".omniwbc-partial"), std::string::npos) << plots.err;
  EXPECT_EQ(plots.err.find("internal error"), std::string::npos) << plots.err;
  expectNothingLooksComplete(dir + "/plots");
  // The CSV itself does not fit: the system's reason.
  std::string dense = kArm;
  dense.replace(dense.find("log_rate_hz: 20"), 15, "log_rate_hz: 1000");
  const std::string big = scenarioFile(dir, "big.yaml", "", dense);
  const CliResult csv = runWithFileSizeLimit(4, "sim " + big + " --no-plots --quiet --out " + dir + "/csv");
  EXPECT_EQ(csv.status, 3) << csv.err;
  EXPECT_NE(csv.err.find(dir + "/csv/big.csv: write failed: File too large"), std::string::npos) << csv.err;
  expectNothingLooksComplete(dir + "/csv");
  // export: the file is written whole or not at all.
  const CliResult urdf = runWithFileSizeLimit(2, "export urdf --out " + dir + "/robot.urdf");
  EXPECT_EQ(urdf.status, 3) << urdf.err;
  EXPECT_NE(urdf.err.find("File too large"), std::string::npos) << urdf.err;
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"arm.yaml", "big.yaml"}));
}

}  // namespace
}  // namespace omniwbc
