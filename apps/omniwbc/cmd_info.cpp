// omniwbc info: the kinematic and dynamic summary of a robot (the default one
// or --robot).
#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/kinematics/mecanum.hpp"

namespace omniwbc::cli {

namespace {
void runInfo(const std::string& robot) {
  const Model model = loadRobotOption(robot);
  Data data(model);
  // A typical ready pose of the arm; zero for other arms.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv);
  for (int i = Model::kBaseDofs; i < model.nv; ++i) {
    const auto& L = model.limits[i];
    if (0.0 < L.q_min || 0.0 > L.q_max) q[i] = 0.5 * (L.q_min + L.q_max);
  }
  check(forwardKinematics(model, data, q), "forwardKinematics");
  std::cout << fmt::format("omniwbc {} -- robot '{}' ({} dof: 3 base + {} arm), from {}\n", "0.1.0", model.name,
                           model.nv, model.armDofs(), model.source);
  double mass = 0;
  for (const auto& in : model.body_inertia) mass += in.mass;
  std::cout << fmt::format("total mass {:.3f} kg, V at h = {:.3f} m, {} mecanum wheels\n\n", mass,
                           model.base_height, model.wheels.size());
  std::cout << fmt::format("{:<4} {:<22} {:<9} {:>9} {:>9} {:>9} {:>9}\n", "q", "joint", "type", "q_min", "q_max",
                           "qd_max", "tau_max");
  for (int i = 0; i < model.nv; ++i) {
    const auto& L = model.limits[i];
    std::cout << fmt::format("{:<4} {:<22} {:<9} {:>9.4g} {:>9.4g} {:>9.4g} {:>9.4g}\n", i, model.joint_names[i],
                             model.joint_type[i] == JointType::Revolute ? "revolute" : "prismatic", L.q_min,
                             L.q_max, L.qd_max, L.tau_max);
  }
  std::cout << "\nframes in S at q = [" << q.transpose().format(Eigen::IOFormat(4, 0, " ")) << "]\n";
  for (const int f : {model.vehicle_frame, model.arm_base_frame, model.flange_frame, model.tool_frame}) {
    if (f < 0) continue;
    const SE3& X = data.oMf[f];
    const Vec3 rpy = rotationToRpy(X.R);
    std::cout << fmt::format("  {:<20} p = [{:8.4f} {:8.4f} {:8.4f}] m  rpy = [{:7.4f} {:7.4f} {:7.4f}] rad\n",
                             model.frames[f].name, X.p.x(), X.p.y(), X.p.z(), rpy.x(), rpy.y(), rpy.z());
  }
  Matrix6X J(6, model.nv);
  check(frameJacobian(model, data, model.tool_frame, J), "frameJacobian");
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto sv = svd.singularValues();
  std::cout << fmt::format("\ntool Jacobian (6 x {}): singular values {:.4f} .. {:.4f}, condition {:.2f}\n",
                           model.nv, sv(0), sv(sv.size() - 1), sv(0) / sv(sv.size() - 1));
  if (!model.wheels.empty()) {
    std::cout << "\nmecanum wheel matrix H(0) (eq. 2.30), rad/s per (v_x, v_y, w_z) in V:\n";
    Eigen::VectorXd w(model.wheels.size());
    for (std::size_t i = 0; i < model.wheels.size(); ++i)
      std::cout << fmt::format("  {:<18} [{:8.4f} {:8.4f} {:8.4f}]\n", model.wheels[i].name,
                               model.wheel_matrix(i, 0), model.wheel_matrix(i, 1), model.wheel_matrix(i, 2));
    check(wheelSpeedsFromBodyTwist(model, Eigen::Vector3d(0.5, 0, 0), w), "wheelSpeedsFromBodyTwist");
    std::cout << "  0.5 m/s forward -> wheel speeds [" << w.transpose().format(Eigen::IOFormat(4, 0, " "))
              << "] rad/s\n";
  }
  // Dynamics at the same pose: the blocks of eq. 2.47 and reflected masses (eq. 2.83).
  const Eigen::VectorXd qd = Eigen::VectorXd::Zero(model.nv);
  check(computeAllTerms(model, data, q, qd, model.tool_frame), "computeAllTerms");
  SubBodyBlocks blocks(model);
  check(subBodyBlocks(model, data, blocks), "subBodyBlocks");
  std::cout << fmt::format("\ndynamics: M_v + M_a,up = diag-ish [{:.2f} {:.2f} {:.3f}] (kg, kg, kg m^2), "
                           "|M_va| = {:.3f}, max |g| = {:.2f} Nm\n",
                           data.M(0, 0), data.M(1, 1), data.M(2, 2), blocks.M_va.norm(),
                           data.gravity.cwiseAbs().maxCoeff());
  std::cout << "reflected mass at the tool (kg), by moving bodies (Table 2.1):\n";
  const Frame& tool = model.frames[model.tool_frame];
  for (const auto& [label, b] : {std::pair{"base", Bodies::Base}, {"arm", Bodies::Arm}, {"whole", Bodies::Whole}}) {
    TaskSpace ws(model, b);
    std::cout << fmt::format("  {:<6}", label);
    for (const auto& [axis, u] : {std::pair{"x", Vec3::UnitX()}, {"y", Vec3::UnitY()}, {"z", Vec3::UnitZ()}}) {
      double m_u = 0;
      const Status st = reflectedMass(model, data, tool.body, tool.placement.p, u, ws, m_u);
      std::cout << fmt::format("  along {}: {:>8}", axis, st == Status::Ok ? fmt::format("{:.3f}", m_u) : "-");
    }
    std::cout << "\n";
  }
  std::cout << "\nnext: omniwbc kin / dyn --q \"...\" --json (docs/cli.md)\n";
}
}  // namespace

void addInfoCommand(CLI::App& app) {
  auto robot = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("info", "kinematic and dynamic summary of a robot");
  c->add_option("--robot", *robot, "Robot file (.yaml or .urdf); default: the embedded RB-KAIROS+ Panda");
  c->callback([robot] { runInfo(*robot); });
}

}  // namespace omniwbc::cli
