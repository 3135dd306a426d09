#pragma once
// Running a study's runs on several threads (docs/sweeps.md): each run is a
// Simulator of its own, so runs share nothing but the read-only robot model.
#include <atomic>
#include <functional>
#include <vector>

#include "omniwbc/sim/metrics.hpp"
#include "omniwbc/sim/simulator.hpp"
#include "omniwbc/sim/sweep.hpp"

namespace omniwbc {

/// The outcome of one finished run: its metrics against the tolerance.
SweepOutcome sweepOutcome(const SweepRun& run, const SimResult& result, const SimMetrics& metrics,
                          const SweepTolerance& tolerance, bool safety);
/// The outcome of a run whose scenario the reader refused (end = refused).
SweepOutcome refusedOutcome(const SweepRun& run, const std::string& message);

struct SweepRunnerOptions {
  int jobs = 1;                          ///< threads (>= 1)
  EngineFactory engine;                  ///< empty: the built-in engine
  const std::atomic<bool>* stop = nullptr;  ///< set (e.g. by SIGINT): no new run starts
};

/// What the runner asks of its caller: the scenario of a run (may throw
/// omniwbc::Error: the run is then "refused"), and what to do with each
/// finished run (called under a lock, one at a time, in completion order;
/// `sim` is the run's simulator with its log, null for a refused run).
struct SweepCallbacks {
  std::function<Scenario(const SweepRun&)> scenario;
  std::function<void(const SweepOutcome&, const Simulator* sim)> finished;
  /// Optional: called in the run's thread without the lock, before `finished`
  /// (e.g. to write the run's log); may throw omniwbc::Error (the sweep stops).
  std::function<void(const SweepOutcome&, const Simulator& sim)> after_run;
  /// Optional: called in the run's thread without the lock once its
  /// simulator is made, before it runs (e.g. to stream its log through
  /// Simulator::on_record); may throw omniwbc::Error (the sweep stops).
  std::function<void(const SweepRun&, Simulator& sim)> before_run;
};

/// Runs `indices` of the spec on opt.jobs threads; returns how many finished.
/// Exceptions other than omniwbc::Error from a run are rethrown after every
/// thread has stopped.
long runSweep(const SweepSpec& spec, const std::vector<long>& indices, const SweepCallbacks& callbacks,
              const SweepRunnerOptions& options);

}  // namespace omniwbc
