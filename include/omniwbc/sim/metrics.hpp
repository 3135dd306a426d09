#pragma once
// Figures of merit of one simulated run (docs/simulator.md defines each):
// the part read off the log from the Simulator's MetricsAccumulator (every
// plant step, online), the rest from SimResult.
#include "omniwbc/sim/sim_metrics.hpp"
#include "omniwbc/sim/simulator.hpp"

namespace omniwbc {

/// The metrics of the simulator's last run: what its MetricsAccumulator saw
/// (every plant step, whatever the in-memory log kept) and the result's
/// events. All zero when the run was not recorded (run(..., record = false)).
SimMetrics computeMetrics(const Simulator& sim, const SimResult& result);

}  // namespace omniwbc
