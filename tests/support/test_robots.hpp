#pragma once
// The robots every test runs on, and random states within their limits.
#include <random>
#include <string>
#include <vector>

#include "omniwbc/model/model.hpp"

namespace omniwbc::test {

std::string sourcePath(const std::string& relative);
/// The whole text of a file (throws std::runtime_error if unreadable).
std::string readFile(const std::string& path);

struct NamedRobot {
  std::string label;
  Model model;
};

/// The shipped robots and the URDF test robots.
std::vector<NamedRobot> allTestRobots();

/// A configuration with the base in a few metres and yaw in (-pi, pi], arm joints within limits.
Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng);
/// Uniform in [-scale, scale] per coordinate.
Eigen::VectorXd randomVelocity(const Model& model, std::mt19937& rng, double scale = 1.0);

}  // namespace omniwbc::test
