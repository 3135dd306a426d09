// The dynamics of the 1 kHz path make no heap allocation.
#include <gtest/gtest.h>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

TEST(RealtimeDynamics, EveryQuantityIsComputedWithoutAllocating) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    TaskSpace whole(m, Bodies::Whole), arm(m, Bodies::Arm), base(m, Bodies::Base);
    SubBodyBlocks blocks(m);
    std::mt19937 rng(1);
    const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
    const Eigen::VectorXd tau = test::randomVelocity(m, rng), zero = Eigen::VectorXd::Zero(m.nv);
    Eigen::VectorXd tau_ext(m.nv);
    const test::AllocationScope scope;
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      EXPECT_EQ(computeTaskSpace(m, d, m.tool_frame, whole), Status::Ok);
      EXPECT_EQ(computeTaskSpace(m, d, m.tool_frame, arm, {0.05, 1e-2, true}), Status::Ok);
      // The base alone has 3 dof for a 6-d task: Lambda^-1 is singular, the robust mode regularises it.
      EXPECT_EQ(computeTaskSpace(m, d, m.tool_frame, base), Status::Singular);
      EXPECT_EQ(computeTaskSpace(m, d, m.tool_frame, base, {0.05, 1e-2, true}), Status::Ok);
      EXPECT_EQ(subBodyBlocks(m, d, blocks), Status::Ok);
      double mu;
      EXPECT_EQ(reflectedMass(m, d, m.frames[m.tool_frame].body, Vec3(0.01, 0, 0), Vec3::UnitX(), whole, mu), Status::Ok);
      EXPECT_EQ(rnea(m, d, q, qd, tau), Status::Ok);
      EXPECT_EQ(nonLinearEffects(m, d, q, qd), Status::Ok);
      EXPECT_EQ(gravityTorques(m, d, q), Status::Ok);
      EXPECT_EQ(crba(m, d, q), Status::Ok);
      EXPECT_EQ(wrenchTorques(m, d, m.nv - 1, Vec3::Zero(), Vec6::Ones(), tau_ext), Status::Ok);
      EXPECT_EQ(forwardDynamics(m, d, q, qd, tau, tau_ext), Status::Ok);
    }
    EXPECT_EQ(scope.count(), 0u) << label;
  }
}

}  // namespace
}  // namespace omniwbc
