// The O(n) products C y and mu v against the formed matrices.
#include <gtest/gtest.h>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

TEST(CoriolisProduct, EqualsTheMatrixTimesTheVectorOnEveryRobot) {
  std::mt19937 rng(11);
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    Eigen::VectorXd out(m.nv);
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng),
                            y = test::randomVelocity(m, rng);
      EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      const Eigen::VectorXd expected = d.C * y;
      EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      ASSERT_EQ(coriolisProduct(m, d, y, out), Status::Ok);
      EXPECT_LT((out - expected).norm(), 1e-10 * std::max(1.0, expected.norm())) << label;
    }
  }
}

TEST(CoriolisProduct, TwoRightHandSidesInOnePassEqualTwoProducts) {
  std::mt19937 rng(13);
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    Eigen::VectorXd out1(m.nv), out2(m.nv);
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng),
                            y1 = test::randomVelocity(m, rng), y2 = test::randomVelocity(m, rng);
      EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
      const Eigen::VectorXd e1 = d.C * y1, e2 = d.C * y2;
      EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
      ASSERT_EQ(coriolisProduct2(m, d, y1, y2, out1, out2), Status::Ok);
      EXPECT_LT((out1 - e1).norm(), 1e-10 * std::max(1.0, e1.norm())) << label;
      EXPECT_LT((out2 - e2).norm(), 1e-10 * std::max(1.0, e2.norm())) << label;
      // Three in one pass (the controller's feed-forward with the admittance and the observer).
      Eigen::VectorXd out3(m.nv), o1(m.nv), o2(m.nv);
      ASSERT_EQ(coriolisProduct3(m, d, y1, y2, qd, o1, o2, out3), Status::Ok);
      const Eigen::VectorXd e3 = d.C * qd;
      EXPECT_LT((o1 - e1).norm(), 1e-10 * std::max(1.0, e1.norm())) << label;
      EXPECT_LT((o2 - e2).norm(), 1e-10 * std::max(1.0, e2.norm())) << label;
      EXPECT_LT((out3 - e3).norm(), 1e-10 * std::max(1.0, e3.norm())) << label;
      // The task-space form with a second product: the same mu v, and C y2.
      TaskSpace ts(m, Bodies::Whole);
      TaskSpaceOptions opt;
      opt.with_mu = false;
      opt.with_jdot = true;
      if (computeTaskSpace(m, d, m.tool_frame, ts, opt) != Status::Ok) continue;
      Vec6 v, mu_v1, mu_v2;
      v.setRandom();
      ASSERT_EQ(taskCoriolisProduct(m, d, ts, v, mu_v1), Status::Ok);
      ASSERT_EQ(taskCoriolisProduct(m, d, ts, v, mu_v2, y2, out2), Status::Ok);
      EXPECT_LT((mu_v1 - mu_v2).norm(), 1e-12 * std::max(1.0, mu_v1.norm())) << label;
      EXPECT_LT((out2 - e2).norm(), 1e-10 * std::max(1.0, e2.norm())) << label;
    }
  }
  const Model m = test::allTestRobots().front().model;
  Data d(m);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.nv), bad = y, out(m.nv), short_out(m.nv - 1);
  bad[3] = NAN;
  EXPECT_EQ(coriolisProduct2(m, d, y, bad, out, out), Status::NonFinite);
  EXPECT_EQ(coriolisProduct2(m, d, y, y, out, short_out), Status::InvalidSize);
}

TEST(CoriolisProduct, TaskSpaceProductEqualsMuTimesTheVector) {
  std::mt19937 rng(12);
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    for (const Bodies b : {Bodies::Whole, Bodies::Arm}) {
      TaskSpace ts(m, b);
      for (int k = 0; k < 10; ++k) {
        const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
        Vec6 v;
        v.setRandom();
        EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
        EXPECT_EQ(coriolisMatrix(m, d, q, qd), Status::Ok);
        if (computeTaskSpace(m, d, m.tool_frame, ts) != Status::Ok) continue;
        const Vec6 expected = ts.mu * v;
        Vec6 out;
        TaskSpaceOptions opt;
        opt.with_mu = false;
        opt.with_jdot = true;
        ASSERT_EQ(computeTaskSpace(m, d, m.tool_frame, ts, opt), Status::Ok);
        ASSERT_EQ(taskCoriolisProduct(m, d, ts, v, out), Status::Ok);
        EXPECT_LT((out - expected).norm(), 1e-8 * std::max(1.0, expected.norm())) << label;
      }
    }
  }
}

TEST(CoriolisProduct, IsAllocationFree) {
  const Model m = test::allTestRobots().front().model;
  Data d(m);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng);
  Eigen::VectorXd out(m.nv);
  EXPECT_EQ(computeAllTerms(m, d, q, qd, m.tool_frame), Status::Ok);
  Eigen::VectorXd out2(m.nv);
  test::AllocationScope scope;
  EXPECT_EQ(coriolisProduct(m, d, qd, out), Status::Ok);
  EXPECT_EQ(coriolisProduct2(m, d, qd, q, out, out2), Status::Ok);
  EXPECT_EQ(coriolisProduct3(m, d, qd, q, qd, out, out2, out), Status::Ok);
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace omniwbc
