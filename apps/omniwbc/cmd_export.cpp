// omniwbc export mjcf|urdf: writes a loaded robot (a robot file's, or a
// scenario file's as the ROS nodes load it) as MJCF or URDF.
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "out_folder.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_export.hpp"
#include "omniwbc/io/scenario_loader.hpp"

namespace omniwbc::cli {

namespace {
struct ExportOptions {
  std::string format, robot, out, scenario, variant;
  bool rollers = false, floating_base = false;
  int rollers_per_wheel = 12;
};

/// The variant of a scenario file the ROS nodes run (loadScenarioParam): the one
/// named, or the first.
Scenario scenarioOption(const ExportOptions& o) {
  std::vector<Scenario> all;
  try {
    all = loadScenarios(o.scenario);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  std::string names;
  for (const Scenario& s : all) {
    if (o.variant.empty() || s.label() == o.variant) return s;
    names += (names.empty() ? "" : ", ") + s.label();
  }
  throw UsageError(fmt::format("--variant: {} has no variant '{}' (it has: {})", o.scenario, o.variant, names));
}

/// URDF with the physics model's shapes (a scenario's own roller settings when given).
std::string urdfText(const Model& model, const ExportOptions& o, const MecanumMjcfOptions& shapes) {
  UrdfOptions uo;
  uo.floating_base = o.floating_base;
  uo.shapes = shapes;
  try {
    return exportUrdfWith(model, uo);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

void runExport(const ExportOptions& o) {
  if (!o.scenario.empty() && !o.robot.empty()) throw UsageError("export: --robot and --scenario exclude each other");
  if (!o.variant.empty() && o.scenario.empty()) throw UsageError("export: --variant needs --scenario");
  if (o.floating_base && o.format != "urdf") throw UsageError("export: --floating-base is for urdf only");
  Model model;
  MecanumMjcfOptions shapes;
  if (o.scenario.empty()) {
    model = loadRobotOption(o.robot);
  } else {
    const Scenario sc = scenarioOption(o);
    model = *scenarioModel(sc);
    shapes = sc.mujoco.model;
  }
  std::string text;
  if (o.format == "mjcf" && o.rollers) {
    MecanumMjcfOptions mo = shapes;
    mo.rollers_per_wheel = o.rollers_per_wheel;
    try {
      text = exportMjcfMecanum(model, mo);
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
  } else if (o.rollers) {
    throw UsageError("export: --rollers is for mjcf only");
  } else if (o.format == "mjcf") text = exportMjcf(model);
  else if (o.format == "urdf") text = urdfText(model, o, shapes);
  else throw UsageError("export: format must be mjcf or urdf, got '" + o.format + "'");
  if (o.out.empty()) {
    std::cout << text;
    return;
  }
  writeOutFile(o.out, text);
}
}  // namespace

void addExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* c = app.add_subcommand("export", "Write the robot as MJCF (MuJoCo) or URDF");
  c->add_option("format", o->format, "mjcf or urdf")->required();
  c->add_option("--robot", o->robot, "Robot file (.yaml or .urdf); default: the embedded RB-KAIROS+ Panda");
  c->add_option("--scenario", o->scenario,
                "Scenario file: its robot as the ROS nodes load it (with decouple_base; its MuJoCo shapes)");
  c->add_option("--variant", o->variant, "with --scenario: the variant (default: the first)");
  c->add_flag("--floating-base", o->floating_base,
              "URDF rooted at the chassis link, without world and the planar base joints (for "
              "robot_state_publisher: the base pose comes from the odom -> chassis transform)");
  c->add_option("--out", o->out, "Output file (default: standard output)");
  c->add_flag("--rollers", o->rollers,
              "MJCF for physics: a floor, the chassis on a free joint, mecanum wheels with passive rollers, "
              "actuators (docs/mujoco.md); default: the base as slide x, slide y, hinge z");
  c->add_option("--rollers-per-wheel", o->rollers_per_wheel, "with --rollers")->capture_default_str();
  c->callback([o] { runExport(*o); });
}

}  // namespace omniwbc::cli
