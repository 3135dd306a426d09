// omniwbc sweep SCENARIO --out DIR [--jobs N] [--shard K/N] [--resume]:
// runs a scenario file's sweep (docs/sweeps.md) on N threads, one row per run
// in runs.csv, then the robustness report; `sweep merge` joins shards and
// `sweep report` redraws the report of a folder.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "out_folder.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/csv_log.hpp"
#include "omniwbc/io/run_files.hpp"
#include "omniwbc/io/sweep_study.hpp"
#include "omniwbc/io/sweep_table.hpp"
#include "omniwbc/sim/sweep_runner.hpp"
#ifdef OMNIWBC_HAS_MUJOCO
#include "omniwbc/mujoco/mujoco_engine.hpp"
#endif
#include "interrupt.hpp"
#include "report/plots.hpp"
#include "report/sweep_report.hpp"

namespace omniwbc::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct SweepOptions {
  std::string scenario;
  std::string out = "omniwbc-sweep";
  int jobs = 0;  // 0 = the cores
  std::string shard;
  bool resume = false, force = false, quiet = false, report = true, plots = true;
  std::string keep_logs = "none";
  std::string engine;  // "" = the study's sweep.engine, else builtin
};

/// "K/N" with 0 <= K < N.
std::pair<long, long> parseShard(const std::string& text) {
  if (text.empty()) return {0, 1};
  const std::size_t slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      std::size_t a = 0, b = 0;
      const long k = std::stol(text.substr(0, slash), &a), n = std::stol(text.substr(slash + 1), &b);
      if (a == slash && b == text.size() - slash - 1 && n >= 1 && k >= 0 && k < n) return {k, n};
    }
  } catch (const std::exception&) {
  }
  throw UsageError("--shard " + text + ": must be K/N with N >= 1 and 0 <= K < N (e.g. 0/4 .. 3/4)");
}

/// A sweep's --out: written in place (runs.csv grows as runs finish), holding these top-level names.
OutOptions sweepFolder(bool force) {
  OutOptions o;
  o.command = "sweep";
  o.claims = {"runs.csv", "sweep.json", "report.html", "robustness.json", "logs", "plots"};
  o.force = force;
  return o;
}

json studyJson(const SweepStudy& study, const SweepOptions& opt, long k, long n) {
  const SweepSpec& spec = study.spec();
  json j;
  j["scenario"] = opt.scenario;
  j["scenario_absolute"] = fs::absolute(opt.scenario).lexically_normal().string();
  j["name"] = study.name();
  j["fingerprint"] = study.fingerprint();
  j["engine"] = opt.engine;
  j["runs"] = spec.runs();
  j["grid"] = spec.gridSize();
  j["samples"] = spec.samples;
  j["seed"] = spec.seed;
  j["shard"] = {k, n};
  j["columns"] = spec.columns();
  std::vector<std::string> grid;
  for (const SweepParameter& p : spec.parameters)
    if (p.distribution.kind == SweepDistribution::Kind::Values) grid.push_back(p.names.front());
  j["grid_columns"] = grid;
  j["paths"] = spec.paths();
  j["tolerance"] = {{"final_position_m", spec.tolerance.final_position_m},
                    {"final_orientation_rad", spec.tolerance.final_orientation_rad},
                    {"safety_violation_steps", spec.tolerance.safety_violation_steps}};
  return j;
}

json readJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw UsageError(path.string() + ": missing (not a sweep folder?)");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw UsageError(path.string() + ": not valid JSON: " + e.what());
  }
}

std::string clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60) : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

/// Progress on the terminal: a line redrawn in place (or every 10 % when not a terminal).
class SweepProgress {
 public:
  SweepProgress(bool enabled, long total, long already)
      : enabled_(enabled), tty_(isatty(STDERR_FILENO)), total_(total), already_(already),
        start_(std::chrono::steady_clock::now()) {}
  void update(long done, long failed) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const long all = already_ + done;
    const double pct = total_ > 0 ? 100.0 * static_cast<double>(all) / static_cast<double>(total_) : 100.0;
    const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total_ - all) : 0.0;
    const std::string line = fmt::format("  sweep: {}/{} runs ({:.0f} %), {} failed, elapsed {}, ETA {}", all, total_, pct,
                                         failed, clock(elapsed), done > 0 ? clock(eta) : "--:--");
    if (tty_) {
      std::fprintf(stderr, "\r%-78s", line.c_str());
      if (all >= total_) std::fprintf(stderr, "\n");
    } else if (static_cast<int>(pct / 10) > last_decile_ || all >= total_) {
      last_decile_ = static_cast<int>(pct / 10);
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_, tty_;
  long total_, already_;
  std::chrono::steady_clock::time_point start_;
  int last_decile_ = -1;
};

EngineFactory engineOf(const std::string& name) {
  if (name == "builtin") return {};
#ifdef OMNIWBC_HAS_MUJOCO
  if (name == "mujoco") return makeMujocoEngine;
#else
  if (name == "mujoco") throw UsageError("--engine mujoco: this omniwbc was built without MuJoCo");
#endif
  throw UsageError("--engine must be builtin or mujoco, got '" + name + "'");
}

/// The report; a failure is a usage error naming the folder (never "internal error").
report::SweepSummary sweepReport(const std::string& dir, bool plots, bool quiet) {
  try {
    return report::writeSweepReport(dir, plots, quiet ? nullptr : &std::cerr);
  } catch (const report::WriteError&) {  // a full disk: exit 3, as itself
    throw;
  } catch (const Error& e) {
    throw UsageError(e.what());
  } catch (const std::exception& e) {  // a malformed sweep.json (nlohmann's exceptions)
    throw UsageError(fmt::format("{}: not a sweep folder: {}", dir, e.what()));
  }
}

int runSweepCommand(const SweepOptions& opt) {
  if (opt.scenario.empty()) throw UsageError("sweep: give a scenario file (or: sweep merge, sweep report)");
  if (opt.keep_logs != "none" && opt.keep_logs != "failed" && opt.keep_logs != "all")
    throw UsageError("--keep-logs must be none, failed or all, got '" + opt.keep_logs + "'");
  if (opt.jobs < 0 || opt.jobs > 256) throw UsageError("--jobs must be 1 to 256 (0: one per core)");
  const auto [k, n] = parseShard(opt.shard);
  SweepStudy study = [&] {
    try {
      return SweepStudy::load(opt.scenario);
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
  }();
  const SweepSpec& spec = study.spec();
  SweepOptions resolved = opt;
  if (resolved.engine.empty()) resolved.engine = spec.engine.empty() ? "builtin" : spec.engine;
  const EngineFactory factory = engineOf(resolved.engine);
  const EngineKind kind = resolved.engine == "mujoco" ? EngineKind::Mujoco : EngineKind::Builtin;
  auto scenarioOf = [&](const SweepRun& run) {
    Scenario s = forEngine(study.scenarioFor(run), kind);
    s.mujoco.frames = false;
    s.mujoco.video = false;
    return s;
  };
  // Run 0 is built on its engine before anything runs: a study no run of which can start fails here.
  try {
    Simulator probe(scenarioOf(drawRun(spec, 0)), factory);
  } catch (const Error& e) {
    throw UsageError(fmt::format("{}: run 0 cannot start: {}", opt.scenario, e.what()));
  }
  // A folder that holds a run is refused unless --resume (this sweep's) or --force (cleared first).
  OutOptions out = sweepFolder(opt.force && !opt.resume);
  out.keep = opt.resume;
  out.resume_option = "--resume";
  OutFolder folder(opt.out, std::move(out));
  const fs::path dir(opt.out);
  const fs::path csv = dir / "runs.csv", meta = dir / "sweep.json";
  const json info = studyJson(study, resolved, k, n);
  const std::string header = sweepHeader(spec);
  SweepTable done_table;
  done_table.header = header;
  if (opt.resume) {
    const json old = readJson(meta);
    for (const char* key : {"fingerprint", "shard", "engine"})
      if (old.value(key, json()) != info[key])
        throw UsageError(fmt::format("--resume: {} holds a run with another {} ({} against {})", opt.out, key,
                                     old.value(key, json()).dump(), info[key].dump()));
    if (fs::exists(csv)) {
      std::string unfinished;
      try {
        done_table = readSweepTable(csv.string(), &unfinished);
      } catch (const Error& e) {
        throw UsageError(e.what());
      }
      if (done_table.header != header) throw UsageError(csv.string() + ": its columns are not this study's");
      if (!unfinished.empty() && !opt.quiet) std::cerr << "omniwbc sweep: " << csv.string() << ": " << unfinished << "\n";
    }
  }
  report::writeFileAtomically(meta.string(), info.dump(2) + "\n");

  std::vector<long> todo;
  for (const long i : shardIndices(spec.runs(), k, n))
    if (!done_table.rows.count(i)) todo.push_back(i);
  const long share = static_cast<long>(shardIndices(spec.runs(), k, n).size());
  // Rows go to runs.csv as runs finish (an interruption keeps them); sorted at the end.
  report::writeFileAtomically(csv.string(), sweepTableText(done_table));
  std::ofstream rows(csv, std::ios::app);
  if (!rows) throw report::WriteError(csv.string(), std::string("cannot append to it: ") + std::strerror(errno));
  const bool keep_all = opt.keep_logs == "all", keep_failed = opt.keep_logs == "failed";
  if (keep_all || keep_failed) {
    fs::create_directories(dir / "logs");
    // A log of a run cut short by a kill (a second Ctrl-C exits at once): --resume runs it again.
    for (const auto& e : fs::directory_iterator(dir / "logs"))
      if (e.path().extension() == ".tmp") fs::remove(e.path());
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(cores);
  if (!opt.quiet)
    std::cerr << fmt::format("omniwbc sweep: {}: {} runs (grid {} x {} samples){}, {} to run on {} thread{}\n", opt.scenario,
                             spec.runs(), spec.gridSize(), spec.samples,
                             n > 1 ? fmt::format(", shard {}/{} holds {}", k, n, share) : "", todo.size(), jobs,
                             jobs == 1 ? "" : "s");
  SweepProgress progress(!opt.quiet, share, share - static_cast<long>(todo.size()));
  long finished = 0, failed = 0;
  std::string write_error;
  SweepCallbacks cb;
  long refused = 0;
  cb.scenario = scenarioOf;
  // With --keep-logs each run streams its CSV log as it goes (as `omniwbc sim` does: whole, whatever
  // the duration, in bounded memory) to logs/run_NNNNNN.csv.tmp, renamed when the run is kept and
  // removed when not (a failed-only keep learns at the end whether it failed).
  std::mutex streams_lock;
  std::map<long, std::unique_ptr<report::CsvLogStream>> streams;  // the runs in flight
  if (keep_all || keep_failed) {
    cb.before_run = [&](const SweepRun& r, Simulator& sim) {  // in the run's thread, unlocked
      auto stream = std::make_unique<report::CsvLogStream>((dir / "logs" / fmt::format("run_{:06}.csv", r.index)).string(),
                                                           sim.log(), sim.scenario().outputs.log_rate_hz,
                                                           sim.scenario().plant.dt);
      report::CsvLogStream* raw = stream.get();
      sim.on_record = [raw](const double* row) { raw->add(row); };
      std::lock_guard<std::mutex> g(streams_lock);
      streams[r.index] = std::move(stream);
    };
    cb.after_run = [&](const SweepOutcome& o, const Simulator&) {
      std::unique_ptr<report::CsvLogStream> stream;
      {
        std::lock_guard<std::mutex> g(streams_lock);
        auto it = streams.find(o.run.index);
        if (it == streams.end()) return;
        stream = std::move(it->second);
        streams.erase(it);
      }
      if (keep_all || !o.success) stream->close();  // else its destructor removes the .tmp
    };
  }
  cb.finished = [&](const SweepOutcome& o, const Simulator*) {
    ++finished;
    if (!o.success) ++failed;
    if (o.end == "refused") ++refused;
    rows << sweepRow(o) << "\n" << std::flush;
    if (!rows && write_error.empty()) write_error = std::string("write failed: ") + std::strerror(errno);
    progress.update(finished, failed);
  };
  SweepRunnerOptions ro;
  ro.jobs = jobs;
  ro.engine = factory;
  ro.stop = interruptFlag();
  // Ctrl-C, and SIGTERM: the runs in flight finish, every finished row is kept.
  const auto t0 = std::chrono::steady_clock::now();
  {
    InterruptGuard interrupt_guard;
    runSweep(spec, todo, cb, ro);
  }  // the handlers restored; interruptStatus() still names the signal that came
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rows.close();
  progress.finish();
  if (!write_error.empty()) throw report::WriteError(csv.string(), write_error);
  // Sorted by index: the same bytes whatever the thread order or the shards.
  SweepTable table;
  try {
    table = readSweepTable(csv.string());
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  report::writeFileAtomically(csv.string(), sweepTableText(table));
  const bool incomplete = static_cast<long>(table.rows.size()) < share;
  if (!opt.quiet)
    std::cerr << fmt::format("omniwbc sweep: {} runs in {:.1f} s ({:.2f} s a run on {} thread{}), {} failed\n", finished, wall,
                             finished ? wall / static_cast<double>(finished) : 0.0, jobs, jobs == 1 ? "" : "s", failed);
  if (incomplete) {
    const int status = interruptStatus();
    folder.complete(status, "interrupted");
    std::cerr << fmt::format("omniwbc sweep: interrupted: {} of {} runs are in {}; --resume continues\n",
                             table.rows.size(), share, csv.string());
    return status;
  }
  if (opt.report && n == 1) {
    const report::SweepSummary summary = sweepReport(opt.out, opt.plots, opt.quiet);
    if (!opt.quiet) report::printSweepSummary(std::cout, summary, opt.out);
  }
  const int status = finished > 0 && refused == finished ? 3 : 0;
  folder.complete(status);
  if (status == 3)
    std::cerr << fmt::format("omniwbc sweep: every run was refused (see the message column of {})\n", csv.string());
  return status;
}

struct MergeOptions {
  std::string out;
  std::vector<std::string> shards;
  bool report = true, plots = true, quiet = false, force = false;
};

int mergeCommand(const MergeOptions& opt) {
  if (opt.shards.empty()) throw UsageError("sweep merge: name the shard folders");
  json first;
  SweepTable merged;
  std::map<long, std::string> from;
  std::set<long> shard_seen;
  long n = 0, runs = 0;
  for (const std::string& s : opt.shards) {
    const json m = readJson(fs::path(s) / "sweep.json");
    long mk = -1, mn = 0;
    try {
      mk = m.at("shard").at(0).get<long>();
      mn = m.at("shard").at(1).get<long>();
      if (first.is_null()) runs = m.at("runs").get<long>();
    } catch (const std::exception& e) {
      throw UsageError(fmt::format("{}/sweep.json: not a sweep's ({})", s, e.what()));
    }
    if (mn < 1 || mk < 0 || mk >= mn || runs < 0)
      throw UsageError(fmt::format("{}/sweep.json: shard {}/{} of {} runs does not exist", s, mk, mn, runs));
    if (first.is_null()) {
      first = m;
      n = mn;
    }
    for (const char* key : {"fingerprint", "engine", "runs"})
      if (m.value(key, json()) != first.value(key, json()))
        throw UsageError(fmt::format("{}: another study than {} ({} {} against {})", s, opt.shards.front(), key,
                                     m.value(key, json()).dump(), first.value(key, json()).dump()));
    if (m.at("shard").at(1).get<long>() != n)
      throw UsageError(fmt::format("{}: shard {} of {}, {} is of {}", s, m["shard"][0].dump(), m["shard"][1].dump(),
                                   opt.shards.front(), n));
    const long k = m.at("shard").at(0).get<long>();
    if (!shard_seen.insert(k).second) throw UsageError(fmt::format("{}: shard {}/{} is given twice", s, k, n));
    SweepTable t;
    try {
      t = readSweepTable((fs::path(s) / "runs.csv").string());
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
    if (merged.header.empty()) merged.header = t.header;
    if (t.header != merged.header) throw UsageError(s + "/runs.csv: its columns differ from " + opt.shards.front());
    for (const auto& [i, row] : t.rows) {
      if (i >= runs || i % n != k)
        throw UsageError(fmt::format("{}/runs.csv: run {} does not belong to shard {}/{}", s, i, k, n));
      if (from.count(i)) throw UsageError(fmt::format("run {} is in both {} and {}", i, from[i], s));
      from[i] = s;
      merged.rows[i] = row;
    }
  }
  std::vector<long> missing;
  for (long i = 0; i < runs; ++i)
    if (!merged.rows.count(i)) missing.push_back(i);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t j = 0; j < std::min<std::size_t>(missing.size(), 10); ++j) list += fmt::format(" {}", missing[j]);
    std::vector<long> absent;
    for (long k = 0; k < n; ++k)
      if (!shard_seen.count(k)) absent.push_back(k);
    std::string shards;
    for (const long k : absent) shards += fmt::format(" {}/{}", k, n);
    throw UsageError(fmt::format("sweep merge: {} of {} runs are missing (runs{}{}){}", missing.size(), runs, list,
                                 missing.size() > 10 ? " ..." : "",
                                 absent.empty() ? "; resume the shards with --resume" : "; shards not given:" + shards));
  }
  OutFolder folder(opt.out, sweepFolder(opt.force));
  const fs::path dir(opt.out);
  json meta = first;
  meta["shard"] = {0, 1};
  meta["merged_from"] = opt.shards;
  report::writeFileAtomically((dir / "sweep.json").string(), meta.dump(2) + "\n");
  report::writeFileAtomically((dir / "runs.csv").string(), sweepTableText(merged));
  if (!opt.quiet) std::cerr << fmt::format("omniwbc sweep merge: {} runs from {} shards into {}\n", runs, n, (dir / "runs.csv").string());
  if (opt.report) {
    const report::SweepSummary summary = sweepReport(opt.out, opt.plots, opt.quiet);
    if (!opt.quiet) report::printSweepSummary(std::cout, summary, opt.out);
  }
  folder.complete(0);
  return 0;
}

}  // namespace

void addSweepCommand(CLI::App& app) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* sweep = app.add_subcommand("sweep", "run a scenario file's sweep (Monte Carlo / grid) in parallel, with a robustness report");
  sweep->add_option("scenario", opt->scenario, "scenario file with a sweep section (docs/sweeps.md)");
  sweep->add_option("--out", opt->out, "output folder (created)")->capture_default_str();
  sweep->add_option("--jobs", opt->jobs, "threads (default: one per core)");
  sweep->add_option("--shard", opt->shard, "run only shard K of N (0 <= K < N: runs i with i % N == K)");
  sweep->add_option("--keep-logs", opt->keep_logs, "none, failed or all: each such run's CSV log in logs/")->capture_default_str();
  sweep->add_option("--engine", opt->engine, "builtin or mujoco (default: the study's sweep.engine, else builtin)");
  sweep->add_flag("--resume", opt->resume, "continue an interrupted sweep in --out (its finished rows are kept)");
  sweep->add_flag("--force", opt->force, "replace an earlier sweep in --out");
  sweep->add_flag("--quiet", opt->quiet, "no progress and no summary");
  sweep->add_flag("--no-report", [opt](std::int64_t) { opt->report = false; }, "only runs.csv");
  sweep->add_flag("--no-plots", [opt](std::int64_t) { opt->plots = false; }, "report without the gnuplot figures");
  sweep->require_subcommand(0, 1);

  auto mopt = std::make_shared<MergeOptions>();
  CLI::App* merge = sweep->add_subcommand("merge", "join shard folders into one (checks no run is missing or twice)");
  merge->add_option("shards", mopt->shards, "the shard folders")->required();
  merge->add_option("--out", mopt->out, "merged folder (created)")->required();
  merge->add_flag("--force", mopt->force, "replace an earlier sweep in --out");
  merge->add_flag("--quiet", mopt->quiet, "no summary");
  merge->add_flag("--no-report", [mopt](std::int64_t) { mopt->report = false; }, "only runs.csv");
  merge->add_flag("--no-plots", [mopt](std::int64_t) { mopt->plots = false; }, "report without the gnuplot figures");
  merge->callback([mopt] {
    const int status = mergeCommand(*mopt);
    if (status != 0) throw CLI::RuntimeError(status);
  });

  auto ropt = std::make_shared<std::pair<std::string, bool>>("", true);
  CLI::App* rep = sweep->add_subcommand("report", "draw the robustness report of a sweep folder again");
  rep->add_option("folder", ropt->first, "a sweep's --out folder")->required();
  rep->add_flag("--no-plots", [ropt](std::int64_t) { ropt->second = false; }, "without the gnuplot figures");
  rep->callback([ropt] {
    if (!fs::is_directory(ropt->first)) throw UsageError(ropt->first + ": not a folder (a sweep's --out)");
    const FolderLock lock(ropt->first, "sweep report");  // not while a sweep writes it
    const report::SweepSummary summary = sweepReport(ropt->first, ropt->second, false);
    report::printSweepSummary(std::cout, summary, ropt->first);
  });

  sweep->callback([sweep, opt] {
    if (sweep->got_subcommand("merge") || sweep->got_subcommand("report")) return;
    const int status = runSweepCommand(*opt);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace omniwbc::cli
