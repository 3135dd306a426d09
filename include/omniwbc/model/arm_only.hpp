#pragma once
// The arm of a mobile manipulator as a fixed-base model (n_base = 0): the base
// held with V at the origin of S. For comparisons with fixed-base libraries and
// for arm-only controllers.
#include "omniwbc/model/model.hpp"

namespace omniwbc {

/// Bodies n_base..nv-1 re-indexed from 0, their frames kept; frames of the base
/// bodies (V, A, the wheels) are dropped, as a Model holds no world frames.
Model armOnly(const Model& model);

}  // namespace omniwbc
