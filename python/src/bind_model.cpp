// Model, Data, the readers of robot files, kinematics, dynamics, task space,
// mecanum kinematics (the Pinocchio habit: f(model, data, ...)).
#include "common.hpp"

#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/dynamics/task_space.hpp"
#include "omniwbc/io/robot_export.hpp"
#include "omniwbc/io/robot_loader.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/kinematics/mecanum.hpp"
#include "omniwbc/model/arm_only.hpp"
#include "omniwbc/model/data.hpp"

namespace omniwbc::python {
namespace {

using ModelHandle = std::shared_ptr<Model>;

std::vector<std::string> frameNames(const Model& m) {
  std::vector<std::string> out;
  for (const Frame& f : m.frames) out.push_back(f.name);
  return out;
}

/// Size check of a model and its data, once per call (the C++ algorithms assume it).
void checkPair(const Model& model, const Data& data) { check(omniwbc::check(model, data), "check(model, data)"); }

Eigen::Matrix4d framePose(const Model& model, const Data& data, const py::object& frame) {
  checkPair(model, data);
  return data.oMf[static_cast<std::size_t>(frameIndex(model, frame))].matrix();
}

}  // namespace

void bindModel(py::module_& m) {
  py::enum_<Bodies>(m, "Bodies", "Which bodies move (thesis Table 2.1)")
      .value("Base", Bodies::Base)
      .value("Arm", Bodies::Arm)
      .value("Whole", Bodies::Whole);
  py::enum_<Status>(m, "Status")
      .value("Ok", Status::Ok)
      .value("InvalidSize", Status::InvalidSize)
      .value("NonFinite", Status::NonFinite)
      .value("UnknownIndex", Status::UnknownIndex)
      .value("Singular", Status::Singular)
      .value("NotAvailable", Status::NotAvailable)
      .value("NotUnitQuaternion", Status::NotUnitQuaternion)
      .value("OutOfRange", Status::OutOfRange);

  py::class_<Model, ModelHandle>(m, "Model", "A robot: the constant kinematic tree (load_robot)")
      .def_readonly("name", &Model::name)
      .def_readonly("source", &Model::source)
      .def_readonly("nv", &Model::nv, "number of joints (= bodies), q = [x_v, y_v, phi_v, q_a]")
      .def_readonly("n_base", &Model::n_base, "3 for a mobile manipulator, 0 for a fixed-base arm")
      .def_property_readonly("n_arm", &Model::armDofs)
      .def_readonly("joint_names", &Model::joint_names)
      .def_readonly("body_names", &Model::body_names)
      .def_property_readonly("frame_names", &frameNames)
      .def_readonly("parent", &Model::parent)
      .def_readonly("gravity", &Model::gravity)
      .def_readonly("base_height", &Model::base_height)
      .def_readonly("vehicle_frame", &Model::vehicle_frame)
      .def_readonly("arm_base_frame", &Model::arm_base_frame)
      .def_readonly("flange_frame", &Model::flange_frame)
      .def_readonly("tool_frame", &Model::tool_frame)
      .def_property_readonly("n_wheels", [](const Model& mm) { return static_cast<int>(mm.wheels.size()); })
      .def_readonly("wheel_matrix", &Model::wheel_matrix, "H(0) of eq. 2.30 (n_w x 3)")
      .def_property_readonly("mass", [](const Model& mm) {
        double s = 0;
        for (const Inertia& in : mm.body_inertia) s += in.mass;
        return s;
      })
      .def_property_readonly("lower_limits", [](const Model& mm) {
        Eigen::VectorXd v(mm.nv);
        for (int i = 0; i < mm.nv; ++i) v[i] = mm.limits[i].q_min;
        return v;
      })
      .def_property_readonly("upper_limits", [](const Model& mm) {
        Eigen::VectorXd v(mm.nv);
        for (int i = 0; i < mm.nv; ++i) v[i] = mm.limits[i].q_max;
        return v;
      })
      .def_property_readonly("torque_limits", [](const Model& mm) {
        Eigen::VectorXd v(mm.nv);
        for (int i = 0; i < mm.nv; ++i) v[i] = mm.limits[i].tau_max;
        return v;
      })
      .def("inertia", [](const Model& mm, const py::object& body) {
        const Inertia& in = mm.body_inertia[static_cast<std::size_t>(bodyIndex(mm, body))];
        return py::make_tuple(in.mass, Vec3(in.com), Mat3(in.I_com));
      }, py::arg("body"), "(mass, com, I_com) of a body, in its body frame")
      .def("frame_id", [](const Model& mm, const std::string& name) { return frameIndex(mm, py::str(name)); },
           "index of a frame; KeyError naming the frames for an unknown name")
      .def("body_id", [](const Model& mm, const std::string& name) { return bodyIndex(mm, py::str(name)); })
      .def("__repr__", [](const Model& mm) {
        return "<omniwbc.Model '" + mm.name + "': nv=" + std::to_string(mm.nv) + ", n_base=" +
               std::to_string(mm.n_base) + ", " + std::to_string(mm.frames.size()) + " frames>";
      });

  m.def("load_robot", [](const std::string& path) { return std::make_shared<Model>(loadRobot(path)); },
        py::arg("path"), "A YAML or URDF robot file (by extension); omniwbc.Error with file:line:col otherwise");
  m.def("load_robot_yaml", [](const std::string& text, const std::string& name) {
    return std::make_shared<Model>(loadRobotYaml(text, name));
  }, py::arg("text"), py::arg("source_name") = "<string>");
  m.def("load_robot_urdf", [](const std::string& text, const std::string& name) {
    return std::make_shared<Model>(loadRobotUrdf(text, name));
  }, py::arg("text"), py::arg("source_name") = "<string>");
  m.def("default_robot", [] { return std::make_shared<Model>(loadDefaultRobot()); },
        "The embedded RB-KAIROS+ with the Panda (robots/rbkairos_panda.yaml)");
  m.def("arm_only", [](const Model& mm) { return std::make_shared<Model>(armOnly(mm)); },
        "The arm alone on a fixed base (n_base = 0)");
  m.def("export_urdf", &exportUrdf, py::arg("model"));
  m.def("export_mjcf", [](const Model& mm) { return exportMjcf(mm); }, py::arg("model"));

  py::class_<Data>(m, "Data", "The preallocated workspace of a model; its arrays are read-only views")
      .def(py::init<const Model&>(), py::arg("model"))
      .def_property_readonly("M", [](py::object self) { return readOnlyView(self.cast<Data&>().M, self); })
      .def_property_readonly("C", [](py::object self) { return readOnlyView(self.cast<Data&>().C, self); })
      .def_property_readonly("bias", [](py::object self) { return readOnlyView(self.cast<Data&>().bias, self); })
      .def_property_readonly("gravity", [](py::object self) { return readOnlyView(self.cast<Data&>().gravity, self); })
      .def_property_readonly("tau", [](py::object self) { return readOnlyView(self.cast<Data&>().tau, self); })
      .def_property_readonly("qdd", [](py::object self) { return readOnlyView(self.cast<Data&>().qdd, self); })
      .def_property_readonly("J", [](py::object self) { return readOnlyView(self.cast<Data&>().J, self); })
      .def_property_readonly("jdot_qd", [](const Data& d) { return Vec6(d.jdot_qd); });

  m.def("check", [](const Model& mm, const Data& d) { return omniwbc::check(mm, d); }, py::arg("model"), py::arg("data"),
        "Status.Ok when data was made for this model");

  // Kinematics.
  m.def("forward_kinematics", [](const Model& mm, Data& d, const Array& q, std::optional<Array> qd) {
    checkPair(mm, d);
    if (qd) check(forwardKinematics(mm, d, vector(q, mm.nv, "q"), vector(*qd, mm.nv, "qd")), "forward_kinematics");
    else check(forwardKinematics(mm, d, vector(q, mm.nv, "q")), "forward_kinematics");
  }, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("qd") = py::none());
  m.def("frame_pose", &framePose, py::arg("model"), py::arg("data"), py::arg("frame"),
        "^S T_frame (4 x 4) after forward_kinematics (compute_all_terms updates only its own frame)");
  m.def("frame_jacobian", [](const Model& mm, const Data& d, const py::object& frame, bool local) {
    checkPair(mm, d);
    Matrix6X J(6, mm.nv);
    check(frameJacobian(mm, d, frameIndex(mm, frame), J, local ? Expressed::InLocal : Expressed::InS), "frame_jacobian");
    return J;
  }, py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("local") = false,
     "6 x nv: [v; omega] of the frame's origin in S (local: in the frame's axes)");
  m.def("point_jacobian", [](const Model& mm, const Data& d, const py::object& body, const Array& point) {
    checkPair(mm, d);
    Matrix6X J(6, mm.nv);
    check(pointJacobian(mm, d, bodyIndex(mm, body), fixedVector<3>(point, "point"), J), "point_jacobian");
    return J;
  }, py::arg("model"), py::arg("data"), py::arg("body"), py::arg("point"), "6 x nv, the point given in the body frame");
  m.def("frame_jdot_qd", [](const Model& mm, const Data& d, const py::object& frame, const Array& qd) {
    checkPair(mm, d);
    Vec6 out;
    check(frameJdotQd(mm, d, frameIndex(mm, frame), vector(qd, mm.nv, "qd"), out), "frame_jdot_qd");
    return out;
  }, py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("qd"), "needs forward_kinematics with qd");

  // Dynamics.
  m.def("crba", [](const Model& mm, Data& d, const Array& q) {
    checkPair(mm, d);
    check(crba(mm, d, vector(q, mm.nv, "q")), "crba");
    return Eigen::MatrixXd(d.M);
  }, py::arg("model"), py::arg("data"), py::arg("q"), "the mass matrix M(q) (eq. 2.47)");
  m.attr("mass_matrix") = m.attr("crba");
  m.def("rnea", [](const Model& mm, Data& d, const Array& q, const Array& qd, const Array& qdd) {
    checkPair(mm, d);
    check(rnea(mm, d, vector(q, mm.nv, "q"), vector(qd, mm.nv, "qd"), vector(qdd, mm.nv, "qdd")), "rnea");
    return Eigen::VectorXd(d.tau);
  }, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("qd"), py::arg("qdd"), "tau = M qdd + C qd + g");
  m.def("non_linear_effects", [](const Model& mm, Data& d, const Array& q, const Array& qd) {
    checkPair(mm, d);
    check(nonLinearEffects(mm, d, vector(q, mm.nv, "q"), vector(qd, mm.nv, "qd")), "non_linear_effects");
    return Eigen::VectorXd(d.bias);
  }, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("qd"), "C qd + g");
  m.def("gravity", [](const Model& mm, Data& d, const Array& q) {
    checkPair(mm, d);
    check(gravityTorques(mm, d, vector(q, mm.nv, "q")), "gravity");
    return Eigen::VectorXd(d.gravity);
  }, py::arg("model"), py::arg("data"), py::arg("q"), "g(q)");
  m.def("coriolis_matrix", [](const Model& mm, Data& d, const Array& q, const Array& qd) {
    checkPair(mm, d);
    check(coriolisMatrix(mm, d, vector(q, mm.nv, "q"), vector(qd, mm.nv, "qd")), "coriolis_matrix");
    return Eigen::MatrixXd(d.C);
  }, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("qd"), "C(q, qd), Christoffel-consistent");
  m.def("forward_dynamics", [](const Model& mm, Data& d, const Array& q, const Array& qd, const Array& tau,
                               std::optional<Array> tau_ext) {
    checkPair(mm, d);
    const Eigen::VectorXd ext = tau_ext ? Eigen::VectorXd(vector(*tau_ext, mm.nv, "tau_ext")) : Eigen::VectorXd::Zero(mm.nv);
    check(forwardDynamics(mm, d, vector(q, mm.nv, "q"), vector(qd, mm.nv, "qd"), vector(tau, mm.nv, "tau"), ext),
          "forward_dynamics");
    return Eigen::VectorXd(d.qdd);
  }, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("qd"), py::arg("tau"), py::arg("tau_ext") = py::none());
  m.def("compute_all_terms", [](const Model& mm, Data& d, const Array& q, const Array& qd, const py::object& frame) {
    checkPair(mm, d);
    const int f = frame.is_none() ? mm.tool_frame : frameIndex(mm, frame);
    check(computeAllTerms(mm, d, vector(q, mm.nv, "q"), vector(qd, mm.nv, "qd"), f), "compute_all_terms");
  }, py::arg("model"), py::arg("data"), py::arg("q"), py::arg("qd"), py::arg("frame") = py::none(),
     "FK, the frame's J (data.J) and J-dot q-dot, M, C qd + g, g into data (no copies)");
  m.def("wrench_torques", [](const Model& mm, Data& d, const py::object& body, const Array& point, const Array& wrench) {
    checkPair(mm, d);
    Eigen::VectorXd tau(mm.nv);
    check(wrenchTorques(mm, d, bodyIndex(mm, body), fixedVector<3>(point, "point"), fixedVector<6>(wrench, "wrench"), tau),
          "wrench_torques");
    return tau;
  }, py::arg("model"), py::arg("data"), py::arg("body"), py::arg("point"), py::arg("wrench"),
     "J^T F for a wrench [force; moment] in S at a point of a body (needs forward_kinematics)");

  // Task space.
  py::class_<TaskSpaceOptions>(m, "TaskSpaceOptions")
      .def(py::init<>())
      .def_readwrite("damping", &TaskSpaceOptions::damping)
      .def_readwrite("threshold", &TaskSpaceOptions::threshold);
  py::class_<TaskSpace>(m, "TaskSpace", "Lambda, J-bar, N, mu of a frame for a selection of bodies (eq. 2.53)")
      .def(py::init<const Model&, Bodies>(), py::arg("model"), py::arg("bodies") = Bodies::Whole)
      .def_readonly("bodies", &TaskSpace::bodies)
      .def_readonly("offset", &TaskSpace::offset)
      .def_readonly("n", &TaskSpace::n)
      .def_property_readonly("Lambda", [](const TaskSpace& t) { return Mat6(t.Lambda); })
      .def_property_readonly("mu", [](const TaskSpace& t) { return Mat6(t.mu); })
      .def_property_readonly("Jbar", [](const TaskSpace& t) { return Eigen::MatrixXd(t.Jbar); })
      .def_property_readonly("N", [](const TaskSpace& t) { return Eigen::MatrixXd(t.N); })
      .def_property_readonly("J", [](const TaskSpace& t) { return Matrix6X(t.J); })
      .def_readonly("condition", &TaskSpace::condition)
      .def_readonly("regularised", &TaskSpace::regularised);
  m.def("task_space", [](const Model& mm, Data& d, const py::object& frame, TaskSpace& ts, const Array& q,
                         const Array& qd, std::optional<TaskSpaceOptions> options) {
    checkPair(mm, d);
    if (ts.n != selectionSize(mm, ts.bodies)) throw py::value_error("task_space: the TaskSpace was made for another model");
    const int f = frame.is_none() ? mm.tool_frame : frameIndex(mm, frame);
    const VecRef qv = vector(q, mm.nv, "q"), qdv = vector(qd, mm.nv, "qd");
    check(computeAllTerms(mm, d, qv, qdv, f), "task_space: compute_all_terms");
    check(coriolisMatrix(mm, d, qv, qdv), "task_space: coriolis_matrix");
    check(computeTaskSpace(mm, d, f, ts, options.value_or(TaskSpaceOptions{})), "task_space");
    return py::make_tuple(Mat6(ts.Lambda), Eigen::MatrixXd(ts.Jbar), Eigen::MatrixXd(ts.N), Mat6(ts.mu));
  }, py::arg("model"), py::arg("data"), py::arg("frame"), py::arg("ts"), py::arg("q"), py::arg("qd"),
     py::arg("options") = py::none(),
     "(Lambda, Jbar, N, mu) of the frame for ts.bodies at (q, qd); Singular raises StatusError (use options.damping)");
  m.def("reflected_mass", [](const Model& mm, Data& d, const py::object& body, const Array& point, const Array& u,
                             TaskSpace& ts, const Array& q) {
    checkPair(mm, d);
    check(crba(mm, d, vector(q, mm.nv, "q")), "reflected_mass: crba");
    double mass = 0;
    check(reflectedMass(mm, d, bodyIndex(mm, body), fixedVector<3>(point, "point"), fixedVector<3>(u, "u"), ts, mass),
          "reflected_mass");
    return mass;
  }, py::arg("model"), py::arg("data"), py::arg("body"), py::arg("point"), py::arg("u"), py::arg("ts"), py::arg("q"),
     "The mass reflected at a point of a body along u in S (eq. 2.83), for the bodies of ts");

  // Mecanum kinematics (eqs. 2.27-2.30).
  m.def("wheel_matrix", [](const Model& mm, double phi) {
    Eigen::MatrixXd H(static_cast<Eigen::Index>(mm.wheels.size()), 3);
    check(wheelMatrixAt(mm, phi, H), "wheel_matrix");
    return H;
  }, py::arg("model"), py::arg("phi"), "H(phi) = H(0) R(phi)^T: base rates in S -> wheel speeds");
  m.def("wheel_speeds_from_body_twist", [](const Model& mm, const Array& twist) {
    Eigen::VectorXd w(static_cast<Eigen::Index>(mm.wheels.size()));
    check(wheelSpeedsFromBodyTwist(mm, fixedVector<3>(twist, "twist"), w), "wheel_speeds_from_body_twist");
    return w;
  }, py::arg("model"), py::arg("twist_V"));
  m.def("body_twist_from_wheel_speeds", [](const Model& mm, const Array& w) {
    Eigen::Vector3d t;
    check(bodyTwistFromWheelSpeeds(mm, vector(w, static_cast<Eigen::Index>(mm.wheels.size()), "wheel_speeds"), t),
          "body_twist_from_wheel_speeds");
    return t;
  }, py::arg("model"), py::arg("wheel_speeds"));
}

}  // namespace omniwbc::python
