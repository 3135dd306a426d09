// The whole-body controller (control/controller.hpp) fed arbitrary states: a
// configuration chosen by the first byte (mode, arm interface, observer and
// detection, feed-forward, inertia shaping), then a sequence of operations
// (update with a state, a set point and a measured wrench; run-time changes of
// stiffness, damping, posture, measured torque; holdSafe; reset), each number
// the nominal one, a small offset from it, or a hostile value (NaN, +-inf,
// +-1e308, 1e155, a denormal, raw bytes).
//
// The documented contract (controller.hpp): update() never emits NaN; on a
// status other than Ok the output is the safe output (base command 0, wheel
// speeds 0, safe_output set); the arm torques stay within the model's tau_max
// (limit_torque is on).
#include <array>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "fuzz_common.hpp"
#include "omniwbc/control/controller.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"

namespace {

using namespace omniwbc;

struct Nominal {
  ModelPtr model = shareModel(loadDefaultRobot());
  Eigen::VectorXd q, qd;
  DesiredPose pose;
  Nominal() {
    const Model& m = *model;
    q = Eigen::VectorXd::Zero(m.nv);
    q.tail(7) << 0, -0.6, 0, -2.2, 0, 1.6, 0.8;
    qd = Eigen::VectorXd::Zero(m.nv);
    Data d(m);
    if (forwardKinematics(m, d, q) != Status::Ok) fuzz::fail("forward kinematics of the nominal state");
    pose.p = d.oMf[m.tool_frame].p;
    pose.q = Eigen::Quaterniond(d.oMf[m.tool_frame].R);
  }
};

/// OMNIWBC_FUZZ_TRACE=1 prints every operation and output (to replay a crash-* input).
const bool g_trace = std::getenv("OMNIWBC_FUZZ_TRACE") != nullptr;

void checkOutput(const Model& m, const ControllerConfig& cfg, Status s, const ControllerOutput& out) {
  if (g_trace)
    std::cerr << "  status " << toString(s) << " fault '" << out.fault << "' safe " << out.safe_output << "\n  tau "
              << out.tau.transpose() << "\n  base_velocity " << out.base_velocity.transpose() << "\n  arm_velocity "
              << out.arm_velocity.transpose() << "\n  arm_position " << out.arm_position.transpose() << "\n";
  fuzz::require(out.status == s, "ControllerOutput::status differs from update()'s");
  fuzz::require(out.tau.size() == m.nv, "tau of the wrong size");
  fuzz::require(fuzz::finite(out.tau), "the controller emits a non-finite torque");
  fuzz::require(fuzz::finite(out.base_velocity) && fuzz::finite(out.base_twist) && fuzz::finite(out.base_acceleration),
                "the controller emits a non-finite base command");
  fuzz::require(fuzz::finite(out.wheel_speeds), "the controller emits non-finite wheel speeds");
  fuzz::require(fuzz::finite(out.arm_velocity) && fuzz::finite(out.arm_position),
                "the controller emits a non-finite arm velocity or position");
  if (out.external_wrench_valid)
    fuzz::require(fuzz::finite(out.external_wrench), "a valid external wrench estimate is not finite");
  if (s != Status::Ok) {
    fuzz::require(out.safe_output, "a failed update does not give the safe output:", toString(s));
    fuzz::require(out.base_velocity.isZero(0.0) && out.base_twist.isZero(0.0) && out.wheel_speeds.isZero(0.0),
                  "the safe output does not stop the base");
    fuzz::require(out.fault != nullptr, "a failed update names no stage");
  }
  if (cfg.limit_torque)
    for (int i = Model::kBaseDofs; i < m.nv; ++i) {
      const double tau_max = m.limits[i].tau_max;
      if (std::isfinite(tau_max))
        fuzz::require(std::abs(out.tau[i]) <= tau_max * (1 + 1e-9), "an arm torque beyond tau_max");
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Nominal nominal;
  const Model& m = *nominal.model;
  fuzz::Bytes in(data, size);

  ControllerConfig cfg;
  const int c = in.byte();
  static constexpr std::array<Bodies, 3> kModes = {Bodies::Whole, Bodies::Arm, Bodies::Base};
  static constexpr std::array<ArmInterface, 3> kArm = {ArmInterface::Torque, ArmInterface::Velocity,
                                                       ArmInterface::Position};
  cfg.mode = kModes[c % 3];
  cfg.arm_interface = kArm[(c / 3) % 3];
  cfg.observer.detection = (c / 9) % 2 == 1;
  cfg.feed_forward = (c / 18) % 2 == 0;
  cfg.shaping.enabled = (c / 36) % 2 == 1;
  std::unique_ptr<Controller> ctl;
  try {
    ctl = std::make_unique<Controller>(nominal.model, cfg);
  } catch (const Error&) {
    return 0;  // a configuration the controller refuses: nothing to fuzz
  }
  cfg = ctl->config();

  Eigen::VectorXd q = nominal.q, qd = nominal.qd, v(m.nv), v2(m.nv);
  ctl->reset(q, qd);
  for (int op = 0; op < 24 && !in.empty(); ++op) {
    const int kind = in.choice(8);
    if (g_trace) std::cerr << "op " << op << ": " << kind << "\n";
    switch (kind) {
      case 0:
      case 1:
      case 2: {  // one control cycle
        if (!q.allFinite() || q.cwiseAbs().maxCoeff() > 1e3) q = nominal.q;  // else the walk sticks at NaN
        if (!qd.allFinite() || qd.cwiseAbs().maxCoeff() > 1e3) qd = nominal.qd;
        in.perturb(q, 0.5);
        in.perturb(qd, 0.5);
        DesiredPose d = nominal.pose;
        in.perturb(d.p, 0.5);
        Eigen::Vector4d coeffs = d.q.coeffs();
        in.perturb(coeffs, 0.5);
        d.q.coeffs() = coeffs;
        in.perturb(d.v);
        in.perturb(d.w);
        in.perturb(d.a);
        in.perturb(d.alpha);
        Vec6 wrench = Vec6::Zero();
        in.perturb(wrench, 20.0);
        const bool with_wrench = cfg.shaping.enabled || in.choice(2) == 1;
        if (g_trace)
          std::cerr << "  q " << q.transpose() << "\n  qd " << qd.transpose() << "\n  p " << d.p.transpose() << " quat "
                    << d.q.coeffs().transpose() << "\n";
        const Status s = ctl->update(q, qd, d, with_wrench ? &wrench : nullptr);
        checkOutput(m, cfg, s, ctl->output());
        break;
      }
      case 3: {  // stiffness
        Vec6 k(800, 800, 800, 60, 60, 60);
        in.perturb(k, 400.0);
        Mat6 K = k.asDiagonal();
        K(in.choice(6), in.choice(6)) = in.number(0.0, 50.0);
        (void)ctl->setStiffness(K);
        Vec6 xi = Vec6::Ones();
        in.perturb(xi, 0.5);
        (void)ctl->setDampingRatio(xi);
        break;
      }
      case 4: {  // posture and its gains
        v = nominal.q;
        in.perturb(v, 0.5);
        (void)ctl->setPosture(v);
        if (in.choice(2) == 1) {
          v = cfg.posture.kp;
          v2 = cfg.posture.kd;
          in.perturb(v, 50.0);
          in.perturb(v2, 10.0);
          (void)ctl->setPostureGains(v, v2);
        }
        break;
      }
      case 5: {  // measured joint torques for the observer
        v = Eigen::VectorXd::Zero(m.nv);
        in.perturb(v, 20.0);
        ctl->setMeasuredTorque(v);
        ctl->setExpectedInteraction(in.choice(2) == 1);
        break;
      }
      case 6: {  // a watchdog's hold
        v = q;
        v2 = qd;
        in.perturb(v, 0.5);
        in.perturb(v2, 0.5);
        if (in.choice(2) == 0) ctl->holdSafe("fuzz");
        else ctl->holdSafe("fuzz", v, v2);
        const ControllerOutput& out = ctl->output();
        fuzz::require(out.status != Status::Ok, "holdSafe gives status Ok");
        checkOutput(m, cfg, out.status, out);
        break;
      }
      default: {  // restart from a measured state
        v = q;
        v2 = qd;
        in.perturb(v, 0.5);
        in.perturb(v2, 0.5);
        ctl->reset(v, v2);
        if (in.choice(2) == 1) ctl->clearCollision();
        break;
      }
    }
  }
  return 0;
}
