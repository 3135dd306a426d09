// omniwbc sweep as a user runs it (docs/sweeps.md): shards merged equal the
// one-machine run byte for byte, whatever the thread count; merge refuses
// missing and doubled runs; Ctrl-C keeps the finished rows and --resume
// completes them into the same file; a run replayed with `sim --run` gives
// its row's metrics; the report's files are written.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.hpp"
#include "omniwbc/io/sweep_table.hpp"

namespace omniwbc {
namespace {

namespace fs = std::filesystem;
const std::string kStudy = std::string(OMNIWBC_SOURCE_DIR) + "/tests/data/sweep_small.yaml";

std::string text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

long lines(const fs::path& p) {
  const std::string t = text(p);
  return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
}

TEST(SweepCli, ShardsMergedEqualTheOneMachineRunByteForByte) {
  const std::string dir = freshDir("sweep_shards");
  const CliResult one = run("sweep " + kStudy + " --out " + dir + "/one --jobs 2 --no-plots --quiet");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_EQ(lines(fs::path(dir) / "one/runs.csv"), 13);  // header + 12 runs
  const CliResult single = run("sweep " + kStudy + " --out " + dir + "/single --jobs 1 --no-plots --quiet");
  ASSERT_EQ(single.status, 0) << single.err;
  EXPECT_EQ(text(fs::path(dir) / "one/runs.csv"), text(fs::path(dir) / "single/runs.csv"));  // threads change nothing
  std::string shards;
  for (int k = 0; k < 3; ++k) {
    const std::string out = dir + "/shard" + std::to_string(k);
    const CliResult r = run("sweep " + kStudy + " --out " + out + " --shard " + std::to_string(k) + "/3 --jobs 1 --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(lines(fs::path(out) / "runs.csv"), 5);  // 4 runs each: 0 3 6 9, 1 4 7 10, 2 5 8 11
    EXPECT_FALSE(fs::exists(fs::path(out) / "report.html"));  // a shard has no report of its own
    shards += " " + out;
  }
  const CliResult m = run("sweep merge" + shards + " --out " + dir + "/merged --no-plots");
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(text(fs::path(dir) / "one/runs.csv"), text(fs::path(dir) / "merged/runs.csv"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "merged/report.html"));
  EXPECT_NE(m.out.find("success:"), std::string::npos) << m.out;
  // The robustness summary counts what runs.csv holds.
  const nlohmann::json j = nlohmann::json::parse(text(fs::path(dir) / "merged/robustness.json"));
  const SweepTable t = readSweepTable(dir + "/merged/runs.csv");
  const std::vector<double> ok = sweepColumn(t, "success");
  EXPECT_EQ(j["runs"].get<long>(), 12);
  EXPECT_EQ(j["successes"].get<long>(), static_cast<long>(std::count(ok.begin(), ok.end(), 1.0)));
}

TEST(SweepCli, MergeRefusesMissingDoubledAndForeignShards) {
  const std::string dir = freshDir("sweep_merge");
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(run("sweep " + kStudy + " --out " + dir + "/s" + std::to_string(k) + " --shard " + std::to_string(k) + "/3 --jobs 1 --quiet").status, 0);
  const CliResult missing = run("sweep merge " + dir + "/s0 " + dir + "/s1 --out " + dir + "/m --no-report");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("4 of 12 runs are missing"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("2/3"), std::string::npos) << missing.err;  // names the shard not given
  const CliResult twice = run("sweep merge " + dir + "/s0 " + dir + "/s0 --out " + dir + "/m --no-report");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("given twice"), std::string::npos) << twice.err;
  // A row of another shard smuggled in (e.g. a copied file) is caught.
  const SweepTable s1 = readSweepTable(dir + "/s1/runs.csv");
  { std::ofstream(dir + "/s0/runs.csv", std::ios::app) << s1.rows.begin()->second << "\n"; }
  ASSERT_EQ(run("sweep " + kStudy + " --out " + dir + "/s2 --shard 2/3 --jobs 1 --quiet").status, 0);
  const CliResult foreign = run("sweep merge " + dir + "/s0 " + dir + "/s1 " + dir + "/s2 --out " + dir + "/m --no-report");
  EXPECT_EQ(foreign.status, 2);
  EXPECT_NE(foreign.err.find("does not belong to shard 0/3"), std::string::npos) << foreign.err;
}

TEST(SweepCli, InterruptKeepsFinishedRowsAndResumeCompletesThem) {
  const std::string dir = freshDir("sweep_resume");
  fs::create_directories(dir);
  // The small study with 300 draws per stiffness: 600 runs, several seconds on one thread.
  std::string study = text(kStudy);
  study.replace(study.find("samples: 6"), 10, "samples: 300");
  const std::string file = dir + "/study.yaml";
  { std::ofstream(file) << study; }
  ASSERT_EQ(run("sweep " + file + " --out " + dir + "/full --jobs 2 --quiet --no-report").status, 0);
  // Ctrl-C (SIGINT) after about a second. --foreground: one signal, to the tool only (without it timeout
  // signals its process group as well, and a second SIGINT exits at once: 3 of 6 runs lost the message).
  const CliResult cut = run("--help >/dev/null 2>&1; timeout --foreground --preserve-status -s INT 1.5 " + std::string(OMNIWBC_CLI) + " sweep " + file +
                            " --out " + dir + "/cut --jobs 1 --no-report");
  EXPECT_EQ(cut.status, 130) << cut.err;
  EXPECT_NE(cut.err.find("--resume continues"), std::string::npos) << cut.err;
  // SIGTERM (a batch system's time limit, scancel): 128 + 15, as `omniwbc sim` exits.
  const CliResult term = run("--help >/dev/null 2>&1; timeout --foreground --preserve-status -s TERM 1.5 " + std::string(OMNIWBC_CLI) +
                             " sweep " + file + " --out " + dir + "/term --jobs 1 --no-report");
  EXPECT_EQ(term.status, 143) << term.err;
  EXPECT_NE(term.err.find("--resume continues"), std::string::npos) << term.err;
  const long kept = lines(fs::path(dir) / "cut/runs.csv") - 1;
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, 600);
  // Every kept row is the uninterrupted run's row.
  const SweepTable full = readSweepTable(dir + "/full/runs.csv"), part = readSweepTable(dir + "/cut/runs.csv");
  for (const auto& [i, row] : part.rows) EXPECT_EQ(row, full.rows.at(i)) << i;
  // Without --resume the folder is refused; with it the rest runs and the file equals the full one.
  const CliResult again = run("sweep " + file + " --out " + dir + "/cut --jobs 2 --quiet --no-report");
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  const CliResult resumed = run("sweep " + file + " --out " + dir + "/cut --jobs 2 --resume --no-report");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find(std::to_string(600 - kept) + " to run"), std::string::npos) << resumed.err;
  EXPECT_EQ(text(fs::path(dir) / "full/runs.csv"), text(fs::path(dir) / "cut/runs.csv"));
  // --resume of another study's folder is refused.
  study.replace(study.find("seed: 5"), 7, "seed: 6");
  { std::ofstream(file) << study; }
  const CliResult other = run("sweep " + file + " --out " + dir + "/cut --resume --quiet --no-report");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("fingerprint"), std::string::npos) << other.err;
}

TEST(SweepCli, ARowCutShortByAKillIsRunAgainOnResume) {
  const std::string dir = freshDir("sweep_cut");
  ASSERT_EQ(run("sweep " + kStudy + " --out " + dir + "/full --jobs 2 --quiet --no-report").status, 0);
  ASSERT_EQ(run("sweep " + kStudy + " --out " + dir + "/cut --jobs 2 --quiet --no-report").status, 0);
  const std::string full = text(fs::path(dir) / "full/runs.csv");
  // The file as a kill mid-write leaves it: the last row cut in its middle, no line break.
  for (const std::size_t keep : {full.size() - 40, full.size() - 1}) {
    { std::ofstream(fs::path(dir) / "cut/runs.csv", std::ios::trunc) << full.substr(0, keep); }
    const CliResult r = run("sweep " + kStudy + " --out " + dir + "/cut --jobs 2 --resume --no-report");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("cut short"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1 to run"), std::string::npos) << r.err;
    EXPECT_EQ(text(fs::path(dir) / "cut/runs.csv"), full);
  }
  // A row cut in the middle of the file is an error, not silently kept.
  std::string broken = full;
  broken.erase(full.find('\n', full.find('\n') + 1) - 5, 5);
  { std::ofstream(fs::path(dir) / "cut/runs.csv", std::ios::trunc) << broken; }
  const CliResult r = run("sweep " + kStudy + " --out " + dir + "/cut --resume --quiet --no-report");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
}

TEST(SweepCli, BadFoldersAndIndicesAreUsageErrors) {
  const std::string dir = freshDir("sweep_bad");
  ASSERT_EQ(run("sweep " + kStudy + " --out " + dir + "/s --shard 0/2 --jobs 1 --quiet").status, 0);
  // A sweep.json edited to shard 0/0 (once a division by zero).
  std::string meta = text(fs::path(dir) / "s/sweep.json");
  const std::size_t at = meta.find("\"shard\"");
  ASSERT_NE(at, std::string::npos);
  meta.replace(at, meta.find(']', at) - at + 1, "\"shard\": [0, 0]");
  { std::ofstream(fs::path(dir) / "s/sweep.json", std::ios::trunc) << meta; }
  const CliResult z = run("sweep merge " + dir + "/s --out " + dir + "/m");
  EXPECT_EQ(z.status, 2) << z.err;
  EXPECT_NE(z.err.find("does not exist"), std::string::npos) << z.err;
  { std::ofstream(dir + "/afile") << "x"; }
  const CliResult f = run("sweep " + kStudy + " --out " + dir + "/afile --quiet");
  EXPECT_EQ(f.status, 2) << f.err;
  EXPECT_EQ(run("sweep report " + dir + "/nothing").status, 2);
  const CliResult neg = run("sim " + kStudy + " --run -3 --out " + dir + "/r --quiet --no-plots");
  EXPECT_EQ(neg.status, 2) << neg.err;
  // A study none of whose runs can start (beyond 1e10 plant steps) is refused before it runs.
  std::string study = text(kStudy);
  study.replace(study.find("duration: 1.5"), 13, "duration: 1e9");
  { std::ofstream(dir + "/long.yaml") << study; }
  const CliResult l = run("sweep " + dir + "/long.yaml --out " + dir + "/l --quiet");
  EXPECT_EQ(l.status, 2) << l.err;
  EXPECT_NE(l.err.find("run 0 cannot start"), std::string::npos) << l.err;
}

TEST(SweepCli, ReplayingARunGivesItsRowsMetrics) {
  const std::string dir = freshDir("sweep_replay");
  ASSERT_EQ(run("sweep " + kStudy + " --out " + dir + "/s --jobs 2 --quiet --no-plots").status, 0);
  const SweepTable t = readSweepTable(dir + "/s/runs.csv");
  const std::vector<double> max_e = sweepColumn(t, "max_position_error_m"), fin = sweepColumn(t, "final_position_error_m");
  for (const long i : {3L, 10L}) {
    const CliResult r =  // --force: the folder holds the run before (docs/cli.md "Output folders")
        run("sim " + kStudy + " --run " + std::to_string(i) + " --out " + dir + "/replay --force --no-plots --quiet");
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json m = nlohmann::json::parse(text(fs::path(dir) / "replay/metrics.json"));
    const nlohmann::json& v = m["variants"]["run " + std::to_string(i)];
    ASSERT_FALSE(v.is_null()) << m.dump();
    EXPECT_DOUBLE_EQ(v["max_position_error_m"].get<double>(), max_e[static_cast<std::size_t>(i)]);
    EXPECT_DOUBLE_EQ(v["final_position_error_m"].get<double>(), fin[static_cast<std::size_t>(i)]);
  }
  const CliResult bad = run("sim " + kStudy + " --run 12 --out " + dir + "/replay --no-plots --quiet");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("runs 0 to 11"), std::string::npos) << bad.err;
}

TEST(SweepCli, ReportHasItsPlotsAndRefusesBadOptions) {
  const std::string dir = freshDir("sweep_report");
  const CliResult r = run("sweep " + kStudy + " --out " + dir + " --jobs 2 --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"report.html", "robustness.json", "plots/hist_max_position_error_m.png",
                        "plots/scatter_final_position_error_m.png"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
  // The final error is the sag m g / K: its most influential parameter is K or the payload, never the delay.
  const nlohmann::json j = nlohmann::json::parse(text(fs::path(dir) / "robustness.json"));
  const std::string top = j["metrics"]["final_position_error_m"]["most_influential"];
  EXPECT_TRUE(top == "K" || top == "payload") << j.dump(2);
  EXPECT_GT(std::abs(j["metrics"]["final_position_error_m"]["rank_correlation"].get<double>()), 0.5);
  EXPECT_EQ(run("sweep " + kStudy + " --out " + dir + " --quiet").status, 2);  // holds a sweep: --force or --resume
  EXPECT_EQ(run("sweep " + kStudy + " --out " + dir + " --force --quiet --no-plots").status, 0);
  for (const char* bad : {"--shard 3/3", "--shard 1", "--shard a/b", "--keep-logs some", "--engine gazebo"}) {
    const CliResult b = run("sweep " + kStudy + " --out " + dir + "/b --quiet " + bad);
    EXPECT_EQ(b.status, 2) << bad << ": " << b.err;
  }
  const CliResult keep = run("sweep " + kStudy + " --out " + dir + "/k --quiet --no-report --keep-logs all --jobs 2");
  ASSERT_EQ(keep.status, 0) << keep.err;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "k/logs/run_000011.csv"));
}

// A kept log is the run's whole log, streamed as the run goes: a 130 s run logged at 1 kHz outgrows
// the 64 MiB in-memory log of a sweep's run (about 110 s), and its CSV still has every row and equals,
// byte for byte, what `omniwbc sim --run` writes for it. Runs not kept leave no file, not even a .tmp.
TEST(SweepCli, AKeptLogOfALongRunIsWholeAndEqualsTheSimLog) {
  const std::string dir = freshDir("sweep_long_log");
  fs::create_directories(dir);
  std::string study = text(kStudy);
  study.replace(study.find("duration: 1.5"), 13, "duration: 130");
  study.replace(study.find("samples: 6"), 10, "samples: 1");
  study.replace(study.find("  animation: false"), 18, "  animation: false\n  log_rate_hz: 1000");
  const std::string file = dir + "/study.yaml";
  { std::ofstream(file) << study; }
  const CliResult keep = run("sweep " + file + " --out " + dir + "/k --quiet --no-report --keep-logs all --jobs 2");
  ASSERT_EQ(keep.status, 0) << keep.err;
  EXPECT_EQ(lines(fs::path(dir) / "k/logs/run_000001.csv"), 1 + 130001);  // the header, t = 0 to 130 s
  const CliResult sim = run("sim " + file + " --run 1 --out " + dir + "/s --no-plots --quiet");
  ASSERT_EQ(sim.status, 0) << sim.err;
  EXPECT_EQ(text(fs::path(dir) / "k/logs/run_000001.csv"), text(fs::path(dir) / "s/run_1.csv"));
  // --keep-logs failed: run 0 (K = 500 sags by m g / K, beyond the tolerance) is kept, run 1 leaves nothing.
  const CliResult failed = run("sweep " + file + " --out " + dir + "/f --quiet --no-report --keep-logs failed --jobs 2");
  ASSERT_EQ(failed.status, 0) << failed.err;
  const std::vector<double> ok = sweepColumn(readSweepTable(dir + "/f/runs.csv"), "success");
  ASSERT_EQ(ok, (std::vector<double>{0.0, 1.0}));
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "f/logs")) kept.push_back(e.path().filename().string());
  EXPECT_EQ(kept, std::vector<std::string>{"run_000000.csv"});
  EXPECT_EQ(text(fs::path(dir) / "f/logs/run_000000.csv"), text(fs::path(dir) / "k/logs/run_000000.csv"));
  fs::remove_all(dir);  // 370 MB of logs
}

}  // namespace
}  // namespace omniwbc
