#pragma once
// Faults in the loop (docs/reliability.md): the scenario the fault tests share
// and what they measure on the true state in the log, for either engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/sim/simulator.hpp"

namespace omniwbc::test {

/// The robot's line and start state for faultScenario: the default robot, or
/// the UR5e on the same base (robots/rbkairos_ur5e.yaml).
struct FaultRobot {
  std::string robot = "default";
  std::string q0 = "[0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]";
  std::string joint = "panda_joint2";  // an arm joint, for spikes
};
inline FaultRobot ur5eFaultRobot(const std::string& robot_file) {
  return {robot_file, "[0, 0, 0,  0, -1.57, 1.57, -1.57, -1.57, 0]", "shoulder_lift_joint"};
}

/// The robot (the default one unless given) in whole-body mode, its task frame
/// moving 1 m along x in 2.5 s (the base follows the task), with the faults
/// appended by the caller.
inline std::string faultScenario(const std::string& faults, double duration = 3.0, const std::string& extra = "",
                                 const FaultRobot& robot = {}) {
  return "robot: " + robot.robot + "\nduration: " + std::to_string(duration) + "\nstart:\n  q: " + robot.q0 + R"(
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
trajectory:
  segments:
    - {offset: [1.0, 0, 0], law: trapezoid, duration: 2.5}
)" + extra + (faults.empty() ? std::string() : "faults:\n" + faults);
}

inline Scenario faultScenarioLoaded(const std::string& text) {
  return loadScenariosYaml(text, "faults.yaml", ".").front();
}

struct FaultRun {
  SimResult result;
  SimLog log;
  double dt = 0;
  int row(double t) const { return std::clamp(static_cast<int>(std::lround(t / dt)), 0, log.rows() - 1); }
  /// True planar base speed (m/s) at a row.
  double baseSpeed(int r) const { return std::hypot(log.at(r, log.qd, 0), log.at(r, log.qd, 1)); }
  /// The task frame's true position error (m) at a row.
  double positionError(int r) const {
    return std::sqrt(std::pow(log.at(r, log.error, 0), 2) + std::pow(log.at(r, log.error, 1), 2) +
                     std::pow(log.at(r, log.error, 2), 2));
  }
  bool allFinite() const {
    return std::all_of(log.values.begin(), log.values.end(), [](double v) { return std::isfinite(v); });
  }
};

inline FaultRun runFaults(const Scenario& s, const EngineFactory& engine = {}) {
  Simulator sim(s, engine);
  FaultRun r;
  r.result = sim.run();
  r.log = sim.log();
  r.dt = s.plant.dt;
  return r;
}

}  // namespace omniwbc::test
