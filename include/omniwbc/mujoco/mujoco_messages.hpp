#pragma once
// MuJoCo's errors and warnings routed to omniwbc (MuJoCo's own handlers print
// and exit the process). Warnings are kept in a per-thread buffer; an error
// inside guarded() jumps back out of MuJoCo and makes guarded() return false
// with the message, so a MuJoCo failure becomes an omniwbc status, never an exit.
#include <csetjmp>
#include <string>

namespace omniwbc::mujoco {

/// Installs the handlers (idempotent, thread-safe).
void installHandlers() noexcept;

struct Guard {
  std::jmp_buf env;
  bool active = false;
  char error[512] = "";    ///< the last MuJoCo error
  char warning[512] = "";  ///< the last MuJoCo warning
  long warnings = 0;       ///< warnings seen on this thread
};
Guard& threadGuard() noexcept;

/// Runs f() with MuJoCo errors caught: false and threadGuard().error if one
/// was raised. The mjData f() used is then in an undefined state and must be
/// reset before it is stepped again. f must not own resources that need
/// destructors (the error unwinds by longjmp).
template <typename F>
bool guarded(F&& f) noexcept {
  Guard& g = threadGuard();
  g.error[0] = '\0';
  g.active = true;
  if (setjmp(g.env) == 0) {
    f();
    g.active = false;
    return true;
  }
  g.active = false;
  return false;
}

}  // namespace omniwbc::mujoco
