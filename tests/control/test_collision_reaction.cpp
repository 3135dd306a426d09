// The reactions after a detected collision (control/collision_reaction.hpp):
// the retract's path and its time rate, the reflex's admittance, the checks,
// and no allocation per cycle.
#include <gtest/gtest.h>

#include "omniwbc/control/collision_reaction.hpp"
#include "omniwbc/core/error.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc {
namespace {

SE3 poseAt(const Vec3& p) {
  SE3 X;
  X.p = p;
  X.R = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  return X;
}

TEST(CollisionReaction, RetractMovesTheSetPointAlongTheForceByItsDistanceOnAQuintic) {
  CollisionReactionConfig c;
  c.kind = CollisionReactionConfig::Kind::Retract;
  c.retract_distance = 0.05;
  c.retract_time = 0.5;
  CollisionReaction r(c);
  const Vec3 p0(0.4, -0.2, 1.1);
  Vec6 F = Vec6::Zero();
  F.head<3>() = Vec3(0, -30, 40);  // |f| = 50 N
  r.trigger(poseAt(p0), Vec3(0, 0.3, 0), F);
  ASSERT_TRUE(r.active());
  EXPECT_NEAR((r.direction() - Vec3(0, -0.6, 0.8)).norm(), 0, 1e-12);
  const double dt = 1e-3;
  double vmax = 0;
  for (int k = 0; k < 600; ++k) vmax = std::max(vmax, r.step(dt, 1.0, F, true).v.norm());
  EXPECT_NEAR((r.desired().p - (p0 + 0.05 * Vec3(0, -0.6, 0.8))).norm(), 0, 1e-12);
  EXPECT_NEAR(vmax, 1.875 * 0.05 / 0.5, 1e-4);  // the quintic's peak 15/8 d/T
  EXPECT_NEAR(r.desired().v.norm(), 0, 1e-12);
  // The orientation is held at the measured one.
  EXPECT_NEAR(r.desired().q.angularDistance(Eigen::Quaterniond(poseAt(p0).R)), 0, 1e-12);
  EXPECT_DOUBLE_EQ(r.stiffnessScale(), 1.0);
}

TEST(CollisionReaction, RetractAtHalfTheTimeRateIsHalfwayWhenTheFullRateEnds) {
  CollisionReactionConfig c;
  c.kind = CollisionReactionConfig::Kind::Retract;
  CollisionReaction a(c), b(c);
  Vec6 F = Vec6::Zero();
  F[0] = 20;
  a.trigger(poseAt(Vec3::Zero()), Vec3::Zero(), F);
  b.trigger(poseAt(Vec3::Zero()), Vec3::Zero(), F);
  for (int k = 0; k < 500; ++k) {
    a.step(1e-3, 1.0, F, true);
    b.step(1e-3, 0.5, F, true);  // the Safe Motion Unit's scaling 0.5: the smaller speed wins
  }
  EXPECT_NEAR(a.desired().p.x(), c.retract_distance, 1e-12);
  EXPECT_NEAR(b.desired().p.x(), 0.5 * c.retract_distance, 1e-12);  // s(1/2) = 1/2
  EXPECT_NEAR(b.desired().v.x(), 0.5 * b.nominal().v.x(), 1e-15);
}

TEST(CollisionReaction, RetractWithoutAForceDirectionGoesBackAlongThePathOrHolds) {
  CollisionReactionConfig c;
  c.kind = CollisionReactionConfig::Kind::Retract;
  CollisionReaction r(c);
  Vec6 weak = Vec6::Zero();
  weak[1] = 1.0;  // below min_force (5 N)
  r.trigger(poseAt(Vec3::Zero()), Vec3(0.2, 0, 0), weak);
  EXPECT_NEAR((r.direction() - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
  r.trigger(poseAt(Vec3::Zero()), Vec3::Zero(), weak);
  EXPECT_EQ(r.direction().norm(), 0.0);
  for (int k = 0; k < 600; ++k) r.step(1e-3, 1.0, weak, true);
  EXPECT_EQ(r.desired().p.norm(), 0.0);
}

TEST(CollisionReaction, ReflexFollowsTheEstimatedWrenchAsAnAdmittanceAtTheStiffnessFloor) {
  CollisionReactionConfig c;
  c.kind = CollisionReactionConfig::Kind::Reflex;
  c.reflex_damping = {100.0, 10.0};
  c.max_speed = 0.25;
  c.stiffness_floor = 0.1;
  CollisionReaction r(c);
  const Vec3 p0(0.1, 0.2, 0.3);
  Vec6 F = Vec6::Zero();
  F.head<3>() = Vec3(10, 0, 0);  // 0.1 m/s
  F[5] = 1.0;                    // 0.1 rad/s about z
  r.trigger(poseAt(p0), Vec3::Zero(), F);
  EXPECT_DOUBLE_EQ(r.stiffnessScale(), 0.1);
  for (int k = 0; k < 1000; ++k) r.step(1e-3, 1.0, F, true);
  EXPECT_NEAR((r.desired().p - (p0 + Vec3(0.1, 0, 0))).norm(), 0, 1e-12);
  EXPECT_NEAR(r.desired().q.angularDistance(Eigen::Quaterniond(poseAt(p0).R)), 0.1, 1e-9);
  // A large force is capped at max_speed; an invalid estimate holds the set point.
  F.head<3>() = Vec3(0, 1000, 0);
  EXPECT_NEAR(r.step(1e-3, 1.0, F, true).v.norm(), 0.25, 1e-12);
  const Vec3 held = r.desired().p;
  r.step(1e-3, 1.0, F, false);
  EXPECT_EQ((r.desired().p - held).norm(), 0.0);
  F[0] = std::nan("");
  r.step(1e-3, 1.0, F, true);
  EXPECT_TRUE(r.desired().p.allFinite());
  EXPECT_EQ((r.desired().p - held).norm(), 0.0);
}

TEST(CollisionReaction, StopAndNoneKeepNoSetPointAndBadSettingsAreRefused) {
  CollisionReactionConfig c;
  c.kind = CollisionReactionConfig::Kind::Stop;
  CollisionReaction r(c);
  r.trigger(poseAt(Vec3::Zero()), Vec3::Zero(), Vec6::Ones());
  EXPECT_FALSE(r.active());
  CollisionReactionConfig bad;
  bad.stiffness_floor = 0;
  EXPECT_THROW(checkReactionConfig(bad), Error);
  bad = {};
  bad.retract_distance = 0.2;
  bad.retract_time = 0.5;  // peak 0.75 m/s > max_speed 0.25
  EXPECT_THROW(checkReactionConfig(bad), Error);
  bad = {};
  bad.reflex_damping[1] = -1;
  EXPECT_THROW(CollisionReaction{bad}, Error);
}

TEST(CollisionReaction, ACycleAllocatesNothing) {
  for (auto kind : {CollisionReactionConfig::Kind::Reflex, CollisionReactionConfig::Kind::Retract}) {
    CollisionReactionConfig c;
    c.kind = kind;
    CollisionReaction r(c);
    Vec6 F = Vec6::Zero();
    F[1] = 30;
    test::AllocationScope count;
    r.trigger(poseAt(Vec3::Zero()), Vec3::Zero(), F);
    for (int k = 0; k < 100; ++k) r.step(1e-3, 0.7, F, true);
    EXPECT_EQ(count.count(), 0u);
  }
}

}  // namespace
}  // namespace omniwbc
