// omniwbc safety: the Safe Motion Unit from the command line (docs/safety.md).
//   reflected-mass: eq. 2.83 at one point with the Table 2.1 row
//   check FILE:     Algorithm 1 for a request file
#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "commands.hpp"
#include "omniwbc/io/safety_files.hpp"
#include "omniwbc/core/error.hpp"
#include "omniwbc/dynamics/rigid_body_dynamics.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/jacobian.hpp"
#include "omniwbc/safety/safety_setup.hpp"

namespace omniwbc::cli {
namespace {

struct MassOptions {
  std::string robot, q, link, point = "0 0 0", direction, moving = "both";
  bool json = false;
};

Bodies movingOption(const std::string& s) {
  if (const std::optional<Bodies> b = movingBodiesFromName(s)) return *b;
  throw UsageError(fmt::format("--moving: '{}' is not one of: {}", s, kMovingBodiesNames));
}

void runReflectedMass(const MassOptions& o) {
  const Model model = loadRobotOption(o.robot);
  const Eigen::VectorXd q = parseVector(o.q, model.nv, "--q");
  const int f = model.frameId(o.link);
  if (f < 0) throw UsageError(fmt::format("--link: unknown link or frame '{}' (known: {})", o.link, model.frameNames()));
  const Vec3 p_local = parseVector(o.point, 3, "--point");
  const Vec3 u_local = parseVector(o.direction, 3, "--direction");
  if (!(u_local.norm() > 1e-9)) throw UsageError("--direction: must not be the zero vector");
  const Bodies moving = movingOption(o.moving);
  if (model.n_base == 0 && moving != Bodies::Arm) throw UsageError("--moving: a fixed-base arm can only move the arm");
  const Frame& fr = model.frames[f];
  const Vec3 point = fr.placement.act(p_local);
  const Vec3 u_body = fr.placement.R * u_local.normalized();
  Data data(model);
  check(forwardKinematics(model, data, q), "forwardKinematics");
  check(crba(model, data, q), "crba");
  const SmuRow row = smuRow(model, fr.body, moving);
  const Vec3 u_S = data.oMi[fr.body].R * u_body, p_S = data.oMi[fr.body].act(point);
  nlohmann::json j;
  j["link"] = o.link;
  j["body"] = model.body_names[fr.body];
  j["point_S"] = toJsonVector(p_S);
  j["direction_S"] = toJsonVector(u_S);
  j["moving"] = o.moving;
  j["table_2_1_row"] = toString(row);
  double m = 0;
  if (row == SmuRow::VehiclePoiArmMoves) {
    j["reflected_mass_kg"] = nullptr;
    j["note"] = "no SMU: a point on the vehicle does not move when only the arm moves";
  } else {
    const Bodies sel = smuSelection(row);
    TaskSpace ts(model, sel);
    const Status s = reflectedMass(model, data, fr.body, point, u_S, ts, m);
    if (s != Status::Ok)
      throw UsageError(fmt::format("the {} cannot move this point along the direction ({})",
                                   sel == Bodies::Base ? "base" : sel == Bodies::Arm ? "arm" : "robot", toString(s)));
    j["reflected_mass_kg"] = m;
    j["selection"] = sel == Bodies::Base ? "base" : sel == Bodies::Arm ? "arm" : "whole";
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("point {} on {} at [{:.4f} {:.4f} {:.4f}] in S, u = [{:.3f} {:.3f} {:.3f}], moving: {}\n",
                           o.link, model.body_names[fr.body], p_S.x(), p_S.y(), p_S.z(), u_S.x(), u_S.y(), u_S.z(),
                           o.moving);
  std::cout << "Table 2.1 row: " << toString(row) << "\n";
  if (row != SmuRow::VehiclePoiArmMoves) std::cout << fmt::format("reflected mass: {:.4f} kg\n", m);
}

void runCheck(const std::string& file, bool json) {
  SafetyCheck c;
  try {
    c = loadSafetyCheck(file);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  SafeMotionUnit smu = [&] {
    try {
      return SafeMotionUnit(c.model, c.setup.pois, c.setup.curves, c.setup.config);
    } catch (const Error& e) {
      throw UsageError(file + ": " + e.what());
    }
  }();
  SafetyResponse res = smu.makeResponse();
  if (const Status s = smu.evaluate(c.request, res); s != Status::Ok)
    throw UsageError(file + ": the request cannot be evaluated: " + toString(s));
  nlohmann::json j;
  j["scaling"] = res.scaling;
  j["safe_twist"] = toJsonVector(res.safe_twist);
  j["limiting_poi"] = res.limiting_poi >= 0 ? nlohmann::json(smu.pois()[res.limiting_poi].name) : nlohmann::json(nullptr);
  j["lookahead_m"] = smu.config().lookahead();
  j["pois"] = nlohmann::json::array();
  for (std::size_t i = 0; i < res.pois.size(); ++i) {
    const PoiReport& r = res.pois[i];
    nlohmann::json p;
    p["name"] = smu.pois()[i].name;
    p["table_2_1_row"] = toString(r.row);
    p["reflected_mass_kg"] = r.reflected_mass;
    p["v_safe_m_s"] = std::isfinite(r.v_safe) ? nlohmann::json(r.v_safe) : nlohmann::json(nullptr);
    p["v_u_m_s"] = r.v_u;
    p["scaling"] = r.scaling;
    p["distance_m"] = std::isfinite(r.distance) ? nlohmann::json(r.distance) : nlohmann::json(nullptr);
    p["active"] = r.active;
    p["within_threshold"] = r.within_threshold;
    j["pois"].push_back(p);
  }
  if (json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << fmt::format("scaling s = {:.4f} (limited by {})\n", res.scaling,
                           res.limiting_poi >= 0 ? smu.pois()[res.limiting_poi].name : "none");
  std::cout << fmt::format("{:<18} {:>10} {:>9} {:>9} {:>8} {:>9} {:>7}\n", "POI", "m_u [kg]", "v_safe", "v_u",
                           "scaling", "dist [m]", "active");
  for (std::size_t i = 0; i < res.pois.size(); ++i) {
    const PoiReport& r = res.pois[i];
    std::cout << fmt::format("{:<18} {:>10.3f} {:>9.3f} {:>9.3f} {:>8.3f} {:>9.2f} {:>7}\n", smu.pois()[i].name,
                             r.reflected_mass, r.v_safe, r.v_u, r.scaling, r.distance, r.active ? "yes" : "no");
  }
}

}  // namespace

void addSafetyCommand(CLI::App& app) {
  CLI::App* safety = app.add_subcommand("safety", "the Safe Motion Unit: reflected mass, safe speed scaling");
  safety->require_subcommand(1);
  auto m = std::make_shared<MassOptions>();
  CLI::App* rm = safety->add_subcommand("reflected-mass", "reflected mass at a point along a direction (eq. 2.83)");
  rm->add_option("--robot", m->robot, "robot file; default: the embedded RB-KAIROS+ Panda");
  rm->add_option("--q", m->q, "configuration (nv numbers)")->required();
  rm->add_option("--link", m->link, "link or frame the point is fixed to")->required();
  rm->add_option("--point", m->point, "point in that frame, m")->capture_default_str();
  rm->add_option("--direction", m->direction, "direction u in that frame")->required();
  rm->add_option("--moving", m->moving, "base | arm | both")->capture_default_str();
  rm->add_flag("--json", m->json, "JSON output");
  rm->callback([m] { runReflectedMass(*m); });
  auto file = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* check = safety->add_subcommand("check", "evaluate a safety request file (Algorithm 1)");
  check->add_option("file", *file, "request file (docs/safety.md)")->required();
  check->add_flag("--json", *json, "JSON output");
  check->callback([file, json] { runCheck(*file, *json); });
}

}  // namespace omniwbc::cli
