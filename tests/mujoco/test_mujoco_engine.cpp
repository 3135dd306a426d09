// The MuJoCo engine: the generated model against omniwbc's (mass, arm mass
// matrix), the rollers against the mecanum kinematics of eq. 2.30, and the
// error routing.
#include <gtest/gtest.h>

#include <random>

#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_export.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "omniwbc/mujoco/mujoco_engine.hpp"
#include "omniwbc/mujoco/mujoco_messages.hpp"
#include "support/alloc_counter.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

Scenario wholeBody() {
  return forEngine(loadScenarios(test::sourcePath("scenarios/thesis/whole_body.yaml")).front(), EngineKind::Mujoco);
}

TEST(MujocoModel, TotalMassAndArmMassMatrixAgreeWithOmniwbc) {
  const Model model = loadDefaultRobot();
  const Scenario s = wholeBody();
  MujocoEngine engine(shareModel(model), s);
  const mjModel* m = engine.mjModelPtr();
  double total = 0, expected = 0;
  for (int b = 0; b < m->nbody; ++b) total += m->body_mass[b];
  for (int i = 0; i < model.nv; ++i) expected += model.body_inertia[i].mass;
  EXPECT_NEAR(total, expected, 1e-6 * expected) << "the wheels and rollers must carry exactly the lumped mass";

  // The arm block of M does not depend on the base: compare it at random arm configurations.
  std::mt19937 rng(5);
  Data data(model);
  mjData* d = mj_makeData(m);
  std::vector<mjtNum> dense(static_cast<std::size_t>(m->nv) * m->nv);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    mj_resetData(m, d);
    d->qpos[2] = model.base_height;
    for (int j = model.n_base; j < model.nv; ++j)
      d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, model.joint_names[j].c_str())]] = q[j];
    mj_forward(m, d);
    mj_fullM(m, dense.data(), d->qM);
    EXPECT_EQ(crba(model, data, q), Status::Ok);
    const Eigen::MatrixXd M = data.M.selfadjointView<Eigen::Upper>();
    for (int r = model.n_base; r < model.nv; ++r)
      for (int c = model.n_base; c < model.nv; ++c) {
        const int dr = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, model.joint_names[r].c_str())];
        const int dc = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, model.joint_names[c].c_str())];
        EXPECT_NEAR(dense[dr * m->nv + dc], M(r, c), 1e-7 * (1 + std::abs(M(r, c)))) << r << "," << c;
      }
  }
  mj_deleteData(d);
}

// The rollers make the base move as eq. 2.30 says: the wheel speeds of a body
// twist give that twist (a little slip allowed).
TEST(MujocoModel, EveryRobotWithWheelsBuildsALoadableRollerModel) {
  // Every shipped and test robot with a mecanum base: MuJoCo loads its roller
  // model, whose mass is the robot's (the UR5e sits on A itself: no
  // zero-length pedestal capsule), and the engine steps it.
  int checked = 0;
  for (const test::NamedRobot& r : test::allTestRobots()) {
    if (r.model.wheels.empty() || r.model.n_base != Model::kBaseDofs) continue;
    ++checked;
    MjModelHandle mj;
    ASSERT_NO_THROW(mj = loadMjcfText(exportMjcfMecanum(r.model), r.model.name)) << r.label;
    double total = 0, expected = 0;
    for (int b = 0; b < mj->nbody; ++b) total += mj->body_mass[b];
    for (const Inertia& in : r.model.body_inertia) expected += in.mass;
    EXPECT_NEAR(total, expected, 1e-6 * expected + 1e-6 * mj->nbody) << r.label;  // massless bodies get 1e-9 kg
    Scenario s = wholeBody();
    s.q0 = Eigen::VectorXd::Zero(r.model.nv);
    s.qd0 = s.q0;
    MujocoEngine engine(shareModel(r.model), s);
    ASSERT_EQ(engine.reset(s.q0, s.qd0), Status::Ok) << r.label;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(r.model.nv);
    const Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(r.model.wheels.size()));
    const Eigen::Vector3d none = Eigen::Vector3d::Zero();
    for (int k = 0; k < 20; ++k) ASSERT_EQ(engine.step(EngineInput{zero, none, w, zero, nullptr, 0}), Status::Ok) << r.label;
  }
  EXPECT_GE(checked, 2);
}

// Names with the characters XML reserves (the robot's, the chassis', a wheel's, an arm joint's) are
// escaped in the roller model: MuJoCo loads it, its names are the robot's own, and the engine steps it.
TEST(MujocoModel, NamesWithXmlSpecialCharactersLoadUnchanged) {
  Model m = loadDefaultRobot();
  m.name = "R&D \"kairos\" <1>";
  m.body_names[Model::kChassisBody] = "chassis<&>";
  m.wheels[0].name = "wheel 'fl' & co";
  m.joint_names[m.n_base] = "joint\"1\"<";
  const std::string xml = exportMjcfMecanum(m);
  EXPECT_NE(xml.find("R&amp;D &quot;kairos&quot; &lt;1&gt;"), std::string::npos);
  MjModelHandle mj;
  ASSERT_NO_THROW(mj = loadMjcfText(xml, m.name));
  EXPECT_GE(mj_name2id(mj.get(), mjOBJ_BODY, "chassis<&>"), 0);
  EXPECT_GE(mj_name2id(mj.get(), mjOBJ_JOINT, "wheel 'fl' & co"), 0);
  EXPECT_GE(mj_name2id(mj.get(), mjOBJ_JOINT, "joint\"1\"<"), 0);
  EXPECT_GE(mj_name2id(mj.get(), mjOBJ_ACTUATOR, "joint\"1\"<"), 0);
  // The plain MJCF export too.
  ASSERT_NO_THROW(mj = loadMjcfText(exportMjcf(m), m.name));
  EXPECT_GE(mj_name2id(mj.get(), mjOBJ_JOINT, "joint\"1\"<"), 0);
  Scenario s = wholeBody();
  MujocoEngine engine(shareModel(m), s);
  ASSERT_EQ(engine.reset(s.q0, s.qd0), Status::Ok);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv);
  const Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.wheels.size()));
  for (int k = 0; k < 20; ++k) ASSERT_EQ(engine.step(EngineInput{zero, Eigen::Vector3d::Zero(), w, zero, nullptr, 0}), Status::Ok);
}

TEST(MujocoModel, RollersRealiseTheMecanumKinematics) {
  const Model model = loadDefaultRobot();
  const Scenario s = wholeBody();
  for (const Eigen::Vector3d twist : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, 0.3, 0),
                                      Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0.2, -0.2, 0.3)}) {
    MujocoEngine engine(shareModel(model), s);
    ASSERT_EQ(engine.reset(s.q0, s.qd0), Status::Ok) << engine.faultMessage();
    Eigen::VectorXd w(model.wheels.size());
    EXPECT_EQ(wheelSpeedsFromBodyTwist(model, twist, w), Status::Ok);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
    const Eigen::Vector3d none = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // the roller passes make the speed ripple: average 1 s
    for (int k = 0; k < 2000; ++k) {
      // Hold the arm with a joint PD so it does not fall over.
      tau = zero;
      tau.tail(model.armDofs()) = 200.0 * (s.q0 - engine.q()).tail(model.armDofs()) -
                                  20.0 * engine.qd().tail(model.armDofs());
      const EngineInput in{tau, none, w, zero, nullptr, 0};
      ASSERT_EQ(engine.step(in), Status::Ok) << engine.faultMessage();
      if (k >= 1000) mean += bodyTwistFromBaseRates(engine.q()[2], engine.qd().head<3>()) / 1000.0;
    }
    const Eigen::Vector3d achieved = mean;
    EXPECT_LT((achieved - twist).norm(), 0.05 * twist.norm() + 0.005)
        << "commanded " << twist.transpose() << ", achieved " << achieved.transpose();
    EXPECT_LT(engine.chassisTilt().cwiseAbs().maxCoeff(), 0.02);
  }
}

// The engine's own step (controls, wrenches, state read-back, odometry) makes
// no heap allocation; MuJoCo's mj_step works in the mjData arena it was given.
TEST(MujocoEngine, StepIsAllocationFree) {
  const Model model = loadDefaultRobot();
  Scenario s = wholeBody();
  s.mujoco.base_pose = ScenarioMujoco::BasePose::Odometry;
  MujocoEngine engine(shareModel(model), s);
  ASSERT_EQ(engine.reset(s.q0, s.qd0), Status::Ok);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv), zero = tau;
  Eigen::VectorXd w = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(model.wheels.size()), 1.0);
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  const AppliedWrench push[1] = {AppliedWrench{model.nv - 1, Vec3::Zero(), (Vec6() << 0, 20, 0, 0, 0, 0).finished()}};
  const test::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    tau.tail(model.armDofs()) = 100.0 * (s.q0 - engine.q()).tail(model.armDofs());
    const EngineInput in{tau, none, w, zero, push, 1};
    ASSERT_EQ(engine.step(in), Status::Ok);
  }
  EXPECT_EQ(scope.count(), 0u);
}

TEST(MujocoMessages, AnErrorInsideMujocoReturnsInsteadOfExiting) {
  mujoco::installHandlers();
  const bool ok = mujoco::guarded([] { mju_error("a test error from MuJoCo"); });
  EXPECT_FALSE(ok);
  EXPECT_STREQ(mujoco::threadGuard().error, "a test error from MuJoCo");
  EXPECT_TRUE(mujoco::guarded([] {}));
}

TEST(MujocoModel, MalformedMjcfGivesMujocosMessage) {
  try {
    loadMjcfText("<mujoco><worldbody><body><geom type='sphere'/></body></worldbody>", "broken");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omniwbc
