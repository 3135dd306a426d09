#include "peers/peers.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "omniwbc/io/robot_export.hpp"

namespace omniwbc::peers {

KDL::Chain kdlArmChain(const Model& model) {
  KDL::Chain chain;
  for (int i = model.n_base; i < model.nv; ++i) {
    const int root = model.n_base > 0 ? Model::kChassisBody : -1;
    if (model.parent[i] != (i == model.n_base ? root : i - 1))
      throw std::runtime_error("kdlArmChain: the arm is not a chain");
    const SE3& X = model.joint_placement[i];
    const Vec3 axis = X.R * model.joint_axis[i];
    const KDL::Vector o(X.p.x(), X.p.y(), X.p.z()), a(axis.x(), axis.y(), axis.z());
    const KDL::Joint joint(model.joint_names[i], o, a,
                           model.joint_type[i] == JointType::Revolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
    const KDL::Rotation R(X.R(0, 0), X.R(0, 1), X.R(0, 2), X.R(1, 0), X.R(1, 1), X.R(1, 2), X.R(2, 0), X.R(2, 1),
                          X.R(2, 2));
    const Inertia& in = model.body_inertia[i];
    const Mat3& I = in.I_com;
    const KDL::RigidBodyInertia rbi(in.mass, KDL::Vector(in.com.x(), in.com.y(), in.com.z()),
                                    KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(model.body_names[i], joint, KDL::Frame(R, o), rbi));
  }
  return chain;
}

MujocoPeer::MujocoPeer(const Model& model) {
  const std::string path = "/tmp/omniwbc_peer_" + std::to_string(getpid()) + "_" + model.name + ".xml";
  std::ofstream(path) << exportMjcf(model);
  char err[1000] = "";
  m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
  std::remove(path.c_str());
  if (!m) throw std::runtime_error(std::string("MuJoCo could not load the exported MJCF: ") + err);
  d = mj_makeData(m);
  for (int i = 0; i < model.nv; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, model.joint_names[i].c_str());
    if (j < 0) throw std::runtime_error("MuJoCo model lacks joint " + model.joint_names[i]);
    dof_of.push_back(m->jnt_dofadr[j]);
  }
  dense.resize(static_cast<std::size_t>(m->nv) * m->nv);
}

MujocoPeer::~MujocoPeer() {
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
}

void MujocoPeer::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  for (std::size_t i = 0; i < dof_of.size(); ++i) {
    d->qpos[dof_of[i]] = q[i];  // hinge and slide joints: qpos index == dof index
    d->qvel[dof_of[i]] = qd[i];
  }
}

void MujocoPeer::forwardPositionVelocity() {
  mj_fwdPosition(m, d);
  mj_fwdVelocity(m, d);
}

Eigen::MatrixXd MujocoPeer::massMatrix() const {
  mj_fullM(m, const_cast<mjtNum*>(dense.data()), d->qM);
  const int n = static_cast<int>(dof_of.size());
  Eigen::MatrixXd M(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) M(r, c) = dense[dof_of[r] * m->nv + dof_of[c]];
  return M;
}

Eigen::VectorXd MujocoPeer::bias() const {
  Eigen::VectorXd b(dof_of.size());
  for (std::size_t i = 0; i < dof_of.size(); ++i) b[i] = d->qfrc_bias[dof_of[i]];
  return b;
}

}  // namespace omniwbc::peers
