// Scenarios, the simulator (built-in engine or MuJoCo with rollers), its log
// as numpy arrays and its metrics as `omniwbc sim` writes them.
#include "common.hpp"

#include "omniwbc/io/run_files.hpp"
#include "omniwbc/io/scenario_loader.hpp"
#include "omniwbc/sim/metrics.hpp"
#include "omniwbc/sim/simulator.hpp"
#ifdef OMNIWBC_HAS_MUJOCO
#include "omniwbc/mujoco/mujoco_engine.hpp"
#endif

namespace omniwbc::python {
namespace {

EngineKind engineOf(const std::string& name) {
  if (name == "builtin") return EngineKind::Builtin;
  if (name == "mujoco") {
#ifdef OMNIWBC_HAS_MUJOCO
    return EngineKind::Mujoco;
#else
    throw py::value_error("engine 'mujoco': this omniwbc was built without MuJoCo (OMNIWBC_WITH_MUJOCO=OFF)");
#endif
  }
  throw py::value_error("engine '" + name + "' is not one of: builtin, mujoco");
}

/// A simulator with the scenario it runs (as prepared for its engine).
struct PySimulator {
  PySimulator(const Scenario& s, const std::string& engine) : scenario(forEngine(s, engineOf(engine))) {
    if (!scenario.model) scenario.model = scenarioModel(scenario);
    EngineFactory factory;
#ifdef OMNIWBC_HAS_MUJOCO
    if (scenario.engine == EngineKind::Mujoco) {
      scenario.mujoco.frames = false;  // no pictures from Python (the CLI renders them)
      factory = makeMujocoEngine;
    }
#endif
    sim = std::make_unique<Simulator>(scenario, factory);
  }
  Scenario scenario;
  std::unique_ptr<Simulator> sim;
  std::optional<SimResult> result;
};

py::dict logColumns(const SimLog& log) {
  py::dict d;
  const py::ssize_t rows = log.rows(), width = log.width;
  for (py::ssize_t c = 0; c < width; ++c) {
    py::array_t<double> col(rows);
    double* out = col.mutable_data();
    for (py::ssize_t r = 0; r < rows; ++r) out[r] = log.values[static_cast<std::size_t>(r * width + c)];
    d[py::str(log.names[static_cast<std::size_t>(c)])] = col;
  }
  return d;
}

py::object metricsDict(const PySimulator& s) {
  if (!s.result) throw py::value_error("metrics: run() the simulator first");
  if (s.sim->log().rows() == 0) throw py::value_error("metrics: the last run was not recorded (run(record=True))");
  report::RunRecord run;
  run.sim = s.sim.get();
  run.result = *s.result;
  run.metrics = computeMetrics(*s.sim, *s.result);
  run.label = s.scenario.label();
  run.engine = toString(s.scenario.engine);
  // The JSON of metrics.json, so the numbers and names are those `omniwbc sim` writes.
  return py::module_::import("json").attr("loads")(report::metricsJson(run).dump());
}

}  // namespace

void bindSim(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", "One variant of a scenario file (docs/scenario-format.md)")
      .def_readonly("name", &Scenario::name)
      .def_readonly("variant", &Scenario::variant)
      .def_property_readonly("label", &Scenario::label)
      .def_readonly("description", &Scenario::description)
      .def_readonly("source", &Scenario::source)
      .def_readwrite("duration", &Scenario::duration)
      .def_readwrite("q0", &Scenario::q0)
      .def_readwrite("qd0", &Scenario::qd0)
      .def_readwrite("controller", &Scenario::controller)
      .def_readwrite("plant", &Scenario::plant)
      .def_property_readonly("model", [](const Scenario& s) { return std::const_pointer_cast<Model>(s.model); });
  m.def("load_scenarios", &loadScenarios, py::arg("path"), "every variant of a scenario file");
  m.def("load_scenario", [](const std::string& path, const std::string& variant) {
    const std::vector<Scenario> all = loadScenarios(path);
    if (variant.empty()) return all.front();
    std::string names;
    for (const Scenario& s : all) {
      if (s.label() == variant) return s;
      names += (names.empty() ? "" : ", ") + s.label();
    }
    throw py::key_error("no variant '" + variant + "' in " + path + " (it has: " + names + ")");
  }, py::arg("path"), py::arg("variant") = "", "one variant (the first by default)");

  py::class_<SimResult>(m, "SimResult")
      .def_property_readonly("end", [](const SimResult& r) { return toString(r.end); })
      .def_readonly("end_time", &SimResult::end_time)
      .def_readonly("message", &SimResult::message)
      .def_readonly("safe_output_cycles", &SimResult::safe_output_cycles)
      .def_readonly("safety_faults", &SimResult::safety_faults)
      .def_readonly("stale_sensor_cycles", &SimResult::stale_sensor_cycles)
      .def_readonly("limits", &SimResult::limits)
      .def_readonly("velocity_clips", &SimResult::velocity_clips)
      .def_readonly("wall_seconds", &SimResult::wall_seconds)
      .def_property_readonly("completed", &SimResult::completed);

  py::class_<PySimulator>(m, "Simulator", "The robot in closed loop with the controller (docs/simulator.md)")
      .def(py::init<const Scenario&, const std::string&>(), py::arg("scenario"), py::arg("engine") = "builtin")
      .def("run", [](PySimulator& s, bool record) {
        SimResult r;
        {
          py::gil_scoped_release released;  // long runs let other Python threads go on
          r = s.sim->run({}, record);
        }
        s.result = r;
        return r;
      }, py::arg("record") = true)
      .def_property_readonly("engine", [](const PySimulator& s) { return std::string(toString(s.scenario.engine)); })
      .def_property_readonly("scenario", [](const PySimulator& s) { return s.scenario; })
      .def_property_readonly("model", [](const PySimulator& s) { return std::const_pointer_cast<Model>(s.scenario.model); })
      .def_property_readonly("log_names", [](const PySimulator& s) { return s.sim->log().names; })
      .def_property_readonly("log", [](py::object self) {
        const SimLog& log = self.cast<PySimulator&>().sim->log();
        const auto w = static_cast<py::ssize_t>(log.width), sz = static_cast<py::ssize_t>(sizeof(double));
        return readOnlyView(log.values.data(), {static_cast<py::ssize_t>(log.rows()), w}, {w * sz, sz}, self);
      }, "rows x columns, read-only (names in log_names)")
      .def("log_columns", [](const PySimulator& s) { return logColumns(s.sim->log()); },
           "{column name: array}, the columns of the CSV log")
      .def("metrics", &metricsDict, "the metrics of the last run, as metrics.json has them")
      .def("set_log_budget", [](PySimulator& s, std::size_t bytes) { s.sim->setLogBudget(bytes); }, py::arg("bytes"),
           "the bytes the in-memory log may take (default 512 MiB; 0: no bound): past it the log keeps every 2nd "
           "row, then every 4th, ... (log_stride); the metrics always see every step")
      .def_property_readonly("log_stride", [](const PySimulator& s) { return s.sim->log().stride; },
                             "plant steps between two rows of the in-memory log (1 unless thinned)");
  m.attr("has_mujoco") =
#ifdef OMNIWBC_HAS_MUJOCO
      true;
#else
      false;
#endif
}

}  // namespace omniwbc::python
