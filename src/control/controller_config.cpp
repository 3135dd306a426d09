#include "omniwbc/control/controller_config.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "omniwbc/control/damping_design.hpp"
#include "omniwbc/core/text.hpp"

#include "omniwbc/core/error.hpp"

namespace omniwbc {

namespace {
void require(bool ok, const std::string& field, const std::string& problem) {
  if (!ok) throw Error("controller." + field, problem);
}
bool spd(const Mat6& A) {
  if (!A.allFinite() || !A.isApprox(A.transpose(), 1e-9)) return false;
  return Eigen::SelfAdjointEigenSolver<Mat6>(A).eigenvalues().minCoeff() > 0;
}
void fillVector(Eigen::VectorXd& v, int n, double value, const std::string& field) {
  if (v.size() == 0) v = Eigen::VectorXd::Constant(n, value);
  require(v.size() == n, field, cat("has ", v.size(), " entries, the model has ", n, " coordinates"));
  require(v.allFinite() && (v.array() >= 0).all(), field, "entries must be finite and >= 0");
}

const char* axisName(int j) {
  static const char* const names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  return names[j];
}
bool sameRatio(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

/// The double diagonalization gives each mode the xi of the axes it belongs to
/// (docs/control.md). Refused: different ratios on axes that K itself couples
/// (their modes mix whatever Lambda is), and, with inertia shaping (a constant
/// Lambda_d), a mode with less than kClearModeShare in the axes whose ratio it gets.
void checkModalRatios(const ControllerConfig& c) {
  const Mat6& K = c.impedance.K;
  const Vec6& xi = c.impedance.xi;
  const char* hint = "; give them the same damping ratio, or use the factorization design";
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      require(sameRatio(xi[i], xi[j]) || std::abs(K(i, j)) <= 1e-9 * std::sqrt(K(i, i) * K(j, j)), "impedance.xi",
              cat("axes ", axisName(i), " and ", axisName(j), " have different damping ratios (", xi[i], ", ", xi[j],
                  ") but K couples them (K(", i, ",", j, ") = ", K(i, j),
                  "): the double diagonalization cannot give their modes per-axis ratios", hint));
  if (!c.shaping.enabled) return;
  ModalDamping modes;
  (void)doubleDiagonalizationDamping(c.shaping.Lambda_d, K, xi, &modes);
  for (int i = 0; i < 6; ++i) {
    if (modes.share[i] >= kClearModeShare) continue;
    std::string parts;
    for (int j = 0; j < 6; ++j)
      parts += cat(j ? ", " : "", axisName(j), " ", fixed(100 * modes.participation(j, i), 0), " %");
    require(false, "impedance.xi",
            cat("with shaping.Lambda_d, mode ", i, " (omega = ", general(std::sqrt(modes.stiffness[i]), 4),
                " rad/s) is shared between axes of different damping ratios (participation ", parts,
                "): it would get xi = ", modes.xi[i], " with only ", fixed(100 * modes.share[i], 0),
                " % of it in the axes of that ratio (at least 67 % needed)", hint,
                ", or a Lambda_d that does not couple those axes"));
  }
}
}  // namespace

void applyDefaultPostureGains(const Model& model, PostureGains& posture) {
  const int nb = model.n_base, na = model.armDofs();
  posture.kp.resize(model.nv);
  posture.kd.resize(model.nv);
  posture.base_follows_task = nb > 0;
  posture.kp.head(nb).setConstant(16.0);   // 1/s^2: omega = 4 rad/s
  posture.kd.head(nb).setConstant(8.0);    // 1/s: 2 omega, critically damped
  posture.kp.tail(na).setConstant(400.0);  // omega = 20 rad/s
  posture.kd.tail(na).setConstant(40.0);
}

ControllerConfig completeConfig(const Model& model, ControllerConfig c) {
  const int nf = static_cast<int>(model.frames.size());
  if (c.mode != Bodies::Arm)
    require(model.n_base == Model::kBaseDofs, "mode", "base and whole-body modes need a mobile base");
  require(model.armDofs() > 0 || c.mode == Bodies::Base, "mode", "arm and whole-body modes need an arm");
  if (c.frame < 0) c.frame = c.mode == Bodies::Base ? model.vehicle_frame : model.tool_frame;
  require(c.frame >= 0 && c.frame < nf, "frame", cat("index ", c.frame, " out of range (0..", nf - 1, ")"));
  require(std::isfinite(c.dt) && c.dt > 0, "dt", "must be positive");
  require(spd(c.impedance.K), "impedance.K", "must be symmetric positive definite");
  require(c.impedance.xi.allFinite() && (c.impedance.xi.array() > 0).all(), "impedance.xi", "must be positive");
  if (c.shaping.enabled) require(spd(c.shaping.Lambda_d), "shaping.Lambda_d", "must be symmetric positive definite");
  if (c.impedance.design == DampingDesign::DoubleDiagonalization) checkModalRatios(c);
  if (c.mode == Bodies::Whole) {
    // Issue 15: with no posture task the base-arm self-motion is undamped (the
    // thesis' whole-body robot wound up 9 rad; the UR5e reached its torque limits).
    require(c.posture.enabled, "posture.enabled",
            "whole-body mode needs the null-space posture task to damp the self-motion of base and arm; "
            "leave its gains out for the defaults (docs/control.md)");
    if (c.posture.kp.size() == 0 && c.posture.kd.size() == 0) applyDefaultPostureGains(model, c.posture);
  }
  fillVector(c.posture.kp, model.nv, 0.0, "posture.kp");
  fillVector(c.posture.kd, model.nv, 0.0, "posture.kd");
  if (c.mode == Bodies::Whole)
    for (int i = 0; i < model.nv; ++i)
      require(c.posture.kd[i] > 0, "posture.kd",
              cat("entry ", i, " is 0: whole-body mode damps the self-motion of every coordinate (kd > 0); "
                  "leave kp and kd out for the defaults (docs/control.md)"));
  require(!c.posture.base_follows_task || (c.mode == Bodies::Whole && model.n_base > 0), "posture.base_follows_task",
          "needs the whole-body mode of a mobile manipulator");
  if (c.posture.q_desired.size() != 0) {
    require(c.posture.q_desired.size() == model.nv, "posture.q_desired",
            cat("has ", c.posture.q_desired.size(), " entries, the model has ", model.nv, " coordinates"));
    require(c.posture.q_desired.allFinite(), "posture.q_desired", "not finite");
  }
  require((c.base_limits.v_max.array() > 0).all() && (c.base_limits.a_max.array() > 0).all(), "base_limits",
          "velocity and acceleration limits must be positive");
  require(c.base_limits.lead_max.allFinite() && (c.base_limits.lead_max.array() > 0).all(), "base_limits.lead_max",
          "must be positive and finite (m/s, rad/s)");
  // The anti-windup caps how far a blocked base's command leads its velocity,
  // and so the base detector's residual: the threshold must stay below it.
  require(!(c.observer.detection && c.observer.base_threshold > 0) ||
              c.observer.base_threshold < c.base_limits.lead_max[0],
          "observer.base_threshold", "must be below base_limits.lead_max[0] (the anti-windup caps the residual)");
  require(c.base_virtual_damping.allFinite() && (c.base_virtual_damping.array() >= 0).all(),
          "base_virtual_damping", "must be finite and >= 0");
  require(c.base_decimation >= 1, "base_decimation", "must be >= 1");
  require(c.task_space.damping >= 0 && c.task_space.threshold > 0, "task_space", "damping >= 0, threshold > 0");
  // The base alone spans 3 of the 6 task directions: Lambda^-1 has rank 3 and the
  // robust mode (zero eigenvalues -> 0) gives its pseudo-inverse.
  if (c.mode == Bodies::Base && c.task_space.damping == 0) {
    c.task_space.damping = 1e-3;
    c.task_space.threshold = 1e-6;
  }
  require(std::isfinite(c.observer.gain) && c.observer.gain > 0, "observer.gain", "must be positive and finite");
  require(std::isfinite(c.observer.wrench_damping) && c.observer.wrench_damping >= 0, "observer.wrench_damping",
          "must be finite and >= 0");
  if (!c.observer.enabled) c.observer.enabled = c.mode == Bodies::Whole && model.armDofs() > 0;
  if (*c.observer.enabled) require(model.armDofs() > 0, "observer.enabled", "the observer needs an arm");
  require(!c.observer.detection || *c.observer.enabled, "observer.detection", "needs the observer (observer.enabled)");
  require(c.observer.thresholds.size() == 0 || c.observer.thresholds.size() == model.armDofs(), "observer.thresholds",
          "must have one entry per arm joint");
  for (Eigen::Index i = 0; i < c.observer.thresholds.size(); ++i)
    require(std::isfinite(c.observer.thresholds[i]) && c.observer.thresholds[i] > 0, "observer.thresholds",
            "every threshold must be positive and finite (N m)");
  require(std::isfinite(c.observer.detection_threshold) && c.observer.detection_threshold > 0,
          "observer.detection_threshold", "must be positive and finite (N m)");
  require(std::isfinite(c.observer.base_threshold) && c.observer.base_threshold >= 0, "observer.base_threshold",
          "must be finite and >= 0 (m/s; 0: off)");
  require(std::isfinite(c.observer.base_time_constant) && c.observer.base_time_constant > 0,
          "observer.base_time_constant", "must be positive and finite (s)");
  require(c.observer.detection_hold >= 1 && c.observer.detection_hold <= 1000, "observer.detection_hold",
          "must be 1 to 1000 cycles");
  if (c.arm_interface != ArmInterface::Torque)
    require(c.mode != Bodies::Base, "arm_interface", "a velocity/position arm needs mode arm or whole");
  return c;
}

}  // namespace omniwbc
