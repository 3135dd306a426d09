#include "support/test_robots.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "omniwbc/io/robot_loader.hpp"

namespace omniwbc::test {

std::string sourcePath(const std::string& relative) { return std::string(OMNIWBC_SOURCE_DIR) + "/" + relative; }

std::vector<NamedRobot> allTestRobots() {
  return {{"rbkairos_panda", loadRobot(sourcePath("robots/rbkairos_panda.yaml"))},
          {"rbkairos_ur5e", loadRobot(sourcePath("robots/rbkairos_ur5e.yaml"))},
          {"test_mobile_arm_urdf", loadRobot(sourcePath("tests/data/test_mobile_arm.urdf"))},
          {"rbkairos_panda_urdf", loadRobot(sourcePath("tests/data/rbkairos_panda.urdf"))}};
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(model.nv);
  q[0] = -3.0 + 6.0 * u(rng);
  q[1] = -3.0 + 6.0 * u(rng);
  q[2] = -M_PI + 2.0 * M_PI * u(rng);
  for (int i = Model::kBaseDofs; i < model.nv; ++i) {
    double lo = model.limits[i].q_min, hi = model.limits[i].q_max;
    if (!std::isfinite(lo)) lo = -M_PI;
    if (!std::isfinite(hi)) hi = M_PI;
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

Eigen::VectorXd randomVelocity(const Model& model, std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(model.nv);
  for (int i = 0; i < model.nv; ++i) v[i] = u(rng);
  return v;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace omniwbc::test
