// omniwbc sim SCENARIO --out DIR: runs every variant of a scenario file in the
// built-in simulator and writes the CSV logs, metrics.json, the plots and
// report.html (docs/simulator.md). omniwbc demo runs the default scenario.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <unistd.h>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "out_folder.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/io/sweep_study.hpp"
#include "omniwbc/core/error.hpp"
#ifdef OMNIWBC_HAS_MUJOCO
#include "omniwbc/mujoco/mujoco_engine.hpp"
#endif
#include "report/plots.hpp"
#include "report/report_html.hpp"
#include "omniwbc/io/csv_log.hpp"
#include "omniwbc/io/run_files.hpp"
#ifdef OMNIWBC_HAS_MUJOCO
#include "report/scene_frames.hpp"
#endif

namespace omniwbc::cli {
namespace {

struct SimOptions {
  std::string scenario;
  std::string out = "omniwbc-out";
  std::vector<std::string> variants;  // empty = all
  long run = -1;                      // >= 0: that run of the file's sweep (docs/sweeps.md)
  bool run_given = false;
  std::string engine = "builtin";  // builtin, mujoco or both
  bool quiet = false;
  bool plots = true;
  bool frames = true;  // MuJoCo's offscreen pictures
  bool force = false;  // replace an earlier run in --out
};

std::vector<EngineKind> enginesOf(const std::string& name) {
  if (name == "builtin") return {EngineKind::Builtin};
#ifndef OMNIWBC_HAS_MUJOCO
  if (name == "mujoco" || name == "both")
    throw UsageError("--engine " + name + ": this omniwbc was built without MuJoCo (OMNIWBC_WITH_MUJOCO=OFF)");
#endif
  if (name == "mujoco") return {EngineKind::Mujoco};
  if (name == "both") return {EngineKind::Builtin, EngineKind::Mujoco};
  throw UsageError("--engine must be builtin, mujoco or both, got '" + name + "'");
}

/// The progress line on a terminal: the fraction, the simulated time and the
/// wall time left at the present pace.
class Progress {
 public:
  Progress(bool enabled, std::string label, double duration)
      : enabled_(enabled), label_(std::move(label)), duration_(duration), t0_(std::chrono::steady_clock::now()) {}
  void operator()(double f) {
    if (!enabled_) return;
    const int pct = static_cast<int>(f * 100.0);
    if (pct == last_) return;
    last_ = pct;
    const int bar = pct / 4;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    const std::string left = f > 0.01 && f < 1.0 ? fmt::format(", {:.0f} s left", wall * (1.0 - f) / f) : "";
    std::fprintf(stderr, "\r  %-24s [%-25s] %3d %%  t = %.1f of %.1f s%s   ", label_.c_str(), std::string(bar, '#').c_str(),
                 pct, f * duration_, duration_, left.c_str());
    if (pct >= 100) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  /// Ends the line of a run that stopped before 100 %.
  void stop() {
    if (enabled_ && last_ >= 0 && last_ < 100) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::string label_;
  double duration_;
  std::chrono::steady_clock::time_point t0_;
  int last_ = -1;
};


/// The in-memory log the report's animation reads (the CSV streams every row at its rate).
constexpr std::size_t kCliLogBudget = std::size_t{8} << 20;

/// The scenario file's variants, or those --variant names, in the order asked.
std::vector<Scenario> selectVariants(const SimOptions& opt) {
  if (opt.run_given) {  // one run of a sweep, replayed with the full report
    if (opt.run < 0) throw UsageError(fmt::format("--run {}: a run index is 0 or more", opt.run));
    if (!opt.variants.empty()) throw UsageError("--run and --variant do not go together");
    try {
      const SweepStudy study = SweepStudy::load(opt.scenario);
      return {study.scenarioFor(drawRun(study.spec(), opt.run))};
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
  }
  std::vector<Scenario> scenarios;
  try {
    scenarios = loadScenarios(opt.scenario);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  if (opt.variants.empty()) return scenarios;
  std::vector<Scenario> picked;
  for (const std::string& v : opt.variants) {
    bool found = false;
    for (const Scenario& s : scenarios)
      if (s.label() == v) {
        picked.push_back(s);
        found = true;
      }
    if (!found) {
      std::string names;
      for (const Scenario& s : scenarios) names += (names.empty() ? "" : ", ") + s.label();
      throw UsageError(fmt::format("{}: no variant '{}' (the file has: {})", opt.scenario, v, names));
    }
  }
  return picked;
}

/// A run's file names: "K_500" (or "K_500_mujoco" beside the built-in run of the same variant).
std::string runStem(const Scenario& s, EngineKind kind, int n_engines) {
  return report::fileStem(s.label()) + (kind == EngineKind::Mujoco && n_engines > 1 ? "_mujoco" : "");
}

/// The top-level names a run of these variants writes in --out (docs/cli.md "Output folders").
std::vector<std::string> runClaims(const std::vector<Scenario>& scenarios, const std::vector<EngineKind>& engines) {
  std::vector<std::string> names = {"metrics.json", "report.html", "plots"};
  const int n = static_cast<int>(engines.size());
  for (const Scenario& s : scenarios)
    for (const EngineKind kind : engines) {
      const std::string stem = runStem(s, kind, n);
      names.insert(names.end(), {stem + ".csv", stem + "_frames", stem + ".webm", stem + ".partial.webm"});
    }
  return names;
}

/// Runs one variant on one engine (with MuJoCo's pictures) and computes its
/// metrics; the simulator is kept in sims, which the record points into.
report::RunRecord runVariant(const SimOptions& opt, const Scenario& file_scenario, EngineKind kind, int n_engines,
                             bool show_progress, std::vector<std::unique_ptr<Simulator>>& sims) {
  Scenario s = forEngine(file_scenario, kind);
  if (!opt.frames) s.mujoco.frames = false;
  [[maybe_unused]] const bool mujoco = kind == EngineKind::Mujoco;
  report::RunRecord run;
  run.engine = toString(kind);
  run.label = n_engines > 1 ? fmt::format("{} [{}]", s.label(), run.engine) : s.label();
  run.file_stem = runStem(s, kind, n_engines);
  EngineFactory factory;
#ifdef OMNIWBC_HAS_MUJOCO
  if (mujoco) factory = makeMujocoEngine;
#endif
  try {
    sims.push_back(std::make_unique<Simulator>(s, factory));
  } catch (const Error& e) {
    throw UsageError(fmt::format("{} [{}]: {}", s.source, run.label, e.what()));
  }
  Progress progress(show_progress, run.label, s.duration);
  Simulator& sim = *sims.back();
  sim.setLogBudget(kCliLogBudget);
  sim.setStopFlag(interruptFlag());
  // The CSV log, written as the run goes.
  report::CsvLogStream csv((std::filesystem::path(opt.out) / (run.file_stem + ".csv")).string(), sim.log(),
                           s.outputs.log_rate_hz, s.plant.dt);
  sim.on_record = [&csv](const double* row) { csv.add(row); };
#ifdef OMNIWBC_HAS_MUJOCO
  std::unique_ptr<report::SceneFrames> scene;
  if (mujoco) {
    scene = std::make_unique<report::SceneFrames>(*sims.back(), opt.out, run.file_stem);
    if (!scene->warning().empty() && !opt.quiet) std::cerr << "omniwbc sim: no MuJoCo frames: " << scene->warning() << "\n";
  }
#endif
  run.sim = sims.back().get();
  run.result = sim.run([&](double f) { progress(f); });
  sim.on_record = nullptr;
  progress.stop();
  csv.close();
#ifdef OMNIWBC_HAS_MUJOCO
  if (scene) {
    scene->finish();
    run.frames = scene->frames();
    run.video = scene->video();
    if (run.video.empty() && !run.frames.empty() && !scene->warning().empty() && !opt.quiet)
      std::cerr << "omniwbc sim: " << scene->warning() << "\n";
  }
#endif
  run.metrics = computeMetrics(*sims.back(), run.result);
  return run;
}

/// The plots (if wanted), metrics.json and report.html of all runs.
void writeReport(const SimOptions& opt, const std::vector<report::RunRecord>& runs, bool want_plots) {
  std::vector<std::string> plots;
  try {
    if (want_plots) plots = report::renderPlots(runs, opt.out);
  } catch (const report::WriteError&) {
    // Ctrl-C reaches gnuplot too (one process group): an interrupted run has no plots.
    if (!interrupted()) throw;
    plots.clear();
  }
  report::writeFileAtomically((std::filesystem::path(opt.out) / "metrics.json").string(),
                              report::scenarioJson(runs).dump(2) + "\n");
  report::writeFileAtomically((std::filesystem::path(opt.out) / "report.html").string(),
                              report::reportHtml(runs, plots));
}

/// The table of the main metrics on stdout, one line per run.
void printSummary(const SimOptions& opt, const std::vector<report::RunRecord>& runs) {
  std::cout << fmt::format("{:<30} {:>7} {:>12} {:>12} {:>10} {:>10} {:>9} {:>8}\n", "variant", "stable",
                           "final e [m]", "max e [m]", "overshoot", "settle [s]", "max tau", "RTF");
  for (const report::RunRecord& r : runs) {
    const SimMetrics& m = r.metrics;
    std::cout << fmt::format("{:<30} {:>7} {:>12.3e} {:>12.3e} {:>10.4f} {:>10} {:>9.1f} {:>8.0f}\n",
                             r.label, m.stable ? "yes" : "NO", m.final_position_error_m,
                             m.max_position_error_m, m.overshoot_ratio,
                             m.settling_time_s ? fmt::format("{:.2f}", *m.settling_time_s) : "never",
                             m.max_abs_joint_torque_nm, m.real_time_factor);
  }
  // The Safe Motion Unit: the achieved POI speeds against their limits while a person is within the threshold.
  for (const report::RunRecord& r : runs) {
    if (!r.sim->scenario().safety.enabled) continue;
    const SimMetrics& m = r.metrics;
    std::string worst;
    for (const SimMetrics::Poi& p : m.pois)
      if (p.violation_steps > 0) worst += fmt::format(" {}={}", p.name, p.violation_steps);
    std::cout << fmt::format("{:<30} safety: max achieved/v_safe {:.3f}, steps above v_safe {}{}\n", r.label,
                             m.max_poi_actual_ratio, m.safety_violation_steps, worst.empty() ? "" : " (" + worst.substr(1) + ")");
  }
  std::cout << fmt::format("report: {}\n", (std::filesystem::absolute(opt.out) / "report.html").string());
}

/// Runs a scenario file: selects the variants, runs each on each engine
/// (writing its log as it ends), writes the report and prints the summary.
/// Everything is written into --out's staging folder and moved into place when
/// complete: a run that fails leaves none of its files.
/// Returns the process exit status (0 ok, 3 a run diverged, 130 interrupted).
int runScenarioFile(const SimOptions& user_opt, bool print_summary) {
  SimOptions opt = user_opt;
  const std::vector<EngineKind> engines = enginesOf(opt.engine);
  const std::vector<Scenario> scenarios = selectVariants(opt);
  const bool want_plots = opt.plots && scenarios.front().outputs.plots;
  if (want_plots && !report::gnuplotAvailable())
    throw UsageError("gnuplot is not installed (apt-get install gnuplot-nox, or pass --no-plots)");
  OutOptions folder;
  folder.command = "sim";
  folder.claims = runClaims(scenarios, engines);
  folder.force = opt.force;
  folder.staged = true;
  OutFolder out(user_opt.out, std::move(folder));
  opt.out = out.dir().string();
  const bool show_progress = !opt.quiet && isatty(STDERR_FILENO);
  if (!opt.quiet)
    std::cerr << fmt::format("omniwbc sim: {} ({} variant{})\n", opt.scenario, scenarios.size(),
                             scenarios.size() == 1 ? "" : "s");
  std::vector<std::unique_ptr<Simulator>> sims;
  std::vector<report::RunRecord> runs;
  int status = 0;
  InterruptGuard interrupt_guard;
  try {
    for (const Scenario& file_scenario : scenarios) {
      for (const EngineKind kind : engines) {
        report::RunRecord run =
            runVariant(opt, file_scenario, kind, static_cast<int>(engines.size()), show_progress, sims);
        const bool run_interrupted = run.result.end == SimResult::End::Interrupted;
        if (!run.result.completed()) {
          std::cerr << fmt::format("omniwbc sim: variant '{}' {}\n", run.label, run.result.message);
          status = run_interrupted ? interruptStatus() : 3;
        }
        runs.push_back(std::move(run));
        if (run_interrupted) break;
      }
      if (interrupted()) break;
    }
    // An interrupted run: its files as far as it went, no plots, the folder marked "interrupted"
    // (also when the signal came after the last step, while writing or plotting).
    writeReport(opt, runs, want_plots && !interrupted());
    if (interrupted()) status = interruptStatus();
  } catch (const report::WriteError& e) {  // named by the file's final path, not the staging folder's
    throw report::WriteError(out.unstaged(e.where()), out.unstaged(e.problem()));
  }
  if (interrupted()) {
    out.complete(status, "interrupted");
    std::cerr << fmt::format("omniwbc sim: interrupted: {} holds the runs up to the interruption ({} says \"interrupted\", "
                             "metrics.json \"end\": \"interrupted\")\n", user_opt.out, kRunMarker);
    return status;
  }
  out.complete(status);
  if (print_summary || !opt.quiet) printSummary(user_opt, runs);
  return status;
}

}  // namespace

void addSimCommand(CLI::App& app) {
  auto opt = std::make_shared<SimOptions>();
  CLI::App* sim = app.add_subcommand("sim", "run a scenario file in the built-in simulator and write a report");
  sim->add_option("scenario", opt->scenario, "scenario file (YAML, docs/scenario-format.md)")->required();
  sim->add_option("--out", opt->out, "output folder (created)")->capture_default_str();
  sim->add_option("--variant", opt->variants, "run only these variants (repeatable)");
  sim->add_option("--run", opt->run, "run only this run of the file's sweep (its index in runs.csv), with the full report")
      ->each([opt](const std::string&) { opt->run_given = true; });
  sim->add_option("--engine", opt->engine, "builtin, mujoco (rollers on a floor, docs/mujoco.md) or both (side by side)")
      ->capture_default_str();
  sim->add_flag("--force", opt->force, "replace an earlier run in --out (its files are removed first)");
  sim->add_flag("--quiet", opt->quiet, "no progress and no table");
  sim->add_flag("--no-plots", [opt](std::int64_t) { opt->plots = false; }, "skip the gnuplot figures");
  sim->add_flag("--no-frames", [opt](std::int64_t) { opt->frames = false; }, "skip MuJoCo's rendered frames and video");
  sim->callback([opt] {
    const int status = runScenarioFile(*opt, false);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

void addDemoCommand(CLI::App& app) {
  auto opt = std::make_shared<SimOptions>();
  opt->scenario = OMNIWBC_DEMO_SCENARIO;
  opt->out = "omniwbc-demo";
  CLI::App* demo = app.add_subcommand(
      "demo", "the main job: whole-body control with a 100 N push (scenarios/thesis/whole_body_push.yaml), report");
  demo->add_option("--out", opt->out, "output folder (created)")->capture_default_str();
  demo->add_option("--scenario", opt->scenario, "another scenario file")->capture_default_str();
  demo->add_option("--engine", opt->engine, "builtin, mujoco or both")->capture_default_str();
  demo->add_flag("--no-plots", [opt](std::int64_t) { opt->plots = false; }, "skip the gnuplot figures");
  demo->add_flag("--force", opt->force, "replace an earlier run in --out (its files are removed first)");
  demo->callback([opt] {
    const int status = runScenarioFile(*opt, true);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace omniwbc::cli
