// The Safe Motion Unit (Algorithm 1), safety curves, and identification:
// chassis mass and COM from wheel loads, the inertial regressor.
#include "common.hpp"

#include "omniwbc/identification/com_from_wheel_loads.hpp"
#include "omniwbc/identification/inertial_identification.hpp"
#include "omniwbc/io/motion_log.hpp"
#include "omniwbc/io/safety_files.hpp"
#include "omniwbc/io/wheel_load_file.hpp"
#include "omniwbc/safety/safe_motion_unit.hpp"

namespace omniwbc::python {
namespace {

py::dict comResultDict(const ComResult& r) {
  py::dict d;
  d["mass"] = r.estimate.mass;
  d["com"] = Eigen::Vector3d(r.estimate.com);
  d["raw_mass"] = r.estimate.raw_mass;
  d["raw_com"] = Eigen::Vector3d(r.estimate.raw_com);
  d["com_corrected"] = r.estimate.com_corrected;
  py::dict u;
  for (const ComUncertainty& c : r.uncertainty) {
    py::dict one;
    one["value"] = Eigen::Vector4d(c.value);
    one["low"] = Eigen::Vector4d(c.low);
    one["high"] = Eigen::Vector4d(c.high);
    u[py::str(c.method)] = one;
  }
  d["uncertainty"] = u;  // per method: (mass, c_x, c_y, c_z)
  return d;
}

BodyRegion regionOf(const py::object& r) {
  if (py::isinstance<py::str>(r)) {
    const std::string name = r.cast<std::string>();
    if (const auto b = bodyRegionFromName(name)) return *b;
    throw py::key_error("unknown body region '" + name + "' (" + bodyRegionNames() + ")");
  }
  return r.cast<BodyRegion>();
}

}  // namespace

void bindSafety(py::module_& m) {
  py::enum_<BodyRegion> region(m, "BodyRegion", "ISO/TS 15066 Annex A body regions");
  for (int i = 0; i < kBodyRegionCount; ++i) region.value(toString(static_cast<BodyRegion>(i)), static_cast<BodyRegion>(i));
  py::enum_<ContactPrimitive>(m, "ContactPrimitive")
      .value("any", ContactPrimitive::Any)
      .value("sphere", ContactPrimitive::Sphere)
      .value("edge", ContactPrimitive::Edge)
      .value("wedge", ContactPrimitive::Wedge)
      .value("flat", ContactPrimitive::Flat);
  py::enum_<SmuRow>(m, "SmuRow")
      .value("VehiclePoiVehicleMoves", SmuRow::VehiclePoiVehicleMoves)
      .value("VehiclePoiArmMoves", SmuRow::VehiclePoiArmMoves)
      .value("VehiclePoiBothMove", SmuRow::VehiclePoiBothMove)
      .value("ArmPoiArmMoves", SmuRow::ArmPoiArmMoves)
      .value("ArmPoiVehicleMoves", SmuRow::ArmPoiVehicleMoves)
      .value("ArmPoiBothMove", SmuRow::ArmPoiBothMove);

  py::class_<PointOfInterest>(m, "PointOfInterest")
      .def(py::init<>())
      .def_readwrite("name", &PointOfInterest::name)
      .def_readwrite("body", &PointOfInterest::body)
      .def_readwrite("point", &PointOfInterest::point)
      .def_readwrite("direction", &PointOfInterest::direction)
      .def_readwrite("along_motion", &PointOfInterest::along_motion)
      .def_readwrite("primitive", &PointOfInterest::primitive)
      .def_readwrite("size", &PointOfInterest::size)
      .def_readwrite("region", &PointOfInterest::region);
  m.def("points_of_interest", [](const Model& mm) { return mm.points_of_interest; }, py::arg("model"),
        "the POIs declared in the robot file");

  py::class_<SafetyCurve>(m, "SafetyCurve", "v_max(m): the largest speed for a reflected mass (section 2.6.1)")
      .def_static("iso", [](const py::object& r, double f) { return SafetyCurve::iso(regionOf(r), f); },
                  py::arg("region"), py::arg("transient_factor") = 1.0)
      .def_static("table", [](std::vector<double> masses, std::vector<double> speeds) {
        return SafetyCurve::table(std::move(masses), std::move(speeds), "SafetyCurve.table");
      }, py::arg("masses"), py::arg("speeds"))
      .def("speed", &SafetyCurve::speed, py::arg("mass"))
      .def("speed", [](const SafetyCurve& c, const Array& masses) {
        py::array_t<double> out(masses.request().shape);
        for (py::ssize_t i = 0; i < masses.size(); ++i) out.mutable_data()[i] = c.speed(masses.data()[i]);
        return out;
      }, py::arg("masses"))
      .def_readonly("name", &SafetyCurve::name)
      .def_readonly("region", &SafetyCurve::region)
      .def_readonly("primitive", &SafetyCurve::primitive)
      .def_readonly("source", &SafetyCurve::source);
  py::class_<SafetyCurveSet>(m, "SafetyCurveSet")
      .def(py::init<>())
      .def("add", &SafetyCurveSet::add, py::arg("curve"))
      .def("find", [](const SafetyCurveSet& s, ContactPrimitive p, const py::object& r) -> std::optional<SafetyCurve> {
        const SafetyCurve* c = s.find(p, regionOf(r));
        if (!c) return std::nullopt;
        return *c;  // a copy: the set's storage moves when curves are added
      }, py::arg("primitive"), py::arg("region"), "a copy of the curve, or None")
      .def_property_readonly("curves", &SafetyCurveSet::curves);
  m.def("iso_ts_15066_curves", &isoTs15066Curves, py::arg("transient_factor") = 1.0);
  m.def("load_safety_curves", &loadSafetyCurves, py::arg("path"));

  py::class_<SafetyConfig>(m, "SafetyConfig")
      .def(py::init<>())
      .def_readwrite("distance_threshold", &SafetyConfig::distance_threshold)
      .def_readwrite("hysteresis", &SafetyConfig::hysteresis)
      .def_readwrite("approach_speed", &SafetyConfig::approach_speed)
      .def_readwrite("max_rate_change", &SafetyConfig::max_rate_change)
      .def_readwrite("reference_frame", &SafetyConfig::reference_frame)
      .def_readwrite("speed_margin", &SafetyConfig::speed_margin)
      .def_readwrite("still_speed", &SafetyConfig::still_speed)
      .def_readwrite("measured_rate_floor", &SafetyConfig::measured_rate_floor)
      .def_readwrite("use_measured", &SafetyConfig::use_measured)
      .def_readwrite("stop_ratio", &SafetyConfig::stop_ratio)
      .def_readwrite("release_ratio", &SafetyConfig::release_ratio)
      .def_property_readonly("lookahead", &SafetyConfig::lookahead);
  py::class_<SafetyRequest>(m, "SafetyRequest")
      .def(py::init<>())
      .def_readwrite("q", &SafetyRequest::q)
      .def_readwrite("twist", &SafetyRequest::twist, "desired [v; omega] of the reference frame, in S")
      .def_readwrite("moving", &SafetyRequest::moving)
      .def_property("humans", [](const SafetyRequest& r) { return Eigen::MatrixXd(r.humans.transpose()); },
                    [](SafetyRequest& r, const Array& h) {
                      if (h.ndim() != 2 || h.shape(1) != 3)
                        throw py::value_error("humans: expected shape (n, 3), got " + shapeText(h));
                      r.humans = matrix(h, h.shape(0), 3, "humans").transpose();
                    }, "positions of people in S, one per row (n x 3)")
      .def_readwrite("base_rates", &SafetyRequest::base_rates)
      .def_readwrite("measured_rates", &SafetyRequest::measured_rates,
                     "nv measured joint rates (empty: none): the conservative bound of docs/safety.md")
      .def_readwrite("time_rate", &SafetyRequest::time_rate, "the set point clock's present rate (NaN: unknown)");
  py::class_<PoiReport>(m, "PoiReport")
      .def_readonly("row", &PoiReport::row)
      .def_readonly("reflected_mass", &PoiReport::reflected_mass)
      .def_readonly("v_safe", &PoiReport::v_safe)
      .def_readonly("v_u", &PoiReport::v_u)
      .def_readonly("v_predicted", &PoiReport::v_predicted)
      .def_readonly("v_measured", &PoiReport::v_measured)
      .def_readonly("measured_velocity", &PoiReport::measured_velocity)
      .def_readonly("lookahead", &PoiReport::lookahead)
      .def_readonly("worst_case_direction", &PoiReport::worst_case_direction)
      .def_readonly("scaling", &PoiReport::scaling)
      .def_readonly("distance", &PoiReport::distance)
      .def_readonly("active", &PoiReport::active)
      .def_readonly("within_threshold", &PoiReport::within_threshold)
      .def_readonly("position", &PoiReport::position)
      .def_readonly("velocity", &PoiReport::velocity)
      .def_readonly("direction", &PoiReport::direction)
      .def_readonly("status", &PoiReport::status);
  py::class_<SafetyResponse>(m, "SafetyResponse")
      .def_readonly("status", &SafetyResponse::status)
      .def_readonly("scaling", &SafetyResponse::scaling)
      .def_readonly("safe_twist", &SafetyResponse::safe_twist)
      .def_readonly("limiting_poi", &SafetyResponse::limiting_poi)
      .def_readonly("protective_stop", &SafetyResponse::protective_stop)
      .def_readonly("pois", &SafetyResponse::pois);
  py::class_<SafeMotionUnit>(m, "SafeMotionUnit", "The generalized Safe Motion Unit (Algorithm 1)")
      .def(py::init([](std::shared_ptr<Model> model, std::optional<std::vector<PointOfInterest>> pois,
                       std::optional<SafetyCurveSet> curves, const SafetyConfig& config) {
             std::vector<PointOfInterest> p = pois ? *pois : model->points_of_interest;
             return std::make_unique<SafeMotionUnit>(std::move(model), std::move(p),
                                                     curves ? *curves : isoTs15066Curves(), config);
           }),
           py::arg("model"), py::arg("pois") = py::none(), py::arg("curves") = py::none(),
           py::arg("config") = SafetyConfig{}, "pois: the robot file's by default; curves: ISO/TS 15066")
      .def("evaluate", [](SafeMotionUnit& u, const SafetyRequest& r) {
        SafetyResponse resp = u.makeResponse();
        const Status s = u.evaluate(r, resp);
        (void)s;  // the response carries the status (bad input: scaling 0)
        return resp;
      }, py::arg("request"), "A response; bad input gives status != Ok and scaling 0")
      .def("reset", &SafeMotionUnit::reset)
      .def_property_readonly("pois", &SafeMotionUnit::pois)
      .def_property_readonly("config", &SafeMotionUnit::config);
  py::class_<SafetyCheck>(m, "SafetyCheck", "A request file of `omniwbc safety check`")
      .def_property_readonly("model", [](const SafetyCheck& c) { return std::const_pointer_cast<Model>(c.model); })
      .def_property_readonly("pois", [](const SafetyCheck& c) { return c.setup.pois; })
      .def_property_readonly("curves", [](const SafetyCheck& c) { return c.setup.curves; })
      .def_property_readonly("config", [](const SafetyCheck& c) { return c.setup.config; })
      .def_readonly("request", &SafetyCheck::request);
  m.def("load_safety_check", &loadSafetyCheck, py::arg("path"));

  // Identification.
  m.def("identify_com", [](const std::string& path) { return comResultDict(identifyCom(loadWheelLoadExperiment(path))); },
        py::arg("path"), "Chassis mass and COM from a wheel-load file, with the three uncertainties");
  m.def("identify_com_yaml", [](const std::string& text, const std::string& name) {
    return comResultDict(identifyCom(parseWheelLoadExperiment(text, name)));
  }, py::arg("text"), py::arg("source_name") = "<string>");
  m.def("identify_com_arrays", [](const Array& contacts, const py::list& phases, double scale_resolution,
                                  double scale_deviation, const py::list& subtract, int mc_samples, std::uint64_t seed,
                                  const std::vector<double>& radii, const std::string& contact_model) {
    if (contacts.ndim() != 2 || contacts.shape(1) != 3)
      throw py::value_error("contacts: expected shape (n_wheels, 3), got " + shapeText(contacts));
    WheelLoadExperiment e;
    e.source = "identify_com_arrays";
    const Eigen::MatrixXd c = matrix(contacts, contacts.shape(0), 3, "contacts");
    for (Eigen::Index w = 0; w < c.rows(); ++w) {
      e.contacts.emplace_back(c.row(w).transpose());
      e.wheel_names.push_back("wheel" + std::to_string(w));
    }
    for (const py::handle h : phases) {
      const py::dict ph = h.cast<py::dict>();
      WheelLoadPhase p;
      p.name = ph.contains("name") ? ph["name"].cast<std::string>() : "phase" + std::to_string(e.phases.size());
      p.readings = ph["readings"].cast<std::vector<std::vector<double>>>();
      if (ph.contains("raised")) p.raised = ph["raised"].cast<std::vector<int>>();
      if (ph.contains("tilt_angle")) p.tilt_angle = ph["tilt_angle"].cast<double>();
      e.phases.push_back(std::move(p));
    }
    for (const py::handle h : subtract) {
      const py::dict f = h.cast<py::dict>();
      Fixture fx;
      fx.name = f.contains("name") ? f["name"].cast<std::string>() : "fixture";
      fx.mass = f["mass"].cast<double>();
      if (f.contains("com") && !f["com"].is_none()) fx.com = fixedVector<3>(f["com"].cast<Array>(), "com");
      e.subtract.push_back(std::move(fx));
    }
    if (contact_model == "round_wheel")
      e.contact_model = WheelContactModel::RoundWheel;
    else if (contact_model == "fixed_contact")
      e.contact_model = WheelContactModel::FixedContact;
    else
      throw py::value_error("contact_model: '" + contact_model + "' is not one of round_wheel, fixed_contact");
    e.radii = radii;
    e.scale_resolution = scale_resolution;
    e.scale_deviation = scale_deviation;
    e.mc_samples = mc_samples;
    e.mc_seed = seed;
    return comResultDict(identifyCom(e));
  }, py::arg("contacts"), py::arg("phases"), py::arg("scale_resolution") = 0.0, py::arg("scale_deviation") = 0.0,
     py::arg("subtract") = py::list(), py::arg("mc_samples") = 20000, py::arg("seed") = 1,
     py::arg("radii") = std::vector<double>(), py::arg("contact_model") = "round_wheel",
     "From arrays: contacts (n_w x 3, chassis frame), phases [{name, readings: per wheel a list of kg, "
     "raised: [wheel indices], tilt_angle: rad}], fixtures [{name, mass, com or None}], radii (m, one per "
     "wheel; needed by the round-wheel model), contact_model 'round_wheel' (default) or 'fixed_contact' "
     "(docs/identification.md)");
  m.def("inertial_regressor", [](const Model& mm, Data& d, const py::object& body, const Array& X, const Array& q,
                                 const Array& qd, const Array& qdd) {
    check(omniwbc::check(mm, d), "check(model, data)");
    const Eigen::MatrixXd T = matrix(X, 4, 4, "X");
    const SE3 P(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>());
    Eigen::Matrix<double, Eigen::Dynamic, 10> Y(mm.nv, 10);
    check(inertialRegressor(mm, d, bodyIndex(mm, body), P, vector(q, mm.nv, "q"), vector(qd, mm.nv, "qd"),
                            vector(qdd, mm.nv, "qdd"), Y),
          "inertial_regressor");
    return Eigen::MatrixXd(Y);
  }, py::arg("model"), py::arg("data"), py::arg("body"), py::arg("X"), py::arg("q"), py::arg("qd"), py::arg("qdd"),
     "Y (nv x 10): tau = tau_known + Y pi, pi = [m, m c, I about P] in P = body frame * X (4 x 4)");
  m.def("inertia_parameters", [](double mass, const Array& com, const Array& I) {
    return InertialParameters(toParameters(Inertia{mass, fixedVector<3>(com, "com"), matrix(I, 3, 3, "I_com")}));
  }, py::arg("mass"), py::arg("com"), py::arg("I_com"), "pi of an inertia in its frame");
}

}  // namespace omniwbc::python
