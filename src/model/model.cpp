#include "omniwbc/model/model.hpp"

#include "omniwbc/core/error.hpp"

#include "omniwbc/model/data.hpp"

namespace omniwbc {

const Model& modelOf(const ModelPtr& model, const char* who) {
  if (!model) throw Error(who, "no model (null ModelPtr)");
  return *model;
}

int Model::frameId(std::string_view frame_name) const {
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == frame_name) return static_cast<int>(i);
  return -1;
}

int Model::bodyId(std::string_view body_name) const {
  for (std::size_t i = 0; i < body_names.size(); ++i)
    if (body_names[i] == body_name) return static_cast<int>(i);
  return -1;
}

std::string Model::frameNames() const {
  std::string out;
  for (const auto& f : frames) {
    if (!out.empty()) out += ", ";
    out += f.name;
  }
  return out;
}

Data::Data(const Model& model)
    : oMi(model.nv), oMf(model.frames.size()), axis(model.nv, Vec3::Zero()),
      omega(model.nv, Vec3::Zero()), vel(model.nv, Vec3::Zero()), J(Matrix6X::Zero(6, model.nv)),
      S(model.nv, Vec6::Zero()), v(model.nv, Vec6::Zero()), a(model.nv, Vec6::Zero()), f(model.nv, Vec6::Zero()),
      Sdot(model.nv, Vec6::Zero()), w(model.nv, Vec6::Zero()), wd(model.nv, Vec6::Zero()),
      w2(model.nv, Vec6::Zero()), wd2(model.nv, Vec6::Zero()), f2(model.nv, Vec6::Zero()), w3(model.nv, Vec6::Zero()),
      wd3(model.nv, Vec6::Zero()), f3(model.nv, Vec6::Zero()), Iw(model.nv), Ic(model.nv), Bc(model.nv, Mat6::Zero()),
      Ic6(model.nv, Mat6::Zero()), M(Eigen::MatrixXd::Zero(model.nv, model.nv)),
      C(Eigen::MatrixXd::Zero(model.nv, model.nv)), tau(Eigen::VectorXd::Zero(model.nv)),
      bias(Eigen::VectorXd::Zero(model.nv)), gravity(Eigen::VectorXd::Zero(model.nv)),
      qdd(Eigen::VectorXd::Zero(model.nv)), tmp(Eigen::VectorXd::Zero(model.nv)),
      M_factor(Eigen::MatrixXd::Zero(model.nv, model.nv)), M_inv_diag(Eigen::VectorXd::Zero(model.nv)) {}

Status check(const Model& model, const Data& data) noexcept {
  const auto nv = static_cast<std::size_t>(model.nv);
  if (model.nv < 0 || model.n_base < 0 || model.n_base > model.nv) return Status::InvalidSize;
  // The model's arrays (a hand-edited Model must keep them consistent).
  if (model.parent.size() != nv || model.joint_placement.size() != nv || model.joint_type.size() != nv ||
      model.joint_axis.size() != nv || model.body_inertia.size() != nv || model.limits.size() != nv ||
      model.joint_names.size() != nv || model.body_names.size() != nv)
    return Status::InvalidSize;
  for (std::size_t i = 0; i < nv; ++i)
    if (model.parent[i] >= static_cast<int>(i) || model.parent[i] < -1) return Status::UnknownIndex;
  for (const Frame& f : model.frames)
    if (f.body < 0 || f.body >= model.nv) return Status::UnknownIndex;
  // The workspace.
  if (data.oMi.size() != nv || data.axis.size() != nv || data.omega.size() != nv || data.vel.size() != nv ||
      data.oMf.size() != model.frames.size() || data.J.cols() != model.nv || data.S.size() != nv ||
      data.v.size() != nv || data.a.size() != nv || data.f.size() != nv || data.Sdot.size() != nv ||
      data.Iw.size() != nv || data.Ic.size() != nv || data.M.rows() != model.nv || data.M.cols() != model.nv ||
      data.C.rows() != model.nv || data.tau.size() != model.nv || data.bias.size() != model.nv ||
      data.gravity.size() != model.nv || data.qdd.size() != model.nv)
    return Status::InvalidSize;
  return Status::Ok;
}

}  // namespace omniwbc
