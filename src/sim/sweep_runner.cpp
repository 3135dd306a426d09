#include "omniwbc/sim/sweep_runner.hpp"

#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

#include "omniwbc/core/error.hpp"

namespace omniwbc {

const std::vector<std::string>& sweepMetricNames() {
  static const std::vector<std::string> names = {
      "stable", "final_position_error_m", "final_orientation_error_rad", "max_position_error_m",
      "rms_position_error_m", "max_orientation_error_rad", "overshoot_ratio", "settling_time_s", "oscillations",
      "max_abs_joint_torque_nm", "final_speed", "base_travel_m", "base_velocity_tracking_rms",
      "max_posture_deviation_rad", "disturbance_deflection_m", "min_safety_scaling", "min_time_rate",
      "max_poi_actual_ratio", "safety_violation_steps", "time_within_threshold_s", "safe_output_cycles",
      "velocity_clips", "end_time_s"};
  return names;
}

SweepOutcome sweepOutcome(const SweepRun& run, const SimResult& r, const SimMetrics& m, const SweepTolerance& tol,
                          bool safety) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SweepOutcome o;
  o.run = run;
  o.end = toString(r.end);
  o.message = r.message;
  o.metrics = {m.stable ? 1.0 : 0.0,
               m.final_position_error_m,
               m.final_orientation_error_rad,
               m.max_position_error_m,
               m.rms_position_error_m,
               m.max_orientation_error_rad,
               m.overshoot_ratio,
               m.settling_time_s ? *m.settling_time_s : nan,
               static_cast<double>(m.oscillations),
               m.max_abs_joint_torque_nm,
               m.final_speed,
               m.base_travel_m,
               m.base_velocity_tracking_rms,
               m.max_posture_deviation_rad,
               m.disturbance_deflection_m ? *m.disturbance_deflection_m : nan,
               safety ? m.min_safety_scaling : nan,
               safety ? m.min_time_rate : nan,
               safety ? m.max_poi_actual_ratio : nan,
               safety ? static_cast<double>(m.safety_violation_steps) : nan,
               safety ? m.time_within_threshold_s : nan,
               static_cast<double>(r.safe_output_cycles),
               static_cast<double>(r.velocity_clips),
               r.end_time};
  o.success = r.completed() && m.stable && m.final_position_error_m <= tol.final_position_m &&
              m.final_orientation_error_rad <= tol.final_orientation_rad &&
              (!safety || m.safety_violation_steps <= tol.safety_violation_steps);
  return o;
}

SweepOutcome refusedOutcome(const SweepRun& run, const std::string& message) {
  SweepOutcome o;
  o.run = run;
  o.end = "refused";
  o.message = message;
  o.metrics.assign(sweepMetricNames().size(), std::numeric_limits<double>::quiet_NaN());
  return o;
}

long runSweep(const SweepSpec& spec, const std::vector<long>& indices, const SweepCallbacks& cb,
              const SweepRunnerOptions& opt) {
  if (opt.jobs < 1) throw Error("sweep", "jobs must be at least 1");
  std::atomic<std::size_t> next{0};
  std::atomic<long> done{0};
  std::mutex lock;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      if (opt.stop && opt.stop->load()) return;
      {
        std::lock_guard<std::mutex> g(lock);
        if (failure) return;
      }
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size()) return;
      try {
        const SweepRun run = drawRun(spec, indices[k]);
        // A run whose scenario the reader refuses, or whose engine cannot be built, is a "refused" row.
        Scenario scenario;
        std::unique_ptr<Simulator> sim;
        try {
          scenario = cb.scenario(run);
          sim = std::make_unique<Simulator>(scenario, opt.engine);
          // The metrics see every step; the in-memory log is thinned past 64 MiB
          // (about 110 s at 1 kHz): a sweep's memory is jobs x 64 MiB at most (kept
          // logs are streamed through on_record, whole).
          sim->setLogBudget(std::size_t{64} << 20);
        } catch (const Error& e) {
          const SweepOutcome o = refusedOutcome(run, e.what());
          std::lock_guard<std::mutex> g(lock);
          cb.finished(o, nullptr);
          ++done;
          continue;
        }
        if (cb.before_run) cb.before_run(run, *sim);
        const SimResult result = sim->run();
        const SimMetrics metrics = computeMetrics(*sim, result);
        const SweepOutcome o = sweepOutcome(run, result, metrics, spec.tolerance, scenario.safety.enabled);
        if (cb.after_run) cb.after_run(o, *sim);
        std::lock_guard<std::mutex> g(lock);
        cb.finished(o, sim.get());
        ++done;
      } catch (...) {
        std::lock_guard<std::mutex> g(lock);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(opt.jobs, static_cast<int>(std::max<std::size_t>(1, indices.size())));
  try {
    for (int i = 1; i < n; ++i) threads.emplace_back(worker);
  } catch (const std::system_error&) {
    // Fewer threads than asked (the system refused one): the ones started do the work.
  }
  worker();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return done.load();
}

}  // namespace omniwbc
