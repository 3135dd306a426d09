#include "report_html.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "omniwbc/io/csv_log.hpp"
#include "omniwbc/kinematics/forward_kinematics.hpp"
#include "omniwbc/kinematics/mecanum.hpp"

namespace omniwbc::report {

extern const char* const kViewerJs;

namespace {

nlohmann::json point(const Vec3& p) {
  auto r = [](double v) { return std::round(v * 1e4) / 1e4; };
  return nlohmann::json::array({r(p.x()), r(p.y()), r(p.z())});
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

nlohmann::json geometry(const Model& m) {
  nlohmann::json g;
  g["has_base"] = m.n_base > 0;
  double L = 0.3, W = 0.25, r = 0.1;
  g["wheels"] = nlohmann::json::array();
  for (const MecanumWheel& w : m.wheels) {
    L = std::max(L, std::abs(w.position.x()));
    W = std::max(W, std::abs(w.position.y()) - 0.06);
    r = w.radius;
    g["wheels"].push_back({w.position.x(), w.position.y(), w.position.z(), w.radius});
  }
  // The chassis box, in V (whose origin is at the height h): from the wheel
  // axles up to the arm mount.
  const double z0 = m.wheels.empty() ? -0.2 : m.wheels.front().position.z();
  const double z1 = m.n_base < m.nv ? m.joint_placement[m.n_base].p.z() : 0.1;
  g["chassis"] = {2 * (L + 0.5 * r), 2 * W, z0, std::max(z0 + 0.1, z1)};
  g["base_height"] = m.base_height;
  return g;
}

/// The same variant on the built-in and the MuJoCo engine, metric by metric.
std::string sideBySide(const std::vector<RunRecord>& runs) {
  std::string h = "<h2>Built-in and MuJoCo side by side</h2>\n<table>\n<tr><th>variant</th><th>engine</th>"
                  "<th>stable</th><th>max position error [m]</th><th>rms position error [m]</th>"
                  "<th>max orientation error [rad]</th><th>deflection [m]</th><th>base velocity tracking rms</th>"
                  "<th>max |tau| [Nm]</th><th>real-time factor</th></tr>\n";
  std::vector<std::string> done;
  for (const RunRecord& a : runs) {
    const std::string v = a.sim->scenario().label();
    if (std::find(done.begin(), done.end(), v) != done.end()) continue;
    done.push_back(v);
    for (const RunRecord& r : runs) {
      if (r.sim->scenario().label() != v) continue;
      const SimMetrics& m = r.metrics;
      h += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td>{:.3e}</td><td>{:.3e}</td><td>{:.3e}</td>"
                       "<td>{}</td><td>{:.3e}</td><td>{:.1f}</td><td>{:.1f}</td></tr>\n",
                       escape(v), r.engine, m.stable ? "good" : "bad", m.stable ? "yes" : "no", m.max_position_error_m,
                       m.rms_position_error_m, m.max_orientation_error_rad,
                       m.disturbance_deflection_m ? fmt::format("{:.4f}", *m.disturbance_deflection_m) : "-",
                       m.base_velocity_tracking_rms, m.max_abs_joint_torque_nm, m.real_time_factor);
    }
  }
  return h + "</table>\n";
}

/// The Safe Motion Unit per variant and POI, while a person is within its
/// threshold: the largest commanded and achieved speed over v_safe, and the
/// plant steps above v_safe (achieved, from the true state).
std::string safetySection(const std::vector<RunRecord>& runs) {
  std::string h;
  for (const RunRecord& r : runs) {
    if (!r.sim->scenario().safety.enabled) continue;
    if (h.empty())
      h = "<h2>Safe Motion Unit</h2>\n<p>While a person is within the threshold of the point of interest: the largest "
          "speed along u over v_safe, commanded and achieved, and the plant steps with the achieved speed above "
          "v_safe.</p>\n<table>\n<tr><th>variant</th><th>POI</th><th>max commanded / v_safe</th>"
          "<th>max achieved / v_safe</th><th>steps above v_safe</th></tr>\n";
    for (const SimMetrics::Poi& p : r.metrics.pois)
      h += fmt::format("<tr><td>{}</td><td>{}</td><td>{:.3f}</td><td class=\"{}\">{:.3f}</td><td class=\"{}\">{}</td></tr>\n",
                       escape(r.label), escape(p.name), p.max_command_ratio, p.max_actual_ratio <= 1.0 ? "good" : "bad",
                       p.max_actual_ratio, p.violation_steps == 0 ? "good" : "bad", p.violation_steps);
  }
  return h.empty() ? h : h + "</table>\n";
}

/// After the contact (docs/collision.md): per variant, the timeline of the first
/// contact, its detection and isolation, the estimated force, the reaction and
/// the rest, and the contact's peak force against the region's transient limit.
std::string collisionSection(const std::vector<RunRecord>& runs) {
  std::string h;
  auto opt = [](const std::optional<double>& v, const char* f) { return v ? fmt::format(fmt::runtime(f), *v) : std::string("-"); };
  for (const RunRecord& r : runs) {
    const Scenario& s = r.sim->scenario();
    if (!s.controller.observer.detection && s.obstacles.empty()) continue;
    const SimMetrics& m = r.metrics;
    if (h.empty())
      h = "<h2>After the contact</h2>\n<p>The first contact with an obstacle (the engine's contact force), its "
          "detection from the momentum observer's residual (or the base's velocity), the link it was isolated to, "
          "the estimated external force at the task frame, the reaction, and the contact's peak force against the "
          "body region's ISO/TS 15066 transient limit (2 F_max).</p>\n<table>\n<tr><th>variant</th><th>engine</th>"
          "<th>contact</th><th>detected [s]</th><th>delay [ms]</th><th>isolated to</th><th>|f-hat| [N]</th>"
          "<th>reaction</th><th>peak force [N]</th><th>limit [N]</th><th>energy [J]</th><th>to rest [s]</th></tr>\n";
    const std::string contact =
        m.contact_time_s ? fmt::format("{:.3f} s, {} on {}", *m.contact_time_s, escape(m.contact_obstacle), escape(m.contact_link))
                         : std::string("none");
    const bool ok_force = !m.peak_force_ratio || *m.peak_force_ratio < 1.0;
    const bool ok_delay = !m.detection_delay_ms || *m.detection_delay_ms <= 10.0;
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td>{}</td><td>{}</td>"
                     "<td>{}{}</td><td class=\"{}\">{:.1f}</td><td>{}</td><td>{:.3f}</td><td>{}</td></tr>\n",
                     escape(r.label), r.engine, contact, opt(m.collision_time_s, "{:.3f}"), ok_delay ? "good" : "bad",
                     opt(m.detection_delay_ms, "{:.0f}"), m.collision_link.empty() ? "-" : escape(m.collision_link),
                     opt(m.estimated_force_n, "{:.1f}"), escape(m.reaction),
                     m.reaction_time_s ? fmt::format(" at {:.3f} s", *m.reaction_time_s) : std::string(),
                     ok_force ? "good" : "bad", m.peak_contact_force_n, opt(m.transient_limit_n, "{:.0f}"),
                     m.contact_energy_j, opt(m.time_to_rest_s, "{:.3f}"));
    if (m.false_detection) h += fmt::format("<tr><td colspan=\"12\" class=\"bad\">{}: detected with no contact or unexpected push before it</td></tr>\n", escape(r.label));
  }
  if (h.empty()) return h;
  return h + "</table>\n<p>The timelines are the figures <code>plots/collision_*.png</code> below.</p>\n";
}

/// MuJoCo's own pictures of the run: the video and a strip of frames.
std::string sceneSection(const std::vector<RunRecord>& runs) {
  std::string h;
  for (const RunRecord& r : runs) {
    if (r.frames.empty()) continue;
    if (h.empty()) h = "<h2>MuJoCo scene (offscreen rendering)</h2>\n";
    h += fmt::format("<h3>{}</h3>\n", escape(r.label));
    if (!r.video.empty())
      // Counts the videos the browser could decode (read by the browser test).
      h += fmt::format("<p><video src=\"{}\" controls muted loop preload=\"auto\" style=\"max-width:100%\" "
                       "onloadeddata=\"var s=document.getElementById('status');"
                       "s.dataset.videos=String((+s.dataset.videos||0)+1)\"></video></p>\n",
                       r.video);
    h += "<p class=\"strip\">";
    const std::size_t n = r.frames.size(), shown = std::min<std::size_t>(n, 6);
    for (std::size_t i = 0; i < shown; ++i) {
      const std::string& f = r.frames[shown == 1 ? 0 : i * (n - 1) / (shown - 1)];
      h += fmt::format("<a href=\"{0}\"><img src=\"{0}\" alt=\"{0}\" style=\"width:32%\"></a> ", f);
    }
    h += fmt::format("</p>\n<p>{} frames in <code>{}</code>.</p>\n", n,
                     escape(r.frames.front().substr(0, r.frames.front().find('/'))));
  }
  return h;
}

}  // namespace

nlohmann::json animationJson(const RunRecord& run) {
  const Simulator& sim = *run.sim;
  const Model& m = sim.model();
  const SimLog& log = sim.log();
  const double dt = sim.scenario().plant.dt;
  // Frames by time: the in-memory log may be thinned (docs/simulator.md "Long
  // runs"); at most kMaxAnimationFrames, so a long run's page stays small.
  constexpr double kMaxAnimationFrames = 3600;
  const double t_end = log.rows() > 0 ? log.at(log.rows() - 1, log.t) : 0.0;
  double fps = sim.scenario().outputs.animation_fps;
  if (fps * t_end > kMaxAnimationFrames) {  // a whole number of steps per frame, rounded up: within the cap
    const double steps = std::max(1.0, std::ceil(t_end / ((kMaxAnimationFrames - 2) * dt) - 1e-9));  // + the first and last rows
    fps = 1.0 / (steps * dt);
  }
  CsvRowPicker frame_picker(fps, dt);
  Data data(m);
  nlohmann::json frames = nlohmann::json::array();
  Eigen::VectorXd wheel_angle = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.wheels.size()));
  Eigen::VectorXd w_speed(wheel_angle.size());
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  const int n = log.rows();
  for (int r = 0; r < n; ++r) {
    if (m.n_base > 0 && !m.wheels.empty()) {
      const Eigen::VectorXd qd = log.block(r, log.qd);
      const double step = r > 0 ? log.at(r, log.t) - log.at(r - 1, log.t) : 0.0;
      if (wheelSpeedsFromBaseRates(m, log.at(r, log.q, 2), qd.head<3>(), w_speed) == Status::Ok)
        wheel_angle += step * w_speed;
    }
    if (!frame_picker.keep(log.at(r, log.t)) && r != n - 1) continue;
    const Eigen::VectorXd q = log.block(r, log.q);
    if (forwardKinematics(m, data, q) != Status::Ok) continue;  // a row of a diverged run: no frame
    nlohmann::json f;
    f["t"] = std::round(log.at(r, log.t) * 1e3) / 1e3;
    if (m.n_base > 0) f["base"] = point(q.head<3>());
    nlohmann::json arm = nlohmann::json::array();
    const int first_arm = m.n_base;  // the mount on the chassis, then each joint origin
    if (m.n_base > 0) arm.push_back(point(data.oMi[m.parent[first_arm]].act(m.joint_placement[first_arm].p)));
    for (int b = first_arm; b < m.nv; ++b) arm.push_back(point(data.oMi[b].p));
    const Vec3 tool = log.vec<3>(r, log.pose_p);
    arm.push_back(point(tool));
    f["arm"] = arm;
    f["tool"] = point(tool);
    f["desired"] = point(log.vec<3>(r, log.desired_p));
    f["force"] = point(log.vec<3>(r, log.wrench));
    if (wheel_angle.size() > 0) {
      nlohmann::json a = nlohmann::json::array();
      for (Eigen::Index i = 0; i < wheel_angle.size(); ++i) a.push_back(std::round(wheel_angle[i] * 1e3) / 1e3);
      f["wheel_angles"] = a;
    }
    for (const Vec3& p : {tool, Vec3(log.vec<3>(r, log.desired_p)), Vec3(q.head<3>())}) {
      xmin = std::min(xmin, p.x());
      xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y());
      ymax = std::max(ymax, p.y());
    }
    frames.push_back(std::move(f));
  }
  nlohmann::json j;
  j["label"] = run.label;
  j["fps"] = fps;  // this run's frames per simulated second: the replay plays in real time
  j["frames"] = std::move(frames);
  j["bounds"] = {xmin, xmax, ymin, ymax};
  if (!run.result.completed()) j["end_message"] = run.result.message;
  return j;
}

std::string reportHtml(const std::vector<RunRecord>& runs, const std::vector<std::string>& plots) {
  const Scenario& s0 = runs.front().sim->scenario();
  nlohmann::json anim;
  anim["fps"] = s0.outputs.animation_fps;
  anim["geometry"] = geometry(runs.front().sim->model());
  anim["runs"] = nlohmann::json::array();
  if (s0.outputs.animation)
    for (const RunRecord& r : runs) anim["runs"].push_back(animationJson(r));
  std::string anim_text = anim.dump();
  // Keep "</script>" out of the embedded JSON.
  for (std::size_t at = anim_text.find("</"); at != std::string::npos; at = anim_text.find("</", at + 2))
    anim_text.replace(at, 2, "<\\/");

  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>omniwbc: {}</title>\n", escape(s0.name));
  html += R"css(<style>
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.bad { background: #fdd; } .good { background: #dfd; }
.banner { background: #b00020; color: #fff; padding: 0.6em 1em; font-weight: bold; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.3em 0; }
#scene { border: 1px solid #bbb; background: #f4f6f8; width: 100%; max-width: 1000px; }
.controls { margin: 0.4em 0; } .controls input[type=range] { width: 50%; vertical-align: middle; }
</style>
</head>
<body>
)css";
  std::vector<std::string> engines;
  for (const RunRecord& r : runs)
    if (std::find(engines.begin(), engines.end(), r.engine) == engines.end()) engines.push_back(r.engine);
  std::string engine_text;
  for (const std::string& e : engines)
    engine_text += (engine_text.empty() ? "" : " and ") +
                   std::string(e == "mujoco" ? "MuJoCo with mecanum rollers (docs/mujoco.md)" : "the built-in simulator");
  html += fmt::format("<h1>{}</h1>\n<p>{}</p>\n<p>Scenario file: <code>{}</code>; engine: {}.</p>\n",
                      escape(s0.name), escape(s0.description), escape(s0.source), engine_text);
  for (const RunRecord& r : runs)
    if (!r.result.completed())
      html += fmt::format("<p class=\"banner\">Variant '{}' did not complete: {}</p>\n", escape(r.label),
                          escape(r.result.message));
  html += "<h2>Metrics</h2>\n<table>\n<tr><th>variant</th><th>stable</th><th>final position error [m]</th>"
          "<th>final orientation error [rad]</th><th>max position error [m]</th><th>rms position error [m]</th>"
          "<th>overshoot</th><th>settling [s]</th><th>max |tau| [Nm]</th><th>deflection [m]</th><th>real-time factor</th></tr>\n";
  for (const RunRecord& r : runs) {
    const SimMetrics& m = r.metrics;
    html += fmt::format(
        "<tr><td><a href=\"{}.csv\">{}</a></td><td class=\"{}\">{}</td><td>{:.3e}</td><td>{:.3e}</td><td>{:.3e}</td>"
        "<td>{:.3e}</td><td>{:.4f}</td><td>{}</td><td>{:.1f}</td><td>{}</td><td>{:.0f}</td></tr>\n",
        r.file_stem, escape(r.label), m.stable ? "good" : "bad", m.stable ? "yes" : "no",
        m.final_position_error_m, m.final_orientation_error_rad, m.max_position_error_m, m.rms_position_error_m,
        m.overshoot_ratio, m.settling_time_s ? fmt::format("{:.2f}", *m.settling_time_s) : "never",
        m.max_abs_joint_torque_nm, m.disturbance_deflection_m ? fmt::format("{:.4f}", *m.disturbance_deflection_m) : "-",
        m.real_time_factor);
  }
  html += "</table>\n<p>All metrics, per variant: <a href=\"metrics.json\">metrics.json</a>.</p>\n";
  html += safetySection(runs);
  html += collisionSection(runs);
  if (engines.size() > 1) html += sideBySide(runs);
  html += sceneSection(runs);
  html += R"html(<h2>Replay</h2>
<div class="controls"><button id="play">pause</button> <select id="variant"></select>
<input id="time" type="range" min="0" max="0" value="0"> <span id="clock"></span>
<span style="color:#666">(drag to orbit, wheel to zoom)</span></div>
<canvas id="scene" width="1000" height="600"></canvas>
<div id="status" data-frame="0" data-drawn="0" data-errors="0">loading</div>
)html";
  if (!plots.empty()) {
    html += "<h2>Plots</h2>\n";
    for (const std::string& p : plots) html += fmt::format("<p><img src=\"{}\" alt=\"{}\"></p>\n", p, p);
  }
  html += "<script type=\"application/json\" id=\"animation-data\">" + anim_text + "</script>\n";
  html += std::string("<script>\n") + kViewerJs + "</script>\n</body>\n</html>\n";
  return html;
}

}  // namespace omniwbc::report
