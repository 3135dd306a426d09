// After the contact in the simulator (issue 20, items 3-4): an unexpected hit
// is detected and isolated, the stop reaction brings the set point to rest at
// its bounded deceleration, an expected push is no collision, and no shipped
// scenario without contact detects one with detection switched on.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "omniwbc/core/error.hpp"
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

/// The first logged row at or after time t (the last row if none).
int rowAt(const SimLog& log, double t) {
  int row = 0;
  while (row + 1 < log.rows() && log.at(row, log.t) < t) ++row;
  return row;
}

/// The last arm joint the scenario's hit loads by more than 20 % of the threshold
/// (J_c^T F at the state when it starts): what isolation must name.
int lastLoadedJoint(const HitRun& r, const WrenchProfile& w, double threshold) {
  const Model& m = r.sim->model();
  const SimLog& log = r.sim->log();
  const int row = rowAt(log, w.start);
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

/// The shipped collision scenario with an unexpected push on the tool and the given reaction.
Scenario toolPush(CollisionReactionConfig::Kind kind, double force, double start, double end) {
  Scenario s = loadScenarios(test::sourcePath("scenarios/safety/collision_stop.yaml")).front();
  s.reaction.kind = kind;
  WrenchProfile w = s.disturbances.front();
  const Model& m = *s.model;
  w.body = m.frames[static_cast<std::size_t>(s.controller.frame >= 0 ? s.controller.frame : m.tool_frame)].body;
  w.point = m.frames[static_cast<std::size_t>(s.controller.frame >= 0 ? s.controller.frame : m.tool_frame)].placement.p;
  w.wrench.setZero();
  w.wrench[2] = -force;  // down, across the motion (along y)
  w.start = start;
  w.end = end;
  s.disturbances = {w};
  return s;
}

Vec3 toolAt(const HitRun& r, double t) {
  const SimLog& log = r.sim->log();
  return log.vec<3>(rowAt(log, t), log.pose_p);
}

TEST(CollisionReaction, TheReflexYieldsToASustainedPushWhereTheStopHoldsAgainstIt) {
  // 20 N down for 1.5 s, unexpected: the stop holds the tool at
  // about F/K; the reflex drops K to 10 % and lets the set point follow F-hat / d.
  const HitRun stop = runOne(toolPush(CollisionReactionConfig::Kind::Stop, 20, 1.0, 2.5));
  const HitRun reflex = runOne(toolPush(CollisionReactionConfig::Kind::Reflex, 20, 1.0, 2.5));
  for (const HitRun* r : {&stop, &reflex}) {
    ASSERT_TRUE(r->result.completed()) << r->result.message;
    ASSERT_GE(r->result.collision_time, 1.0);
    EXPECT_LT(r->result.collision_time, 1.03);
  }
  const double K = 1500, F = 20;
  const double t_det = reflex.result.collision_time;
  const double x_stop = toolAt(stop, t_det).z() - toolAt(stop, 2.5).z();
  const double x_reflex = toolAt(reflex, t_det).z() - toolAt(reflex, 2.5).z();
  std::printf("measured: push 20 N for 1.5 s: tool moved %.4f m with the stop, %.4f m with the reflex (F/K = %.4f)\n",
              x_stop, x_reflex, F / K);
  EXPECT_LT(std::abs(x_stop), 2 * F / K);
  // The set point moves at F / d = 0.2 m/s and the tool runs ahead of it by
  // F / (0.1 K), where the lowered spring balances the push: far more than F/K.
  const double expected = F / 100.0 * (2.5 - t_det) + F / (0.1 * K);
  EXPECT_NEAR(x_reflex, expected, 0.1 * expected);
  EXPECT_EQ(reflex.metrics.reaction, "reflex");
  // After the push the set point stops where the person left it: the robot comes to rest.
  EXPECT_LT(reflex.metrics.final_speed, 0.05);
}

TEST(CollisionReaction, TheRetractTakesTheToolItsDistanceAlongTheEstimatedForce) {
  // A 60 N hit on the tool, down, for 50 ms: the tool retracts 5 cm along the
  // estimated force (the direction the hit pushed it) and rests there.
  const HitRun r = runOne(toolPush(CollisionReactionConfig::Kind::Retract, 60, 1.2, 1.25));
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  ASSERT_GE(r.result.collision_time, 1.2);
  const Vec3 f = r.result.collision_wrench.head<3>();
  EXPECT_LT(f.normalized().z(), -0.9) << f.transpose();  // the estimate points along the true force
  const Vec3 moved = toolAt(r, 4.9) - toolAt(r, r.result.collision_time);
  std::printf("measured: retract after a 60 N hit: the tool moved [%.4f %.4f %.4f] m\n", moved.x(), moved.y(), moved.z());
  EXPECT_NEAR(moved.dot(f.normalized()), 0.05, 0.01);
  EXPECT_LT(r.metrics.final_speed, 0.01);
}

TEST(CollisionReaction, TheSafetyUnitSlowsTheRetract) {
  // The smaller speed wins: with a person standing within the threshold the
  // unit's scaling slows the retract's motion (its own clock runs at the rate).
  Scenario fast = toolPush(CollisionReactionConfig::Kind::Retract, 60, 1.2, 1.25);
  fast.reaction.retract_distance = 0.15;  // peak 0.7 m/s: above what the unit allows near a person
  fast.reaction.retract_time = 0.4;
  fast.reaction.max_speed = 1.0;
  Scenario slow = fast;
  Scenario person = loadScenarios(test::sourcePath("scenarios/safety/arm_reach_person.yaml")).front();
  slow.safety = person.safety;
  slow.safety.humans.resize(1);
  slow.safety.humans[0] = person.safety.humans[0];
  slow.safety.humans[0].times = {0.0};
  slow.safety.humans[0].positions = {Vec3(-0.637, 0.9, 0)};  // standing 0.9 m from the tool from the start
  const HitRun a = runOne(fast), b = runOne(slow);
  ASSERT_TRUE(a.result.completed() && b.result.completed()) << a.result.message << b.result.message;
  ASSERT_GE(a.result.collision_time, 0);
  ASSERT_GE(b.result.collision_time, 0);
  // The time each took to cover 90 % of its retract.
  auto ninety = [](const HitRun& r) {
    const SimLog& log = r.sim->log();
    const Vec3 p0 = toolAt(r, r.result.collision_time);
    const Vec3 u = r.result.collision_wrench.head<3>().normalized();
    for (int row = 0; row < log.rows(); ++row)
      if (log.at(row, log.t) > r.result.collision_time && (log.vec<3>(row, log.pose_p) - p0).dot(u) > 0.135)
        return log.at(row, log.t) - r.result.collision_time;
    return 1e9;
  };
  const double ta = ninety(a), tb = ninety(b);
  std::printf("measured: retract to 90 %%: %.3f s alone, %.3f s with a person within the threshold (min scaling %.3f)\n",
              ta, tb, b.metrics.min_safety_scaling);
  EXPECT_LT(b.metrics.min_safety_scaling, 0.8);
  EXPECT_GT(tb, 1.2 * ta);
}

TEST(CollisionReaction, TheBuiltinEngineRefusesObstaclesAndTheReaderChecksThem) {
  Scenario s = loadScenarios(test::sourcePath("scenarios/safety/collision_stop.yaml")).front();
  s.obstacles.push_back(Obstacle{});
  EXPECT_THROW(Simulator{s}, Error);
  const std::string dir = ::testing::TempDir();
  const std::string base = "robot: default\nduration: 1\nstart: {q: [0, 0, 0, 0, -0.6, 0, -2.2, 0, 1.6, 0.8]}\ncontroller: {mode: arm}\n";
  for (const std::string& bad :
       {std::string("obstacles: [{kind: human, center: [0, 0, 1], size: [0.1, 0.1, 0.1]}]\n"),
        std::string("obstacles: [{kind: human, center: [0, 0, 1], axis: [0, 0, 1]}]\n"),
        std::string("obstacles: [{kind: fixed, center: [0, 0, 1], region: chest}]\n"),
        std::string("obstacles: [{name: a, center: [0, 0, 1]}, {name: a, center: [1, 0, 1]}]\n"),
        std::string("controller: {mode: arm, observer: {detection: {reaction: {kind: retract, distance: 0.5, time: 0.1}}}}\n"),
        std::string("controller: {mode: arm, observer: {detection: {reaction: {kind: reflex, stiffness_floor: 0}}}}\n"),
        std::string("controller: {mode: arm, observer: {detection: {reaction: jump}}}\n")}) {
    std::string text = base + bad;
    if (bad.rfind("controller", 0) == 0) text.replace(text.find("controller: {mode: arm}\n"), 24, "");
    const std::string path = dir + "/bad_obstacle.yaml";
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    EXPECT_THROW(loadScenarios(path), Error) << bad;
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


/// toolPush in whole-body mode (the base velocity-controlled, a posture that
/// damps every coordinate), the push horizontal along x so that base and arm
/// both take part.
Scenario wholeBodyToolPush(CollisionReactionConfig::Kind kind, double force, double start, double end) {
  Scenario s = toolPush(kind, force, start, end);
  const Model& m = *s.model;
  s.controller.mode = Bodies::Whole;
  s.plant.base_drive = BaseDrive::Velocity;
  s.controller.posture.kp = Eigen::VectorXd::Constant(m.nv, 100.0);
  s.controller.posture.kp.head(3).setZero();
  s.controller.posture.kd = Eigen::VectorXd::Constant(m.nv, 20.0);
  s.controller.posture.kd.head(3).setConstant(8.0);
  s.disturbances.front().wrench.setZero();
  s.disturbances.front().wrench[0] = force;
  return s;
}

TEST(CollisionReaction, RetractAndReflexWorkInWholeBodyModeToo) {
  // Retract: a 60 N hit along x for 50 ms; the tool goes 5 cm along the estimate and rests.
  const HitRun r = runOne(wholeBodyToolPush(CollisionReactionConfig::Kind::Retract, 60, 1.2, 1.25));
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  ASSERT_GE(r.result.collision_time, 1.2);
  EXPECT_LT(r.result.collision_time, 1.225);
  EXPECT_EQ(r.metrics.reaction, "retract");
  const Vec3 f = r.result.collision_wrench.head<3>();
  EXPECT_GT(f.normalized().x(), 0.9) << f.transpose();  // the estimate points along the true force
  const Vec3 moved = toolAt(r, 4.9) - toolAt(r, r.result.collision_time);
  std::printf("measured: whole-body retract after a 60 N hit along x: the tool moved [%.4f %.4f %.4f] m\n", moved.x(),
              moved.y(), moved.z());
  EXPECT_NEAR(moved.dot(f.normalized()), 0.05, 0.01);
  EXPECT_LT(r.metrics.final_speed, 0.01);
  // Reflex: 30 N along x for 1 s (20 N stays under the threshold here until
  // the posture changes), with d = 150 N s/m so that F / d = 0.2 m/s stays under
  // max_speed: detected at once, it yields far more than the stop's F/K (the
  // set point follows F-hat / d, the lowered spring F / (0.1 K)); then the tool
  // settles on the set point where the push left it.
  const HitRun stop = runOne(wholeBodyToolPush(CollisionReactionConfig::Kind::Stop, 30, 1.0, 2.0));
  Scenario sr = wholeBodyToolPush(CollisionReactionConfig::Kind::Reflex, 30, 1.0, 2.0);
  sr.reaction.reflex_damping[0] = 150.0;
  const HitRun reflex = runOne(sr);
  for (const HitRun* h : {&stop, &reflex}) {
    ASSERT_TRUE(h->result.completed()) << h->result.message;
    ASSERT_GE(h->result.collision_time, 1.0);
    EXPECT_LT(h->result.collision_time, 1.03);
  }
  const double t0 = 0.99;  // before the push
  const double x_stop = toolAt(stop, 2.0).x() - toolAt(stop, t0).x();
  const double x_reflex = toolAt(reflex, 2.0).x() - toolAt(reflex, t0).x();
  const double t = reflex.result.collision_time;
  const double expected = 30.0 / 150.0 * (2.0 - t) + 30.0 / (0.1 * 1500);  // F/d t + F/(0.1 K), as in arm mode
  std::printf("measured: whole-body push 30 N along x for 1 s: %.4f m with the stop (F/K %.4f), %.4f m with the reflex "
              "(F/d t + F/(0.1 K) = %.4f)\n", x_stop, 30.0 / 1500, x_reflex, expected);
  EXPECT_NEAR(x_stop, 30.0 / 1500, 0.1 * 30.0 / 1500);  // the whole body yields F/K, no more
  EXPECT_NEAR(x_reflex, expected, 0.15 * expected);
  EXPECT_EQ(reflex.metrics.reaction, "reflex");
  const SimLog& log = reflex.sim->log();
  const int last = log.rows() - 1;
  EXPECT_LT((log.vec<3>(last, log.pose_p) - log.vec<3>(last, log.desired_p)).norm(), 5e-3);
}

// Base mode (the arm held by its joint PD, the task frame V): a contact on the chassis is the base
// detector's. An unexpected 300 N against the base's motion for 0.3 s (the contact ends as the base
// backs away) is detected from the base velocity, isolated to the chassis, the brake takes the base
// to rest and the back-off takes it 0.1 m back, against the push, commanded at most at its speed; before the
// push nothing is detected. The built-in base loop is first order, as the detector's model: its
// floor here is 0.0003 m/s, so this tests the reaction's path in base mode, not the detector's
// floor (MuJoCo's rollers: chassis_hits_leg.yaml, docs/collision.md).
TEST(CollisionReaction, InBaseModeAChassisContactIsDetectedBrakedAndBackedOff) {
  Scenario s = loadScenarios(test::sourcePath("scenarios/thesis/base_only.yaml")).front();
  s.duration = 5.0;
  s.controller.observer.enabled = true;  // off by default in base mode
  s.controller.observer.detection = true;
  s.controller.observer.base_threshold = 0.03;  // m/s; 300 N gives F T_b / M = 0.073
  s.reaction.kind = CollisionReactionConfig::Kind::Stop;
  s.reaction.base_back_off = 0.1;
  s.reaction.base_back_off_speed = 0.1;
  WrenchProfile push;
  push.link = s.model->body_names[Model::kChassisBody];
  push.body = Model::kChassisBody;
  push.point = Vec3(0.3, 0.0, 0.2);  // the chassis' front
  push.wrench << -300, 0, 0, 0, 0, 0;  // against the motion along x
  push.start = 2.0;
  push.end = 2.3;
  push.expected = false;
  s.disturbances = {push};
  const HitRun r = runOne(s);
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  std::printf("measured: base mode, 300 N on the chassis at 2.0 s: detected at %.3f s, joint %d, the run's "
              "largest residual %.2f of the threshold\n", r.result.collision_time, r.result.collision_joint,
              r.result.max_residual_ratio);
  ASSERT_GE(r.result.collision_time, push.start);  // nothing before the push
  EXPECT_LT(r.result.collision_time, push.start + 0.05);  // 0.073 (1 - exp(-t / T_b)) > 0.03: 26 ms, + 2 cycles
  EXPECT_EQ(r.result.collision_joint, Model::kChassisBody);
  EXPECT_EQ(r.metrics.reaction, "stop");
  // The base: 0.1 m back along -x from where it was at the detection (the push came from +x), within
  // 1 cm (the brake's motion along y is not undone); once the push has ended and the base loop has
  // settled (3 T_b), never faster than the back-off speed; at rest at the end.
  const SimLog& log = r.sim->log();
  const int hit = rowAt(log, r.result.collision_time), last = log.rows() - 1;
  const Eigen::Vector2d target = log.vec<2>(hit, log.q) + Eigen::Vector2d(-0.1, 0.0);
  const Eigen::Vector2d end = log.vec<2>(last, log.q);
  double v_back = 0, cmd_back = 0;
  for (int row = rowAt(log, push.end + 0.15); row <= last; ++row) {
    v_back = std::max(v_back, log.vec<2>(row, log.qd).norm());
    cmd_back = std::max(cmd_back, log.vec<2>(row, log.base_cmd).norm());
  }
  std::printf("measured: base mode back-off: ends %.4f m from its target, commanded at most %.4f m/s, measured at "
              "most %.4f m/s after the push\n", (end - target).norm(), cmd_back, v_back);
  EXPECT_LT((end - target).norm(), 0.01);
  EXPECT_LE(cmd_back, 0.1 + 1e-9);  // the back-off's cap, on the command
  EXPECT_LT(v_back, 0.1 * 1.05);    // the base follows it through its loop (T_b) and the arm's reaction
  EXPECT_LT(log.vec<2>(last, log.qd).norm(), 1e-3);
}

}  // namespace
}  // namespace omniwbc
