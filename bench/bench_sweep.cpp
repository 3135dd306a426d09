// The sweep's speed (issue 21, docs/sweeps.md): runs of the shipped whole-body
// push study (14 s simulated each, built-in engine) on 1 and 2 threads. Each
// iteration runs the same `runs` indices; the counters give the seconds per
// run and the projection to the study's 1000 runs. A benchmark, not a test:
//   build/omniwbc_bench_sweep --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <numeric>

#include <benchmark/benchmark.h>

#include "omniwbc/io/sweep_study.hpp"
#include "omniwbc/sim/sweep_runner.hpp"

namespace {

const omniwbc::SweepStudy& study() {
  static const omniwbc::SweepStudy s =
      omniwbc::SweepStudy::load(OMNIWBC_SOURCE_DIR "/scenarios/sweeps/whole_body_push_uncertainty.yaml");
  return s;
}

void BM_sweep_push(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const long runs = state.range(1);
  std::vector<long> indices(static_cast<std::size_t>(runs));
  std::iota(indices.begin(), indices.end(), 0L);
  omniwbc::SweepCallbacks cb;
  cb.scenario = [](const omniwbc::SweepRun& r) { return study().scenarioFor(r); };
  long ok = 0;
  cb.finished = [&](const omniwbc::SweepOutcome& o, const omniwbc::Simulator*) { ok += o.end == "completed"; };
  omniwbc::SweepRunnerOptions opt;
  opt.jobs = jobs;
  for (auto _ : state) {
    ok = 0;
    omniwbc::runSweep(study().spec(), indices, cb, opt);
    if (ok != runs) state.SkipWithError("a run did not complete");
  }
  state.counters["s_per_run"] =
      benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["s_per_1000_runs"] = benchmark::Counter(
      static_cast<double>(runs) / 1000.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_sweep_push)
    ->Name("omniwbc/sweep_push")
    ->ArgNames({"jobs", "runs"})
    ->Args({1, 100})
    ->Args({2, 100})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
