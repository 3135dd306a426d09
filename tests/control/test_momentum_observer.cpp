// The generalized-momentum observer against a constructed ground truth: the
// whole robot (base and arm, torque-driven so the base moves too) integrated
// with the forward dynamics under known joint torques and a known external
// wrench at the tool; the residual must converge to the arm's external torques
// J_a^T F and the wrench estimate to F. Plus the controller with the observer
// on: the same torques without a push, allocation-free, and the whole body
// yielding F/K under a push on both robots and both engines (issue 20).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "omniwbc/control/controller.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/estimation/momentum_observer.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

struct ObserverRun {
  Eigen::VectorXd residual, truth;
  Vec6 F_hat = Vec6::Zero();
};

/// 1.5 s at 1 kHz: base and arm driven by smooth joint torques (gravity
/// compensated plus a sinusoid), a constant wrench F at the tool from t = 0.5 s.
/// from_mass: the Controller's formulation (updateFromMass: M_k - M_{k-1} and b, no C).
ObserverRun runObserver(const Model& m, const Eigen::VectorXd& q0, const Vec6& F, double gain, bool from_mass = false) {
  Data d(m), dd(m);
  MomentumObserver obs(m, Eigen::VectorXd::Constant(m.armDofs(), gain));
  Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(m.nv), tau = Eigen::VectorXd::Zero(m.nv),
                  tau_ext = Eigen::VectorXd::Zero(m.nv), tau_prev = Eigen::VectorXd::Zero(m.nv),
                  filtered = Eigen::VectorXd::Zero(m.armDofs());
  const double dt = 1e-3;
  const Frame& tool = m.frames[m.tool_frame];
  ObserverRun out;
  for (int k = 0; k <= 1500; ++k) {
    const double t = k * dt;
    // The observer sees the state and the torque applied over the last step.
    EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
    if (from_mass) {
      EXPECT_EQ(obs.updateFromMass(d.M, qd, d.bias, tau_prev, dt), Status::Ok);
    } else {
      EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      EXPECT_EQ(obs.update(d, qd, tau_prev, dt), Status::Ok);
    }
    const Vec6 w = t >= 0.5 ? F : Vec6::Zero();
    EXPECT_EQ(forwardKinematics(m, dd, q), Status::Ok);
    EXPECT_EQ(wrenchTorques(m, dd, tool.body, tool.placement.p, w, tau_ext), Status::Ok);
    if (k == 1500) {
      // The observer's defining property: r-dot = K_O (tau_ext,a - r), a
      // first-order lag of the true external torque (which changes as the
      // pushed arm moves); `filtered` is that lag of the truth.
      out.residual = obs.residual();
      out.truth = filtered;
      EXPECT_EQ(obs.wrenchAt(d.J, 1e-3, out.F_hat), Status::Ok);
      break;
    }
    tau = d.gravity;
    // Accelerations of about 2 rad/s^2 (m/s^2) on every coordinate, whatever its inertia.
    for (int j = 0; j < m.nv; ++j) tau[j] += d.M(j, j) * (2.0 * std::sin(2.0 * t + j) - 5.0 * qd[j]);
    EXPECT_EQ(forwardDynamics(m, dd, q, qd, tau, tau_ext), Status::Ok);
    // Semi-implicit Euler at 0.1 ms inside the 1 ms step (the observer's
    // discretisation error, not the integrator's, is what is measured).
    for (int sub = 0; sub < 10; ++sub) {
      EXPECT_EQ(forwardDynamics(m, dd, q, qd, tau, tau_ext), Status::Ok);
      qd += 1e-4 * dd.qdd;
      q += 1e-4 * qd;
    }
    tau_prev = tau;
    filtered += (1.0 - std::exp(-gain * dt)) * (tau_ext.tail(m.armDofs()) - filtered);
  }
  return out;
}

TEST(MomentumObserver, ResidualIsTheArmsExternalTorqueWhileTheBaseMoves) {
  for (const char* robot : {"robots/rbkairos_panda.yaml", "robots/rbkairos_ur5e.yaml"}) {
    const Model m = loadRobot(test::sourcePath(robot));
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(m.nv);
    if (m.armDofs() == 7)
      q0.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
    else
      q0.tail(6) << 0, -1.57, 1.57, -1.57, -1.57, 0;
    Vec6 F;
    F << 15, -20, 10, 1.0, -0.5, 0.8;
    for (const bool from_mass : {false, true}) {
      const char* how = from_mass ? "from M_k - M_{k-1}" : "from C";
      const ObserverRun r = runObserver(m, q0, F, 100.0, from_mass);
      const double err = (r.residual - r.truth).norm();
      std::printf("measured: %s (%s), 1 s after a constant push: |r - lag(J_a^T F)| = %.3g N m of %.3g; "
                  "|F-hat - F| = %.3g of |F| = %.3g\n",
                  robot, how, err, r.truth.norm(), (r.F_hat - F).norm(), F.norm());
      EXPECT_LT(err, 0.01 * r.truth.norm()) << robot << " " << how;
      EXPECT_LT((r.F_hat - F).norm(), 0.02 * F.norm()) << robot << " " << how;
      // No push: the residual stays at the noise of the discretisation.
      const ObserverRun none = runObserver(m, q0, Vec6::Zero(), 100.0, from_mass);
      std::printf("measured: %s (%s) without a push: |r| = %.3g N m\n", robot, how, none.residual.norm());
      EXPECT_LT(none.residual.norm(), 0.01 * r.truth.norm()) << robot << " " << how;
    }
  }
}

TEST(MomentumObserver, BadInputIsRefusedAndRestarts) {
  const Model m = loadDefaultRobot();
  EXPECT_THROW(MomentumObserver(m, Eigen::VectorXd::Constant(3, 10.0)), Error);
  EXPECT_THROW(MomentumObserver(m, Eigen::VectorXd::Constant(m.armDofs(), 0.0)), Error);
  MomentumObserver obs(m, Eigen::VectorXd::Constant(m.armDofs(), 50.0));
  Data d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), qd = Eigen::VectorXd::Zero(m.nv), tau = Eigen::VectorXd::Zero(m.nv);
  q.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  ASSERT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
  ASSERT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
  EXPECT_EQ(obs.update(d, qd, tau, 1e-3), Status::Ok);
  tau[5] = NAN;
  EXPECT_EQ(obs.update(d, qd, tau, 1e-3), Status::NonFinite);
  EXPECT_FALSE(obs.started());
  EXPECT_TRUE(obs.residual().isZero(0.0));
  EXPECT_EQ(obs.update(d, qd, Eigen::VectorXd::Zero(3), 1e-3), Status::InvalidSize);
}

ControllerConfig wholeBodyWithObserver(const Model& m) {
  ControllerConfig c;
  c.mode = Bodies::Whole;
  c.impedance.K.diagonal() << 1500, 1500, 1500, 100, 100, 100;
  applyDefaultPostureGains(m, c.posture);
  c.observer.enabled = true;
  return c;
}

// With no external force the observer changes nothing the controller commands
// (it shares the controller's Data: a corrupted term would show here), and the
// cycle stays allocation-free.
TEST(MomentumObserver, ControllerWithTheObserverCommandsTheSameWithoutAPushAndAllocatesNothing) {
  const Model m = loadDefaultRobot();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nv), qd = Eigen::VectorXd::Constant(m.nv, 0.05);
  q.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  ControllerConfig on = wholeBodyWithObserver(m), off = on;
  off.observer.enabled = false;
  on.observer.feed_base = false;  // the law must be untouched, whatever the residual
  Controller a(shareModel(m), on), b(shareModel(m), off);
  DesiredPose goal;
  goal.p = Vec3(0.6, 0.1, 0.8);
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(a.update(q, qd, goal), Status::Ok);
    ASSERT_EQ(b.update(q, qd, goal), Status::Ok);
    EXPECT_LT((a.output().tau - b.output().tau).norm(), 1e-9 * b.output().tau.norm());
    EXPECT_LT((a.output().base_velocity - b.output().base_velocity).norm(), 1e-12);
  }
  EXPECT_TRUE(a.output().external_wrench_valid);
  test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    if (k == 100) a.reset(q, qd);  // restarts the observer, in the loop too
    (void)a.update(q, qd, goal);
  }
  EXPECT_EQ(scope.count(), 0u);
}

// Issue 20, item 2: with the estimate fed to the base admittance, the whole
// body yields F/K within 1 % under the thesis' push (Fig. 5.12, K = 500 and
// 5000) and the UR5e's 60 N push, on the built-in engine (before: 0.198 m for
// 0.2; MuJoCo in tests/apps/test_mujoco_cli.cpp).
TEST(MomentumObserver, WholeBodyPushDeflectsByFOverKWithinOnePercent) {
  struct Case {
    const char* file;
    const char* variant;
    double F, K;
  };
  for (const Case& c : {Case{"scenarios/thesis/whole_body_push.yaml", "K=500", 100, 500},
                        Case{"scenarios/thesis/whole_body_push.yaml", "K=5000", 100, 5000},
                        Case{"scenarios/mujoco/ur5e_whole_body_push.yaml", "", 60, 1200}}) {
    for (Scenario& s : loadScenarios(test::sourcePath(c.file))) {
      if (*c.variant && s.label() != c.variant) continue;
      s.controller.observer.enabled = true;
      Simulator sim(s);
      const SimResult r = sim.run();
      const SimMetrics mt = computeMetrics(sim, r);
      ASSERT_TRUE(mt.disturbance_deflection_m.has_value());
      std::printf("measured: %s %s with the observer: deflection %.5f m, F/K %.5f m\n", c.file, s.label().c_str(),
                  *mt.disturbance_deflection_m, c.F / c.K);
      EXPECT_TRUE(mt.stable) << s.label();
      EXPECT_NEAR(*mt.disturbance_deflection_m, c.F / c.K, 0.01 * c.F / c.K) << c.file << " " << s.label();
    }
  }
}

}  // namespace
}  // namespace omniwbc
