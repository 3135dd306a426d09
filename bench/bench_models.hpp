#pragma once
// Robots of the benchmarks: the default robot (rbkairos10), its arm alone
// (panda7) and Panda-like arm chains of any length (chainN).
#include <cstdlib>

#include "omniwbc/core/status.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc::bench {

Model rbkairos10();
Model panda7();
/// A fixed-base chain of n joints cycling through the Panda's DH rows and inertials.
Model pandaLikeChain(int n);

}  // namespace omniwbc::bench

namespace omniwbc::bench {
/// A benchmark whose call fails measures nothing: stop loudly.
inline void ok(Status s) {
  if (s != Status::Ok) std::abort();
}
}  // namespace omniwbc::bench
