// omniwbc dyn: whole-body dynamics and task-space quantities at a state.
#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/model/wheel_joints.hpp"

namespace omniwbc::cli {

namespace {
struct DynOptions {
  std::string robot, q, qd, frame, bodies = "whole";
  double damping = 0.0;
  bool json = false, wheel_joints = false;
};

Bodies parseBodies(const std::string& s) {
  if (s == "whole") return Bodies::Whole;
  if (s == "arm") return Bodies::Arm;
  if (s == "base") return Bodies::Base;
  throw UsageError("--bodies: expected whole, arm or base, got '" + s + "'");
}

void runDyn(const DynOptions& o) {
  Model model = loadRobotOption(o.robot);
  if (o.wheel_joints) {
    if (model.wheels.empty()) throw UsageError("--wheel-joints: the robot has no mecanum wheels");
    model = withWheelJoints(model);
  }
  const Eigen::VectorXd q = parseVector(o.q, model.nv, "--q");
  const Eigen::VectorXd qd = parseVector(o.qd, model.nv, "--qd");
  const int frame = frameOption(model, o.frame);
  const Bodies bodies = parseBodies(o.bodies);
  if (!(o.damping >= 0)) throw UsageError("--damping: must be >= 0");
  Data data(model);
  check(computeAllTerms(model, data, q, qd, frame), "computeAllTerms");
  check(coriolisMatrix(model, data, q, qd), "coriolisMatrix");
  TaskSpace ts(model, bodies);
  TaskSpaceOptions opt;
  opt.damping = o.damping;
  const Status st = computeTaskSpace(model, data, frame, ts, opt);
  SubBodyBlocks blocks(model);
  check(subBodyBlocks(model, data, blocks), "subBodyBlocks");
  nlohmann::json j;
  j["robot"] = model.name;
  j["dof"] = model.nv;
  j["frame"] = model.frames[frame].name;
  j["bodies"] = o.bodies;
  j["mass_matrix"] = toJson(data.M);
  j["coriolis_matrix"] = toJson(data.C);
  j["gravity"] = toJsonVector(data.gravity);
  j["bias"] = toJsonVector(data.bias);
  j["blocks"] = {{"M_v", toJson(blocks.M_v)}, {"M_a_up", toJson(blocks.M_a_up)}, {"M_va", toJson(blocks.M_va)},
                 {"M_a", toJson(blocks.M_a)}};
  j["task_space_status"] = toString(st);
  j["lambda"] = toJson(ts.Lambda);
  j["mu"] = toJson(ts.mu);
  j["jbar"] = toJson(ts.Jbar);
  j["nullspace"] = toJson(ts.N);
  j["condition"] = std::isfinite(ts.condition) ? nlohmann::json(ts.condition) : nlohmann::json(nullptr);
  j["regularised"] = ts.regularised;
  if (o.json) {
    std::cout << j.dump() << "\n";
    return;
  }
  const Eigen::IOFormat f(5, 0, " ", "\n", "  [", "]");
  std::cout << fmt::format("robot {} ({} dof), frame {}, bodies {}\n", model.name, model.nv,
                           model.frames[frame].name, o.bodies);
  std::cout << "mass matrix M (eq. 2.47):\n" << data.M.format(f) << "\n";
  std::cout << "gravity g:\n" << data.gravity.transpose().format(f) << "\n";
  std::cout << "bias C qd + g:\n" << data.bias.transpose().format(f) << "\n";
  std::cout << fmt::format("task space: {} (condition {:.3g}{})\n", toString(st), ts.condition,
                           ts.regularised ? ", regularised" : "");
  std::cout << "Lambda (eq. 2.53a):\n" << ts.Lambda.format(f) << "\n";
}
}  // namespace

void addDynCommand(CLI::App& app) {
  auto o = std::make_shared<DynOptions>();
  CLI::App* c = app.add_subcommand("dyn", "Mass, Coriolis, gravity and task-space quantities at a state");
  c->add_option("--robot", o->robot, "Robot file (.yaml or .urdf); default: the embedded RB-KAIROS+ Panda");
  c->add_option("--q", o->q, "Configuration [x_v y_v phi_v q_a...]")->required();
  c->add_option("--qd", o->qd, "Velocity")->required();
  c->add_option("--frame", o->frame, "Task frame (default: the tool frame)");
  c->add_option("--bodies", o->bodies, "Task-space selection: whole, arm or base (Table 2.1)");
  c->add_option("--damping", o->damping, "Robust-mode damping near singularities (0 = off)");
  c->add_flag("--wheel-joints", o->wheel_joints,
              "Model the wheel angles: q = [x y phi theta_1..theta_4 q_a] (eqs. 2.49-2.51)");
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] { runDyn(*o); });
}

}  // namespace omniwbc::cli
