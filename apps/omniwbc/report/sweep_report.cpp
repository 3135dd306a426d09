#include "sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/run_files.hpp"
#include "omniwbc/io/sweep_table.hpp"
#include "omniwbc/sim/sweep.hpp"
#include "plots.hpp"

namespace omniwbc::report {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

/// The metrics the report shows, with their units; those that apply to no run are left out.
const std::vector<std::pair<std::string, std::string>>& keyMetrics() {
  static const std::vector<std::pair<std::string, std::string>> k = {
      {"max_position_error_m", "m"},      {"final_position_error_m", "m"},   {"disturbance_deflection_m", "m"},
      {"max_orientation_error_rad", "rad"}, {"max_abs_joint_torque_nm", "Nm"}, {"settling_time_s", "s"},
      {"max_poi_actual_ratio", "-"},      {"safety_violation_steps", "steps"}, {"time_within_threshold_s", "s"},
      {"min_time_rate", "-"}};
  return k;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return std::nan("");
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string esc(const std::string& s) {
  std::string o;
  for (const char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string shellQuoted(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./-=") == std::string::npos)
    return s;
  std::string o = "'";
  for (const char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

}  // namespace

SweepSummary writeSweepReport(const std::string& dir_name, bool want_plots, std::ostream* warnings) {
  const fs::path dir(dir_name);
  std::ifstream meta_in(dir / "sweep.json");
  if (!meta_in) throw Error((dir / "sweep.json").string(), "missing (not a sweep folder?)");
  const json meta = json::parse(meta_in);
  const SweepTable table = readSweepTable((dir / "runs.csv").string());
  const std::vector<std::string> params = meta.at("columns").get<std::vector<std::string>>();
  SweepSummary sum;
  sum.runs = static_cast<long>(table.rows.size());
  const std::vector<double> success = sweepColumn(table, "success");
  const std::vector<std::string> ends = sweepTextColumn(table, "end"), why = sweepTextColumn(table, "message");
  std::vector<long> index;
  for (const auto& [i, row] : table.rows) index.push_back(i);
  sum.successes = static_cast<long>(std::count(success.begin(), success.end(), 1.0));
  std::map<std::string, long> end_count;
  for (const std::string& e : ends) ++end_count[e];
  sum.ends.assign(end_count.begin(), end_count.end());
  if (sum.runs > 0) {  // Wilson score interval, 95 %
    const double n = static_cast<double>(sum.runs), p = static_cast<double>(sum.successes) / n, z = 1.959964;
    const double c = (p + z * z / (2 * n)) / (1 + z * z / n);
    const double h = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
    sum.success_rate = p;
    sum.success_low = std::max(0.0, c - h);
    sum.success_high = std::min(1.0, c + h);
  }
  std::map<std::string, std::vector<double>> pv;
  for (const std::string& p : params) pv[p] = sweepColumn(table, p);
  std::map<std::string, std::vector<double>> mv;
  for (const auto& [name, unit] : keyMetrics()) {
    const std::vector<double> v = sweepColumn(table, name);
    std::vector<double> finite;
    for (const double x : v)
      if (std::isfinite(x)) finite.push_back(x);
    if (finite.empty()) continue;
    mv[name] = v;
    SweepSummary::Metric m;
    m.name = name;
    m.count = static_cast<long>(finite.size());
    m.min = *std::min_element(finite.begin(), finite.end());
    m.max = *std::max_element(finite.begin(), finite.end());
    m.median = quantile(finite, 0.5);
    m.p95 = quantile(finite, 0.95);
    for (const std::string& p : params) {  // rank correlation over the runs where the metric applies
      std::vector<double> x, y;
      for (std::size_t r = 0; r < v.size(); ++r)
        if (std::isfinite(v[r]) && std::isfinite(pv[p][r])) {
          x.push_back(pv[p][r]);
          y.push_back(v[r]);
        }
      const double rho = rankCorrelation(x, y);
      if (std::abs(rho) >= 0.1 && std::abs(rho) > std::abs(m.rho)) {  // below 0.1: no parameter explains it
        m.rho = rho;
        m.influence = p;
      }
    }
    sum.metrics.push_back(m);
  }
  // The worst runs: failures first (refused, diverged, ... before a run that only missed its tolerance), then by max error.
  const std::vector<double> max_err = sweepColumn(table, "max_position_error_m");
  std::vector<std::size_t> order(index.size());
  std::iota(order.begin(), order.end(), 0);
  auto rank = [&](std::size_t r) {
    if (ends[r] != "completed") return 0;
    return success[r] == 1.0 ? 2 : 1;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (rank(a) != rank(b)) return rank(a) < rank(b);
    const double ea = std::isfinite(max_err[a]) ? max_err[a] : INFINITY, eb = std::isfinite(max_err[b]) ? max_err[b] : INFINITY;
    return ea > eb;
  });
  const std::string scenario = meta.value("scenario_absolute", meta.value("scenario", "SCENARIO"));
  const std::string engine = meta.value("engine", "builtin");
  for (std::size_t j = 0; j < order.size() && sum.worst.size() < 10; ++j) {
    const std::size_t r = order[j];
    if (success[r] == 1.0) break;  // the worst runs are the failures (ordered first)
    SweepSummary::Worst w;
    w.index = index[r];
    w.end = ends[r] == "completed" ? (success[r] == 1.0 ? "success" : "out of tolerance") : ends[r];
    w.why = why[r];
    for (const std::string& p : params) w.values.emplace_back(p, pv[p][r]);
    w.replay = ends[r] == "refused" ? std::string("(refused: the reader's message is in runs.csv)")
                                    : fmt::format("omniwbc sim {} --run {}{} --out {}", shellQuoted(scenario), w.index,
                                                  engine == "mujoco" ? " --engine mujoco" : "",
                                                  shellQuoted((fs::absolute(dir) / fmt::format("replay_{}", w.index)).string()));
    sum.worst.push_back(w);
  }

  // Plots: a numeric table for gnuplot (no quoted text), histograms, scatter against the most influential parameter.
  if (want_plots && gnuplotAvailable() && sum.runs > 0) {
    fs::create_directories(dir / "plots");
    std::string data = "success";
    for (const std::string& p : params) data += "," + p;
    for (const auto& [name, v] : mv) data += "," + name;
    data += "\n";
    for (std::size_t r = 0; r < index.size(); ++r) {
      data += success[r] == 1.0 ? "1" : "0";
      for (const std::string& p : params) data += fmt::format(",{:.9g}", pv[p][r]);
      for (const auto& [name, v] : mv) data += std::isfinite(v[r]) ? fmt::format(",{:.9g}", v[r]) : ",NaN";
      data += "\n";
    }
    writeFileAtomically((dir / "plots" / "sweep_data.csv").string(), data);
    auto column = [&](const std::string& name) {  // 1-based in sweep_data.csv
      int c = 2;
      for (const std::string& p : params) {
        if (p == name) return c;
        ++c;
      }
      for (const auto& [m, v] : mv) {
        if (m == name) return c;
        ++c;
      }
      return 1;
    };
    std::string g = "set datafile separator ','\nset datafile missing 'NaN'\nset grid\nset key top right\n";
    std::vector<std::string> outputs;
    auto figure = [&](const std::string& name, int w, int h) {
      g += fmt::format("set terminal pngcairo noenhanced size {},{} font 'DejaVu Sans,10'\nset output 'plots/{}.tmp'\n", w, h, name);
      outputs.push_back("plots/" + name);
    };
    for (const SweepSummary::Metric& m : sum.metrics) {
      // Histogram: bins computed here (gnuplot's own binning moves with the data range).
      const std::vector<double>& v = mv[m.name];
      const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(m.count))), 5, 40);
      const double lo = m.min, hi = m.max > m.min ? m.max : m.min + 1e-12;
      const double width = (hi - lo) / bins;
      std::vector<long> ok(bins, 0), bad(bins, 0);
      for (std::size_t r = 0; r < v.size(); ++r) {
        if (!std::isfinite(v[r])) continue;
        const int b = std::clamp(static_cast<int>((v[r] - lo) / width), 0, bins - 1);
        ++(success[r] == 1.0 ? ok : bad)[b];
      }
      std::string hist = "# bin centre, successes, failures\n";
      for (int b = 0; b < bins; ++b) hist += fmt::format("{:.9g},{},{}\n", lo + (b + 0.5) * width, ok[b], bad[b]);
      writeFileAtomically((dir / "plots" / fmt::format("hist_{}.dat", m.name)).string(), hist);
      figure(fmt::format("hist_{}.png", m.name), 640, 380);
      g += fmt::format(
          "set title '{} over {} runs'\nset xlabel '{}'\nset ylabel 'runs'\nset style fill solid 0.6\nset boxwidth {:.9g}\n"
          "plot 'plots/hist_{}.dat' using 1:($2+$3) with boxes lc rgb '#c0392b' title 'failure', "
          "'' using 1:2 with boxes lc rgb '#2e86c1' title 'success'\n",
          m.name, m.count, m.name, width * 0.9, m.name);
      if (!m.influence.empty()) {
        figure(fmt::format("scatter_{}.png", m.name), 640, 420);
        const int x = column(m.influence), y = column(m.name);
        g += fmt::format(
            "set title '{} against {} (rank correlation {:.2f})'\nset xlabel '{}'\nset ylabel '{}'\n"
            "plot 'plots/sweep_data.csv' skip 1 using (${}==1?${}:NaN):{} with points pt 7 ps 0.5 lc rgb '#2e86c1' title 'success', "
            "'' skip 1 using (${}==0?${}:NaN):{} with points pt 7 ps 0.7 lc rgb '#c0392b' title 'failure'\n",
            m.name, m.influence, m.rho, m.influence, m.name, 1, x, y, 1, x, y);
      }
    }
    // A grid of two parameters (e.g. K_t x K_r): the success fraction at each grid point.
    const std::vector<std::string> grid = meta.value("grid_columns", std::vector<std::string>{});
    bool positive = true;
    if (grid.size() == 2)
      for (const std::string& p : grid)
        for (const double v : pv[p]) positive = positive && v > 0;
    if (grid.size() == 2) {
      std::map<std::pair<double, double>, std::pair<long, long>> cell;
      for (std::size_t r = 0; r < index.size(); ++r) {
        auto& c = cell[{pv[grid[0]][r], pv[grid[1]][r]}];
        c.first += success[r] == 1.0;
        ++c.second;
      }
      std::string map = "# x, y, success fraction, runs\n";
      for (const auto& [xy, c] : cell)
        map += fmt::format("{:.9g},{:.9g},{:.6g},{}\n", xy.first, xy.second, static_cast<double>(c.first) / c.second, c.second);
      writeFileAtomically((dir / "plots" / "map.dat").string(), map);
      figure("success_map.png", 700, 560);
      g += fmt::format(
          "set title 'success fraction over {} x {}'\nset xlabel '{}'\nset ylabel '{}'\n{}"
          "set offsets graph 0.08, graph 0.08, graph 0.14, graph 0.08\n"
          "set palette defined (0 '#c0392b', 0.5 '#f1c40f', 1 '#27ae60')\nset cbrange [0:1]\nset cblabel 'success'\n"
          "plot 'plots/map.dat' using 1:2:3 with points pt 5 ps 4 lc palette notitle, "
          "'' using 1:2:(sprintf('%.0f%%', 100*$3)) with labels offset 0,1.6 notitle\nunset logscale xy\n",
          grid[0], grid[1], grid[0], grid[1], positive ? "set logscale xy\n" : "");
    }
    g += "unset output\n";
    try {
      drawWithGnuplot(dir, "plots/sweep.gp", g, outputs);  // removes its .tmp files when it fails
      sum.plots = outputs;
    } catch (const Error& e) {  // the runs are done: a report without its pictures, and why
      if (warnings) *warnings << "omniwbc sweep: the report has no plots: " << e.what() << "\n";
    }
  }

  // robustness.json and report.html.
  json j;
  j["runs"] = sum.runs;
  j["successes"] = sum.successes;
  j["success_rate"] = sum.success_rate;
  j["success_rate_95"] = {sum.success_low, sum.success_high};
  for (const auto& [e, c] : sum.ends) j["ends"][e] = c;
  for (const SweepSummary::Metric& m : sum.metrics)
    j["metrics"][m.name] = {{"runs", m.count}, {"min", m.min}, {"median", m.median}, {"p95", m.p95}, {"max", m.max},
                            {"most_influential", m.influence}, {"rank_correlation", m.rho}};
  j["worst"] = json::array();
  for (const SweepSummary::Worst& w : sum.worst) {
    json o = {{"index", w.index}, {"end", w.end}, {"message", w.why}, {"replay", w.replay}};
    for (const auto& [p, v] : w.values) o["values"][p] = v;
    j["worst"].push_back(o);
  }
  writeFileAtomically((dir / "robustness.json").string(), j.dump(2) + "\n");

  std::string h = fmt::format(
      "<!doctype html><html><head><meta charset='utf-8'><title>omniwbc sweep: {0}</title><style>"
      "body{{font-family:sans-serif;margin:2em;max-width:1400px}}table{{border-collapse:collapse;margin:1em 0}}"
      "td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}th{{background:#eee}}td.l{{text-align:left}}"
      "code{{background:#f4f4f4;padding:1px 4px}}img{{margin:4px;border:1px solid #ddd}}</style></head><body>"
      "<h1>Sweep: {0}</h1><p>Scenario <code>{1}</code>, engine {2}, {3} runs (grid {4} &times; {5} samples, seed {6}).</p>",
      esc(meta.value("name", "")), esc(scenario), esc(engine), sum.runs, meta.value("grid", 0L), meta.value("samples", 0L),
      meta.value("seed", 0L));
  const json tol = meta.value("tolerance", json::object());
  const bool safety = !mv.count("safety_violation_steps") ? false : true;
  h += fmt::format(
      "<h2>Success: {} of {} runs ({:.1f} %, 95 % interval {:.1f} to {:.1f} %)</h2><p>A success completes, is stable (at rest at "
      "the end) and ends within {} m and {} rad of the goal{}.</p><table><tr><th>end</th><th>runs</th></tr>",
      sum.successes, sum.runs, 100 * sum.success_rate, 100 * sum.success_low, 100 * sum.success_high,
      tol.value("final_position_m", 0.0), tol.value("final_orientation_rad", 0.0),
      safety ? fmt::format(", with at most {} plant steps of a POI above its safe speed", tol.value("safety_violation_steps", 0L)) : "");
  for (const auto& [e, c] : sum.ends) h += fmt::format("<tr><td class=l>{}</td><td>{}</td></tr>", esc(e), c);
  h += "</table><h2>Metrics</h2><table><tr><th>metric</th><th>runs</th><th>min</th><th>median</th><th>95 %</th><th>max</th>"
       "<th>most influential parameter</th><th>rank correlation</th></tr>";
  for (const SweepSummary::Metric& m : sum.metrics)
    h += fmt::format("<tr><td class=l>{}</td><td>{}</td><td>{:.4g}</td><td>{:.4g}</td><td>{:.4g}</td><td>{:.4g}</td><td class=l>{}</td><td>{:.2f}</td></tr>",
                     esc(m.name), m.count, m.min, m.median, m.p95, m.max, esc(m.influence), m.rho);
  h += "</table>";
  for (const std::string& p : sum.plots) h += fmt::format("<img src='{}' alt='{}'>", esc(p), esc(p));
  h += "<h2>Worst runs</h2><p>Each replays as a normal run with its full report (logs, plots, 3D replay):</p><table><tr><th>run</th><th>outcome</th>";
  for (const std::string& p : params) h += "<th>" + esc(p) + "</th>";
  h += "<th class=l>replay</th></tr>";
  for (const SweepSummary::Worst& w : sum.worst) {
    h += fmt::format("<tr><td>{}</td><td class=l title='{}'>{}</td>", w.index, esc(w.why), esc(w.end));
    for (const auto& [p, v] : w.values) h += fmt::format("<td>{:.6g}</td>", v);
    h += fmt::format("<td class=l><code>{}</code></td></tr>", esc(w.replay));
  }
  h += "</table><p>Every run's parameters and metrics: <a href='runs.csv'>runs.csv</a>; this summary: "
       "<a href='robustness.json'>robustness.json</a>.</p></body></html>\n";
  writeFileAtomically((dir / "report.html").string(), h);
  return sum;
}

void printSweepSummary(std::ostream& os, const SweepSummary& s, const std::string& dir) {
  os << fmt::format("success: {} of {} runs ({:.1f} %, 95 % interval {:.1f} to {:.1f} %)\n", s.successes, s.runs,
                    100 * s.success_rate, 100 * s.success_low, 100 * s.success_high);
  for (const SweepSummary::Metric& m : s.metrics)
    os << fmt::format("  {:<28} median {:<11.4g} 95 % {:<11.4g} max {:<11.4g} most influential: {}\n", m.name, m.median,
                      m.p95, m.max, m.influence.empty() ? "none (|rho| < 0.1)" : fmt::format("{} ({:+.2f})", m.influence, m.rho));
  for (std::size_t i = 0; i < std::min<std::size_t>(s.worst.size(), 3); ++i)
    os << fmt::format("  worst: run {} ({}): {}\n", s.worst[i].index, s.worst[i].end, s.worst[i].replay);
  os << fmt::format("report: {}\n", (fs::absolute(dir) / "report.html").string());
}

}  // namespace omniwbc::report
