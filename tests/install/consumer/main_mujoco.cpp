// omniwbc::mujoco: the roller model of an installed robot file loads into MuJoCo.
#include <cstdio>

#include <omniwbc/io/robot_export.hpp>
#include <omniwbc/io/robot_loader.hpp>
#include <omniwbc/mujoco/mujoco_engine.hpp>

int main(int argc, char** argv) {
  const omniwbc::Model model = argc > 1 ? omniwbc::loadRobot(argv[1]) : omniwbc::loadDefaultRobot();
  const omniwbc::MjModelHandle m = omniwbc::loadMjcfText(omniwbc::exportMjcfMecanum(model), model.name);
  std::printf("consumer_mujoco: %s: %d MuJoCo bodies, %d dof\n", model.name.c_str(), m->nbody, m->nv);
  // chassis on a free joint (6), the arm, every wheel (1) with its passive rollers (1 each)
  return m->nv > 6 + model.armDofs() + static_cast<int>(model.wheels.size()) ? 0 : 1;
}
