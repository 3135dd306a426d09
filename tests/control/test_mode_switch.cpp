// Switching base | arm | whole at run time (ModeSwitchingController) in closed
// loop with the plant under a constant push on the tool: the commands a robot
// receives (arm torques, base twist) change no faster across a switch than the
// torque-rate and base-acceleration limits allow, while an instant switch to a
// freshly reset controller jumps; after the blend the output is the new mode's.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "omniwbc/control/mode_switch.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/sim/plant.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

Eigen::VectorXd ready(const Model& m) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv);
  q.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  return q;
}

DesiredPose holdAt(const Model& m, const Eigen::VectorXd& q, int frame) {
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
  DesiredPose p;
  p.p = d.oMf[static_cast<std::size_t>(frame)].p;
  p.q = Eigen::Quaterniond(d.oMf[static_cast<std::size_t>(frame)].R);
  return p;
}

struct Trace {
  double max_dtau = 0, max_dtwist = 0;  // largest change of a command between two cycles
  int failures = 0, switches_refused = 0, mismatches_after_blend = 0;
  std::size_t allocations = 0;
};

constexpr double kDt = 1e-3, kBaseAccel = 2.0;  // m/s^2, rad/s^2
const Bodies kSequence[] = {Bodies::Arm, Bodies::Base, Bodies::Whole, Bodies::Arm, Bodies::Whole};

/// 6 s under a 20 N push along y at the tool; a switch every second. With
/// `blend`, one ModeSwitchingController; without, an instant switch between
/// three controllers, each reset from the measured state when it takes over.
Trace run(bool blend) {
  auto model = shareModel(loadDefaultRobot());
  const Model& m = *model;
  ControllerConfig cfg;
  cfg.dt = kDt;
  cfg.base_limits.a_max = Eigen::Vector3d::Constant(kBaseAccel);
  Plant plant(model);
  Eigen::VectorXd q0 = ready(m);
  EXPECT_EQ(plant.reset(q0, Eigen::VectorXd::Zero(m.nv)), Status::Ok);
  ModeSwitchingController switcher(model, cfg, 0.5);
  std::unique_ptr<Controller> naive[3];
  for (Bodies b : {Bodies::Base, Bodies::Arm, Bodies::Whole}) {
    ControllerConfig c = cfg;
    c.mode = b;
    c.frame = -1;
    naive[static_cast<int>(b)] = std::make_unique<Controller>(model, c);
  }
  Bodies mode = Bodies::Whole;
  DesiredPose desired = holdAt(m, q0, switcher.frame());
  Data d(m);
  Eigen::VectorXd tau_ext = Eigen::VectorXd::Zero(m.nv), tau_prev = Eigen::VectorXd::Zero(m.nv);
  Eigen::Vector3d twist_prev = Eigen::Vector3d::Zero();
  Vec6 push = Vec6::Zero();
  push[1] = 20.0;
  Trace tr;
  const Frame& tool = m.frames[static_cast<std::size_t>(m.tool_frame)];
  for (int k = 0; k < 6000; ++k) {
    const Eigen::VectorXd& q = plant.q();
    const Eigen::VectorXd& qd = plant.qd();
    if (k > 0 && k % 1000 == 0) {
      const Bodies next = kSequence[k / 1000 - 1];
      const int frame = next == Bodies::Base ? m.vehicle_frame : m.tool_frame;
      desired = holdAt(m, q, frame);  // the caller holds the new frame where it is
      if (blend) {
        if (switcher.requestMode(next, q, qd) != Status::Ok) ++tr.switches_refused;
      } else {
        naive[static_cast<int>(next)]->reset(q, qd);
      }
      mode = next;
    }
    const ControllerOutput* out = nullptr;
    {
      test::AllocationScope scope;
      if (blend) {
        if (switcher.update(q, qd, desired) != Status::Ok) ++tr.failures;
        out = &switcher.output();
      } else {
        Controller& c = *naive[static_cast<int>(mode)];
        if (c.update(q, qd, desired) != Status::Ok) ++tr.failures;
        out = &c.output();
      }
      tr.allocations += scope.count();
    }
    if (blend && !switcher.blending()) {
      const ControllerOutput& a = switcher.active().output();
      if (a.tau != out->tau || a.base_twist != out->base_twist) ++tr.mismatches_after_blend;
    }
    if (k > 0) {
      tr.max_dtau = std::max(tr.max_dtau, (out->tau - tau_prev).tail(m.armDofs()).cwiseAbs().maxCoeff());
      tr.max_dtwist = std::max(tr.max_dtwist, (out->base_twist - twist_prev).cwiseAbs().maxCoeff());
    }
    tau_prev = out->tau;
    twist_prev = out->base_twist;
    EXPECT_EQ(forwardKinematics(m, d, q), Status::Ok);
    EXPECT_EQ(wrenchTorques(m, d, tool.body, tool.placement.p, push, tau_ext), Status::Ok);
    if (plant.step(out->tau, out->base_velocity, tau_ext) != Status::Ok) {
      ++tr.failures;
      break;
    }
  }
  return tr;
}

TEST(ModeSwitch, CommandsStayContinuousAcrossEverySwitchUnderAPush) {
  const Trace blended = run(true), instant = run(false);
  // The Panda's torque-rate limit is 1000 N m/s: 1 N m per 1 ms cycle. The
  // blend adds at most 1.5 / 0.5 s times the gap between the two laws per second.
  const double tau_step = 1000.0 * kDt;
  RecordProperty("blend_dtau", std::to_string(blended.max_dtau));
  RecordProperty("instant_dtau", std::to_string(instant.max_dtau));
  RecordProperty("blend_dtwist", std::to_string(blended.max_dtwist));
  RecordProperty("instant_dtwist", std::to_string(instant.max_dtwist));
  EXPECT_EQ(blended.failures, 0);
  EXPECT_EQ(blended.switches_refused, 0);
  EXPECT_EQ(blended.mismatches_after_blend, 0);
  EXPECT_EQ(blended.allocations, 0u);
  // The blend's own share: d(a)/cycle <= 1.5 / 500 times the gap between the two
  // laws, which is at most what the instant switch jumps by.
  const double blend_share = 1.5 / 500.0;
  EXPECT_LE(blended.max_dtau, tau_step + blend_share * instant.max_dtau) << "instant switch: " << instant.max_dtau;
  // The base admittance limits the acceleration (BaseCommandLimits::a_max).
  const double twist_step = kBaseAccel * kDt;
  EXPECT_LE(blended.max_dtwist, twist_step + blend_share * instant.max_dtwist)
      << "instant switch: " << instant.max_dtwist;
  // The test can fail: switching at once jumps in torque or in the base command.
  EXPECT_GT(std::max(instant.max_dtau / tau_step, instant.max_dtwist / twist_step), 3.0)
      << "instant: dtau " << instant.max_dtau << ", dtwist " << instant.max_dtwist;
}

TEST(ModeSwitch, RefusesBadRequestsAndNamesTheMode) {
  auto model = shareModel(loadDefaultRobot());
  const Model& m = *model;
  ModeSwitchingController s(model, ControllerConfig{}, 0.2);
  const Eigen::VectorXd q = ready(m), qd = Eigen::VectorXd::Zero(m.nv);
  EXPECT_EQ(s.mode(), Bodies::Whole);
  EXPECT_EQ(s.frame(), m.tool_frame);
  EXPECT_EQ(s.requestMode(Bodies::Whole, q, qd), Status::Ok);  // the same mode: nothing to do
  EXPECT_FALSE(s.blending());
  Eigen::VectorXd bad = q;
  bad[4] = std::nan("");
  EXPECT_EQ(s.requestMode(Bodies::Base, bad, qd), Status::NonFinite);
  EXPECT_EQ(s.requestMode(Bodies::Base, q.head(3), qd), Status::InvalidSize);
  EXPECT_EQ(s.mode(), Bodies::Whole);
  // Before the first cycle: the start mode, no blend (nothing was commanded yet).
  ASSERT_EQ(s.requestMode(Bodies::Arm, q, qd), Status::Ok);
  EXPECT_FALSE(s.blending());
  EXPECT_EQ(s.mode(), Bodies::Arm);
  ASSERT_EQ(s.update(q, qd, holdAt(m, q, s.frame())), Status::Ok);
  ASSERT_EQ(s.requestMode(Bodies::Base, q, qd), Status::Ok);
  EXPECT_EQ(s.frame(), m.vehicle_frame);
  EXPECT_TRUE(s.blending());
  EXPECT_DOUBLE_EQ(s.blendWeight(), 0.0);
  EXPECT_EQ(s.requestMode(Bodies::Arm, q, qd), Status::NotAvailable);  // still blending
  const DesiredPose hold = holdAt(m, q, s.frame());
  double last = 0;
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(s.update(q, qd, hold), Status::Ok);
    EXPECT_GE(s.blendWeight(), last);
    last = s.blendWeight();
  }
  EXPECT_FALSE(s.blending());
  EXPECT_EQ(s.requestMode(Bodies::Whole, q, qd), Status::Ok);
  EXPECT_THROW(ModeSwitchingController(model, ControllerConfig{}, 0.0), Error);
  Mat6 K = Mat6::Identity();
  K(0, 1) = 5;  // not symmetric
  EXPECT_EQ(s.setStiffness(K), Status::Singular);
  EXPECT_EQ(s.setStiffness(200 * Mat6::Identity()), Status::Ok);
  for (Bodies b : {Bodies::Base, Bodies::Arm, Bodies::Whole})
    EXPECT_DOUBLE_EQ(s.controller(b).config().impedance.K(0, 0), 200.0);
}

// Whole mode from a base-mode start (the base-only thesis scenarios give the
// base no posture damping, which whole mode refuses on its own): the switch
// fills the default damping and whole mode is there; zero damping set live in
// whole mode is refused and changes no mode's gains.
TEST(ModeSwitch, WholeModeFromABaseStartGetsItsDampingAndRefusesNone) {
  const auto scenarios = loadScenarios(test::sourcePath("scenarios/thesis/base_only.yaml"));
  ASSERT_EQ(scenarios.size(), 1u);
  const Scenario& s = scenarios[0];
  ASSERT_EQ(s.controller.mode, Bodies::Base);
  ModeSwitchingController msc(s.model, s.controller, 0.5);
  EXPECT_EQ(msc.unavailableReason(Bodies::Whole), "");
  const ControllerConfig& whole = msc.controller(Bodies::Whole).config();
  EXPECT_GT(whole.posture.kd.minCoeff(), 0.0);
  EXPECT_TRUE(whole.posture.enabled);
  const Eigen::VectorXd q = s.q0, qd = Eigen::VectorXd::Zero(s.model->nv);
  EXPECT_EQ(msc.requestMode(Bodies::Whole, q, qd), Status::Ok);
  const Eigen::VectorXd kd_before = msc.controller(Bodies::Arm).config().posture.kd;
  Eigen::VectorXd kp = whole.posture.kp, kd = whole.posture.kd;
  kd[4] = 0.0;
  EXPECT_EQ(msc.setPostureGains(kp, kd), Status::Singular);
  EXPECT_EQ(msc.controller(Bodies::Arm).config().posture.kd, kd_before);
}

TEST(ModeSwitch, LiveGainsReachEveryModeAndActOnTheLaw) {
  auto model = shareModel(loadDefaultRobot());
  const Model& m = *model;
  ModeSwitchingController s(model, ControllerConfig{}, 0.2);
  const Eigen::VectorXd q = ready(m), qd = Eigen::VectorXd::Zero(m.nv);
  const DesiredPose hold = holdAt(m, q, s.frame());
  ASSERT_EQ(s.update(q, qd, hold), Status::Ok);
  const Mat6 D1 = s.active().damping();
  EXPECT_EQ(s.setDampingRatio(Vec6::Constant(-1.0)), Status::Singular);
  EXPECT_EQ(s.setDampingRatio(Vec6::Constant(std::nan(""))), Status::NonFinite);
  ASSERT_EQ(s.setDampingRatio(Vec6::Constant(2.0)), Status::Ok);
  ASSERT_EQ(s.update(q, qd, hold), Status::Ok);
  // The factorization design (eq. 2.67) is linear in xi: D doubles.
  EXPECT_LT((s.active().damping() - 2.0 * D1).norm(), 1e-9 * D1.norm());
  for (Bodies b : {Bodies::Base, Bodies::Arm, Bodies::Whole})
    EXPECT_DOUBLE_EQ(s.controller(b).config().impedance.xi[3], 2.0);
  const Eigen::VectorXd kp = Eigen::VectorXd::Constant(m.nv, 9.0), kd = Eigen::VectorXd::Constant(m.nv, 6.0);
  EXPECT_EQ(s.setPostureGains(kp.head(3), kd), Status::InvalidSize);
  EXPECT_EQ(s.setPostureGains(-kp, kd), Status::NonFinite);
  ASSERT_EQ(s.setPostureGains(kp, kd), Status::Ok);
  for (Bodies b : {Bodies::Base, Bodies::Arm, Bodies::Whole}) EXPECT_EQ(s.controller(b).config().posture.kp, kp);
}

}  // namespace
}  // namespace omniwbc
