// The whole-body impedance controller, its configuration (with the
// external-force observer and collision detection), the collision reactions,
// set-point trajectories and the time law, and the built-in plant (to close
// the loop from Python).
#include "common.hpp"

#include <cmath>

#include "omniwbc/control/collision_reaction.hpp"
#include "omniwbc/control/controller.hpp"
#include "omniwbc/control/trajectory.hpp"
#include "omniwbc/sim/plant.hpp"

namespace omniwbc::python {
namespace {

/// A unit quaternion (w, x, y, z), normalised; ValueError for a non-finite or (near) zero one.
Eigen::Quaterniond quaternion(const Array& wxyz, const char* name) {
  const Eigen::Map<const Eigen::VectorXd> v = vector(wxyz, 4, name);
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-6) throw py::value_error(std::string(name) + ": not a rotation (norm " + std::to_string(n) + ")");
  q.coeffs() /= n;
  return q;
}
Eigen::Vector4d wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

}  // namespace

void bindControl(py::module_& m) {
  py::enum_<DampingDesign>(m, "DampingDesign")
      .value("Factorization", DampingDesign::Factorization)
      .value("DoubleDiagonalization", DampingDesign::DoubleDiagonalization);
  py::enum_<ArmInterface>(m, "ArmInterface")
      .value("Torque", ArmInterface::Torque)
      .value("Velocity", ArmInterface::Velocity)
      .value("Position", ArmInterface::Position);
  py::enum_<TimeLaw>(m, "TimeLaw").value("Trapezoid", TimeLaw::Trapezoid).value("Quintic", TimeLaw::Quintic);
  py::enum_<BaseDrive>(m, "BaseDrive")
      .value("Velocity", BaseDrive::Velocity)
      .value("Torque", BaseDrive::Torque)
      .value("Locked", BaseDrive::Locked);

  py::class_<DesiredPose>(m, "DesiredPose", "The set point D: pose, twist and acceleration in S")
      .def(py::init([](const Array& p, const Array& q) {
             DesiredPose d;
             d.p = fixedVector<3>(p, "p");
             d.q = quaternion(q, "q");
             return d;
           }),
           py::arg("p") = py::make_tuple(0.0, 0.0, 0.0), py::arg("q") = py::make_tuple(1.0, 0.0, 0.0, 0.0))
      .def_static("from_matrix", [](const Array& X) {
        const Eigen::MatrixXd T = matrix(X, 4, 4, "X");
        DesiredPose d;
        d.p = T.topRightCorner<3, 1>();
        d.q = Eigen::Quaterniond(Mat3(T.topLeftCorner<3, 3>()));
        d.q.normalize();
        return d;
      }, py::arg("X"), "The pose of a 4 x 4 transform (e.g. frame_pose), at rest")
      .def_readwrite("p", &DesiredPose::p)
      .def_property("q", [](const DesiredPose& d) { return wxyz(d.q); },
                    [](DesiredPose& d, const Array& q) { d.q = quaternion(q, "q"); }, "unit quaternion (w, x, y, z)")
      .def_readwrite("v", &DesiredPose::v)
      .def_readwrite("w", &DesiredPose::w)
      .def_readwrite("a", &DesiredPose::a)
      .def_readwrite("alpha", &DesiredPose::alpha);

  py::class_<PoseError>(m, "PoseError")
      .def_property_readonly("x", [](const PoseError& e) { return Vec6(e.x); }, "x-tilde = [^D p_ed; 2 eps_ed] (eq. 3.5)")
      .def_property_readonly("xd", [](const PoseError& e) { return Vec6(e.xd); }, "x-tilde-dot (eq. 3.6)")
      .def_property_readonly("v_t", [](const PoseError& e) { return Vec6(e.v_t); })
      .def_property_readonly("vd_t", [](const PoseError& e) { return Vec6(e.vd_t); })
      .def_property_readonly("R_SD", [](const PoseError& e) { return Mat3(e.R_SD); });

  py::class_<ImpedanceGains>(m, "ImpedanceGains")
      .def(py::init<>())
      .def_readwrite("K", &ImpedanceGains::K, "6 x 6 SPD stiffness in D (N/m, Nm/rad)")
      .def_readwrite("xi", &ImpedanceGains::xi, "damping ratio per axis")
      .def_readwrite("design", &ImpedanceGains::design);
  py::class_<PostureGains>(m, "PostureGains")
      .def(py::init<>())
      .def_readwrite("enabled", &PostureGains::enabled)
      .def_readwrite("q_desired", &PostureGains::q_desired, "nv; empty = the first state seen")
      .def_readwrite("kp", &PostureGains::kp)
      .def_readwrite("kd", &PostureGains::kd)
      .def_readwrite("base_follows_task", &PostureGains::base_follows_task);
  py::class_<InertiaShaping>(m, "InertiaShaping")
      .def(py::init<>())
      .def_readwrite("enabled", &InertiaShaping::enabled)
      .def_readwrite("Lambda_d", &InertiaShaping::Lambda_d);
  py::class_<BaseCommandLimits>(m, "BaseCommandLimits")
      .def(py::init<>())
      .def_readwrite("v_max", &BaseCommandLimits::v_max)
      .def_readwrite("a_max", &BaseCommandLimits::a_max)
      .def_readwrite("lead_max", &BaseCommandLimits::lead_max, "anti-windup: m/s planar, rad/s yaw ahead of the measured base");
  py::class_<ObserverConfig>(m, "ObserverConfig",
                             "The generalized-momentum observer and collision detection (docs/collision.md)")
      .def(py::init<>())
      .def_readwrite("enabled", &ObserverConfig::enabled, "None: on in whole mode, off in base and arm mode")
      .def_readwrite("gain", &ObserverConfig::gain, "K_O, 1/s")
      .def_readwrite("feed_base", &ObserverConfig::feed_base, "whole mode: the estimated wrench enters the base admittance")
      .def_readwrite("wrench_damping", &ObserverConfig::wrench_damping)
      .def_readwrite("detection", &ObserverConfig::detection)
      .def_readwrite("thresholds", &ObserverConfig::thresholds, "N m per arm joint; empty: detection_threshold")
      .def_readwrite("detection_threshold", &ObserverConfig::detection_threshold, "N m")
      .def_readwrite("detection_hold", &ObserverConfig::detection_hold, "cycles")
      .def_readwrite("base_threshold", &ObserverConfig::base_threshold, "m/s; 0: no base detection")
      .def_readwrite("base_time_constant", &ObserverConfig::base_time_constant, "s");
  py::class_<ControllerConfig>(m, "ControllerConfig", "docs/control.md; checked against the model by Controller")
      .def(py::init([](Bodies mode, double dt, py::object K) {
             ControllerConfig c;
             c.mode = mode;
             c.dt = dt;
             if (!K.is_none()) c.impedance.K = matrix(K.cast<Array>(), 6, 6, "K");
             return c;
           }),
           py::arg("mode") = Bodies::Whole, py::arg("dt") = 1e-3, py::arg("K") = py::none())
      .def_readwrite("mode", &ControllerConfig::mode)
      .def_readwrite("frame", &ControllerConfig::frame)
      .def_readwrite("dt", &ControllerConfig::dt)
      .def_readwrite("impedance", &ControllerConfig::impedance)
      .def_property("K", [](const ControllerConfig& c) { return c.impedance.K; },
                    [](ControllerConfig& c, const Array& K) { c.impedance.K = matrix(K, 6, 6, "K"); })
      .def_property("xi", [](const ControllerConfig& c) { return c.impedance.xi; },
                    [](ControllerConfig& c, const Array& xi) { c.impedance.xi = fixedVector<6>(xi, "xi"); })
      .def_readwrite("feed_forward", &ControllerConfig::feed_forward)
      .def_readwrite("posture", &ControllerConfig::posture)
      .def_readwrite("shaping", &ControllerConfig::shaping)
      .def_readwrite("task_space", &ControllerConfig::task_space)
      .def_readwrite("base_limits", &ControllerConfig::base_limits)
      .def_readwrite("base_virtual_damping", &ControllerConfig::base_virtual_damping)
      .def_readwrite("base_decimation", &ControllerConfig::base_decimation)
      .def_readwrite("arm_interface", &ControllerConfig::arm_interface)
      .def_readwrite("limit_torque", &ControllerConfig::limit_torque)
      .def_readwrite("limit_torque_rate", &ControllerConfig::limit_torque_rate)
      .def_readwrite("observer", &ControllerConfig::observer);

  py::class_<ControllerOutput>(m, "ControllerOutput", "What one cycle commands (copies on access)")
      .def_property_readonly("tau", [](const ControllerOutput& o) { return Eigen::VectorXd(o.tau); }, "nv: arm rows the torques to send, base rows tau_v")
      .def_property_readonly("base_acceleration", [](const ControllerOutput& o) { return Eigen::VectorXd(o.base_acceleration); })
      .def_property_readonly("base_velocity", [](const ControllerOutput& o) { return Eigen::VectorXd(o.base_velocity); }, "rates in S")
      .def_property_readonly("base_twist", [](const ControllerOutput& o) { return Eigen::VectorXd(o.base_twist); }, "(v_x, v_y, omega_z) in V")
      .def_property_readonly("wheel_speeds", [](const ControllerOutput& o) { return Eigen::VectorXd(o.wheel_speeds); }, "rad/s")
      .def_property_readonly("arm_velocity", [](const ControllerOutput& o) { return Eigen::VectorXd(o.arm_velocity); })
      .def_property_readonly("arm_position", [](const ControllerOutput& o) { return Eigen::VectorXd(o.arm_position); })
      .def_property_readonly("error", [](const ControllerOutput& o) { return o.error; })
      .def_readonly("status", &ControllerOutput::status)
      .def_property_readonly("fault", [](const ControllerOutput& o) { return std::string(o.fault); },
                             "the stage that failed ('' when Ok)")
      .def_readonly("fault_index", &ControllerOutput::fault_index)
      .def_readonly("limits", &ControllerOutput::limits, "LimitFlag bits that clipped")
      .def_readonly("condition", &ControllerOutput::condition)
      .def_readonly("safe_output", &ControllerOutput::safe_output)
      .def_property_readonly("external_wrench", [](const ControllerOutput& o) { return Vec6(o.external_wrench); },
                             "the observer's estimate at the task frame, [force; moment] in S")
      .def_readonly("external_wrench_valid", &ControllerOutput::external_wrench_valid)
      .def_readonly("collision", &ControllerOutput::collision, "latched until Controller.clear_collision()")
      .def_readonly("collision_joint", &ControllerOutput::collision_joint, "the joint whose link is in contact; -1: none")
      .def_readonly("collision_ratio", &ControllerOutput::collision_ratio, "max |r_i| / threshold_i this cycle");

  py::class_<Controller>(m, "Controller", "The whole-body Cartesian impedance controller (section 3.3)")
      .def(py::init([](std::shared_ptr<Model> model, const ControllerConfig& c) {
             return std::make_unique<Controller>(std::move(model), c);
           }),
           py::arg("model"), py::arg("config"))
      .def("update",
           [](Controller& c, const Array& q, const Array& qd, const DesiredPose& desired, std::optional<Array> w) {
             const int nv = c.model().nv;
             if (w) {
               const Vec6 wrench = fixedVector<6>(*w, "wrench_ext");
               return c.update(vector(q, nv, "q"), vector(qd, nv, "qd"), desired, &wrench);
             }
             return c.update(vector(q, nv, "q"), vector(qd, nv, "qd"), desired);
           },
           py::arg("q"), py::arg("qd"), py::arg("desired"), py::arg("wrench_ext") = py::none(),
           "One cycle; returns the Status (not Ok: the documented safe output, see output.fault)")
      .def_property_readonly("output", &Controller::output, py::return_value_policy::reference_internal)
      .def("reset", [](Controller& c, const Array& q, const Array& qd) {
        const auto qv = vector(q, c.model().nv, "q"), qdv = vector(qd, c.model().nv, "qd");
        if (!qv.allFinite() || !qdv.allFinite()) throw StatusError("Controller.reset", Status::NonFinite);
        c.reset(qv, qdv);
      }, py::arg("q"), py::arg("qd"))
      .def("set_posture", [](Controller& c, const Array& q) { check(c.setPosture(vector(q, c.model().nv, "q")), "set_posture"); },
           py::arg("q_desired"))
      .def("set_stiffness", [](Controller& c, const Array& K) { check(c.setStiffness(matrix(K, 6, 6, "K")), "set_stiffness"); },
           py::arg("K"))
      .def("base_reference_rate", &Controller::baseReferenceRate, py::arg("desired"))
      .def_property_readonly("config", &Controller::config, py::return_value_policy::copy,
                             "a copy of the configuration in use (set_stiffness / set_posture change it)")
      .def_property_readonly("damping", &Controller::damping, "D_d of the last cycle, D axes")
      .def("set_measured_torque", [](Controller& c, const Array& tau) { c.setMeasuredTorque(vector(tau, c.model().nv, "tau")); },
           py::arg("tau"), "nv: the joint torques measured since the last update, for the observer")
      .def("set_expected_interaction", &Controller::setExpectedInteraction, py::arg("expected"),
           "while True no collision is detected (a person guiding the robot, a planned push)")
      .def("clear_collision", &Controller::clearCollision, "forget a latched collision")
      .def_property("base_brake", &Controller::baseBrake, &Controller::setBaseBrake,
                    "the stop reaction's base brake: the base command goes to rest at its acceleration limit")
      .def("back_off_base", [](Controller& c, const Array& d, double speed) {
             c.backOffBase(fixedVector<2>(d, "displacement"), speed);
           }, py::arg("displacement"), py::arg("speed"),
           "with the brake on: the base goes this displacement (m, in S) rest to rest at most speed m/s, then rests")
      .def_property_readonly("backing_off", &Controller::backingOff);

  py::enum_<CollisionReactionConfig::Kind>(m, "ReactionKind")
      .value("None_", CollisionReactionConfig::Kind::None)
      .value("Stop", CollisionReactionConfig::Kind::Stop)
      .value("Reflex", CollisionReactionConfig::Kind::Reflex)
      .value("Retract", CollisionReactionConfig::Kind::Retract);
  py::class_<CollisionReactionConfig>(m, "CollisionReactionConfig", "docs/collision.md, Reactions")
      .def(py::init<>())
      .def_readwrite("kind", &CollisionReactionConfig::kind)
      .def_readwrite("stop_rate", &CollisionReactionConfig::stop_rate)
      .def_readwrite("stiffness_floor", &CollisionReactionConfig::stiffness_floor)
      .def_readwrite("reflex_damping", &CollisionReactionConfig::reflex_damping)
      .def_readwrite("max_speed", &CollisionReactionConfig::max_speed)
      .def_readwrite("retract_distance", &CollisionReactionConfig::retract_distance)
      .def_readwrite("retract_time", &CollisionReactionConfig::retract_time)
      .def_readwrite("min_force", &CollisionReactionConfig::min_force)
      .def_readwrite("base_back_off", &CollisionReactionConfig::base_back_off, "m; 0: the brake only")
      .def_readwrite("base_back_off_speed", &CollisionReactionConfig::base_back_off_speed, "m/s");
  py::class_<CollisionReaction>(m, "CollisionReaction",
                                "The set point after a detection: reflex (follow the estimated force) or retract")
      .def(py::init<const CollisionReactionConfig&>(), py::arg("config"))
      .def("trigger", [](CollisionReaction& r, const Array& X, const Array& v_desired, const Array& wrench) {
             const Eigen::Matrix4d T = matrix(X, 4, 4, "X");
             r.trigger(SE3(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>()), fixedVector<3>(v_desired, "v_desired"),
                       fixedVector<6>(wrench, "wrench"));
           }, py::arg("X"), py::arg("v_desired"), py::arg("wrench"),
           "at the detection: the task frame's pose (4 x 4), the set point's velocity, the estimated wrench")
      .def("step", [](CollisionReaction& r, double dt, double rate, const Array& wrench, bool valid) {
             return r.step(dt, rate, fixedVector<6>(wrench, "wrench"), valid);
           }, py::arg("dt"), py::arg("rate"), py::arg("wrench"), py::arg("valid") = true,
           "one control period: the reaction's set point")
      .def_property_readonly("active", &CollisionReaction::active)
      .def_property_readonly("desired", &CollisionReaction::desired)
      .def_property_readonly("nominal", &CollisionReaction::nominal)
      .def_property_readonly("stiffness_scale", &CollisionReaction::stiffnessScale)
      .def_property_readonly("direction", [](const CollisionReaction& r) { return Vec3(r.direction()); })
      .def("reset", &CollisionReaction::reset);

  py::class_<PathLimits>(m, "PathLimits")
      .def(py::init([](double v, double a, double w, double alpha) { return PathLimits{v, a, w, alpha}; }),
           py::arg("v_max") = 0.5, py::arg("a_max") = 0.5, py::arg("w_max") = 0.5, py::arg("alpha_max") = 0.5)
      .def_readwrite("v_max", &PathLimits::v_max)
      .def_readwrite("a_max", &PathLimits::a_max)
      .def_readwrite("w_max", &PathLimits::w_max)
      .def_readwrite("alpha_max", &PathLimits::alpha_max);
  py::class_<PathPoint>(m, "PathPoint")
      .def_readonly("s", &PathPoint::s)
      .def_readonly("sd", &PathPoint::sd)
      .def_readonly("sdd", &PathPoint::sdd);
  py::class_<PoseTrajectory>(m, "PoseTrajectory", "A straight line and a slerp under a time law")
      .def(py::init([](const Array& p0, const Array& p1, const Array& q0, const Array& q1, TimeLaw law, double duration,
                       double accel_fraction, const PathLimits& limits) {
             PoseTrajectorySpec s;
             s.p0 = fixedVector<3>(p0, "p0");
             s.p1 = fixedVector<3>(p1, "p1");
             s.q0 = quaternion(q0, "q0");
             s.q1 = quaternion(q1, "q1");
             s.law = law;
             s.duration = duration;
             s.accel_fraction = accel_fraction;
             s.limits = limits;
             return std::make_unique<PoseTrajectory>(s);
           }),
           py::arg("p0"), py::arg("p1"), py::arg("q0") = py::make_tuple(1.0, 0.0, 0.0, 0.0),
           py::arg("q1") = py::make_tuple(1.0, 0.0, 0.0, 0.0), py::arg("law") = TimeLaw::Trapezoid,
           py::arg("duration") = 0.0, py::arg("accel_fraction") = 0.25, py::arg("limits") = PathLimits{})
      .def_property_readonly("duration", &PoseTrajectory::duration)
      .def_property_readonly("path_length", &PoseTrajectory::pathLength)
      .def_property_readonly("rotation_angle", &PoseTrajectory::rotationAngle)
      .def("law", &PoseTrajectory::law, py::arg("t"))
      .def("at", py::overload_cast<double>(&PoseTrajectory::at, py::const_), py::arg("t"))
      .def("at", py::overload_cast<const PathPoint&>(&PoseTrajectory::at, py::const_), py::arg("point"));
  py::class_<TimeScaling>(m, "TimeScaling", "The time law relaxed by the safety unit's scaling s")
      .def(py::init<double>(), py::arg("max_rate_change") = 2.0)
      .def("reset", &TimeScaling::reset, py::arg("tau") = 0.0, py::arg("rate") = 1.0)
      .def("step", &TimeScaling::step, py::arg("dt"), py::arg("s"))
      .def("clamp_rate", &TimeScaling::clampRate, py::arg("max_rate"))
      .def("apply", &TimeScaling::apply, py::arg("trajectory"))
      .def_property_readonly("tau", &TimeScaling::tau)
      .def_property_readonly("rate", &TimeScaling::rate)
      .def_property_readonly("rate_dot", &TimeScaling::rateDot);

  py::class_<PlantConfig>(m, "PlantConfig")
      .def(py::init<>())
      .def_readwrite("dt", &PlantConfig::dt)
      .def_readwrite("base_drive", &PlantConfig::base_drive)
      .def_readwrite("base_time_constant", &PlantConfig::base_time_constant)
      .def_readwrite("torque_limits", &PlantConfig::torque_limits)
      .def_readwrite("velocity_limits", &PlantConfig::velocity_limits)
      .def_readwrite("divergence_speed", &PlantConfig::divergence_speed);
  py::class_<Plant>(m, "Plant", "The built-in plant: whole-body forward dynamics, semi-implicit Euler")
      .def(py::init([](std::shared_ptr<Model> model, const PlantConfig& c) {
             return std::make_unique<Plant>(std::move(model), c);
           }),
           py::arg("model"), py::arg("config") = PlantConfig{})
      .def("reset", [](Plant& p, const Array& q, const Array& qd) {
        const int nv = static_cast<int>(p.q().size());
        check(p.reset(vector(q, nv, "q"), vector(qd, nv, "qd")), "Plant.reset");
      }, py::arg("q"), py::arg("qd"))
      .def("step", [](Plant& p, const Array& tau, const Array& base_velocity, std::optional<Array> tau_ext) {
        const int nv = static_cast<int>(p.q().size());
        const Eigen::VectorXd ext = tau_ext ? Eigen::VectorXd(vector(*tau_ext, nv, "tau_ext")) : Eigen::VectorXd::Zero(nv);
        return p.step(vector(tau, nv, "tau"), fixedVector<3>(base_velocity, "base_velocity"), ext);
      }, py::arg("tau"), py::arg("base_velocity"), py::arg("tau_ext") = py::none(),
         "One step of dt; returns the Status (NonFinite: diverged)")
      .def_property_readonly("q", [](const Plant& p) { return Eigen::VectorXd(p.q()); })
      .def_property_readonly("qd", [](const Plant& p) { return Eigen::VectorXd(p.qd()); })
      .def_property_readonly("time", &Plant::time);
}

}  // namespace omniwbc::python
