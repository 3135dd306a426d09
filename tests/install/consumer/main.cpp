// A program outside the omniwbc tree, built against the installed package.
#include <cstdio>

#include <omniwbc/io/robot_loader.hpp>
#include <omniwbc/kinematics/forward_kinematics.hpp>

int main(int argc, char** argv) {
  const omniwbc::Model model = argc > 1 ? omniwbc::loadRobot(argv[1]) : omniwbc::loadDefaultRobot();
  omniwbc::Data data(model);
  if (omniwbc::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nv)) != omniwbc::Status::Ok) return 1;
  const auto& p = data.oMf[model.tool_frame].p;
  std::printf("consumer: %s has %d dof, tool at %.4f %.4f %.4f\n", model.name.c_str(), model.nv, p.x(), p.y(), p.z());
  return model.nv == 9 ? 0 : 1;
}
