// The C++ side of the Python binding tests (python/tests/test_reference.py):
// every quantity the bindings return, computed by the library directly for
// one state, printed as JSON with every double to 17 significant digits.
//
//   omniwbc_python_reference ROBOT_FILE "q..." "qd..." "qdd..." "wrench (6)" "point (3)"
#include <iostream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/identification/inertial_identification.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/kinematics/mecanum.hpp"

namespace {

using namespace omniwbc;

Eigen::VectorXd parse(const std::string& text, Eigen::Index n) {
  std::istringstream in(text);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(in >> v[i])) throw std::runtime_error("expected " + std::to_string(n) + " numbers: " + text);
  return v;
}

template <typename M>
nlohmann::json matrix(const M& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(row);
  }
  return j;
}

template <typename V>
nlohmann::json vec(const V& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

void ok(Status s, const char* what) {
  if (s != Status::Ok) throw std::runtime_error(std::string(what) + ": " + toString(s));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc != 7) throw std::runtime_error("usage: robot q qd qdd wrench point");
    const Model m = loadRobot(argv[1]);
    const Eigen::VectorXd q = parse(argv[2], m.nv), qd = parse(argv[3], m.nv), qdd = parse(argv[4], m.nv);
    const Vec6 F = parse(argv[5], 6);
    const Vec3 point = parse(argv[6], 3);
    const int body = m.nv - 1;
    Data d(m);
    nlohmann::json j;
    ok(forwardKinematics(m, d, q, qd), "forwardKinematics");
    j["tool_pose"] = matrix(d.oMf[static_cast<std::size_t>(m.tool_frame)].matrix());
    Matrix6X J(6, m.nv);
    ok(frameJacobian(m, d, m.tool_frame, J), "frameJacobian");
    j["tool_jacobian"] = matrix(J);
    ok(frameJacobian(m, d, m.tool_frame, J, Expressed::InLocal), "frameJacobian local");
    j["tool_jacobian_local"] = matrix(J);
    ok(pointJacobian(m, d, body, point, J), "pointJacobian");
    j["point_jacobian"] = matrix(J);
    Vec6 jdqd;
    ok(frameJdotQd(m, d, m.tool_frame, qd, jdqd), "frameJdotQd");
    j["tool_jdot_qd"] = vec(jdqd);
    Eigen::VectorXd tau(m.nv);
    ok(wrenchTorques(m, d, body, point, F, tau), "wrenchTorques");
    j["wrench_torques"] = vec(tau);
    ok(rnea(m, d, q, qd, qdd), "rnea");
    j["rnea"] = vec(d.tau);
    ok(forwardDynamics(m, d, q, qd, d.tau, Eigen::VectorXd::Zero(m.nv)), "forwardDynamics");
    j["forward_dynamics"] = vec(d.qdd);
    ok(crba(m, d, q), "crba");
    j["mass_matrix"] = matrix(d.M);
    ok(nonLinearEffects(m, d, q, qd), "nonLinearEffects");
    j["non_linear_effects"] = vec(d.bias);
    ok(gravityTorques(m, d, q), "gravityTorques");
    j["gravity"] = vec(d.gravity);
    ok(coriolisMatrix(m, d, q, qd), "coriolisMatrix");
    j["coriolis_matrix"] = matrix(d.C);
    for (const Bodies b : {Bodies::Whole, Bodies::Arm}) {
      TaskSpace ts(m, b);
      ok(computeAllTerms(m, d, q, qd, m.tool_frame), "computeAllTerms");
      ok(coriolisMatrix(m, d, q, qd), "coriolisMatrix");
      TaskSpaceOptions opt;
      opt.damping = 0.05;
      ok(computeTaskSpace(m, d, m.tool_frame, ts, opt), "computeTaskSpace");
      const std::string k = b == Bodies::Whole ? "whole" : "arm";
      j["task_space_" + k] = {{"Lambda", matrix(ts.Lambda)}, {"Jbar", matrix(ts.Jbar)}, {"N", matrix(ts.N)},
                              {"mu", matrix(ts.mu)}};
      TaskSpace ws(m, b);
      ok(crba(m, d, q), "crba");
      double mass = 0;
      ok(reflectedMass(m, d, body, point, Vec3(1, 0, 0), ws, mass), "reflectedMass");
      j["reflected_mass_" + k] = mass;
    }
    Eigen::MatrixXd H(static_cast<Eigen::Index>(m.wheels.size()), 3);
    if (!m.wheels.empty()) {
      ok(wheelMatrixAt(m, q[2], H), "wheelMatrixAt");
      j["wheel_matrix"] = matrix(H);
    }
    Eigen::Matrix<double, Eigen::Dynamic, 10> Y(m.nv, 10);
    ok(inertialRegressor(m, d, body, SE3(), q, qd, qdd, Y), "inertialRegressor");
    j["inertial_regressor"] = matrix(Y);
    std::cout << j.dump() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "omniwbc_python_reference: " << e.what() << "\n";
    return 2;
  }
}
