#include "plots.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <sys/statvfs.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"

namespace omniwbc::report {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

struct Script {
  std::string text;
  std::vector<std::string> outputs;  // relative to dir
  void figure(const std::string& name, int width, int height) {
    text += fmt::format("set terminal pngcairo noenhanced size {},{} font 'DejaVu Sans,10'\n", width, height);
    text += fmt::format("set output {}\n", quoted("plots/" + name + ".tmp"));
    outputs.push_back("plots/" + name);
  }
};

/// "plot" clauses, one line per run, of column `col` (1-based) against time.
std::string timeLines(const std::vector<RunRecord>& runs, int col, const std::string& dash = "") {
  std::string s;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i) s += ", ";
    s += fmt::format("{} skip 1 using 1:{} with lines lw 1.5 lc {} {} title {}", quoted(runs[i].file_stem + ".csv"),
                     col, i + 1, dash, quoted(runs[i].label));
  }
  return s;
}

/// A PNG file with its signature and its IEND chunk: not cut short.
bool wholePng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char head[8] = {}, tail[8] = {};
  if (!in.read(head, 8) || std::string(head, 8) != "\x89PNG\r\n\x1a\n") return false;
  in.seekg(-8, std::ios::end);
  return static_cast<bool>(in.read(tail, 8)) && std::string(tail, 8) == "IEND\xae\x42\x60\x82";
}

/// " (no space left on the device of DIR: N bytes free)" when under 1 MiB is free, else "".
std::string fullDisk(const fs::path& dir) {
  struct statvfs v {};
  if (::statvfs(dir.c_str(), &v) != 0) return "";
  const double free_bytes = static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
  return free_bytes < 1024.0 * 1024.0
             ? fmt::format(" (no space left on the device of {}: {:.0f} bytes free)", dir.string(), free_bytes)
             : "";
}

}  // namespace

void drawWithGnuplot(const fs::path& dir, const std::string& script_name, const std::string& script,
                     const std::vector<std::string>& outputs) {
  const fs::path script_path = dir / script_name;
  writeFileAtomically(script_path.string(), script);
  const std::string cmd = fmt::format("cd {} && gnuplot {} 2>&1", quoted(fs::absolute(dir).string()), quoted(script_name));
  std::string messages;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw WriteError(script_path.string(), "cannot start gnuplot");
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) messages += buf;
  const int rc = pclose(p);
  while (!messages.empty() && messages.back() == '\n') messages.pop_back();
  const std::string said = messages.empty() ? "" : "; gnuplot said: " + messages;
  std::error_code ec;
  auto removeAll = [&] {
    for (const std::string& out : outputs) fs::remove(dir / (out + ".tmp"), ec);
  };
  for (const std::string& out : outputs) {
    const fs::path tmp = dir / (out + ".tmp");
    if (wholePng(tmp)) continue;
    const auto size = fs::file_size(tmp, ec);
    const std::string drawn = ec ? "not drawn" : fmt::format("cut short ({} bytes)", size);
    removeAll();
    throw WriteError((dir / out).string(), drawn + fullDisk(dir) + said);
  }
  if (rc != 0) {
    removeAll();
    throw WriteError(script_path.string(),
                     fmt::format("gnuplot failed (status {}){}{}", WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, fullDisk(dir), said));
  }
  for (const std::string& out : outputs) {
    fs::rename(dir / (out + ".tmp"), dir / out, ec);
    if (ec) {
      removeAll();
      throw WriteError((dir / out).string(), "cannot rename it into place: " + ec.message());
    }
  }
}

bool gnuplotAvailable() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

std::vector<std::string> renderPlots(const std::vector<RunRecord>& runs, const std::string& dir) {
  fs::create_directories(fs::path(dir) / "plots");
  const Simulator& first = *runs.front().sim;
  const SimLog& log = first.log();
  const Model& model = first.model();
  const bool moving_base = model.n_base > 0 && first.scenario().controller.mode != Bodies::Arm;
  Script g;
  g.text = "# Drawn by omniwbc sim from the CSV logs; run with: cd <report folder> && gnuplot plots/plots.gp\n"
           "set datafile separator ','\nset grid\nset key outside right top\nset xlabel 'time [s]'\n";
  const char* axes[] = {"x", "y", "z"};
  // Tracking error per axis, in D (thesis Figs. 5.1-5.12).
  for (const auto& [name, block, unit, label] :
       {std::tuple{"error_position.png", log.error.at, "m", "position error"},
        std::tuple{"error_orientation.png", log.error.at + 3, "rad", "orientation error 2 eps"}}) {
    g.figure(name, 900, 720);
    g.text += fmt::format("set multiplot layout 3,1 title '{} in D'\n", label);
    for (int i = 0; i < 3; ++i) {
      g.text += fmt::format("set ylabel '{} {} [{}]'\n", label[0] == 'p' ? "e" : "2eps", axes[i], unit);
      g.text += "plot " + timeLines(runs, block + i + 1) + "\n";
    }
    g.text += "unset multiplot\n";
  }
  if (moving_base) {
    g.figure("base_velocity.png", 900, 720);
    g.text += "set multiplot layout 3,1 title 'base velocity: achieved (solid) and commanded (dashed), S rates'\n";
    const char* names[] = {"x-dot [m/s]", "y-dot [m/s]", "phi-dot [rad/s]"};
    for (int i = 0; i < 3; ++i) {
      g.text += fmt::format("set ylabel '{}'\n", names[i]);
      g.text += "plot " + timeLines(runs, log.qd.at + i + 1) + ", " +
                timeLines(runs, log.base_cmd.at + i + 1, "dt 2") + "\n";
    }
    g.text += "unset multiplot\n";
  }
  // Paths seen from above.
  g.figure("base_path.png", 760, 700);
  g.text += "set title 'paths from above: base (thick), task frame (thin), set point (dashed)'\n"
            "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nplot ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string f = quoted(runs[i].file_stem + ".csv"), t = quoted(runs[i].label);
    if (i) g.text += ", ";
    if (model.n_base > 0)
      g.text += fmt::format("{} skip 1 using {}:{} with lines lw 3 lc {} title {}, ", f, log.q.at + 1, log.q.at + 2,
                            i + 1, t);
    g.text += fmt::format("{} skip 1 using {}:{} with lines lw 1 lc {} notitle, ", f, log.pose_p.at + 1,
                          log.pose_p.at + 2, i + 1);
    g.text += fmt::format("{} skip 1 using {}:{} with lines dt 2 lc {} notitle", f, log.desired_p.at + 1,
                          log.desired_p.at + 2, i + 1);
  }
  g.text += "\nset size noratio\nunset title\nset xlabel 'time [s]'\n";
  // Arm torques per variant.
  for (const RunRecord& r : runs) {
    g.figure("joint_torques_" + r.file_stem + ".png", 900, 420);
    g.text += fmt::format("set title 'applied arm joint torques: {}'\nset ylabel 'tau [Nm]'\nplot ",
                          r.label);
    for (int j = model.n_base; j < model.nv; ++j)
      g.text += fmt::format("{}{} skip 1 using 1:{} with lines title {}", j > model.n_base ? ", " : "",
                            quoted(r.file_stem + ".csv"), log.tau.at + j + 1, quoted(model.joint_names[j]));
    g.text += "\nunset title\n";
  }
  if (!first.scenario().disturbances.empty()) {
    g.figure("external_force.png", 900, 360);
    g.text += "set title 'external force, S'\nset ylabel 'F [N]'\nplot ";
    for (int i = 0; i < 3; ++i)
      g.text += fmt::format("{}{} skip 1 using 1:{} with lines lw 1.5 title 'F{}'", i ? ", " : "",
                            quoted(runs.front().file_stem + ".csv"), log.wrench.at + i + 1, axes[i]);
    g.text += "\nunset title\n";
  }
  if (log.safety.size > 0) {
    // The Safe Motion Unit: the clock's rate and s, then each POI's speed along u
    // (desired at the nominal time law, commanded, achieved) against its limit.
    using C = SimLog::PoiColumn;
    const int n_poi = log.poiCount();
    auto column = [&](int k, C c) { return log.poiColumn(k, c) + 1; };  // gnuplot counts from 1
    // The red points: rows whose state column reads WithinThreshold.
    const double within = SimLog::poiStateFloor(SimLog::PoiState::WithinThreshold);
    const auto& pois = first.scenario().safety.setup.pois;
    for (const RunRecord& r : runs) {
      const std::string f = quoted(r.file_stem + ".csv");
      g.figure("safety_speed_" + r.file_stem + ".png", 900, 260 + 170 * n_poi);
      g.text += fmt::format("set multiplot layout {},1 title 'Safe Motion Unit: {} (solid: achieved, dashed: "
                            "commanded, dotted: desired, black: safe speed)'\n",
                            n_poi + 1, r.label);
      g.text += fmt::format("set ylabel 's, rate'\nset yrange [0:1.05]\nplot {} skip 1 using 1:{} with lines lw 1.5 "
                            "title 's requested', {} skip 1 using 1:{} with lines lw 1.5 title 'time rate'\n"
                            "set autoscale y\n",
                            f, log.safetyColumn(SimLog::SafetyColumn::Scaling) + 1, f,
                            log.safetyColumn(SimLog::SafetyColumn::TimeRate) + 1);
      for (int i = 0; i < n_poi; ++i) {
        g.text += fmt::format("set ylabel '{} [m/s]'\n", pois[i].name);
        g.text += fmt::format("plot {0} skip 1 using 1:{1} with lines lc rgb 'black' lw 2 title 'v_safe', "
                              "{0} skip 1 using 1:{2} with lines dt 3 lc 1 title 'desired', "
                              "{0} skip 1 using 1:{3} with lines dt 2 lc 2 title 'commanded', "
                              "{0} skip 1 using 1:{4} with lines lc 3 title 'achieved', "
                              "{0} skip 1 using 1:(${5} > {6} ? 0 : 1/0) with points pt 7 ps 0.3 lc rgb 'red' "
                              "title 'person within threshold'\n",
                              f, column(i, C::VSafe), column(i, C::VDesired), column(i, C::VCommand),
                              column(i, C::VActual), column(i, C::State), within);
      }
      g.text += "unset multiplot\n";
    }
    g.figure("reflected_mass.png", 900, 420);
    g.text += fmt::format("set title 'reflected mass along u per POI (eq. 2.83): {}'\nset ylabel 'm_u [kg]'\n"
                          "set logscale y\nplot ",
                          runs.front().label);
    for (int i = 0; i < n_poi; ++i)
      g.text += fmt::format("{}{} skip 1 using 1:{} with lines lw 1.5 title {}", i ? ", " : "",
                            quoted(runs.front().file_stem + ".csv"), column(i, C::Mass),
                            quoted(pois[i].name));
    g.text += "\nunset logscale y\nunset title\n";
  }
  if (log.collision.size > 0) {
    // After the contact (docs/collision.md): the contact force against the
    // region's transient limit, the estimated external force, and the residual
    // against its band with the detection and the reaction as steps.
    const int c = log.collision.at + 1;  // gnuplot counts from 1
    for (const RunRecord& r : runs) {
      const std::string f = quoted(r.file_stem + ".csv");
      double limit = 0;
      for (const Obstacle& o : r.sim->scenario().obstacles) limit = std::max(limit, o.transient_limit);
      g.figure("collision_" + r.file_stem + ".png", 900, 640);
      g.text += fmt::format("set multiplot layout 3,1 title 'after the contact: {}'\nset lmargin 10\nset rmargin 30\n", r.label);
      // Around the first event (contact or detection), if there was one.
      const std::optional<double> t0 = r.metrics.contact_time_s ? r.metrics.contact_time_s : r.metrics.collision_time_s;
      if (t0) g.text += fmt::format("set xrange [{}:{}]\n", std::max(0.0, *t0 - 0.2), *t0 + 1.0);
      g.text += fmt::format("set ylabel 'force [N]'\nplot {0} skip 1 using 1:{1} with lines lw 1.5 title 'contact "
                            "force (engine)', {0} skip 1 using 1:(sqrt(${2}**2+${3}**2+${4}**2)) with lines lw 1.5 "
                            "title '|f-hat| at the task frame'{5}\n",
                            f, c + 9, c, c + 1, c + 2,
                            limit > 0 ? fmt::format(", {} with lines dt 2 lc rgb 'red' title 'transient limit'", limit)
                                      : std::string());
      g.text += fmt::format("set ylabel 'max |r_i| / threshold'\nplot {0} skip 1 using 1:{1} with lines lw 1.5 "
                            "title 'residual ratio', 1 with lines dt 2 lc rgb 'black' title 'threshold'\n",
                            f, c + 6);
      g.text += fmt::format("set ylabel 'event'\nset yrange [-0.1:1.1]\nplot {0} skip 1 using 1:{1} with steps lw 2 "
                            "title 'collision detected', {0} skip 1 using 1:(${2} * 0.9) with steps lw 2 dt 2 "
                            "title 'reaction running'\nset autoscale xy\nunset lmargin\nunset rmargin\nunset multiplot\n",
                            f, c + 7, c + 8);
    }
  }
  g.text += "unset output\n";
  drawWithGnuplot(dir, "plots/plots.gp", g.text, g.outputs);
  return g.outputs;
}

}  // namespace omniwbc::report
