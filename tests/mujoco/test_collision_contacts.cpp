// Real contacts in MuJoCo (docs/collision.md): the tool hits a person's lower
// arm (ISO/TS 15066 contact spring) and a rigid shelf, a chassis corner clips
// a lower leg. What a user measures: the detection delay from the first
// contact, the link isolated against the link touched, the peak force against
// the region's transient limit, the energy put in and the time to rest.
#include <gtest/gtest.h>

#include <cstdio>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/mujoco/mujoco_engine.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

struct ContactRun {
  std::string name;
  SimResult result;
  SimMetrics metrics;
  double final_contact_force = 0;
};

std::vector<ContactRun> runFile(const char* file) {
  std::vector<ContactRun> runs;
  for (const Scenario& s0 : loadScenarios(test::sourcePath(file))) {
    const Scenario s = forEngine(s0, EngineKind::Mujoco);
    Simulator sim(s, makeMujocoEngine);
    ContactRun r;
    r.name = s.label();
    r.result = sim.run();
    r.metrics = computeMetrics(sim, r.result);
    const SimLog& log = sim.log();
    r.final_contact_force = log.at(log.rows() - 1, log.collision, 9);
    std::printf("measured: %s [%s]: contact %s on %s at %.3f s, detected %s %.1f ms later, isolated to %s; peak %.1f N "
                "(limit %.0f N), energy %.3f J, rest after %.3f s, final contact force %.1f N\n",
                file, r.name.c_str(), r.metrics.contact_obstacle.c_str(), r.metrics.contact_link.c_str(),
                r.result.contact_time, r.metrics.collision_time_s ? "" : "NOT",
                r.metrics.detection_delay_ms.value_or(-1), r.metrics.collision_link.c_str(), r.result.peak_contact_force,
                r.metrics.transient_limit_n.value_or(0), r.result.contact_energy, r.metrics.time_to_rest_s.value_or(-1),
                r.final_contact_force);
    runs.push_back(std::move(r));
  }
  return runs;
}

const ContactRun& named(const std::vector<ContactRun>& runs, const std::string& name) {
  for (const ContactRun& r : runs)
    if (r.name == name) return r;
  throw std::runtime_error("no variant " + name);
}

/// What every hit of the tool scenarios shows: a completed run with a contact,
/// detected within 10 ms of it and never before it.
void expectAHitDetectedWithin10ms(const ContactRun& r) {
  ASSERT_TRUE(r.result.completed()) << r.result.message;
  ASSERT_GE(r.result.contact_time, 0) << "no contact";
  ASSERT_TRUE(r.metrics.detection_delay_ms.has_value());
  EXPECT_FALSE(r.metrics.false_detection);
  EXPECT_LE(*r.metrics.detection_delay_ms, 10.0);
}

int bodyIndex(const Model& m, const std::string& name) {
  for (std::size_t i = 0; i < m.body_names.size(); ++i)
    if (m.body_names[i] == name) return static_cast<int>(i);
  return -1;
}

TEST(MujocoContacts, TheToolHitsAPersonDetectedWithin10msUnderTheTransientLimit) {
  const std::vector<ContactRun> runs = runFile("scenarios/collision/tool_hits_person.yaml");
  const Model& m = *loadScenarios(test::sourcePath("scenarios/collision/tool_hits_person.yaml")).front().model;
  ASSERT_EQ(runs.size(), 5u);
  for (const ContactRun& r : runs) {
    SCOPED_TRACE(r.name);
    ASSERT_NO_FATAL_FAILURE(expectAHitDetectedWithin10ms(r));
    EXPECT_EQ(r.metrics.contact_link, "panda_link7");  // the hand touches first
    // Isolation names the touched link or one before it (the joints after it may feel nothing).
    EXPECT_GE(r.result.collision_joint, m.n_base);
    EXPECT_LE(r.result.collision_joint, bodyIndex(m, r.metrics.contact_link));
    EXPECT_TRUE(r.metrics.time_to_rest_s.has_value());
  }
  // At the speed the Safe Motion Unit allows, every reaction keeps the peak
  // under the lower arm's transient limit (2 x 160 N).
  for (const char* v : {"stop", "reflex", "retract"}) {
    const ContactRun& r = named(runs, v);
    SCOPED_TRACE(v);
    ASSERT_TRUE(r.metrics.peak_force_ratio.has_value());
    EXPECT_LT(*r.metrics.peak_force_ratio, 1.0);
    EXPECT_LT(r.metrics.min_safety_scaling, 1.0);  // the unit did slow the approach
  }
  // The stop rests against the person (its set point beyond the contact); the
  // reflex and the retract leave it, and put less energy into it.
  const ContactRun &stop = named(runs, "stop"), &reflex = named(runs, "reflex"), &retract = named(runs, "retract");
  EXPECT_GT(stop.final_contact_force, 1.0);
  EXPECT_LT(retract.final_contact_force, 1e-9);
  EXPECT_LT(reflex.final_contact_force, 0.5 * stop.final_contact_force);
  EXPECT_LT(reflex.result.contact_energy, stop.result.contact_energy);
  EXPECT_LT(retract.result.contact_energy, stop.result.contact_energy);
  // Without the unit the hit is faster and harder.
  EXPECT_GT(named(runs, "no safety unit").result.peak_contact_force, 1.3 * stop.result.peak_contact_force);
  EXPECT_GT(named(runs, "rigid shelf").result.peak_contact_force, 0);
}

TEST(MujocoContacts, TheUr5eToolHitsAPersonDetectedWithin10msUnderTheTransientLimit) {
  // The same hit on the second shipped robot (its robot file's POIs): the UR5e's
  // wrist touches the lower arm; detected within 10 ms, isolated to an arm
  // joint, the peak under the transient limit with and without the unit,
  // lower with it; the retract leaves the person, the stop rests on them.
  const std::vector<ContactRun> runs = runFile("scenarios/collision/ur5e_tool_hits_person.yaml");
  ASSERT_EQ(runs.size(), 3u);
  for (const ContactRun& r : runs) {
    SCOPED_TRACE(r.name);
    ASSERT_NO_FATAL_FAILURE(expectAHitDetectedWithin10ms(r));
    EXPECT_EQ(r.metrics.contact_obstacle, "forearm");
    EXPECT_GE(r.result.collision_joint, 3);  // an arm joint
    ASSERT_TRUE(r.metrics.peak_force_ratio.has_value());
    EXPECT_LT(*r.metrics.peak_force_ratio, 1.0);
  }
  const ContactRun &stop = named(runs, "stop"), &retract = named(runs, "retract"), &fast = named(runs, "no safety unit");
  EXPECT_LT(stop.metrics.min_safety_scaling, 1.0);
  EXPECT_GT(fast.result.peak_contact_force, 1.2 * stop.result.peak_contact_force);
  EXPECT_GT(stop.final_contact_force, 1.0);
  EXPECT_LT(retract.final_contact_force, 1e-9);
  EXPECT_LT(retract.result.contact_energy, stop.result.contact_energy);
}

TEST(MujocoContacts, AChassisCornerClipsALegAndTheBaseDetectorNamesTheChassis) {
  const std::vector<ContactRun> runs = runFile("scenarios/collision/chassis_hits_leg.yaml");
  for (const ContactRun& r : runs) {
    SCOPED_TRACE(r.name);
    EXPECT_TRUE(r.result.completed()) << r.result.message;
    ASSERT_GE(r.result.contact_time, 0) << "no contact";
    EXPECT_EQ(r.metrics.contact_link, "rbkairos_chassis");
    EXPECT_FALSE(r.metrics.false_detection);  // nothing before the contact
    ASSERT_TRUE(r.metrics.collision_time_s.has_value());
    EXPECT_EQ(r.metrics.collision_link, "rbkairos_chassis");
  }
  // The back-off: the brake alone leaves the corner resting against the leg;
  // backing off 0.1 m frees it (no contact force at the end), and the peak is
  // no higher than with the brake alone.
  const ContactRun& braked = named(runs, "with the safety unit");
  const ContactRun& backed = named(runs, "with the safety unit, backing off");
  EXPECT_GT(braked.final_contact_force, 100.0);
  EXPECT_LT(backed.final_contact_force, 1e-9);
  EXPECT_LE(backed.result.peak_contact_force, braked.result.peak_contact_force * 1.01);
  // At full speed the hit slows the base at once: detected from its velocity within 50 ms.
  const ContactRun& fast = named(runs, "no safety unit");
  EXPECT_LE(*fast.metrics.detection_delay_ms, 50.0);
  // The stop reaction brakes the base at its acceleration limit: without a
  // reaction the base's admittance goes on pushing and the peak is far higher.
  for (Scenario s : loadScenarios(test::sourcePath("scenarios/collision/chassis_hits_leg.yaml"))) {
    if (s.label() != "no safety unit") continue;
    s.reaction.kind = CollisionReactionConfig::Kind::None;
    Simulator sim(forEngine(s, EngineKind::Mujoco), makeMujocoEngine);
    const SimResult none = sim.run();
    ASSERT_TRUE(none.completed()) << none.message;
    std::printf("measured: chassis hit at full speed: peak %.1f N without a reaction, %.1f N with the stop's brake\n",
                none.peak_contact_force, fast.result.peak_contact_force);
    EXPECT_GT(none.peak_contact_force, 1.4 * fast.result.peak_contact_force);
    EXPECT_GT(none.contact_energy, 2.0 * fast.result.contact_energy);
  }
}

TEST(MujocoContacts, AFreeHitOnTheHumanBodyGivesTheIsoPeakForce) {
  // Ground truth of the body-region model (ISO/TS 15066 Annex A, robot-facts.md):
  // a robot of reflected mass m_R hitting a region of mass m_H through the
  // region's spring k at speed v peaks at F = v sqrt(mu k), mu = (1/m_H + 1/m_R)^-1.
  // The arm coasts into the lower arm (compensated for gravity, no task or
  // posture stiffness, no contact damping), so only the contact acts.
  Scenario s = loadScenarios(test::sourcePath("scenarios/collision/tool_hits_person.yaml")).front();
  const Model& m = *s.model;
  s.safety.enabled = false;
  s.controller.observer.detection = false;
  s.reaction.kind = CollisionReactionConfig::Kind::None;
  s.controller.impedance.K = Vec6(1, 1, 1, 0.1, 0.1, 0.1).asDiagonal();
  s.controller.impedance.xi = Vec6::Constant(0.01);
  s.controller.feed_forward = false;
  s.controller.posture.kp = Eigen::VectorXd::Zero(m.nv);
  s.controller.posture.kd = Eigen::VectorXd::Zero(m.nv);
  s.trajectory.clear();
  s.duration = 0.4;
  s.obstacles.front().damping_ratio = 0;
  s.obstacles.front().stance_hz = 0;  // free: the standard's model
  // The hand (link 7's sphere at its COM) moving along +y at 0.3 m/s: qd = J^+ v.
  const int hand = bodyIndex(m, "panda_link7");
  Data d(m);
  ASSERT_EQ(forwardKinematics(m, d, s.q0), Status::Ok);
  Matrix6X J(6, m.nv);
  const Vec3 c = m.body_inertia[static_cast<std::size_t>(hand)].com;
  ASSERT_EQ(pointJacobian(m, d, hand, c, J), Status::Ok);
  const Eigen::MatrixXd Ja = J.topRows<3>().rightCols(m.armDofs());
  s.qd0 = Eigen::VectorXd::Zero(m.nv);
  s.qd0.tail(m.armDofs()) = Ja.completeOrthogonalDecomposition().solve(Vec3(0, 0.3, 0));
  // The person just ahead of the hand: 2 cm gap (sphere radius 0.05, cylinder 0.04).
  const Vec3 hand_at = d.oMi[static_cast<std::size_t>(hand)].act(c);
  s.obstacles.front().center = Vec3(hand_at.x(), hand_at.y() + 0.05 + 0.04 + 0.02, hand_at.z());
  const Scenario sm = forEngine(s, EngineKind::Mujoco);
  Simulator sim(sm, makeMujocoEngine);
  const SimResult r = sim.run();
  ASSERT_TRUE(r.completed()) << r.message;
  ASSERT_GE(r.contact_time, 0);
  // The state at the first contact: the hand's speed along -n (n = -y here) and m_R along n.
  const SimLog& log = sim.log();
  int row = 0;
  while (row + 1 < log.rows() && log.at(row, log.t) < r.contact_time - 1e-9) ++row;
  const Eigen::VectorXd q = log.block(row, log.q), qd = log.block(row, log.qd);
  ASSERT_EQ(forwardKinematics(m, d, q), Status::Ok);
  ASSERT_EQ(crba(m, d, q), Status::Ok);
  ASSERT_EQ(pointJacobian(m, d, hand, c, J), Status::Ok);
  const Vec3 n(0, 1, 0);
  const double v = n.dot(J.topRows<3>() * qd);
  const int na = m.armDofs();
  const Eigen::MatrixXd Maa = d.M.bottomRightCorner(na, na);
  const Eigen::VectorXd Jn = J.topRows<3>().rightCols(na).transpose() * n;
  const double m_R = 1.0 / Jn.dot(Maa.llt().solve(Jn));
  const Obstacle& o = sm.obstacles.front();
  const double mu = 1.0 / (1.0 / o.mass + 1.0 / m_R);
  const double F_iso = v * std::sqrt(mu * o.stiffness);
  std::printf("measured: free hit at %.3f m/s, m_R %.2f kg, m_H %.1f kg, k %.0f N/m: peak %.1f N, ISO v sqrt(mu k) %.1f N\n",
              v, m_R, o.mass, o.stiffness, r.peak_contact_force, F_iso);
  EXPECT_GT(v, 0.25);
  EXPECT_NEAR(r.peak_contact_force, F_iso, 0.05 * F_iso);  // 1.2 % at 1 ms (measured)
}

}  // namespace
}  // namespace omniwbc
