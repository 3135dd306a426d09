#include "omniwbc/mujoco/mujoco_messages.hpp"

#include <cstdio>
#include <mutex>

#include <mujoco/mujoco.h>

namespace omniwbc::mujoco {
namespace {

void onError(const char* msg) {
  Guard& g = threadGuard();
  std::snprintf(g.error, sizeof g.error, "%s", msg ? msg : "");
  if (g.active) std::longjmp(g.env, 1);
  // Outside guarded(): MuJoCo carries on after the handler returns; the
  // caller sees the failure in its return value (mj_loadXML, mj_makeData).
}

void onWarning(const char* msg) {
  Guard& g = threadGuard();
  std::snprintf(g.warning, sizeof g.warning, "%s", msg ? msg : "");
  ++g.warnings;
}

}  // namespace

Guard& threadGuard() noexcept {
  thread_local Guard g;
  return g;
}

void installHandlers() noexcept {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = onError;
    mju_user_warning = onWarning;
  });
}

}  // namespace omniwbc::mujoco
