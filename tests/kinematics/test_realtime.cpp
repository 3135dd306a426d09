// The kinematics of the 1 kHz path make no heap allocation.
#include <gtest/gtest.h>

#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

TEST(Realtime, KinematicsAllocateNothing) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(1);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
    Matrix6X J(6, m.nv), Jd(6, m.nv), Ja(6, m.armDofs());
    Vec6 a;
    Eigen::VectorXd w(m.wheels.size());
    Eigen::Vector3d tw;
    const test::AllocationScope scope;
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(forwardKinematics(m, d, q, qd), Status::Ok);
      EXPECT_EQ(frameJacobian(m, d, m.tool_frame, J), Status::Ok);
      EXPECT_EQ(frameJacobian(m, d, m.tool_frame, J, Expressed::InLocal), Status::Ok);
      EXPECT_EQ(frameJdotQd(m, d, m.tool_frame, qd, a), Status::Ok);
      EXPECT_EQ(pointJacobianDerivative(m, d, m.parent.size() - 1, Vec3(0.1, 0, 0), Jd), Status::Ok);
      EXPECT_EQ(armJacobian(m, d, m.tool_frame, Ja), Status::Ok);
      if (!m.wheels.empty()) {
        EXPECT_EQ(wheelSpeedsFromBaseRates(m, q[2], qd.head<3>(), w), Status::Ok);
        EXPECT_EQ(bodyTwistFromWheelSpeeds(m, w, tw), Status::Ok);
      }
    }
    EXPECT_EQ(scope.count(), 0u) << label;
  }
}

TEST(Realtime, TheCounterSeesAllocations) {
  static std::vector<double>* sink = nullptr;
  std::size_t seen = 0;
  {
    const test::AllocationScope scope;
    sink = new std::vector<double>(100);
    seen = scope.count();
  }
  delete sink;
  EXPECT_GE(seen, 2u);
}

}  // namespace
}  // namespace omniwbc
