#include "interrupt.hpp"

#include <csignal>
#include <cstdlib>

namespace omniwbc::cli {
namespace {

std::atomic<bool> g_interrupt{false};
std::atomic<int> g_signal{0};

extern "C" void onInterrupt(int sig) {
  if (g_interrupt.load()) std::_Exit(128 + sig);  // a second signal does not wait
  g_signal = sig;  // before the flag: whoever sees the flag sees the signal
  g_interrupt = true;
}

}  // namespace

const std::atomic<bool>* interruptFlag() { return &g_interrupt; }
bool interrupted() { return g_interrupt.load(); }
int interruptStatus() { return 128 + (g_signal.load() != 0 ? g_signal.load() : SIGINT); }

InterruptGuard::InterruptGuard() {
  g_interrupt = false;
  g_signal = 0;
  int_ = std::signal(SIGINT, onInterrupt);
  term_ = std::signal(SIGTERM, onInterrupt);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, int_);
  std::signal(SIGTERM, term_);
}

}  // namespace omniwbc::cli
