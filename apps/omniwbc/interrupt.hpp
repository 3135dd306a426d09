#pragma once
// Ctrl-C and SIGTERM (what a batch system sends at its time limit or on
// scancel) for the long commands, sim and sweep alike: the first signal sets
// the stop flag (the run in progress ends at its next step, the runs in
// flight of a sweep finish), a second exits at once. An interrupted command
// exits with 128 + the signal, as a shell reports it: 130 for SIGINT, 143
// for SIGTERM.
#include <atomic>

namespace omniwbc::cli {

/// The flag the first signal sets (for Simulator::setStopFlag and
/// SweepRunnerOptions::stop).
const std::atomic<bool>* interruptFlag();
/// Whether a signal arrived since the InterruptGuard was made.
bool interrupted();
/// The exit status of an interrupted command: 128 + the signal.
int interruptStatus();

/// Installs the handlers for SIGINT and SIGTERM (clearing the flag) and puts
/// the previous ones back when it goes.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*int_)(int);
  void (*term_)(int);
};

}  // namespace omniwbc::cli
