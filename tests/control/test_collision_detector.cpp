// Collision detection and isolation on the momentum observer's residual
// (issue 20, item 3; docs/control.md "Collision detection"): the band test,
// the hold, the isolation rule against J_c^T F computed independently, the
// expected-interaction switch, bad input, no allocation.
#include <gtest/gtest.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/estimation/collision_detector.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "support/alloc_counter.hpp"

namespace omniwbc {
namespace {

TEST(CollisionDetector, DetectsAfterTheHoldAndIsolatesTheLastLoadedJoint) {
  const Model m = loadDefaultRobot();
  CollisionDetector det(m, Eigen::VectorXd::Constant(7, 5.0), 2, 0.2);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(7);
  r[1] = 4.9;  // inside the band
  ASSERT_EQ(det.update(r, false), Status::Ok);
  EXPECT_FALSE(det.detected());
  EXPECT_NEAR(det.ratio(), 0.98, 1e-12);
  r[1] = 6.0;
  r[4] = 1.2;  // significant (above 0.2 x 5 N m) but inside its band
  r[6] = 0.9;  // not significant
  ASSERT_EQ(det.update(r, false), Status::Ok);
  EXPECT_FALSE(det.detected());  // one cycle out: the hold is 2
  ASSERT_EQ(det.update(r, false), Status::Ok);
  ASSERT_TRUE(det.detected());
  EXPECT_EQ(det.joint(), m.n_base + 4);  // the last significant joint, not joint 2 that fired
  // Latched until cleared; an expected interaction detects nothing.
  ASSERT_EQ(det.update(Eigen::VectorXd::Zero(7), false), Status::Ok);
  EXPECT_TRUE(det.detected());
  det.clear();
  EXPECT_FALSE(det.detected());
  EXPECT_EQ(det.joint(), -1);
  for (int k = 0; k < 5; ++k) ASSERT_EQ(det.update(r, true), Status::Ok);
  EXPECT_FALSE(det.detected());
  // An out-of-band cycle between in-band ones does not add up to the hold.
  CollisionDetector d2(m, Eigen::VectorXd::Constant(7, 5.0), 2);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(d2.update(k % 2 ? r : Eigen::VectorXd::Zero(7), false), Status::Ok);
  EXPECT_FALSE(d2.detected());
}

TEST(CollisionDetector, IsolationMatchesTheContactJacobian) {
  // Residual = J_c^T F of a contact on each arm link (the observer's steady
  // state): isolated to the contact's link when the force loads its joint, and
  // never to a link after it.
  const Model m = loadDefaultRobot();
  Data d(m);
  Eigen::VectorXd q(m.nv);
  q << 0, 0, 0, 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
  ASSERT_EQ(forwardKinematics(m, d, q), Status::Ok);
  const Vec3 forces[] = {Vec3(0, -60, 0), Vec3(0, 0, -60), Vec3(40, 0, 30)};
  int exact = 0, detectable = 0;
  for (int link = m.n_base; link < m.nv; ++link)
    for (const Vec3& F : forces) {
      Matrix6X J(6, m.nv);
      ASSERT_EQ(pointJacobian(m, d, link, Vec3(0.08, 0.03, -0.05), J), Status::Ok);
      const Eigen::VectorXd tau = J.topRows<3>().transpose() * F;
      const Eigen::VectorXd r = tau.tail(m.armDofs());
      if (r.cwiseAbs().maxCoeff() <= 5.0) continue;  // too weak to detect
      ++detectable;
      CollisionDetector det(m, Eigen::VectorXd::Constant(7, 5.0), 1, 0.2);
      ASSERT_EQ(det.update(r, false), Status::Ok);
      ASSERT_TRUE(det.detected());
      int last_loaded = -1;
      for (int i = 0; i < r.size(); ++i)
        if (std::abs(r[i]) > 1.0) last_loaded = m.n_base + i;
      EXPECT_EQ(det.joint(), last_loaded) << m.body_names[static_cast<std::size_t>(link)];
      EXPECT_LE(det.joint(), link);  // the contact is on the isolated link or a later one
      exact += det.joint() == link;
    }
  // Most contacts are isolated to their own link (the rest load no joint of it).
  EXPECT_GE(2 * exact, detectable) << exact << " of " << detectable;
}

TEST(CollisionDetector, BadInputAndConfiguration) {
  const Model m = loadDefaultRobot();
  CollisionDetector det(m, Eigen::VectorXd::Constant(7, 5.0));
  EXPECT_EQ(det.update(Eigen::VectorXd::Zero(6), false), Status::InvalidSize);
  Eigen::VectorXd r = Eigen::VectorXd::Constant(7, 100.0);
  r[3] = NAN;
  EXPECT_EQ(det.update(r, false), Status::NonFinite);
  EXPECT_FALSE(det.detected());  // a NaN is no collision (and no silent one: the status says it)
  EXPECT_THROW(CollisionDetector(m, Eigen::VectorXd::Constant(6, 5.0)), Error);
  Eigen::VectorXd bad = Eigen::VectorXd::Constant(7, 5.0);
  bad[2] = 0;
  EXPECT_THROW(CollisionDetector(m, bad), Error);
  EXPECT_THROW(CollisionDetector(m, Eigen::VectorXd::Constant(7, 5.0), 0), Error);
  EXPECT_THROW(CollisionDetector(m, Eigen::VectorXd::Constant(7, 5.0), 1, 0.0), Error);
  // The cycle allocates nothing.
  CollisionDetector d2(m, Eigen::VectorXd::Constant(7, 5.0), 2);
  const Eigen::VectorXd z = Eigen::VectorXd::Constant(7, 6.0);
  test::AllocationScope scope;
  for (int k = 0; k < 100; ++k) (void)d2.update(z, k % 3 == 0);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace omniwbc
