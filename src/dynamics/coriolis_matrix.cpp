// Christoffel-consistent Coriolis matrix (eq. 2.47's C). With body Jacobians J_i
// (columns S_j of the supporting joints) and spatial inertias I_i in S,
//   C = sum_i J_i^T (I_i J-dot_i + B_i J_i),
//   B_i = 1/2 [ (v_i x*) I_i - I_i (v_i x) + (I_i v_i) x-bar* ],
// so that C qd = sum_i J_i^T (I_i a_i + v_i x* I_i v_i) (the RNEA bias without
// gravity), M-dot - 2C = -sum J_i^T ((I_i v_i) x-bar*) J_i + (skew terms) is
// skew-symmetric, and C(q, x) y = C(q, y) x. Grouping by subtrees, with
// composite Ic_d and Bc_d of the deeper joint d of each pair:
//   C_kj = S_k . (Ic_j S-dot_j + Bc_j S_j)          (k an ancestor of j, or k = j)
//   C_kj = (Ic_k S_k) . S-dot_j + (Bc_k^T S_k) . S_j (k a descendant of j)
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/dynamics/spatial_kinematics.hpp"

namespace omniwbc {

Status coriolisMatrix(const Model& model, Data& data, const VecRef& q, const VecRef& qd) noexcept {
  if (const Status s = bodyPlacements(model, data, q); s != Status::Ok) return s;
  if (const Status s = checkState(model, qd); s != Status::Ok) return s;
  detail::spatialPositions(model, data);
  detail::spatialVelocities(model, data, qd);
  for (int i = 0; i < model.nv; ++i) {
    const Mat6 I = data.Iw[i].matrix();
    data.Ic6[i] = I;
    data.Bc[i] = 0.5 * (crossForceMatrix(data.v[i]) * I - I * crossMotionMatrix(data.v[i]) +
                        crossForceBarMatrix(data.Iw[i] * data.v[i]));
  }
  for (int i = model.nv - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p < 0) continue;
    data.Ic6[p] += data.Ic6[i];
    data.Bc[p] += data.Bc[i];
  }
  data.C.setZero();
  for (int j = 0; j < model.nv; ++j) {
    const Vec6 Y = data.Ic6[j] * data.Sdot[j] + data.Bc[j] * data.S[j];
    const Vec6 F = data.Ic6[j] * data.S[j];
    const Vec6 G = data.Bc[j].transpose() * data.S[j];
    data.C(j, j) = data.S[j].dot(Y);
    for (int k = model.parent[j]; k >= 0; k = model.parent[k]) {
      data.C(k, j) = data.S[k].dot(Y);                           // k ancestor of j
      data.C(j, k) = F.dot(data.Sdot[k]) + G.dot(data.S[k]);     // j descendant of k
    }
  }
  return Status::Ok;
}

namespace {
/// C(q, qd) y_k for K right-hand sides in one pass: the per-body velocity
/// quantities (I_i v_i) are shared. Scratch: data.w, wd, f (w2, wd2, f2; w3, wd3, f3).
template <int K>
void coriolisProducts(const Model& model, Data& data, const VecRef* const (&y)[K],
                      Eigen::Ref<Eigen::VectorXd>* const (&out)[K]) {
  static_assert(K >= 1 && K <= 3, "scratch for three products");
  std::vector<Vec6>* const W[3] = {&data.w, &data.w2, &data.w3};
  std::vector<Vec6>* const Wd[3] = {&data.wd, &data.wd2, &data.wd3};
  std::vector<Vec6>* const F[3] = {&data.f, &data.f2, &data.f3};
  for (int i = 0; i < model.nv; ++i) {  // w_i = J_i y, wd_i = J-dot_i y
    const int p = model.parent[i];
    for (int k = 0; k < K; ++k) {
      const double yi = (*y[k])[i];
      Vec6& w = (*W[k])[i];
      Vec6& wd = (*Wd[k])[i];
      w = data.S[i] * yi;
      wd = data.Sdot[i] * yi;
      if (p >= 0) {
        w += (*W[k])[p];
        wd += (*Wd[k])[p];
      }
    }
  }
  for (int i = model.nv - 1; i >= 0; --i) {  // f_i = I_i wd_i + B_i w_i, summed over subtrees
    const SpatialInertia& I = data.Iw[i];
    const Vec6& v = data.v[i];
    const Vec6 Iv = I * v;
    for (int k = 0; k < K; ++k) {
      const Vec6& w = (*W[k])[i];
      // I wd + (v x* I w - I (v x w) + w x* I v) / 2, with the two I-products of
      // wd and v x w merged into one.
      const Vec6 a = (*Wd[k])[i] - 0.5 * crossMotion(v, w);
      (*F[k])[i] = I * a + 0.5 * (crossForce(v, I * w) + crossForce(w, Iv));
    }
  }
  for (int i = model.nv - 1; i >= 0; --i) {
    const int p = model.parent[i];
    for (int k = 0; k < K; ++k) {
      std::vector<Vec6>& f = *F[k];
      (*out[k])[i] = data.S[i].dot(f[i]);
      if (p >= 0) f[p] += f[i];
    }
  }
}
}  // namespace

Status coriolisProduct(const Model& model, Data& data, const VecRef& y, Eigen::Ref<Eigen::VectorXd> out) noexcept {
  if (y.size() != model.nv || out.size() != model.nv) return Status::InvalidSize;
  if (!y.allFinite()) return Status::NonFinite;
  coriolisProducts<1>(model, data, {&y}, {&out});
  return Status::Ok;
}

Status coriolisProduct2(const Model& model, Data& data, const VecRef& y1, const VecRef& y2,
                        Eigen::Ref<Eigen::VectorXd> out1, Eigen::Ref<Eigen::VectorXd> out2) noexcept {
  if (y1.size() != model.nv || out1.size() != model.nv || y2.size() != model.nv || out2.size() != model.nv)
    return Status::InvalidSize;
  if (!y1.allFinite() || !y2.allFinite()) return Status::NonFinite;
  coriolisProducts<2>(model, data, {&y1, &y2}, {&out1, &out2});
  return Status::Ok;
}

Status coriolisProduct3(const Model& model, Data& data, const VecRef& y1, const VecRef& y2, const VecRef& y3,
                        Eigen::Ref<Eigen::VectorXd> out1, Eigen::Ref<Eigen::VectorXd> out2,
                        Eigen::Ref<Eigen::VectorXd> out3) noexcept {
  for (const auto* v : {&y1, &y2, &y3})
    if (v->size() != model.nv) return Status::InvalidSize;
  if (out1.size() != model.nv || out2.size() != model.nv || out3.size() != model.nv) return Status::InvalidSize;
  if (!y1.allFinite() || !y2.allFinite() || !y3.allFinite()) return Status::NonFinite;
  coriolisProducts<3>(model, data, {&y1, &y2, &y3}, {&out1, &out2, &out3});
  return Status::Ok;
}

}  // namespace omniwbc
