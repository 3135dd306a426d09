#pragma once
// Sub-body views of the whole-body dynamics (eq. 2.47, Table 2.1):
//   M = [ M_v + M_a,up   M_va ]
//       [ M_va^T         M_a  ]
// and the selections the controller and the safety unit work with.
#include "omniwbc/core/status.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc {

/// Which bodies move: the base alone (arm locked), the arm alone (base held), or both.
enum class Bodies { Base, Arm, Whole };

/// First coordinate and number of coordinates of a selection.
inline int selectionOffset(const Model& m, Bodies b) { return b == Bodies::Arm ? m.n_base : 0; }
inline int selectionSize(const Model& m, Bodies b) {
  return b == Bodies::Base ? m.n_base : b == Bodies::Arm ? m.nv - m.n_base : m.nv;
}

/// The blocks of eq. 2.47 at a configuration (sized at construction).
struct SubBodyBlocks {
  explicit SubBodyBlocks(const Model& m);
  Eigen::MatrixXd M_v;     ///< the vehicle's own inertia (chassis and carriers), n_base x n_base
  Eigen::MatrixXd M_a_up;  ///< what the arm adds to the base block
  Eigen::MatrixXd M_va;    ///< coupling, n_base x n_a
  Eigen::MatrixXd M_a;     ///< the arm, n_a x n_a
};

/// Fills the blocks from data.M (call crba first); M_v from the base bodies' inertias.
Status subBodyBlocks(const Model& model, const Data& data, SubBodyBlocks& out) noexcept;

}  // namespace omniwbc
