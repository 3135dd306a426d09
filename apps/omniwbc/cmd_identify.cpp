// omniwbc identify com: chassis mass and COM from wheel loads, with uncertainty.
#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/io/wheel_load_file.hpp"
#include "omniwbc/io/motion_log.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/identification/com_from_wheel_loads.hpp"
#include "omniwbc/identification/inertial_identification.hpp"

namespace omniwbc::cli {

namespace {
struct IdentifyOptions {
  std::string data;
  bool json = false;
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void runIdentifyCom(const IdentifyOptions& o) {
  ComResult r;
  WheelLoadExperiment e;
  try {
    e = loadWheelLoadExperiment(o.data);
    r = identifyCom(e);
  } catch (const Error& err) {
    throw UsageError(err.what());
  }
  const auto& est = r.estimate;
  nlohmann::json j;
  j["mass_kg"] = est.mass;
  j["com_m"] = vec(est.com);
  j["raw_mass_kg"] = est.raw_mass;
  j["raw_com_m"] = vec(est.raw_com);
  j["com_corrected"] = est.com_corrected;
  if (!est.com_corrected) {
    nlohmann::json missing = nlohmann::json::array();
    for (const auto& f : e.subtract)
      if (!f.com) missing.push_back(f.name);
    j["fixtures_without_com"] = missing;
  }
  for (const auto& u : r.uncertainty) {
    nlohmann::json m;
    const char* what = u.method == "worst_case" ? "half_width" : "std";
    m[std::string("mass_kg_") + what] = u.value[0];
    m[std::string("com_m_") + what] = {u.value[1], u.value[2], u.value[3]};
    if (u.method == "monte_carlo") {
      m["samples"] = e.mc_samples;
      m["seed"] = e.mc_seed;
      m["mass_kg_interval95"] = {u.low[0], u.high[0]};
      m["com_m_interval95"] = {{u.low[1], u.high[1]}, {u.low[2], u.high[2]}, {u.low[3], u.high[3]}};
    }
    j["uncertainty"][u.method] = m;
  }
  if (o.json) {
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << fmt::format("mass {:.4f} kg (raw {:.4f} kg)\n", est.mass, est.raw_mass);
  std::cout << fmt::format("COM  [{:.7f}, {:.7f}, {:.7f}] m{}\n", est.com.x(), est.com.y(), est.com.z(),
                           est.com_corrected ? "" : "  (raw: a fixture's COM is unknown)");
  for (const auto& u : r.uncertainty)
    std::cout << fmt::format("  {:<12} mass +-{:.4f} kg, COM +-[{:.6f}, {:.6f}, {:.6f}] m ({})\n", u.method,
                             u.value[0], u.value[1], u.value[2], u.value[3],
                             u.method == "worst_case" ? "bound" : "1 sigma");
}
struct InertiaOptions {
  std::string robot, log, target = "payload", frame;
  bool json = false;
};

void runIdentifyInertia(const InertiaOptions& o) {
  const Model model = loadRobotOption(o.robot);
  InertiaTarget target;
  if (o.target == "payload") target = InertiaTarget::Payload;
  else if (o.target == "base") target = InertiaTarget::Base;
  else throw UsageError("--target: expected payload or base, got '" + o.target + "'");
  const int frame = frameOption(model, o.frame);
  InertiaEstimate est;
  try {
    est = identifyInertia(model, target, frame, loadMotionLog(model, o.log));
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  nlohmann::json j;
  j["target"] = o.target;
  j["frame"] = target == InertiaTarget::Payload ? model.frames[frame].name : model.frames[model.vehicle_frame].name;
  j["samples"] = est.samples;
  j["residual_rms"] = est.residual_rms;
  j["physically_consistent"] = est.physically_consistent;
  if (!est.physically_consistent) j["consistency_problem"] = est.consistency;
  for (std::size_t i = 0; i < est.names.size(); ++i)
    j["parameters"][est.names[i]] = {{"value", est.value[i]}, {"standard_error", est.standard_error[i]}};
  j["mass_kg"] = est.inertia.mass;
  j["com_m"] = vec(est.inertia.com);
  if (o.json) {
    std::cout << j.dump() << "\n";
    return;
  }
  std::cout << fmt::format("{} inertial parameters from {} samples (residual rms {:.4g}), {}\n", o.target, est.samples,
                           est.residual_rms, est.physically_consistent ? "physically consistent" : est.consistency);
  for (std::size_t i = 0; i < est.names.size(); ++i)
    std::cout << fmt::format("  {:<6} {:>12.6g} +- {:.3g}\n", est.names[i], est.value[i], est.standard_error[i]);
}
}  // namespace

void addIdentifyCommand(CLI::App& app) {
  CLI::App* id = app.add_subcommand("identify", "Identification (docs/identification.md)");
  id->require_subcommand(1);
  auto o = std::make_shared<IdentifyOptions>();
  CLI::App* c = id->add_subcommand("com", "Chassis mass and centre of mass from wheel loads");
  c->add_option("--data", o->data, "Wheel-load experiment file (YAML)")->required();
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] { runIdentifyCom(*o); });
  auto oi = std::make_shared<InertiaOptions>();
  CLI::App* ci = id->add_subcommand("inertia", "Inertial parameters of a payload or of the base from a motion log");
  ci->add_option("--robot", oi->robot, "Robot file (.yaml or .urdf); default: the embedded RB-KAIROS+ Panda");
  ci->add_option("--log", oi->log, "CSV log: t, q0.., qd0.., qdd0.., tau0.. (or w0.. wheel torques)")->required();
  ci->add_option("--target", oi->target, "payload (10 parameters at --frame) or base (m, m cx, m cy, Izz in V)");
  ci->add_option("--frame", oi->frame, "Frame the payload is attached at (default: the tool frame)");
  ci->add_flag("--json", oi->json, "Print one JSON object");
  ci->callback([oi] { runIdentifyInertia(*oi); });
}

}  // namespace omniwbc::cli
