#include "omniwbc/dynamics/sub_bodies.hpp"

namespace omniwbc {

SubBodyBlocks::SubBodyBlocks(const Model& m)
    : M_v(Eigen::MatrixXd::Zero(m.n_base, m.n_base)), M_a_up(Eigen::MatrixXd::Zero(m.n_base, m.n_base)),
      M_va(Eigen::MatrixXd::Zero(m.n_base, m.nv - m.n_base)),
      M_a(Eigen::MatrixXd::Zero(m.nv - m.n_base, m.nv - m.n_base)) {}

Status subBodyBlocks(const Model& model, const Data& data, SubBodyBlocks& out) noexcept {
  const int nb = model.n_base, na = model.nv - model.n_base;
  if (out.M_v.rows() != nb || out.M_a.rows() != na) return Status::InvalidSize;
  // M_v: the base bodies alone, sum_i S^T I_i S over the base joints (eq. 2.44).
  out.M_v.setZero();
  for (int i = 0; i < nb; ++i) {
    for (int r = 0; r <= i; ++r)  // ancestors of body i among the base joints
      for (int c = 0; c <= i; ++c) out.M_v(r, c) += data.S[r].dot(data.Iw[i] * data.S[c]);
  }
  out.M_a_up = data.M.topLeftCorner(nb, nb) - out.M_v;
  out.M_va = data.M.topRightCorner(nb, na);
  out.M_a = data.M.bottomRightCorner(na, na);
  return Status::Ok;
}

}  // namespace omniwbc
