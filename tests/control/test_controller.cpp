// The Controller class in closed loop with the simulated robot (Plant): the
// whole-body, base-only and arm-only modes, limits, the safe output and the
// real-time properties of update().
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <functional>

#include "omniwbc/control/controller.hpp"
#include "omniwbc/control/impedance_law.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/sim/plant.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

Eigen::VectorXd start(const Model& m, double phi = 0.0) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q[2] = phi;
  q.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  return q;
}

DesiredPose poseOf(const Model& m, const Eigen::VectorXd& q, int frame) {
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  DesiredPose p;
  p.p = d.oMf[frame].p;
  p.q = Eigen::Quaterniond(d.oMf[frame].R);
  return p;
}

struct Trace {
  std::vector<double> t;
  std::vector<Vec6> x;  // pose error in D
  Eigen::VectorXd q, qd;
  std::uint32_t limits = 0;
  double max_rotation_from_start = 0;
  int steps = 0;
};

/// Runs the controller on the plant for `seconds`; `force` at the task frame in S.
Trace run(const Model& m, ControllerConfig cfg, PlantConfig pc, Eigen::VectorXd q0, Eigen::VectorXd qd0,
          const std::function<DesiredPose(double)>& target, double seconds,
          const std::function<Vec3(double)>& force = [](double) { return Vec3::Zero(); }) {
  Controller ctl(shareModel(m), cfg);
  Plant plant(shareModel(m), pc);
  EXPECT_EQ(plant.reset(q0, qd0), Status::Ok);
  ctl.reset(q0, qd0);
  Trace tr;
  Eigen::VectorXd tau_ext = Eigen::VectorXd::Zero(m.nv);
  const Frame& f = m.frames[ctl.config().frame];
  const Eigen::Quaterniond q_start = poseOf(m, q0, ctl.config().frame).q;
  for (double t = 0; t < seconds; t += pc.dt) {
    const Status s = ctl.update(plant.q(), plant.qd(), target(t));
    EXPECT_EQ(s, Status::Ok) << "t = " << t;
    if (s != Status::Ok) break;
    const ControllerOutput& out = ctl.output();
    tr.limits |= out.limits;
    tr.t.push_back(t);
    tr.x.push_back(out.error.x);
    const SE3& X = ctl.data().oMf[ctl.config().frame];
    tr.max_rotation_from_start = std::max(tr.max_rotation_from_start, Eigen::Quaterniond(X.R).angularDistance(q_start));
    Vec6 w = Vec6::Zero();
    w.head<3>() = force(t);
    Data& d = plant.data();
    EXPECT_EQ(forwardKinematics(m, d, plant.q()), Status::Ok);
    EXPECT_EQ(wrenchTorques(m, d, f.body, f.placement.p, w, tau_ext), Status::Ok);
    const Status ps = plant.step(out.tau, out.base_velocity, tau_ext);
    EXPECT_EQ(ps, Status::Ok) << "t = " << t;
    if (ps != Status::Ok) break;
    ++tr.steps;
  }
  tr.q = plant.q();
  tr.qd = plant.qd();
  return tr;
}

ControllerConfig wholeBody(const Model& m) {
  ControllerConfig c;
  c.mode = Bodies::Whole;
  c.impedance.K.diagonal() << 1500, 1500, 1500, 100, 100, 100;
  c.posture.kp = Eigen::VectorXd::Zero(m.nv);
  c.posture.kd = Eigen::VectorXd::Zero(m.nv);
  c.posture.kd.head(3) << 10, 10, 100;        // thesis 5.2.2 K_v (base)
  c.posture.kp.tail(7) << 50, 50, 50, 50, 10, 10, 10;
  c.posture.kd.tail(7).setConstant(10);
  return c;
}

TEST(Controller, WholeBodyFreeMotionConvergesWithTheVelocityControlledBase) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m);
  const DesiredPose from = poseOf(m, q0, m.tool_frame);
  PoseTrajectorySpec spec;
  spec.p0 = from.p;
  spec.q0 = from.q;
  spec.p1 = from.p + Vec3(0.4, 0.2, 0.0);
  spec.q1 = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vec3::UnitZ())) * from.q;
  const PoseTrajectory path(spec);
  const Trace tr = run(m, wholeBody(m), PlantConfig{}, q0, Eigen::VectorXd::Zero(m.nv),
                       [&](double t) { return path.at(t); }, path.duration() + 4.0);
  ASSERT_EQ(tr.steps, static_cast<int>(std::ceil((path.duration() + 4.0) / 1e-3)));
  EXPECT_LT(tr.x.back().head<3>().norm(), 1e-4);
  EXPECT_LT(tr.x.back().tail<3>().norm(), 1e-3);
  double worst = 0;
  for (const Vec6& x : tr.x) worst = std::max(worst, x.head<3>().norm());
  EXPECT_LT(worst, 0.02);                          // tracking along the way
  EXPECT_GT(std::hypot(tr.q[0], tr.q[1]), 0.05);  // the base took part
}

/// A base with no couplings (thesis 5.2.1, footnote 2): chassis COM on the z
/// axis of V, a symmetric inertia and no arm, so M_v is diagonal.
Model decoupledBase() {
  std::string yaml = test::readFile(test::sourcePath("robots/rbkairos_panda.yaml"));
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) yaml.replace(at, from.size(), to);
  };
  replace("com: [-0.0285857, 0.0088398, 0.0361638]", "com: [0, 0, 0.0361638]");
  replace("mount: {xyz: [-0.2731, 0, 0.34362]", "mount: {xyz: [0, 0, 0.34362]");
  return loadRobotYaml(yaml, "decoupled");
}

struct StepResponse {
  double overshoot = 0;  // largest excursion past the target, as a share of the step
  int zero_crossings = 0;
  double final_error = 0;
};

StepResponse baseStep(double xi, BaseDrive drive) {
  const Model m = decoupledBase();
  ControllerConfig c;
  c.mode = Bodies::Base;
  c.impedance.K = Mat6::Identity() * 5000;  // thesis 5.2.1
  c.impedance.xi = Vec6::Constant(xi);
  c.posture.kp = Eigen::VectorXd::Constant(m.nv, 200);
  c.posture.kd = Eigen::VectorXd::Constant(m.nv, 20);
  PlantConfig pc;
  pc.base_drive = drive;
  pc.base_time_constant = 0.005;
  const Eigen::VectorXd q0 = start(m, M_PI / 2);
  DesiredPose goal = poseOf(m, q0, m.vehicle_frame);
  const double step = 0.2;
  goal.p.x() += step;
  const Trace tr = run(m, c, pc, q0, Eigen::VectorXd::Zero(m.nv), [&](double) { return goal; }, 4.0);
  StepResponse r;
  // The step is along S x = D -y (the base starts at phi = pi/2, thesis Fig. 5.6): x-tilde_y from +step to 0.
  double prev = 0;
  for (const Vec6& x : tr.x) {
    const double e = x[1] / step;  // 1 at the start, 0 at the target
    r.overshoot = std::max(r.overshoot, -e);
    if (prev != 0 && (e > 0) != (prev > 0) && std::abs(e) > 1e-3) ++r.zero_crossings;
    if (std::abs(e) > 1e-3) prev = e;
  }
  r.final_error = tr.x.back().head<3>().norm();
  return r;
}

TEST(Controller, BaseOnlyCriticallyDampedHasNoOvershoot) {
  for (const BaseDrive drive : {BaseDrive::Torque, BaseDrive::Velocity}) {
    const StepResponse r = baseStep(1.0, drive);
    EXPECT_LT(r.overshoot, 5e-3) << static_cast<int>(drive);
    EXPECT_EQ(r.zero_crossings, 0);
    EXPECT_LT(r.final_error, 1e-3);
  }
}

TEST(Controller, BaseOnlyLowDampingOscillates) {
  const StepResponse r = baseStep(0.2, BaseDrive::Torque);
  // A second-order system with xi = 0.2 overshoots by exp(-pi xi / sqrt(1 - xi^2)) = 0.527.
  EXPECT_NEAR(r.overshoot, 0.527, 0.03);
  EXPECT_GE(r.zero_crossings, 3);
}

// Arm mode, base held: a constant force at the tool deflects it by K^-1 F (eq. 3.10 at rest).
TEST(Controller, ConstantForceGivesTheDeflectionFOverK) {
  const Model m = loadDefaultRobot();
  ControllerConfig c = wholeBody(m);
  c.mode = Bodies::Arm;
  PlantConfig pc;
  pc.base_drive = BaseDrive::Locked;
  const Eigen::VectorXd q0 = start(m);
  const DesiredPose goal = poseOf(m, q0, m.tool_frame);
  const Vec3 F(0, 15, -10);
  const Trace tr = run(m, c, pc, q0, Eigen::VectorXd::Zero(m.nv), [&](double) { return goal; }, 5.0,
                       [&](double t) { return F * std::min(1.0, t); });
  const Vec3 expected = goal.q.toRotationMatrix().transpose() * F / 1500.0;  // in D
  EXPECT_LT((tr.x.back().head<3>() - expected).norm(), 0.01 * expected.norm());
}

// Whole body on an ideal torque-controlled base without torque limits (the
// thesis' Simulink setting, Fig. 5.12): the same. (100 N at the tool needs more
// than the Panda's 12 Nm wrist torque in this posture; with the limits on, the
// law saturates: docs/control.md.)
TEST(Controller, WholeBodyDeflectionFOverKOnATorqueBase) {
  const Model m = loadDefaultRobot();
  PlantConfig pc;
  pc.base_drive = BaseDrive::Torque;
  pc.torque_limits = false;
  ControllerConfig c = wholeBody(m);
  c.limit_torque = c.limit_torque_rate = false;
  const Eigen::VectorXd q0 = start(m);
  const DesiredPose goal = poseOf(m, q0, m.tool_frame);
  const Vec3 F(0, 100, 0);  // thesis Fig. 5.12
  const Trace tr = run(m, c, pc, q0, Eigen::VectorXd::Zero(m.nv), [&](double) { return goal; }, 6.0,
                       [&](double t) { return F * std::min(1.0, t); });
  const Vec3 expected = goal.q.toRotationMatrix().transpose() * F / 1500.0;
  EXPECT_LT((tr.x.back().head<3>() - expected).norm(), 0.01 * expected.norm());
}

// Thesis 5.2.1: without the secondary task the arm's self-motion goes on after
// the tool has settled; with it the posture settles.
TEST(Controller, SelfMotionDriftsWithoutThePostureTaskAndSettlesWithIt) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m);
  const DesiredPose goal = poseOf(m, q0, m.tool_frame);
  // Start with a velocity in the dynamically consistent null space of the tool task.
  Data d(m);
  TaskSpace ts(m, Bodies::Arm);
  EXPECT_EQ(computeAllTerms(m, d, q0, Eigen::VectorXd::Zero(m.nv), m.tool_frame), Status::Ok);
  EXPECT_EQ(computeTaskSpace(m, d, m.tool_frame, ts, {0.0, 1e-3, false}), Status::Ok);
  Eigen::VectorXd qd0 = Eigen::VectorXd::Zero(m.nv);
  Eigen::VectorXd v(7);
  v << 0.3, -0.2, 0.4, 0.1, -0.3, 0.2, 0.1;
  qd0.tail(7) = (Eigen::MatrixXd::Identity(7, 7) - ts.Jbar * ts.J) * v;  // J qd0 = 0
  ControllerConfig c = wholeBody(m);
  c.mode = Bodies::Arm;
  PlantConfig pc;
  pc.base_drive = BaseDrive::Locked;
  c.posture.enabled = false;
  const Trace drift = run(m, c, pc, q0, qd0, [&](double) { return goal; }, 6.0);
  c.posture.enabled = true;
  const Trace settle = run(m, c, pc, q0, qd0, [&](double) { return goal; }, 6.0);
  EXPECT_LT(drift.x.back().head<3>().norm(), 5e-3);  // the tool holds in both cases
  EXPECT_LT(settle.x.back().head<3>().norm(), 5e-3);
  EXPECT_GT(drift.qd.tail(7).norm(), 0.05);
  EXPECT_LT(settle.qd.tail(7).norm(), 1e-3);
  EXPECT_LT((settle.q - q0).tail(7).norm(), 0.05);
}

TEST(Controller, NullSpaceTorqueMakesNoTaskForce) {
  const Model m = loadDefaultRobot();
  Data d(m);
  TaskSpace ts(m, Bodies::Whole);
  std::mt19937 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
    EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
    EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
    ASSERT_EQ(computeTaskSpace(m, d, m.tool_frame, ts), Status::Ok);
    Eigen::VectorXd work(m.nv), tau_n(m.nv);
    const Eigen::VectorXd kp = Eigen::VectorXd::Constant(m.nv, 80), kd = Eigen::VectorXd::Constant(m.nv, 30);
    ASSERT_EQ(nullspaceTorque(m, d, ts, q, qd, Eigen::VectorXd::Zero(m.nv), kp, kd, work, tau_n), Status::Ok);
    EXPECT_LT((ts.Jbar.transpose() * tau_n).norm(), 1e-9 * std::max(1.0, tau_n.norm()));
  }
}

// The target is the start rotated by 0.6 rad, written as the antipodal quaternion:
// the tool turns by 0.6 rad, not 2 pi - 0.6.
TEST(Controller, AntipodalTargetQuaternionTakesTheShortWay) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m);
  DesiredPose goal = poseOf(m, q0, m.tool_frame);
  goal.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Vec3::UnitX())) * goal.q;
  if (goal.q.w() > 0) goal.q.coeffs() = -goal.q.coeffs();
  ControllerConfig c = wholeBody(m);
  c.mode = Bodies::Arm;
  PlantConfig pc;
  pc.base_drive = BaseDrive::Locked;
  const Trace tr = run(m, c, pc, q0, Eigen::VectorXd::Zero(m.nv), [&](double) { return goal; }, 4.0);
  EXPECT_LT(tr.x.back().tail<3>().norm(), 1e-2);
  EXPECT_LT(tr.max_rotation_from_start, 0.6 + 0.05);
}

TEST(Controller, LimitClippingIsReported) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m);
  DesiredPose goal = poseOf(m, q0, m.tool_frame);
  goal.p += Vec3(0.5, 0.0, 0.0);  // a far step on a stiff spring
  ControllerConfig c = wholeBody(m);
  c.impedance.K = Mat6::Identity() * 5000;
  c.base_limits.v_max = Eigen::Vector3d(0.2, 0.2, 0.3);
  c.base_limits.a_max = Eigen::Vector3d(0.5, 0.5, 1.0);
  Controller ctl(shareModel(m), c);
  ctl.reset(q0, Eigen::VectorXd::Zero(m.nv));
  Plant plant(shareModel(m));
  EXPECT_EQ(plant.reset(q0, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  std::uint32_t seen = 0;
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(m.nv), zero = Eigen::VectorXd::Zero(m.nv);
  bool first = true;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_EQ(ctl.update(plant.q(), plant.qd(), goal), Status::Ok);
    const ControllerOutput& out = ctl.output();
    seen |= out.limits;
    for (int j = 3; j < m.nv; ++j) {
      EXPECT_LE(std::abs(out.tau[j]), m.limits[j].tau_max + 1e-12);
      if (!first) EXPECT_LE(std::abs(out.tau[j] - prev[j]), m.limits[j].taud_max * 1e-3 + 1e-9);
    }
    const Eigen::Vector3d tw = out.base_twist;
    EXPECT_LE(std::abs(tw[0]), 0.2 + 1e-12);
    EXPECT_LE(std::abs(tw[1]), 0.2 + 1e-12);
    prev = out.tau;
    first = false;
    EXPECT_EQ(plant.step(out.tau, out.base_velocity, zero), Status::Ok);
  }
  EXPECT_TRUE(seen & kTorqueRateClipped);
  EXPECT_TRUE(seen & kBaseVelocityClipped);
  EXPECT_TRUE(seen & kBaseAccelerationClipped);
}

TEST(Controller, TorqueLimitIsReported) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m);
  DesiredPose goal = poseOf(m, q0, m.tool_frame);
  goal.p += Vec3(0.0, 0.0, 0.3);
  ControllerConfig c = wholeBody(m);
  c.mode = Bodies::Arm;
  c.limit_torque_rate = false;
  c.impedance.K = Mat6::Identity() * 5000;
  Controller ctl(shareModel(m), c);
  ASSERT_EQ(ctl.update(q0, Eigen::VectorXd::Zero(m.nv), goal), Status::Ok);
  EXPECT_TRUE(ctl.output().limits & kTorqueClipped);
  for (int j = 3; j < m.nv; ++j) EXPECT_LE(std::abs(ctl.output().tau[j]), m.limits[j].tau_max);
}

TEST(Controller, BadInputGivesTheSafeOutputAndAStatus) {
  const Model m = loadDefaultRobot();
  ControllerConfig c = wholeBody(m);
  c.limit_torque_rate = false;
  Controller ctl(shareModel(m), c);
  const Eigen::VectorXd q0 = start(m), zero = Eigen::VectorXd::Zero(m.nv);
  DesiredPose goal = poseOf(m, q0, m.tool_frame);
  goal.p.x() += 0.3;
  ASSERT_EQ(ctl.update(q0, zero, goal), Status::Ok);
  Data d(m);
  EXPECT_EQ(gravityTorques(m, d, q0), Status::Ok);
  auto expectSafe = [&](Status expected) {
    const ControllerOutput& out = ctl.output();
    EXPECT_EQ(out.status, expected);
    EXPECT_TRUE(out.safe_output);
    EXPECT_TRUE(out.tau.allFinite());
    EXPECT_LT((out.tau.tail(7) - d.gravity.tail(7)).norm(), 1e-9);
    EXPECT_TRUE(out.tau.head(3).isZero(0.0));
    EXPECT_TRUE(out.base_velocity.isZero(0.0));
    EXPECT_TRUE(out.wheel_speeds.isZero(0.0));
  };
  Eigen::VectorXd bad = q0;
  bad[5] = NAN;
  EXPECT_EQ(ctl.update(bad, zero, goal), Status::NonFinite);
  expectSafe(Status::NonFinite);
  Eigen::VectorXd inf = zero;
  inf[0] = INFINITY;
  EXPECT_EQ(ctl.update(q0, inf, goal), Status::NonFinite);
  expectSafe(Status::NonFinite);
  EXPECT_EQ(ctl.update(q0.head(5), zero, goal), Status::InvalidSize);
  expectSafe(Status::InvalidSize);
  DesiredPose nonunit = goal;
  nonunit.q.coeffs() *= 1.5;
  EXPECT_EQ(ctl.update(q0, zero, nonunit), Status::NotUnitQuaternion);
  expectSafe(Status::NotUnitQuaternion);
  nonunit.q.coeffs() << NAN, 0, 0, 1;
  EXPECT_EQ(ctl.update(q0, zero, nonunit), Status::NonFinite);
  expectSafe(Status::NonFinite);
  // Finite but absurd (fuzz_controller found q = 1e308 accepted with NaN arm commands).
  bad = q0;
  bad[4] = 1e308;
  EXPECT_EQ(ctl.update(bad, zero, goal), Status::OutOfRange);
  expectSafe(Status::OutOfRange);
  EXPECT_STREQ(ctl.output().fault, "input q");
  EXPECT_EQ(ctl.output().fault_index, 4);
  Eigen::VectorXd fast = zero;
  fast[9] = -1e155;
  EXPECT_EQ(ctl.update(q0, fast, goal), Status::OutOfRange);
  expectSafe(Status::OutOfRange);
  DesiredPose far = goal;
  far.p.x() = 1e9;
  EXPECT_EQ(ctl.update(q0, zero, far), Status::OutOfRange);
  expectSafe(Status::OutOfRange);
  EXPECT_STREQ(ctl.output().fault, "set point position");
  far = goal;
  far.v.y() = 1e5;
  EXPECT_EQ(ctl.update(q0, zero, far), Status::OutOfRange);
  expectSafe(Status::OutOfRange);
  // And it recovers on the next good cycle.
  EXPECT_EQ(ctl.update(q0, zero, goal), Status::Ok);
  EXPECT_FALSE(ctl.output().safe_output);
}

TEST(Controller, BadConfigurationIsRejectedWithTheField) {
  const Model m = loadDefaultRobot();
  ControllerConfig c = wholeBody(m);
  c.impedance.K(0, 0) = -1;
  try {
    Controller ctl(shareModel(m), c);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "controller.impedance.K");
  }
  c = wholeBody(m);
  c.posture.kp = Eigen::VectorXd::Zero(4);
  EXPECT_THROW({ Controller ctl(shareModel(m), c); }, Error);
  c = wholeBody(m);
  c.frame = 999;
  EXPECT_THROW({ Controller ctl(shareModel(m), c); }, Error);
}

// Inertia shaping (eq. 2.61): at rest on target, the task acceleration under a
// measured external wrench is Lambda_d^-1 F_ext.
TEST(Controller, InertiaShapingGivesTheDesiredTaskInertia) {
  const Model m = loadDefaultRobot();
  ControllerConfig c = wholeBody(m);
  c.limit_torque = c.limit_torque_rate = false;
  c.shaping.enabled = true;
  c.shaping.Lambda_d = Vec6(5, 5, 5, 0.5, 0.5, 0.5).asDiagonal();
  Controller ctl(shareModel(m), c);
  const Eigen::VectorXd q0 = start(m), zero = Eigen::VectorXd::Zero(m.nv);
  const DesiredPose goal = poseOf(m, q0, m.tool_frame);
  Vec6 F;
  F << 10, -5, 8, 0.5, 0.2, -0.3;
  ASSERT_EQ(ctl.update(q0, zero, goal, &F), Status::Ok);
  Data d(m);
  Eigen::VectorXd tau_ext(m.nv);
  EXPECT_EQ(forwardKinematics(m, d, q0), Status::Ok);
  const Frame& f = m.frames[m.tool_frame];
  EXPECT_EQ(wrenchTorques(m, d, f.body, f.placement.p, F, tau_ext), Status::Ok);
  EXPECT_EQ(forwardDynamics(m, d, q0, zero, ctl.output().tau, tau_ext), Status::Ok);  // torque base: tau_v acts
  EXPECT_EQ(computeAllTerms(m, d, q0, zero, m.tool_frame), Status::Ok);
  const Vec6 acc_S = d.J * d.qdd;  // J-dot qd = 0 at rest
  const Mat3 R = goal.q.toRotationMatrix();
  Vec6 acc_D, F_D;
  acc_D << R.transpose() * acc_S.head<3>(), R.transpose() * acc_S.tail<3>();
  F_D << R.transpose() * F.head<3>(), R.transpose() * F.tail<3>();
  const Vec6 expected = c.shaping.Lambda_d.inverse() * F_D;
  EXPECT_LT((acc_D - expected).norm(), 1e-6 * expected.norm()) << acc_D.transpose() << "\n" << expected.transpose();
  EXPECT_EQ(ctl.update(q0, zero, goal, nullptr), Status::NotAvailable);  // shaping needs the wrench
}

// The watchdog's hold when only the odometry is stale (the arm's state is
// fresh): the arm, moving at 0.5 rad/s per joint when the hold starts, comes
// to rest against gravity; the gravity-only hold (stale joint states) lets it
// coast. Allocation-free, finite, named.
TEST(Controller, HoldWithAFreshArmStateDampsItsMotion) {
  auto model = shareModel(loadDefaultRobot());
  const Model& m = *model;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nv), qd0 = Eigen::VectorXd::Zero(m.nv);
  q0.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  qd0.tail(7).setConstant(0.5);
  auto speedAfter = [&](bool damped, std::size_t& allocations) {
    Controller c(model, ControllerConfig{});
    PlantConfig pc;
    pc.base_drive = BaseDrive::Locked;
    Plant plant(model, pc);
    EXPECT_EQ(plant.reset(q0, qd0), Status::Ok);
    DesiredPose hold;
    EXPECT_EQ(c.update(plant.q(), plant.qd(), hold), Status::Ok);  // one valid cycle: q_valid
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
    allocations = 0;
    for (int k = 0; k < 1500; ++k) {
      test::AllocationScope scope;
      if (damped)
        c.holdSafe("stale odometry", plant.q(), plant.qd());
      else
        c.holdSafe("stale joint states");
      allocations += scope.count();
      EXPECT_TRUE(c.output().tau.allFinite());
      EXPECT_TRUE(c.output().safe_output);
      EXPECT_EQ(c.output().base_twist, Eigen::Vector3d::Zero());
      if (plant.step(c.output().tau, Eigen::Vector3d::Zero(), zero) != Status::Ok) break;
    }
    EXPECT_STREQ(c.output().fault, damped ? "stale odometry" : "stale joint states");
    return plant.qd().tail(7).norm();
  };
  std::size_t a_damped = 0, a_plain = 0;
  const double damped = speedAfter(true, a_damped), plain = speedAfter(false, a_plain);
  RecordProperty("arm_speed_damped", std::to_string(damped));
  RecordProperty("arm_speed_gravity_only", std::to_string(plain));
  EXPECT_LT(damped, 0.01) << "gravity only: " << plain;  // from 1.32 rad/s
  EXPECT_GT(plain, 0.1);
  EXPECT_EQ(a_damped, 0u);
  EXPECT_EQ(a_plain, 0u);
  // Bad input: the gravity-only hold, never a NaN.
  Controller c(model, ControllerConfig{});
  Eigen::VectorXd bad = q0;
  bad[5] = std::nan("");
  c.holdSafe("stale odometry", bad, qd0);
  EXPECT_TRUE(c.output().tau.allFinite());
  c.holdSafe("stale odometry", q0.head(3), qd0);
  EXPECT_TRUE(c.output().tau.allFinite());
}

// The counter the allocation tests rely on sees Eigen's heap, which goes
// through malloc, not operator new (tests/support/alloc_counter.cpp).
TEST(AllocationCounter, SeesEigenAndOperatorNew) {
  test::AllocationScope eigen;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(257, 0.0, 1.0);
  volatile double sum = v.sum();
  (void)sum;
  EXPECT_GE(eigen.count(), 1u);
  test::AllocationScope vector;
  std::vector<int> w(100, 1);
  volatile int first = w[3];
  (void)first;
  EXPECT_GE(vector.count(), 1u);
}

TEST(Controller, UpdateIsAllocationFreeInEveryMode) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m), qd = Eigen::VectorXd::Constant(m.nv, 0.05);
  for (const Bodies mode : {Bodies::Whole, Bodies::Arm, Bodies::Base}) {
    ControllerConfig c = wholeBody(m);
    c.mode = mode;
    c.arm_interface = mode == Bodies::Base ? ArmInterface::Torque : ArmInterface::Velocity;
    Controller ctl(shareModel(m), c);
    DesiredPose goal = poseOf(m, q0, ctl.config().frame);
    goal.p.x() += 0.1;
    EXPECT_EQ(ctl.update(q0, qd, goal), Status::Ok);
    Eigen::VectorXd bad = q0;
    bad[4] = NAN;
    test::AllocationScope scope;
    int refused = 0;
    for (int k = 0; k < 200; ++k) refused += ctl.update(k == 100 ? bad : q0, qd, goal) != Status::Ok;
    EXPECT_EQ(scope.count(), 0u) << static_cast<int>(mode);
    EXPECT_EQ(refused, 1) << "only the NaN state gives the safe output";
    EXPECT_TRUE(ctl.output().tau.allFinite());
  }
  ControllerConfig c = wholeBody(m);
  c.posture.base_follows_task = true;
  Controller ctl(shareModel(m), c);
  const DesiredPose goal = poseOf(m, q0, ctl.config().frame);
  EXPECT_EQ(ctl.update(q0, qd, goal), Status::Ok);
  test::AllocationScope scope;
  int refused = 0;
  for (int k = 0; k < 200; ++k) refused += ctl.update(q0, qd, goal) != Status::Ok;
  EXPECT_EQ(scope.count(), 0u) << "base_follows_task";
  EXPECT_EQ(refused, 0);
}

TEST(Controller, BaseFollowsTaskReferenceIsTheBasePoseThatPutsTheToolOnTheSetPoint) {
  // With the robot at rest exactly where the arm posture puts the tool on the
  // set point, the posture task has nothing to do; shifting and turning the set
  // point moves the base reference by the same planar motion, and the null-space
  // torque then pulls the base that way.
  const Model m = loadDefaultRobot();
  ControllerConfig c = wholeBody(m);
  c.posture.base_follows_task = true;
  c.posture.kp.head(3).setConstant(16);
  c.feed_forward = false;
  Eigen::VectorXd q0 = start(m, 0.4);
  q0[0] = 0.3;
  q0[1] = -0.2;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  Controller ctl(shareModel(m), c);
  const DesiredPose here = poseOf(m, q0, ctl.config().frame);
  ASSERT_EQ(ctl.update(q0, zero, here), Status::Ok);
  Data d(m);
  EXPECT_EQ(gravityTorques(m, d, q0), Status::Ok);
  EXPECT_LT((ctl.output().tau - d.gravity).norm(), 1e-6);
  // Set point 0.2 m further along x of S: the base is pulled along +x.
  DesiredPose ahead = here;
  ahead.p.x() += 0.2;
  Controller ctl2(shareModel(m), c);
  ASSERT_EQ(ctl2.update(q0, zero, ahead), Status::Ok);
  EXPECT_GT(ctl2.output().tau[0], 0.0);
  EXPECT_THROW(
      [&] {
        ControllerConfig arm = c;
        arm.mode = Bodies::Arm;
        Controller bad(shareModel(m), arm);
      }(),
      Error);
}


// The stop reaction's back-off on a base contact (Controller::backOffBase, with
// the brake): the base goes its displacement in S from where it is, rest to
// rest, never faster than the back-off speed nor accelerating beyond a_max,
// while the arm holds the tool; then it rests. Allocation-free. A non-finite
// displacement leaves the brake alone.
TEST(Controller, BaseBackOffGoesItsDistanceRestToRestWithinItsSpeedAndAcceleration) {
  const Model m = loadDefaultRobot();
  const Eigen::VectorXd q0 = start(m);
  const DesiredPose hold = poseOf(m, q0, m.tool_frame);
  ControllerConfig c = wholeBody(m);
  c.base_limits.a_max = Eigen::Vector3d(0.5, 0.5, 1.0);
  Controller ctl(shareModel(m), c);
  ctl.reset(q0, Eigen::VectorXd::Zero(m.nv));
  Plant plant(shareModel(m));
  ASSERT_EQ(plant.reset(q0, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  ctl.setBaseBrake(true);
  ctl.backOffBase(Eigen::Vector2d(std::nan(""), 0), 0.1);
  EXPECT_FALSE(ctl.backingOff());
  const Eigen::Vector2d d(-0.06, 0.08);  // 0.1 m
  ctl.backOffBase(d, 0.1);
  EXPECT_TRUE(ctl.backingOff());
  std::size_t allocations = 0;
  double v_max = 0, a_max = 0;
  Eigen::Vector2d v_prev = Eigen::Vector2d::Zero();
  for (int k = 0; k < 4000; ++k) {
    test::AllocationScope scope;
    ASSERT_EQ(ctl.update(plant.q(), plant.qd(), hold), Status::Ok);
    allocations += scope.count();
    const Eigen::Vector2d v = ctl.output().base_velocity.head<2>();
    v_max = std::max(v_max, v.norm());
    a_max = std::max(a_max, (v - v_prev).norm() / 1e-3);
    v_prev = v;
    ASSERT_EQ(plant.step(ctl.output().tau, ctl.output().base_velocity, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_LT((plant.q().head<2>() - q0.head<2>() - d).norm(), 5e-3) << plant.q().head<2>().transpose();
  EXPECT_LE(v_max, 0.1 + 1e-9);
  EXPECT_GT(v_max, 0.09);  // it did run at its speed (0.1 m at 0.1 m/s, 0.5 m/s^2)
  EXPECT_LE(a_max, 0.5 * std::sqrt(2.0) + 1e-6);  // each axis within a_max
  EXPECT_LT(ctl.output().base_velocity.norm(), 1e-6);  // at rest at the end
  EXPECT_LT(plant.qd().head<3>().norm(), 1e-3);
  EXPECT_FALSE(ctl.backingOff());  // there: done by itself, the brake holds
  ctl.backOffBase(d, 0.1);
  ctl.setBaseBrake(false);
  EXPECT_FALSE(ctl.backingOff());
}

}  // namespace
}  // namespace omniwbc
