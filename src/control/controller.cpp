#include "omniwbc/control/controller.hpp"

#include "omniwbc/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "omniwbc/control/damping_design.hpp"
#include "omniwbc/control/impedance_law.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"

namespace omniwbc {

namespace {
/// Relative off-diagonal residual at which the Jacobi sweeps on Lambda stop
/// (per pair, beside the diagonal): from the last cycle's eigenvectors about one
/// sweep gets there, and sqrtMatrix() corrects for the residual to second order
/// (accuracy and sweeps measured: docs/control.md, "Lambda^1/2 in the 1 kHz loop").
constexpr double kLambdaRootTolerance = 1e-5;
}  // namespace

Controller::Controller(ModelPtr model, ControllerConfig config)
    : Controller(modelOf(model, "Controller"), model, std::move(config)) {}

Controller::Controller(const Model& model, ModelPtr owner, ControllerConfig config)
    : owner_(std::move(owner)), model_(model), cfg_(completeConfig(model, std::move(config))), data_(model), ts_(model, cfg_.mode),
      base_(model), arm_(model) {
  const int nv = model.nv, na = model.armDofs();
  out_.tau = Eigen::VectorXd::Zero(nv);
  out_.wheel_speeds = Eigen::VectorXd::Zero(static_cast<int>(model.wheels.size()));
  out_.arm_velocity = Eigen::VectorXd::Zero(na);
  out_.arm_position = Eigen::VectorXd::Zero(na);
  tau_sel_ = Eigen::VectorXd::Zero(ts_.n);
  tau_n_ = Eigen::VectorXd::Zero(ts_.n);
  work_ = Eigen::VectorXd::Zero(ts_.n);
  y_base_ = Eigen::VectorXd::Zero(nv);
  c_base_ = Eigen::VectorXd::Zero(nv);
  tau_prev_ = Eigen::VectorXd::Zero(nv);
  q_valid_ = Eigen::VectorXd::Zero(nv);
  work_hold_ = Eigen::VectorXd::Zero(na);
  posture_from_state_ = cfg_.posture.q_desired.size() == 0;
  if (posture_from_state_) cfg_.posture.q_desired = Eigen::VectorXd::Zero(nv);
  q_ref_ = cfg_.posture.q_desired;
  qd_ref_ = Eigen::VectorXd::Zero(nv);
  if (!posture_from_state_)
    if (const Status s = postureChanged(); s != Status::Ok)
      throw Error("posture.q_desired", std::string("forward kinematics failed: ") + toString(s));
  if (cfg_.shaping.enabled) Lambda_d_inv_ = cfg_.shaping.Lambda_d.llt().solve(Mat6::Identity());
  K_sqrt_ = symmetricSqrt(cfg_.impedance.K);
  tau_applied_ = Eigen::VectorXd::Zero(nv);
  tau_measured_ = Eigen::VectorXd::Zero(nv);
  qd_n_ = Eigen::VectorXd::Zero(nv);
  cqd_ = bias_ = Eigen::VectorXd::Zero(nv);
  if (cfg_.observer.enabled.value_or(false)) observer_.emplace(model, Eigen::VectorXd::Constant(na, cfg_.observer.gain));
  if (cfg_.observer.enabled.value_or(false) && cfg_.observer.detection)
    detector_.emplace(model,
                      cfg_.observer.thresholds.size() ? cfg_.observer.thresholds
                                                      : Eigen::VectorXd::Constant(na, cfg_.observer.detection_threshold),
                      cfg_.observer.detection_hold);
  if (cfg_.observer.enabled.value_or(false) && cfg_.observer.detection && model.n_base > 0 &&
      cfg_.observer.base_threshold > 0)
    base_detector_.emplace(cfg_.observer.base_threshold, cfg_.observer.base_time_constant, cfg_.observer.detection_hold);
}

void Controller::setMeasuredTorque(const Eigen::Ref<const Eigen::VectorXd>& tau) noexcept {
  have_measured_ = tau.size() == model_.nv && tau.allFinite() && tau_measured_.size() == model_.nv;
  if (have_measured_) tau_measured_ = tau;
}

Eigen::Vector2d baseBackOffDisplacement(const CollisionReactionConfig& reaction, const ControllerOutput& out) noexcept {
  if (!(reaction.base_back_off > 0) || out.collision_joint != Model::kChassisBody) return Eigen::Vector2d::Zero();
  return reaction.base_back_off * out.base_contact_away;  // zero when the detector gave no direction
}

void Controller::backOffBase(const Eigen::Vector2d& displacement, double speed) noexcept {
  if (!displacement.allFinite() || !std::isfinite(speed) || !(speed > 0)) return;
  back_off_displacement_ = displacement;
  back_off_speed_ = speed;
  back_off_ = true;
  back_off_started_ = false;
}

void Controller::clearCollision() noexcept {
  if (detector_) detector_->clear();
  if (base_detector_) base_detector_->clear();
  out_.collision = false;
  out_.collision_joint = -1;
  out_.base_contact_away.setZero();
}

void Controller::reset(const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  if (q.size() != model_.nv || qd.size() != model_.nv || !q.allFinite() || !qd.allFinite()) return;
  base_.reset(cfg_.mode == Bodies::Arm ? Eigen::Vector3d::Zero() : Eigen::Vector3d(qd.head<3>()));
  arm_.reset(q.tail(model_.armDofs()), qd.tail(model_.armDofs()));
  cycle_ = 0;
  have_prev_ = false;  // the torque-rate limit restarts from the next command
  if (observer_) {
    observer_->restart();  // reset() is noexcept and may run in the loop: no new observer
    out_.external_wrench.setZero();
    out_.external_wrench_valid = false;
  }
  if (base_detector_) base_detector_->restart(qd.head<2>());
}

void Controller::resume(const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  const Eigen::VectorXd& last = out_.tau;
  const bool continuous = last.size() == model_.nv && last.allFinite();
  reset(q, qd);
  if (continuous) {  // tau_prev_ is preallocated (nv): no allocation
    tau_prev_ = last;
    have_prev_ = true;
  }
}

Status Controller::setPosture(const Eigen::Ref<const Eigen::VectorXd>& q_desired) noexcept {
  if (q_desired.size() != model_.nv) return Status::InvalidSize;
  if (!q_desired.allFinite()) return Status::NonFinite;
  cfg_.posture.q_desired = q_desired;
  posture_from_state_ = false;
  return postureChanged();
}

Status Controller::postureChanged() noexcept {
  q_ref_ = cfg_.posture.q_desired;
  qd_ref_.setZero();
  if (!cfg_.posture.base_follows_task) return Status::Ok;
  // ^V T_E at the desired arm posture: forward kinematics with the base at the origin.
  q_ref_.head<3>().setZero();
  const Status s = bodyPlacements(model_, data_, q_ref_);
  q_ref_ = cfg_.posture.q_desired;
  if (s != Status::Ok) return s;
  const Frame& f = model_.frames[cfg_.frame];
  X_VE_posture_ = data_.oMi[Model::kChassisBody].inverse() * (data_.oMi[f.body] * f.placement);
  return Status::Ok;
}

void Controller::planarBaseReference(const DesiredPose& desired, Vec3& p_V, double& yaw,
                                     Eigen::Vector3d& rate) const noexcept {
  // ^S T_V,ref = ^S T_D (^V T_E)^-1, projected on the plane (x, y, yaw), and its
  // rates from the desired twist: p-dot_V = v_D - omega_D x (p_D - p_V), phi-dot = omega_z.
  const Mat3 R = desired.q.toRotationMatrix() * X_VE_posture_.R.transpose();
  p_V = desired.p - R * X_VE_posture_.p;
  yaw = std::atan2(R(1, 0), R(0, 0));
  const Vec3 v_V = desired.v - desired.w.cross(desired.p - p_V);
  rate << v_V.x(), v_V.y(), desired.w.z();
}

Eigen::Vector3d Controller::baseReferenceRate(const DesiredPose& desired) const noexcept {
  if (!cfg_.posture.base_follows_task || posture_from_state_)
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 p_V;
  double yaw;
  Eigen::Vector3d rate;
  planarBaseReference(desired, p_V, yaw, rate);
  return rate;
}

void Controller::baseReference(const Eigen::Ref<const Eigen::VectorXd>& q, const DesiredPose& desired) noexcept {
  Vec3 p_V;
  double yaw;
  Eigen::Vector3d rate;
  planarBaseReference(desired, p_V, yaw, rate);
  q_ref_[0] = p_V.x();
  q_ref_[1] = p_V.y();
  q_ref_[2] = q[2] + std::remainder(yaw - q[2], 2.0 * M_PI);
  qd_ref_.head<3>() = rate;
}

Status checkStiffness(const Mat6& K) noexcept {
  if (!K.allFinite()) return Status::NonFinite;
  if (!K.isApprox(K.transpose(), 1e-9) || Eigen::LLT<Mat6>(K).info() != Eigen::Success) return Status::Singular;
  return Status::Ok;
}

Status Controller::setStiffness(const Mat6& K) noexcept {
  if (const Status s = checkStiffness(K); s != Status::Ok) return s;
  cfg_.impedance.K = K;
  K_sqrt_ = symmetricSqrt(K);
  return Status::Ok;
}

Status Controller::setDampingRatio(const Vec6& xi) noexcept {
  if (!xi.allFinite()) return Status::NonFinite;
  if (!(xi.array() > 0).all()) return Status::Singular;
  cfg_.impedance.xi = xi;
  return Status::Ok;
}

Status Controller::setPostureGains(const Eigen::Ref<const Eigen::VectorXd>& kp,
                                   const Eigen::Ref<const Eigen::VectorXd>& kd) noexcept {
  if (kp.size() != model_.nv || kd.size() != model_.nv) return Status::InvalidSize;
  if (!kp.allFinite() || !kd.allFinite() || (kp.array() < 0).any() || (kd.array() < 0).any()) return Status::NonFinite;
  // Whole mode damps the self-motion of every coordinate (completeConfig, issue 15).
  if (cfg_.mode == Bodies::Whole && !(kd.array() > 0).all()) return Status::Singular;
  cfg_.posture.kp = kp;
  cfg_.posture.kd = kd;
  return Status::Ok;
}

void Controller::holdSafe(const char* reason, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  const int nv = model_.nv, n0 = model_.n_base, na = model_.armDofs();
  if (q.size() != nv || qd.size() != nv || !q.allFinite() || !qd.allFinite() || crba(model_, data_, q) != Status::Ok ||
      gravityTorques(model_, data_, q) != Status::Ok || !data_.gravity.allFinite()) {
    holdSafe(reason);
    return;
  }
  q_valid_ = q;
  have_valid_ = true;
  // Gravity at q and damping of the arm's joint rates, M-weighted as the posture task (eq. 3.11).
  constexpr double kHoldDamping = 10.0;  // 1/s where the posture task has none
  for (int j = 0; j < na; ++j) {
    const double kd = cfg_.posture.kd[n0 + j] > 0 ? cfg_.posture.kd[n0 + j] : kHoldDamping;
    work_hold_[j] = kd * qd[n0 + j];
  }
  out_.tau.setZero();
  out_.tau.tail(na) = data_.gravity.tail(na);
  out_.tau.tail(na).noalias() -= data_.M.bottomRightCorner(na, na) * work_hold_;  // no temporary: allocation-free
  const bool damped = out_.tau.allFinite();
  out_.limits = 0;
  safeOutput(Status::NotAvailable, damped);  // base command 0, the torque limits; gravity alone if not finite
  out_.status = Status::NotAvailable;
  out_.fault = reason;
  out_.fault_index = -1;
}

void Controller::holdSafe(const char* reason) noexcept {
  out_.limits = 0;
  safeOutput(Status::NotAvailable);
  out_.status = Status::NotAvailable;
  out_.fault = reason;
  out_.fault_index = -1;
}

Status Controller::checkInput(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const Vec6* wrench_ext) noexcept {
  const int nv = model_.nv;
  if (q.size() != nv) return fail(Status::InvalidSize, "input q", static_cast<int>(q.size()));
  if (qd.size() != nv) return fail(Status::InvalidSize, "input qd", static_cast<int>(qd.size()));
  // Finite and within any physical range (kMaxInput*): a finite absurd state
  // (q = 1e308, found by fuzz_controller) gave NaN arm commands with status Ok.
  for (int i = 0; i < nv; ++i)
    if (!std::isfinite(q[i])) return fail(Status::NonFinite, "input q", i);
  for (int i = 0; i < nv; ++i)
    if (std::abs(q[i]) > kMaxInputPosition) return fail(Status::OutOfRange, "input q", i);
  for (int i = 0; i < nv; ++i)
    if (!std::isfinite(qd[i])) return fail(Status::NonFinite, "input qd", i);
  for (int i = 0; i < nv; ++i)
    if (std::abs(qd[i]) > kMaxInputRate) return fail(Status::OutOfRange, "input qd", i);
  if (cfg_.shaping.enabled && !wrench_ext) return fail(Status::NotAvailable, "input wrench_ext (inertia shaping)");
  if (wrench_ext)
    for (int i = 0; i < 6; ++i) {
      if (!std::isfinite((*wrench_ext)[i])) return fail(Status::NonFinite, "input wrench_ext", i);
      if (std::abs((*wrench_ext)[i]) > kMaxInputWrench) return fail(Status::OutOfRange, "input wrench_ext", i);
    }
  return Status::Ok;
}

Status Controller::checkSetPoint(const DesiredPose& d) noexcept {
  const double c[4] = {d.q.w(), d.q.x(), d.q.y(), d.q.z()};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(c[i])) return fail(Status::NonFinite, "set point orientation", i);
  if (!(d.q.norm() > 1e-9)) return fail(Status::Singular, "set point orientation");
  const Vec3* parts[5] = {&d.p, &d.v, &d.w, &d.a, &d.alpha};
  const char* names[5] = {"set point position", "set point velocity", "set point angular velocity",
                          "set point acceleration", "set point angular acceleration"};
  const double bounds[5] = {kMaxInputPosition, kMaxInputRate, kMaxInputRate, kMaxInputAcceleration,
                            kMaxInputAcceleration};
  for (int k = 0; k < 5; ++k)
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite((*parts[k])[i])) return fail(Status::NonFinite, names[k], i);
      if (std::abs((*parts[k])[i]) > bounds[k]) return fail(Status::OutOfRange, names[k], i);
    }
  return Status::Ok;
}

Status Controller::update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          const DesiredPose& desired, const Vec6* wrench_ext) noexcept {
  out_.limits = 0;
  out_.safe_output = false;
  out_.fault = "";
  out_.fault_index = -1;
  Status s = checkInput(q, qd, wrench_ext);
  if (s == Status::Ok) s = checkSetPoint(desired);
  if (s == Status::Ok) s = runLaw(q, qd, desired, wrench_ext);
  if (s != Status::Ok) safeOutput(s);
  out_.status = s;
  tau_applied_ = out_.tau;  // what the robot applies until the next cycle (the observer's input)
  ++cycle_;
  return s;
}

// One cycle as named stages (the MuJoCo habit: mj_fwdPosition, mj_fwdVelocity,
// ...); the first that fails names itself in ControllerOutput::fault.
Status Controller::runLaw(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                          const DesiredPose& desired, const Vec6* wrench_ext) noexcept {
  if (posture_from_state_) {
    cfg_.posture.q_desired = q;
    posture_from_state_ = false;
    if (const Status s = postureChanged(); s != Status::Ok) return fail(s, "posture reference");
  }
  const bool has_base = cfg_.mode != Bodies::Arm;
  // The admittance runs this cycle (at its own rate, eq. 3.13).
  const bool admittance_now = has_base && cycle_ % cfg_.base_decimation == 0;
  Vec6 mu_v = Vec6::Zero();
  bool have_cv = false;
  if (const Status s = modelTerms(q, qd, desired); s != Status::Ok) return s;
  have_cqd_ = false;
  if (const Status s = feedForward(qd, admittance_now, mu_v, have_cv); s != Status::Ok) return fail(s, "feed-forward mu v");
  observe(qd);  // C qd from the feed-forward's pass when it ran
  if (const Status s = primaryTask(wrench_ext, mu_v); s != Status::Ok) return fail(s, "impedance law");
  if (const Status s = secondaryTask(q, qd, desired); s != Status::Ok) return fail(s, "null-space posture task");
  assembleTorques(q, qd);
  if (has_base) {
    if (const Status s = baseAdmittance(q, qd, admittance_now, have_cv); s != Status::Ok) return fail(s, "base admittance");
  } else {
    out_.base_acceleration.setZero();
    out_.base_velocity.setZero();
    out_.base_twist.setZero();
    out_.wheel_speeds.setZero();
  }
  limitArmTorques();
  armInterface();
  if (!out_.tau.allFinite() || !out_.base_velocity.allFinite() || !out_.base_twist.allFinite() ||
      !out_.wheel_speeds.allFinite())
    return fail(Status::NonFinite, "output check");
  return Status::Ok;
}

Status Controller::fail(Status s, const char* stage, int index) noexcept {
  out_.fault = stage;
  out_.fault_index = index;
  return s;
}

Status Controller::modelTerms(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                              const DesiredPose& desired) noexcept {
  // The law needs no bias (C enters only through coriolisProduct); a velocity
  // or position arm's admittance does.
  const bool need_bias = cfg_.arm_interface != ArmInterface::Torque;
  if (const Status s = computeAllTerms(model_, data_, q, qd, cfg_.frame, need_bias); s != Status::Ok)
    return fail(s, "model terms (computeAllTerms)");
  q_valid_ = q;
  have_valid_ = true;
  // mu enters only as mu v (the feed-forward), and C only as C y: both come from
  // O(n) products (coriolisProduct) instead of forming C and mu.
  TaskSpaceOptions opt = cfg_.task_space;
  opt.with_mu = false;
  opt.with_jdot = cfg_.feed_forward || cfg_.shaping.enabled;
  opt.with_nullspace = false;  // tau_n = -N (M grad V) as a product (nullspaceProject)
  // computeAllTerms left the frame's Jacobian in data.J.
  if (const Status s = computeTaskSpace(model_, data_, cfg_.frame, data_.J, ts_, opt); s != Status::Ok)
    return fail(s, "task space");
  out_.condition = ts_.condition;
  const Vec6 twist = data_.J * qd;  // the whole task-frame twist (the held bodies may still move)
  if (const Status s = poseError(data_.oMf[cfg_.frame], twist, desired, out_.error); s != Status::Ok)
    return fail(s, "pose error (set point)");
  return Status::Ok;
}

Status Controller::feedForward(const Eigen::Ref<const Eigen::VectorXd>& qd, bool admittance_now, Vec6& mu_v,
                               bool& have_cv) noexcept {
  // The admittance needs C_v qd_v, the base rows of C(q, qd) [qd_v; 0]
  // (eq. 3.13): computed with mu v when both are due.
  if (admittance_now) y_base_.head<3>() = qd.head<3>();  // its arm rows stay 0
  if (!(cfg_.feed_forward || cfg_.shaping.enabled)) return Status::Ok;
  // Feed-forward: mu v_t; inertia shaping: mu (J_x qd) = mu (x-tilde-dot + v_t). In S axes.
  const Mat3& R = out_.error.R_SD;
  const Vec6 v_D = cfg_.shaping.enabled ? Vec6(out_.error.xd + out_.error.v_t) : out_.error.v_t;
  Vec6 v_S;
  v_S << R * v_D.head<3>(), R * v_D.tail<3>();
  // With the null-space coupling (below), in the same C y pass: y = J-bar v + qd_n.
  const bool coupled = nullspaceVelocity(qd);
  if (v_S.isZero(0.0) && !coupled) return Status::Ok;
  const VecRef y0(qd_n_.head(ts_.n));
  const VecRef y_base(y_base_);
  Eigen::Ref<Eigen::VectorXd> c_base(c_base_);
  // The observer's C qd in the same pass.
  const VecRef y_qd(qd);
  Eigen::Ref<Eigen::VectorXd> c_qd(cqd_);
  const bool with_qd = observer_.has_value();
  const Status s = taskCoriolisProductWith(model_, data_, ts_, v_S, y0, mu_v, admittance_now ? &y_base : nullptr,
                                           admittance_now ? &c_base : nullptr, with_qd ? &y_qd : nullptr,
                                           with_qd ? &c_qd : nullptr);
  have_cv = admittance_now && s == Status::Ok;
  have_cqd_ = with_qd && s == Status::Ok;
  return s;
}

// The task's share of the null-space motion (docs/control.md, "Null-space
// coupling"): mu v assumes qd = J-bar x-dot, but a redundant robot also moves
// by qd_n = qd - J-bar J qd (the posture task, the base following the set
// point), which reaches the task through C and J-dot:
//     Lambda x-ddot = F - mu x-dot - eta_n,  eta_n = J-bar^T (C qd_n) - Lambda J-dot qd_n
// (from M qdd + C qd = J^T F + N^T tau_0 and J M^-1 N^T = 0). The
// feed-forward adds eta_n, which makes the task's closed loop exact again.
// qd_n into qd_n_.head(n) (zero without redundancy); true when it is not zero.
bool Controller::nullspaceVelocity(const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  const int o = ts_.offset, n = ts_.n;
  auto v = qd_n_.head(n);  // a buffer of nv: the selection may change with the mode, no allocation
  if (n <= 6) {            // no redundancy: no null-space motion
    v.setZero();
    return false;
  }
  v = qd.segment(o, n);
  const Vec6 xdot = ts_.J * v;
  v.noalias() -= ts_.Jbar * xdot;
  return !v.isZero(0.0);
}

Status Controller::primaryTask(const Vec6* wrench_ext, const Vec6& mu_v) noexcept {
  // The control law under 3.9, or 2.61 with inertia shaping.
  const Mat6 Lambda_design =
      cfg_.shaping.enabled ? cfg_.shaping.Lambda_d : taskMatrixInD(out_.error.R_SD, ts_.Lambda);
  if (cfg_.impedance.design == DampingDesign::Factorization) {
    // Warm-started: about one Jacobi sweep a cycle (see kLambdaRootTolerance).
    lambda_eigen_.compute(Lambda_design, kLambdaRootTolerance);
    D_ = factorizationDampingFromRoots(lambda_eigen_.sqrtMatrix(), K_sqrt_, cfg_.impedance.xi);
  } else {
    D_ = doubleDiagonalizationDamping(Lambda_design, cfg_.impedance.K, cfg_.impedance.xi);
  }
  return cfg_.shaping.enabled
             ? impedanceTorqueShaped(model_, data_, ts_, out_.error, cfg_.impedance.K, D_, Lambda_d_inv_, *wrench_ext,
                                     tau_sel_, &mu_v)
             : impedanceTorque(model_, data_, ts_, out_.error, cfg_.impedance.K, D_, cfg_.feed_forward, tau_sel_,
                               &mu_v, &Lambda_design);
}

Status Controller::secondaryTask(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                 const DesiredPose& desired) noexcept {
  // Eqs. 3.11-3.12, not for the base alone (3 DOF, no redundancy).
  if (!cfg_.posture.enabled || cfg_.mode == Bodies::Base) return Status::Ok;
  if (cfg_.posture.base_follows_task) baseReference(q, desired);
  const int o = ts_.offset, n = ts_.n;
  if (const Status s = nullspaceTorque(model_, data_, ts_, q, qd, q_ref_, cfg_.posture.kp.segment(o, n),
                                       cfg_.posture.kd.segment(o, n), work_, tau_n_, &qd_ref_);
      s != Status::Ok)
    return s;
  tau_sel_ += tau_n_;
  return Status::Ok;
}

void Controller::assembleTorques(const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  out_.tau.setZero();
  out_.tau.segment(ts_.offset, ts_.n) = tau_sel_;
  if (cfg_.mode != Bodies::Base) return;
  // The arm is held: gravity plus a joint-space PD to the posture.
  for (int j = model_.n_base; j < model_.nv; ++j)
    out_.tau[j] = data_.gravity[j] - cfg_.posture.kp[j] * (q[j] - cfg_.posture.q_desired[j]) - cfg_.posture.kd[j] * qd[j];
}

Status Controller::baseAdmittance(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd, bool admittance_now,
                                  bool have_cv) noexcept {
  // The admittance interface of the base (eq. 3.13), at its own rate.
  const double phi = q[2];
  if (admittance_now) {
    const Eigen::Vector3d damping_force = base_.dampingForce(phi, cfg_.base_virtual_damping);
    if (!have_cv)
      if (const Status s = coriolisProduct(model_, data_, y_base_, c_base_); s != Status::Ok) return s;
    // With the observer: the estimated push on the task frame acts on the base
    // as on a torque-controlled one (J_v^T F-hat), so the whole body yields F/K.
    Eigen::Vector3d tau_v = out_.tau.head<3>();
    if (cfg_.mode == Bodies::Whole && cfg_.observer.feed_base && out_.external_wrench_valid)
      tau_v.noalias() += data_.J.leftCols<3>().transpose() * out_.external_wrench;
    if (const Status s = admittanceAccelerationFrom(data_, c_base_.head<3>(), tau_v,
                                                    out_.base_acceleration, damping_force);
        s != Status::Ok)
      return s;
    // The brake (a stop reaction): to rest in one base period, clipped to a_max by the step.
    const double Tb = cfg_.dt * cfg_.base_decimation;
    if (base_brake_) out_.base_acceleration = -base_.velocity() / Tb;
    if (base_brake_ && back_off_) {
      // The back-off: towards the target at the speed that can still stop in
      // the distance left at a_max (v = sqrt(2 a d)), capped at the back-off speed.
      const double a = std::min(cfg_.base_limits.a_max[0], cfg_.base_limits.a_max[1]);
      if (!back_off_started_) {
        back_off_target_ = q.head<2>() + back_off_displacement_;
        back_off_started_ = true;
        back_off_cycles_ = 0;
        const double T = back_off_displacement_.norm() / back_off_speed_ + back_off_speed_ / a + 1.0;
        back_off_max_cycles_ = static_cast<long>(std::min(T, 1e6) / Tb) + 1;
      }
      const Eigen::Vector2d left = back_off_target_ - q.head<2>();
      const double d = left.norm();
      if (d < 5e-3 || ++back_off_cycles_ > back_off_max_cycles_) {
        back_off_ = false;  // there, or out of time: the brake holds from here
      } else {
        const double v = std::min(back_off_speed_, std::sqrt(2.0 * a * d));
        out_.base_acceleration.head<2>() = (Eigen::Vector2d(left / d * v) - base_.velocity().head<2>()) / Tb;
      }
    }
    out_.limits |= base_.step(phi, out_.base_acceleration, cfg_.dt * cfg_.base_decimation, cfg_.base_limits);
    // Anti-windup: never further ahead of the measured base than lead_max.
    out_.limits |= base_.limitLead(qd.head<3>(), cfg_.base_limits.lead_max);
  }
  out_.base_velocity = base_.velocity();
  out_.base_twist = base_.bodyTwist(phi);
  if (!model_.wheels.empty()) return base_.wheelSpeeds(model_, phi, out_.wheel_speeds);
  return Status::Ok;
}

// The generalized-momentum observer (estimation/momentum_observer.hpp): its
// residual from the torques of the last cycle, and the external wrench at the
// task frame. Needs M, b = C q-dot + g and J of modelTerms (updateFromMass:
// no Coriolis matrix). A failure only invalidates the estimate: the law runs on without it.
void Controller::observe(const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  out_.external_wrench_valid = false;
  if (!observer_) return;
  // b = C qd + g: C qd from the feed-forward's pass, or a pass of its own.
  if (!have_cqd_ && coriolisProduct(model_, data_, qd, cqd_) != Status::Ok) return;
  bias_ = cqd_ + data_.gravity;
  const Status so = observer_->updateFromMass(data_.M, qd, bias_, have_measured_ ? tau_measured_ : tau_applied_, cfg_.dt);
  have_measured_ = false;
  if (so != Status::Ok) return;
  out_.external_wrench_valid =
      observer_->wrenchAt(data_.J, cfg_.observer.wrench_damping, out_.external_wrench) == Status::Ok;
  if (detector_ && detector_->update(observer_->residual(), expected_interaction_) == Status::Ok) {
    if (!out_.collision && detector_->detected()) out_.collision_joint = detector_->joint();
    out_.collision = out_.collision || detector_->detected();
    out_.collision_ratio = detector_->ratio();
  }
  // The chassis: the base command held over the last cycle against the measured base rates.
  if (base_detector_ && base_detector_->update(out_.base_velocity.head<2>(), qd.head<2>(), cfg_.dt,
                                               expected_interaction_) == Status::Ok) {
    if (!out_.collision && base_detector_->detected()) {
      out_.collision_joint = Model::kChassisBody;
      const Eigen::Vector2d& r = base_detector_->residual();
      out_.base_contact_away = r.norm() > 0 ? Eigen::Vector2d(-r / r.norm()) : Eigen::Vector2d::Zero();
    }
    out_.collision = out_.collision || base_detector_->detected();
    out_.collision_ratio = std::max(out_.collision_ratio, base_detector_->ratio());
  }
}

void Controller::armInterface() noexcept {
  if (cfg_.arm_interface == ArmInterface::Torque || model_.armDofs() == 0) return;
  out_.limits |= arm_.step(model_, data_, out_.tau.tail(model_.armDofs()), cfg_.dt);
  out_.arm_velocity = arm_.velocity();
  out_.arm_position = arm_.position();
}

void Controller::limitArmTorques() noexcept {
  for (int j = model_.n_base; j < model_.nv; ++j) {
    const JointLimits& l = model_.limits[j];
    double t = out_.tau[j];
    if (cfg_.limit_torque && std::abs(t) > l.tau_max) {
      t = std::copysign(l.tau_max, t);
      out_.limits |= kTorqueClipped;
    }
    if (cfg_.limit_torque_rate && have_prev_ && std::isfinite(l.taud_max)) {
      const double step = l.taud_max * cfg_.dt;
      const double lo = tau_prev_[j] - step, hi = tau_prev_[j] + step;
      if (t < lo || t > hi) {
        t = std::clamp(t, lo, hi);
        out_.limits |= kTorqueRateClipped;
      }
    }
    out_.tau[j] = t;
  }
  tau_prev_ = out_.tau;
  have_prev_ = true;
}

void Controller::safeOutput(Status, bool arm_torque_set) noexcept {
  out_.safe_output = true;
  if (!arm_torque_set) {
    out_.tau.setZero();
    if (have_valid_ && gravityTorques(model_, data_, q_valid_) == Status::Ok && data_.gravity.allFinite())
      out_.tau.tail(model_.armDofs()) = data_.gravity.tail(model_.armDofs());
  }
  base_.reset(Eigen::Vector3d::Zero());
  out_.base_acceleration.setZero();
  out_.base_velocity.setZero();
  out_.base_twist.setZero();
  out_.wheel_speeds.setZero();
  limitArmTorques();
  out_.arm_velocity.setZero();  // a velocity/position arm holds its last position command
}

}  // namespace omniwbc
