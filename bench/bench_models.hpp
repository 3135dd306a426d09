#pragma once
// Robots of the benchmarks: the default robot (rbkairos10), its arm alone
// (panda7) and Panda-like arm chains of any length (chainN).
#include "omniwbc/model/model.hpp"

namespace omniwbc::bench {

Model rbkairos10();
Model panda7();
/// A fixed-base chain of n joints cycling through the Panda's DH rows and inertials.
Model pandaLikeChain(int n);

}  // namespace omniwbc::bench
