// Inertial parameters from motion data: the regressor against the RNEA, and
// recovery of a payload and of the base from noisy logs within their standard errors.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include <unistd.h>

#include "omniwbc/io/motion_log.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/identification/inertial_identification.hpp"
#include "support/test_robots.hpp"

namespace omniwbc {
namespace {

Inertia payload() {
  Inertia p;
  p.mass = 1.5;
  p.com = Vec3(0.01, -0.02, 0.05);
  p.I_com << 0.004, 0.0003, -0.0002, 0.0003, 0.005, 0.0001, -0.0002, 0.0001, 0.003;
  return p;
}

/// The robot with a payload rigidly attached at a frame.
Model withPayload(Model m, int frame, const Inertia& p) {
  const Frame& f = m.frames[frame];
  m.body_inertia[f.body] = m.body_inertia[f.body] + p.expressedIn(f.placement);
  return m;
}

TEST(InertialRegressor, YpiIsTheTorqueOfTheBody) {
  for (const auto& [label, m] : test::allTestRobots()) {
    Data d(m);
    std::mt19937 rng(1);
    Eigen::Matrix<double, Eigen::Dynamic, 10> Y(m.nv, 10);
    for (int s = 0; s < 50; ++s) {
      const int frame = static_cast<int>(rng() % m.frames.size());
      const Model mp = withPayload(m, frame, payload());
      Data dp(mp);
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVelocity(m, rng),
                            qdd = test::randomVelocity(m, rng, 2.0);
      EXPECT_EQ(rnea(m, d, q, qd, qdd), Status::Ok);
      const Eigen::VectorXd tau0 = d.tau;
      EXPECT_EQ(rnea(mp, dp, q, qd, qdd), Status::Ok);
      ASSERT_EQ(inertialRegressor(m, d, m.frames[frame].body, m.frames[frame].placement, q, qd, qdd, Y), Status::Ok);
      EXPECT_LT((Y * toParameters(payload()) - (dp.tau - tau0)).norm(), 1e-9 * std::max(1.0, dp.tau.norm())) << label;
    }
  }
}

std::vector<MotionSample> noisyLog(const Model& truth, double sigma, unsigned seed) {
  const Trajectory tr = excitationTrajectory(truth, 20.0, 0.01, seed);
  Data d(truth);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<MotionSample> log;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    EXPECT_EQ(rnea(truth, d, tr.q[k], tr.qd[k], tr.qdd[k]), Status::Ok);
    Eigen::VectorXd tau = d.tau;
    for (int j = 0; j < tau.size(); ++j) tau[j] += noise(rng);
    log.push_back({tr.q[k], tr.qd[k], tr.qdd[k], tau});
  }
  return log;
}

TEST(InertialIdentification, ExcitationStaysWithinTheJointLimits) {
  const Model m = loadDefaultRobot();
  const Trajectory tr = excitationTrajectory(m, 20.0, 0.01, 3);
  for (const auto& q : tr.q)
    for (int j = 3; j < m.nv; ++j) {
      EXPECT_GE(q[j], m.limits[j].q_min);
      EXPECT_LE(q[j], m.limits[j].q_max);
    }
}

TEST(InertialIdentification, RecoversAPayloadWithinItsStandardErrors) {
  const Model m = loadDefaultRobot();
  const Model truth = withPayload(m, m.tool_frame, payload());
  const InertiaEstimate est = identifyInertia(m, InertiaTarget::Payload, m.tool_frame, noisyLog(truth, 0.05, 7));
  const InertialParameters pi = toParameters(payload());
  for (int k = 0; k < 10; ++k) {
    EXPECT_LT(std::abs(est.value[k] - pi[k]), 4.0 * est.standard_error[k]) << est.names[k];
    EXPECT_GT(est.standard_error[k], 0.0);
  }
  EXPECT_NEAR(est.inertia.mass, 1.5, 0.05);
  EXPECT_TRUE(est.physically_consistent) << est.consistency;
  EXPECT_NEAR(est.residual_rms, 0.05, 0.01);  // the residual is the injected noise
}

/// A "true" robot whose chassis differs from the model's, and its planar
/// parameters [m, m c_x, m c_y, Izz about V].
Model alteredBase(const Model& m, Eigen::Vector4d& expected) {
  Model truth = m;
  Inertia& ch = truth.body_inertia[Model::kChassisBody];
  ch.mass = 190.0;
  ch.com = Vec3(-0.03, 0.012, -0.1);
  ch.I_com(2, 2) = 9.5;
  expected << ch.mass, ch.mass * ch.com.x(), ch.mass * ch.com.y(),
      ch.I_com(2, 2) + ch.mass * (ch.com.x() * ch.com.x() + ch.com.y() * ch.com.y());
  return truth;
}

TEST(InertialIdentification, RecoversTheBaseWithinItsStandardErrors) {
  const Model m = loadDefaultRobot();
  Eigen::Vector4d expected;
  const Model truth = alteredBase(m, expected);
  const InertiaEstimate est = identifyInertia(m, InertiaTarget::Base, -1, noisyLog(truth, 0.5, 8));
  for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(est.value[k] - expected[k]), 4.0 * est.standard_error[k]) << est.names[k];
  EXPECT_TRUE(est.physically_consistent);
}

/// A time-stepping simulation: the forward dynamics of the true robot at 1 kHz
/// (semi-implicit Euler) under a computed-torque tracking controller of the
/// excitation, logged like a real robot: encoders with 1e-6 rad noise and
/// quantisation, torque sensors with noise, velocities and accelerations by
/// central differences of the encoder signal over +-20 ms, at 100 Hz.
std::vector<MotionSample> simulatedLog(const Model& truth, double tau_sigma, unsigned seed) {
  const double dt = 1e-3, duration = 20.0;
  const Trajectory ref = excitationTrajectory(truth, duration, dt, seed);
  Data d(truth);
  std::mt19937 rng(seed);
  std::normal_distribution<double> enc(0.0, 1e-6), torque(0.0, tau_sigma);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(truth.nv);
  Eigen::VectorXd q = ref.q[0], qd = ref.qd[0];
  std::vector<Eigen::VectorXd> q_meas, tau_meas;
  for (std::size_t k = 0; k < ref.t.size(); ++k) {
    EXPECT_EQ(crba(truth, d, q), Status::Ok);
    const Eigen::MatrixXd M = d.M;
    EXPECT_EQ(nonLinearEffects(truth, d, q, qd), Status::Ok);
    const Eigen::VectorXd v = ref.qdd[k] + 40.0 * (ref.qd[k] - qd) + 400.0 * (ref.q[k] - q);
    const Eigen::VectorXd tau = M * v + d.bias;
    Eigen::VectorXd qm = q, tm = tau;
    for (int j = 0; j < truth.nv; ++j) {
      qm[j] = std::round((q[j] + enc(rng)) / 1e-7) * 1e-7;  // 1e-7 rad / m quantisation
      tm[j] += torque(rng);
    }
    q_meas.push_back(qm);
    tau_meas.push_back(tm);
    EXPECT_EQ(forwardDynamics(truth, d, q, qd, tau, zero), Status::Ok);
    qd += dt * d.qdd;
    q += dt * qd;
  }
  std::vector<MotionSample> log;
  const int h = 20;  // 20 ms stencil: differentiation noise well below the signal
  for (std::size_t k = h; k + h < q_meas.size(); k += 10) {
    const Eigen::VectorXd qdot = (q_meas[k + h] - q_meas[k - h]) / (2 * h * dt);
    const Eigen::VectorXd qddot = (q_meas[k + h] - 2 * q_meas[k] + q_meas[k - h]) / (h * dt * h * dt);
    log.push_back({q_meas[k], qdot, qddot, tau_meas[k]});
  }
  return log;
}

TEST(InertialIdentification, RecoversAPayloadFromASimulatedNoisyLog) {
  const Model m = loadDefaultRobot();
  const Model truth = withPayload(m, m.tool_frame, payload());
  const InertiaEstimate est = identifyInertia(m, InertiaTarget::Payload, m.tool_frame, simulatedLog(truth, 0.05, 12));
  const InertialParameters pi = toParameters(payload());
  for (int k = 0; k < 10; ++k) EXPECT_LT(std::abs(est.value[k] - pi[k]), 4.0 * est.standard_error[k]) << est.names[k];
  EXPECT_NEAR(est.inertia.mass, 1.5, 0.05);
  EXPECT_TRUE(est.physically_consistent) << est.consistency;
}

TEST(InertialIdentification, RecoversTheBaseFromASimulatedNoisyLog) {
  const Model m = loadDefaultRobot();
  Eigen::Vector4d expected;
  const Model truth = alteredBase(m, expected);
  const InertiaEstimate est = identifyInertia(m, InertiaTarget::Base, -1, simulatedLog(truth, 0.5, 13));
  for (int k = 0; k < 4; ++k) EXPECT_LT(std::abs(est.value[k] - expected[k]), 4.0 * est.standard_error[k]) << est.names[k];
}

TEST(InertialIdentification, RefusesAMotionThatExcitesNothing) {
  const Model m = loadDefaultRobot();
  std::vector<MotionSample> still(50, {Eigen::VectorXd::Zero(m.nv), Eigen::VectorXd::Zero(m.nv),
                                       Eigen::VectorXd::Zero(m.nv), Eigen::VectorXd::Zero(m.nv)});
  for (auto& s : still) s.q[6] = -1.5;
  EXPECT_THROW(identifyInertia(m, InertiaTarget::Payload, m.tool_frame, still), Error);
}

TEST(InertialIdentification, CsvLogWithWheelTorquesGivesTheBaseForces) {
  const Model m = loadDefaultRobot();
  const std::vector<MotionSample> log = noisyLog(m, 0.0, 9);
  const std::string path = ::testing::TempDir() + "omniwbc_log_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream f(path);
    f << "t";
    for (const char* p : {"q", "qd", "qdd"})
      for (int j = 0; j < m.nv; ++j) f << "," << p << j;
    for (int j = 3; j < m.nv; ++j) f << ",tau" << j;
    for (int w = 0; w < 4; ++w) f << ",w" << w;
    f << "\n";
    f.precision(17);
    for (std::size_t k = 0; k < 200; ++k) {
      const auto& s = log[k];
      f << k * 0.01;
      for (const auto* v : {&s.q, &s.qd, &s.qdd})
        for (int j = 0; j < m.nv; ++j) f << "," << (*v)[j];
      for (int j = 3; j < m.nv; ++j) f << "," << s.tau[j];
      // Minimum-norm wheel torques with H(phi)^T tau_w = tau_v.
      const double c = std::cos(s.q[2]), sn = std::sin(s.q[2]);
      Eigen::Matrix3d Rt;
      Rt << c, sn, 0, -sn, c, 0, 0, 0, 1;
      const Eigen::MatrixXd H = m.wheel_matrix * Rt;
      const Eigen::VectorXd tw = H * (H.transpose() * H).inverse() * s.tau.head<3>();
      for (int w = 0; w < 4; ++w) f << "," << tw[w];
      f << "\n";
    }
  }
  const std::vector<MotionSample> back = loadMotionLog(m, path);
  std::remove(path.c_str());
  ASSERT_EQ(back.size(), 200u);
  for (std::size_t k = 0; k < back.size(); ++k) EXPECT_LT((back[k].tau - log[k].tau).norm(), 1e-9);
}

}  // namespace
}  // namespace omniwbc
