// After the contact in the simulator (issue 20, items 3-4): an unexpected hit
// is detected and isolated, the stop reaction brings the set point to rest at
// its bounded deceleration, an expected push is no collision, and no shipped
// scenario without contact detects one with detection switched on.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

struct HitRun {
  std::unique_ptr<Simulator> sim;
  SimResult result;
  SimMetrics metrics;
};

HitRun runOne(const Scenario& s) {
  HitRun r;
  r.sim = std::make_unique<Simulator>(s);
  r.result = r.sim->run();
  r.metrics = computeMetrics(*r.sim, r.result);
  return r;
}

/// The last arm joint the scenario's hit loads by more than 20 % of the threshold
/// (J_c^T F at the state when it starts): what isolation must name.
int lastLoadedJoint(const HitRun& r, const WrenchProfile& w, double threshold) {
  const Model& m = r.sim->model();
  const SimLog& log = r.sim->log();
  int row = 0;
  while (row + 1 < log.rows() && log.at(row, log.t) < w.start) ++row;
  Data d(m);
  EXPECT_EQ(forwardKinematics(m, d, log.block(row, log.q)), Status::Ok);
  Matrix6X J(6, m.nv);
  EXPECT_EQ(pointJacobian(m, d, w.body, w.point, J), Status::Ok);
  const Eigen::VectorXd tau = J.transpose() * w.wrench;
  int last = -1;
  for (int j = m.n_base; j < m.nv; ++j)
    if (std::abs(tau[j]) > 0.2 * threshold) last = j;
  return last;
}

TEST(CollisionReaction, AnUnexpectedHitIsDetectedIsolatedAndTheSetPointStops) {
  for (const Scenario& s : loadScenarios(test::sourcePath("scenarios/safety/collision_stop.yaml"))) {
    SCOPED_TRACE(s.label());
    const HitRun r = runOne(s);
    ASSERT_TRUE(r.result.completed()) << r.result.message;
    EXPECT_FALSE(r.metrics.false_detection);
    if (s.label() == "expected push") {
      EXPECT_FALSE(r.metrics.collision_time_s.has_value());  // declared interaction: complied with, not detected
      EXPECT_LT(r.metrics.final_position_error_m, 1e-4);      // and the motion completes
      continue;
    }
    ASSERT_TRUE(r.metrics.collision_time_s.has_value());
    ASSERT_TRUE(r.metrics.detection_delay_ms.has_value());
    EXPECT_LE(*r.metrics.detection_delay_ms, 25.0);
    const WrenchProfile& hit = s.disturbances.front();
    const int expected = lastLoadedJoint(r, hit, s.controller.observer.detection_threshold);
    EXPECT_EQ(r.result.collision_joint, expected);
    EXPECT_LE(r.result.collision_joint, hit.body);  // never a link after the one hit
    if (s.label() != "elbow hit") EXPECT_EQ(r.result.collision_joint, hit.body);
    // The stop: the set point's clock goes from its rate to 0 in at most 1 / stop_rate s
    // (bounded deceleration), then the set point stays where it stopped.
    const SimLog& log = r.sim->log();
    const double t_rest = *r.metrics.collision_time_s + 1.0 / s.reaction.stop_rate + 0.01;
    int rest = 0;
    while (rest + 1 < log.rows() && log.at(rest, log.t) < t_rest) ++rest;
    const Vec3 stopped = log.vec<3>(rest, log.desired_p);
    EXPECT_LT((log.vec<3>(log.rows() - 1, log.desired_p) - stopped).norm(), 1e-9);
    // Short of the goal (0.4 m along y): it stopped on the way.
    const Vec3 start = log.vec<3>(0, log.desired_p);
    EXPECT_LT((stopped - start).norm(), 0.35);
    // Smoothly: the set point's speed never jumps (no step in its velocity).
    double max_dv = 0;
    for (int k = 2; k < log.rows(); ++k) {
      const double dt = log.at(k, log.t) - log.at(k - 1, log.t);
      const Vec3 v1 = (log.vec<3>(k, log.desired_p) - log.vec<3>(k - 1, log.desired_p)) / dt;
      const Vec3 v0 = (log.vec<3>(k - 1, log.desired_p) - log.vec<3>(k - 2, log.desired_p)) / dt;
      max_dv = std::max(max_dv, (v1 - v0).norm() / dt);
    }
    EXPECT_LT(max_dv, 5.0) << "set-point acceleration in m/s^2";
  }
}

TEST(CollisionReaction, NoShippedScenarioWithoutContactDetectsOne) {
  // Detection on (5 N m, 2 cycles) in every shipped scenario of the built-in
  // engine: their pushes are declared expected (the default), their motions
  // and sensor noise must not trip it.
  int runs = 0;
  for (const char* dir : {"scenarios/thesis", "scenarios/safety", "scenarios/mujoco"})
    for (const auto& e : std::filesystem::directory_iterator(test::sourcePath(dir))) {
      if (e.path().extension() != ".yaml" || e.path().filename() == "collision_stop.yaml") continue;
      for (Scenario s : loadScenarios(e.path().string())) {
        if (s.controller.mode == Bodies::Base) continue;  // the arm is held by a joint PD there: no observer task
        // Velocities differentiated from quantised positions (the thesis' Gazebo
        // setting) put the residual's floor at 59 N m: detection needs measured
        // velocities (docs/control.md, "Collision detection").
        if (s.sensors.differentiate_qd) continue;
        s.controller.observer.enabled = true;
        s.controller.observer.detection = true;
        s.controller.observer.feed_base = false;  // the scenario's own behaviour
        s.duration = std::min(s.duration, 14.0);
        SCOPED_TRACE(e.path().filename().string() + " [" + s.label() + "]");
        Simulator sim(s);
        const SimResult r = sim.run();
        EXPECT_LT(r.collision_time, 0) << "detected at " << r.collision_time << " s, joint " << r.collision_joint;
        std::printf("measured: %s [%s] residual floor %.2f N m\n", e.path().filename().string().c_str(), s.label().c_str(),
                    r.max_residual_ratio * s.controller.observer.detection_threshold);
        ++runs;
      }
    }
  EXPECT_GE(runs, 20);
}

}  // namespace
}  // namespace omniwbc
