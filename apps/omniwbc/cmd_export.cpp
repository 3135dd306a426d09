// omniwbc export mjcf|urdf: writes a loaded robot as MJCF or URDF.
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_export.hpp"

namespace omniwbc::cli {

namespace {
struct ExportOptions {
  std::string format, robot, out;
  bool rollers = false;
  int rollers_per_wheel = 12;
};

void runExport(const ExportOptions& o) {
  const Model model = loadRobotOption(o.robot);
  std::string text;
  if (o.format == "mjcf" && o.rollers) {
    MecanumMjcfOptions mo;
    mo.rollers_per_wheel = o.rollers_per_wheel;
    try {
      text = exportMjcfMecanum(model, mo);
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
  } else if (o.rollers) {
    throw UsageError("export: --rollers is for mjcf only");
  } else if (o.format == "mjcf") text = exportMjcf(model);
  else if (o.format == "urdf") text = exportUrdf(model);
  else throw UsageError("export: format must be mjcf or urdf, got '" + o.format + "'");
  if (o.out.empty()) {
    std::cout << text;
    return;
  }
  const std::string tmp = o.out + ".partial";
  {
    std::ofstream f(tmp);
    if (!(f << text)) throw UsageError("--out: cannot write '" + o.out + "'");
  }
  if (std::rename(tmp.c_str(), o.out.c_str()) != 0) throw UsageError("--out: cannot write '" + o.out + "'");
}
}  // namespace

void addExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* c = app.add_subcommand("export", "Write the robot as MJCF (MuJoCo) or URDF");
  c->add_option("format", o->format, "mjcf or urdf")->required();
  c->add_option("--robot", o->robot, "Robot file (.yaml or .urdf); default: the embedded RB-KAIROS+ Panda");
  c->add_option("--out", o->out, "Output file (default: standard output)");
  c->add_flag("--rollers", o->rollers,
              "MJCF for physics: a floor, the chassis on a free joint, mecanum wheels with passive rollers, "
              "actuators (docs/mujoco.md); default: the base as slide x, slide y, hinge z");
  c->add_option("--rollers-per-wheel", o->rollers_per_wheel, "with --rollers")->capture_default_str();
  c->callback([o] { runExport(*o); });
}

}  // namespace omniwbc::cli
