#include "omniwbc/model/model.hpp"

#include "omniwbc/model/data.hpp"

namespace omniwbc {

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
      w2(model.nv, Vec6::Zero()), wd2(model.nv, Vec6::Zero()), f2(model.nv, Vec6::Zero()), Iw(model.nv), Ic(model.nv), Bc(model.nv, Mat6::Zero()),
      Ic6(model.nv, Mat6::Zero()), M(Eigen::MatrixXd::Zero(model.nv, model.nv)),
      C(Eigen::MatrixXd::Zero(model.nv, model.nv)), tau(Eigen::VectorXd::Zero(model.nv)),
      bias(Eigen::VectorXd::Zero(model.nv)), gravity(Eigen::VectorXd::Zero(model.nv)),
      qdd(Eigen::VectorXd::Zero(model.nv)), tmp(Eigen::VectorXd::Zero(model.nv)),
      M_factor(Eigen::MatrixXd::Zero(model.nv, model.nv)), M_inv_diag(Eigen::VectorXd::Zero(model.nv)) {}

}  // namespace omniwbc
