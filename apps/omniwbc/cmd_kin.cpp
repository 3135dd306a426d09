// omniwbc kin: forward kinematics, whole-body Jacobian and J-dot q-dot of a frame.
#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"

namespace omniwbc::cli {

namespace {
struct KinOptions {
  std::string robot, q, qd, frame;
  bool json = false;
};

void runKin(const KinOptions& o) {
  const Model model = loadRobotOption(o.robot);
  const Eigen::VectorXd q = parseVector(o.q, model.nv, "--q");
  const int frame = frameOption(model, o.frame);
  Data data(model);
  Matrix6X J(6, model.nv);
  Vec6 jdqd = Vec6::Zero();
  const bool with_qd = !o.qd.empty();
  if (with_qd) {
    const Eigen::VectorXd qd = parseVector(o.qd, model.nv, "--qd");
    check(forwardKinematics(model, data, q, qd), "forwardKinematics");
    check(frameJdotQd(model, data, frame, qd, jdqd), "frameJdotQd");
  } else {
    check(forwardKinematics(model, data, q), "forwardKinematics");
  }
  check(frameJacobian(model, data, frame, J), "frameJacobian");
  const SE3& X = data.oMf[frame];
  const Eigen::Vector4d quat = rotationToQuaternionWxyz(X.R);
  if (o.json) {
    nlohmann::json j;
    j["robot"] = model.name;
    j["dof"] = model.nv;
    j["frame"] = model.frames[frame].name;
    j["position"] = toJsonVector(X.p);
    j["quaternion"] = toJsonVector(quat);
    j["rotation"] = toJson(X.R);
    j["jacobian"] = toJson(J);
    if (with_qd) j["jdot_qd"] = toJsonVector(jdqd);
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << fmt::format("robot {} ({} dof), frame {}\n", model.name, model.nv, model.frames[frame].name);
  std::cout << fmt::format("position   [{:.6f}, {:.6f}, {:.6f}] m in S\n", X.p.x(), X.p.y(), X.p.z());
  std::cout << fmt::format("quaternion [w {:.6f}, x {:.6f}, y {:.6f}, z {:.6f}]\n", quat[0], quat[1], quat[2],
                           quat[3]);
  const Eigen::IOFormat fmt6(6, 0, " ", "\n", "  [", "]");
  std::cout << "jacobian (rows vx vy vz wx wy wz in S):\n" << J.format(fmt6) << "\n";
  if (with_qd) std::cout << "jdot_qd:\n" << jdqd.transpose().format(fmt6) << "\n";
}
}  // namespace

void addKinCommand(CLI::App& app) {
  auto o = std::make_shared<KinOptions>();
  CLI::App* c = app.add_subcommand("kin", "Forward kinematics, Jacobian and J-dot q-dot of a frame");
  c->add_option("--robot", o->robot, "Robot file (.yaml or .urdf); default: the embedded RB-KAIROS+ Panda");
  c->add_option("--q", o->q, "Configuration [x_v y_v phi_v q_a...]")->required();
  c->add_option("--qd", o->qd, "Velocity (adds jdot_qd)");
  c->add_option("--frame", o->frame, "Frame name (default: the tool frame)");
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] { runKin(*o); });
}

}  // namespace omniwbc::cli
