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
      computeAllTerms(m, d, q, qd, m.tool_frame);
      coriolisMatrix(m, d, q, qd);
      computeTaskSpace(m, d, m.tool_frame, whole);
      computeTaskSpace(m, d, m.tool_frame, arm, {0.05, 1e-2, true});
      computeTaskSpace(m, d, m.tool_frame, base);
      subBodyBlocks(m, d, blocks);
      double mu;
      reflectedMass(m, d, m.frames[m.tool_frame].body, Vec3(0.01, 0, 0), Vec3::UnitX(), whole, mu);
      rnea(m, d, q, qd, tau);
      nonLinearEffects(m, d, q, qd);
      gravityTorques(m, d, q);
      crba(m, d, q);
      wrenchTorques(m, d, m.nv - 1, Vec3::Zero(), Vec6::Ones(), tau_ext);
      forwardDynamics(m, d, q, qd, tau, tau_ext);
    }
    EXPECT_EQ(scope.count(), 0u) << label;
  }
}

}  // namespace
}  // namespace omniwbc
