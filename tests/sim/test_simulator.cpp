// The simulator's parts: scenario reading and its errors, wrench profiles, the
// sensor model, the chained trajectory, the integrator, the control rate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "omniwbc/sim/sensor.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

const char* kMinimal = R"(
duration: 1
start:
  q: [0, 0, 0,  0, -0.6, 0, -2.2, 0, 1.6, 0.8]
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  posture:
    kp: [0, 0, 0,  50, 50, 50, 50, 10, 10, 10]
    kd: [10, 10, 100,  10, 10, 10, 10, 10, 10, 10]
)";

std::vector<Scenario> load(const std::string& text) { return loadScenariosYaml(text, "test.yaml", "."); }

/// The message of the Error that loading `text` throws ("" if none).
std::string loadError(const std::string& text) {
  try {
    load(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(ScenarioFile, MinimalFileReadsWithDefaults) {
  const auto s = load(kMinimal);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "test");
  EXPECT_EQ(s[0].controller.mode, Bodies::Whole);
  EXPECT_DOUBLE_EQ(s[0].plant.dt, 1e-3);
  EXPECT_EQ(s[0].controller.frame, loadDefaultRobot().tool_frame);
  EXPECT_DOUBLE_EQ(s[0].controller.impedance.K(0, 0), 1500);
}

TEST(ScenarioFile, VariantsReplaceOnlyWhatTheySet) {
  const std::string text = std::string(kMinimal) + R"(
variants:
  - {name: soft, set: {controller: {stiffness: [50, 50, 50, 10, 10, 10]}}}
  - {name: slow, set: {controller: {rate_hz: 500}}}
)";
  const auto s = load(text);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].label(), "soft");
  EXPECT_DOUBLE_EQ(s[0].controller.impedance.K(0, 0), 50);
  EXPECT_DOUBLE_EQ(s[0].controller.posture.kd[2], 100);  // kept from the base scenario
  EXPECT_DOUBLE_EQ(s[1].controller.impedance.K(0, 0), 1500);
  EXPECT_DOUBLE_EQ(s[1].controller.dt, 2e-3);
}

TEST(ScenarioFile, ErrorsNameTheFileTheLineAndTheField) {
  struct Case {
    std::string text, expected;
  };
  const std::string m = kMinimal;
  const std::vector<Case> cases = {
      {replaced(m, "duration: 1", "duration: -1"), "field 'duration': must be positive"},
      {replaced(m, "duration: 1", "duraton: 1"), "field 'duraton': unknown key"},
      {replaced(m, "mode: whole", "mode: wholebody"), "field 'controller.mode': 'wholebody' is not one of"},
      {replaced(m, "mode: whole", "mode: whole\n  frame: panda_hand_tcp"), "unknown frame 'panda_hand_tcp'"},
      {replaced(m, "q: [0, 0, 0,  0, -0.6", "q: [0, 0,  0, -0.6"), "field 'start.q': must be a list of 10 numbers"},
      {replaced(m, "q: [0, 0, 0,  0, -0.6, 0, -2.2", "q: [0, 0, 0,  0, -0.6, 0, 2.2"), "outside the limits"},
      {replaced(m, "stiffness: [1500,", "stiffness: [.nan,"), "field 'controller.stiffness[0]': must be a finite number"},
      {replaced(m, "mode: whole", "mode: whole\n  rate_hz: 300"), "controller.rate_hz"},
      {m + "disturbances:\n  - {shape: constant, link: no_such_link, force: [1, 0, 0]}\n",
       "field 'disturbances[0].link': unknown link 'no_such_link'"},
      {m + "disturbances:\n  - {shape: trapezoid, frame: panda_tcp, force: [1, 0, 0], start: 1, end: 2, ramp: 0.6}\n",
       "two ramps must fit"},
      {m + "disturbances:\n  - {shape: sampled, frame: panda_tcp, times: [0, 1, 1], forces: [[0,0,0],[1,0,0],[2,0,0]]}\n",
       "times must increase strictly"},
      {m + "trajectory:\n  segments:\n    - {offset: [1, 0, 0], rotation: {axis: [0, 0, 0], angle: 1}}\n",
       "field 'trajectory.segments[0].rotation.axis': must not be zero"},
      {m + "variants:\n  - {name: a, set: {duration: 2}}\n  - {name: a, set: {duration: 3}}\n", "'a' is used twice"},
      {m + "variants:\n  - {name: a, set: {duration: 0}}\n", "field 'duration': must be positive"},
      {replaced(replaced(m, "mode: whole", "mode: base"), "    kp: [0, 0, 0,  50, 50, 50, 50, 10, 10, 10]\n", ""),
       "base mode holds the arm"},
      {"duration: [1\n", "test.yaml:"},
      {replaced(m, "duration: 1", "robot: no/such/robot.yaml\nduration: 1"), "cannot open robot file"},
  };
  for (const Case& c : cases) {
    const std::string msg = loadError(c.text);
    EXPECT_NE(msg.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << msg;
    EXPECT_EQ(msg.rfind("test.yaml", 0), 0u) << msg;  // starts with the file name
  }
  // The line and column of the field are given.
  EXPECT_NE(loadError(replaced(m, "duration: 1", "duration: -1")).find("test.yaml:2:"), std::string::npos);
}

TEST(ScenarioFile, MissingFileIsAClearError) {
  try {
    loadScenarios("/no/such/scenario.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open scenario file"), std::string::npos);
  }
}

TEST(WrenchProfile, ShapesInTime) {
  WrenchProfile w;
  w.wrench << 0, 100, 0, 0, 0, 0;
  w.shape = WrenchProfile::Shape::Trapezoid;
  w.start = 3;
  w.end = 7;
  w.ramp = 0.5;
  EXPECT_EQ(w.at(2.9)[1], 0);
  EXPECT_NEAR(w.at(3.25)[1], 50, 1e-9);
  EXPECT_NEAR(w.at(5.0)[1], 100, 1e-9);
  EXPECT_NEAR(w.at(6.75)[1], 50, 1e-9);
  EXPECT_EQ(w.at(7.0)[1], 0);
  // An impulse: its integral is F * width.
  w.shape = WrenchProfile::Shape::Impulse;
  w.start = 1;
  w.end = 1.1;
  double J = 0;
  for (int k = 0; k < 3000; ++k) J += 1e-3 * w.at(1e-3 * k)[1];
  EXPECT_NEAR(J, 10.0, 0.11);
  // Sampled: linear in between, zero outside.
  w.shape = WrenchProfile::Shape::Sampled;
  w.times = {1, 2, 4};
  w.samples = {Vec6::Zero(), Vec6::Constant(10), Vec6::Zero()};
  EXPECT_NEAR(w.at(1.5)[0], 5, 1e-12);
  EXPECT_NEAR(w.at(3.0)[0], 5, 1e-12);
  EXPECT_EQ(w.at(0.5)[0], 0);
  EXPECT_EQ(w.at(4.5)[0], 0);
}

TEST(Sensor, DelayQuantisationAndNoise) {
  SensorModel m;
  m.delay = 3e-3;
  m.quantum_q = 0.01;
  Sensor s(m, 2, 1e-3);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2), qd = Eigen::VectorXd::Zero(2);
  s.reset(q, qd);
  for (int k = 1; k <= 10; ++k) {
    q.setConstant(0.1 * k + 0.003);
    s.measure(q, qd);
    if (k > 3) EXPECT_NEAR(s.q()[0], std::round((0.1 * (k - 3) + 0.003) / 0.01) * 0.01, 1e-12) << k;
  }
  SensorModel n;
  n.noise_qd = 0.2;
  Sensor noisy(n, 1, 1e-3);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(1);
  noisy.reset(z, z);
  double sum = 0, sum2 = 0;
  const int N = 20000;
  for (int k = 0; k < N; ++k) {
    noisy.measure(z, z);
    sum += noisy.qd()[0];
    sum2 += noisy.qd()[0] * noisy.qd()[0];
    EXPECT_EQ(noisy.q()[0], 0.0);
  }
  EXPECT_NEAR(sum / N, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / N), 0.2, 0.005);
}

TEST(ScenarioTrajectory, LegsChainStepsJumpAndVelocityIsTheDerivative) {
  const std::string text = std::string(kMinimal) + R"(
trajectory:
  start: 0.5
  segments:
    - {offset: [1, 0, 0], law: quintic, duration: 2, pause: 1}
    - {offset: [0, 0.5, 0], rotation: {axis: [0, 0, 1], angle: 0.5}, law: step}
)";
  const Scenario s = load(text)[0];
  const ScenarioTrajectory traj(s, Vec3(1, 2, 3), Eigen::Quaterniond::Identity());
  EXPECT_NEAR((traj.at(0.2).p - Vec3(1, 2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((traj.at(2.5).p - Vec3(2, 2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR((traj.at(3.49).p - Vec3(2, 2, 3)).norm(), 0, 1e-12);  // the pause
  EXPECT_NEAR((traj.at(3.5).p - Vec3(2, 2.5, 3)).norm(), 0, 1e-12);  // the step
  EXPECT_NEAR(traj.at(3.5).q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Vec3::UnitZ()))), 0, 1e-12);
  EXPECT_NEAR((traj.finalPosition() - Vec3(2, 2.5, 3)).norm(), 0, 1e-12);
  for (double t : {0.7, 1.3, 2.1}) {
    const double h = 1e-6;
    const Vec3 fd = (traj.at(t + h).p - traj.at(t - h).p) / (2 * h);
    EXPECT_NEAR((fd - traj.at(t).v).norm(), 0, 1e-6) << t;
  }
}

/// Total energy of the passive arm on a locked base: kinetic plus potential.
double energy(const Model& m, Data& d, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  EXPECT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);
  double potential = 0;
  for (int b = 0; b < m.nv; ++b)
    potential -= m.body_inertia[b].mass * m.gravity.dot(d.oMi[b].act(m.body_inertia[b].com));
  return kineticEnergy(m, d) + potential;
}

struct Drift {
  double energy_error = 0, kinetic_max = 0;
};

Drift energyDrift(double dt) {
  const Model m = loadDefaultRobot();
  PlantConfig pc;
  pc.dt = dt;
  pc.base_drive = BaseDrive::Locked;
  pc.velocity_limits = false;  // a free fall, not the drives' speed limit
  Plant plant(shareModel(m), pc);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q.tail(7) << 0, -0.3, 0, -1.8, 0, 1.2, 0;
  EXPECT_EQ(plant.reset(q, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  Data d(m);
  const double e0 = energy(m, d, plant.q(), plant.qd());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  Drift drift;
  for (int k = 0; k < static_cast<int>(std::lround(0.5 / dt)); ++k) {
    EXPECT_EQ(plant.step(zero, Eigen::Vector3d::Zero(), zero), Status::Ok);
    drift.energy_error = std::max(drift.energy_error, std::abs(energy(m, d, plant.q(), plant.qd()) - e0));
    drift.kinetic_max = std::max(drift.kinetic_max, kineticEnergy(m, d));
  }
  return drift;
}

TEST(Integrator, SemiImplicitEulerKeepsTheEnergyOfTheFallingArmBoundedAndIsFirstOrder) {
  // The arm falls freely under gravity for 0.5 s with zero torque: the energy
  // error stays at a few per cent of the kinetic energy gained and halves with the step.
  const Drift coarse = energyDrift(1e-3), fine = energyDrift(5e-4);
  EXPECT_GT(coarse.kinetic_max, 5.0);
  EXPECT_LT(coarse.energy_error, 0.03 * coarse.kinetic_max);
  EXPECT_NEAR(coarse.energy_error / fine.energy_error, 2.0, 0.4);
}

TEST(Simulator, TheControllerRunsAtItsOwnRateWithAZeroOrderHold) {
  const std::string text = std::string(kMinimal) + "  rate_hz: 250\n" + R"(
trajectory:
  segments:
    - {offset: [0.1, 0, 0], law: quintic, duration: 0.6}
)";
  const Scenario s = load(text)[0];
  Simulator sim(scenarioModel(s), s);
  const SimResult r = sim.run();
  ASSERT_TRUE(r.completed()) << r.message;
  const SimLog& log = sim.log();
  ASSERT_EQ(log.rows(), 1001);
  int changes = 0;
  for (int row = 1; row < log.rows(); ++row) {
    const bool changed = log.at(row, log.tau, 4) != log.at(row - 1, log.tau, 4);
    if (changed) {
      ++changes;
      EXPECT_EQ(row % 4, 0) << row;  // only on controller cycles
    }
  }
  EXPECT_GT(changes, 100);
}

TEST(Simulator, ExternalWrenchIsLoggedAndMovesTheRobot) {
  const std::string text = std::string(kMinimal) +
                           "disturbances:\n  - {shape: constant, frame: panda_tcp, force: [0, 0, -30], start: 0.2}\n";
  // (the run lasts 1 s: long enough to settle at K = 1500 with the arm's inertia)
  const Scenario s = load(text)[0];
  Simulator sim(scenarioModel(s), s);
  ASSERT_TRUE(sim.run().completed());
  const SimLog& log = sim.log();
  EXPECT_EQ(log.at(100, log.wrench, 2), 0.0);
  EXPECT_EQ(log.at(500, log.wrench, 2), -30.0);
  const int last = log.rows() - 1;
  // Pushed down by F = 30 N against K = 1500 N/m: F/K = 2 cm below the set point.
  EXPECT_NEAR(log.at(last, log.desired_p, 2) - log.at(last, log.pose_p, 2), 0.02, 0.001);
  EXPECT_NEAR(std::abs(log.at(last, log.error, 2)), 0.02, 0.001);
}

TEST(Plant, ArmJointSpeedsSaturateAtTheirLimits) {
  // The arm falls from upright with no torque: a fast fall, capped at qd_max.
  const Model m = loadDefaultRobot();
  PlantConfig pc;
  pc.base_drive = BaseDrive::Locked;
  Plant plant(shareModel(m), pc);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q[4] = 0.3;  // joint 2 tilted: the arm topples
  EXPECT_EQ(plant.reset(q, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  double fastest = 0;
  for (int k = 0; k < 1500; ++k) {
    ASSERT_EQ(plant.step(zero, Eigen::Vector3d::Zero(), zero), Status::Ok);
    for (int j = m.n_base; j < m.nv; ++j) {
      EXPECT_LE(std::abs(plant.qd()[j]), m.limits[j].qd_max + 1e-12);
      fastest = std::max(fastest, std::abs(plant.qd()[j]) / m.limits[j].qd_max);
    }
  }
  EXPECT_GT(plant.velocityClips(), 0);
  EXPECT_NEAR(fastest, 1.0, 1e-12);
}

TEST(DecoupleBase, PutsTheChassisComAndTheArmMountOnTheAxisOfV) {
  Model m = loadDefaultRobot();
  decoupleBase(m);
  EXPECT_EQ(m.body_inertia[Model::kChassisBody].com.head<2>().norm(), 0.0);
  EXPECT_EQ(m.joint_placement[Model::kChassisBody + 1].p.head<2>().norm(), 0.0);
  // At q = 0 only the arm's own COM offsets still couple x, y and yaw.
  Data d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  EXPECT_EQ(crba(m, d, q), Status::Ok);
  const double decoupled = std::abs(d.M(0, 2)) + std::abs(d.M(1, 2));
  const Model coupled = loadDefaultRobot();
  Data dc(coupled);
  EXPECT_EQ(crba(coupled, dc, q), Status::Ok);
  EXPECT_GT(std::abs(dc.M(0, 2)) + std::abs(dc.M(1, 2)), 10 * decoupled);  // what is left: the arm's link COMs
}

// Issue 15, item 7: whole-body mode with no posture task given must not run
// away. The thesis' whole-body motion (scenarios/thesis/whole_body.yaml: the
// tool 3 m x, 1 m y, pi/6 about z in 8 s) with no `posture:` block, on both
// robots: the defaults (docs/control.md) make it stable, on the goal, the arm
// near its start posture and below its torque limits. Before: the Panda wound
// up 9 rad and ended 2.3 cm off; the UR5e hit 150 N m and 1.7 m of error.
constexpr const char* kWholeBodyNoPosture = R"(
robot: ROBOT
duration: 14
start:
  q: START
controller:
  mode: whole
  stiffness: [1500, 1500, 1500, 100, 100, 100]
  damping_ratio: 1
  base:
    v_max: [1.0, 1.0, 1.0]
    a_max: [2.0, 2.0, 2.0]
trajectory:
  start: 0.5
  segments:
    - offset: [3, 1, 0]
      rotation: {axis: [0, 0, 1], angle: pi/6}
      law: quintic
      duration: 8
)";

void expectWholeBodyDefaultsSettle(const std::string& robot, const std::string& start, double torque_limit) {
  const std::string text = replaced(replaced(kWholeBodyNoPosture, "ROBOT", robot), "START", start);
  const auto scenarios = loadScenariosYaml(text, "no_posture.yaml", test::sourcePath("."));
  ASSERT_EQ(scenarios.size(), 1u);
  const ControllerConfig& c = scenarios[0].controller;
  EXPECT_TRUE(c.posture.enabled);
  EXPECT_TRUE(c.posture.base_follows_task);
  Simulator sim(scenarios[0]);
  const SimResult r = sim.run();
  const SimMetrics mt = computeMetrics(sim, r);
  std::printf("measured: %s with the default posture: stable %d, final error %.3g m, %.3g rad, posture deviation "
              "at most %.3g rad, torque at most %.3g N m\n",
              robot.c_str(), mt.stable, mt.final_position_error_m, mt.final_orientation_error_rad,
              mt.max_posture_deviation_rad, mt.max_abs_joint_torque_nm);
  EXPECT_TRUE(mt.stable);
  EXPECT_LT(mt.final_position_error_m, 1e-3);
  EXPECT_LT(mt.final_orientation_error_rad, 1e-2);
  EXPECT_LT(mt.max_posture_deviation_rad, 0.5);
  EXPECT_LT(mt.max_abs_joint_torque_nm, 0.8 * torque_limit);
}

TEST(WholeBodyDefaults, PandaSettlesWithoutAPostureBlock) {
  expectWholeBodyDefaultsSettle("default", "[0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]", 87.0);
}

TEST(WholeBodyDefaults, Ur5eSettlesWithoutAPostureBlock) {
  expectWholeBodyDefaultsSettle("robots/rbkairos_ur5e.yaml", "[0, 0, 0,  0, -1.57, 1.57, -1.57, -1.57, 0]", 150.0);
}

// Whole-body mode refuses a posture task that leaves a coordinate undamped,
// naming the entry, and base_follows_task: false without gains (the defaults
// follow the task: with a fixed base reference they wound the arm up by 6 rad,
// measured on this motion). The bare ControllerConfig's defaults (the C++ API
// and Python) are the scenario file's: simulated, they settle.
TEST(WholeBodyDefaults, UndampedSelfMotionIsRefusedAndTheFlagIsKept) {
  const std::string whole = replaced(replaced(kWholeBodyNoPosture, "ROBOT", "default"), "START",
                                     "[0, 0, 0,  0, 0, 0, -2.3, 0, 2.4, 0.8]");
  auto error = [&](const std::string& text) {
    try {
      const auto s = loadScenariosYaml(text, "t.yaml", test::sourcePath("."));
      (void)completeConfig(*s[0].model, s[0].controller);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string off = replaced(whole, "  damping_ratio: 1", "  damping_ratio: 1\n  posture: {enabled: false}");
  EXPECT_NE(error(off).find("posture"), std::string::npos) << error(off);
  const std::string undamped = replaced(
      whole, "  damping_ratio: 1",
      "  damping_ratio: 1\n  posture: {kp: [0,0,0, 1,1,1,1,1,1,1], kd: [1,1,1, 1,1,0,1,1,1,1]}");
  EXPECT_NE(error(undamped).find("entry 5"), std::string::npos) << error(undamped);
  const std::string fixed_base =
      replaced(whole, "  damping_ratio: 1", "  damping_ratio: 1\n  posture: {base_follows_task: false}");
  EXPECT_NE(error(fixed_base).find("base_follows_task"), std::string::npos) << error(fixed_base);
  auto s = loadScenariosYaml(whole, "t.yaml", test::sourcePath("."));
  s[0].controller.posture = PostureGains{};  // as a bare ControllerConfig has it
  const ControllerConfig c = completeConfig(*s[0].model, s[0].controller);
  EXPECT_TRUE(c.posture.base_follows_task);
  EXPECT_GT(c.posture.kd.minCoeff(), 0.0);
  Simulator sim(s[0]);
  const SimResult r = sim.run();
  const SimMetrics mt = computeMetrics(sim, r);
  std::printf("measured: the bare ControllerConfig's default posture: stable %d, final error %.3g m, posture "
              "deviation at most %.3g rad\n", mt.stable, mt.final_position_error_m, mt.max_posture_deviation_rad);
  EXPECT_TRUE(mt.stable);
  EXPECT_LT(mt.final_position_error_m, 1e-3);
}

}  // namespace
}  // namespace omniwbc
