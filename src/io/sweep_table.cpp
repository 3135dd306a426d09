// runs.csv of a sweep (docs/sweeps.md).
#include "omniwbc/io/sweep_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"

namespace omniwbc {
namespace {

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : (std::isnan(v) ? "" : (v > 0 ? "inf" : "-inf")); }

std::string quoted(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

}  // namespace

std::string sweepHeader(const SweepSpec& spec) {
  std::string h = "index,seed";
  for (const std::string& c : spec.columns()) h += "," + quoted(c);
  h += ",end,success";
  for (const std::string& m : sweepMetricNames()) h += "," + m;
  return h + ",message";
}

std::string sweepRow(const SweepOutcome& o) {
  std::string r = fmt::format("{},{}", o.run.index, o.run.seed);
  for (const double v : o.run.values) r += "," + number(v);
  r += "," + o.end + "," + (o.success ? "1" : "0");
  for (const double v : o.metrics) r += "," + number(v);
  return r + "," + quoted(o.message);
}

std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> f(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        f.back() += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        f.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

SweepTable readSweepTable(const std::string& path, std::string* unfinished) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the sweep's runs.csv");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string all = buffer.str();
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at < all.size()) {
    const std::size_t nl = all.find('\n', at);
    lines.push_back(all.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
    at = nl == std::string::npos ? all.size() : nl + 1;
  }
  const bool cut = !all.empty() && all.back() != '\n';  // the last line has no end
  SweepTable t;
  if (lines.empty() || lines[0].rfind("index,seed", 0) != 0)
    throw Error(path, "line 1: not a sweep's runs.csv (the header must start with index,seed)");
  t.header = lines[0];
  const std::size_t width = csvFields(t.header).size();
  std::map<long, int> line_of;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const int n = static_cast<int>(k) + 1;
    const std::string& line = lines[k];
    if (line.empty()) continue;
    const std::vector<std::string> f = csvFields(line);
    const bool open_quote = std::count(line.begin(), line.end(), '"') % 2 != 0;
    const bool last = k + 1 == lines.size();
    if (unfinished && last && (cut || open_quote || f.size() != width)) {
      *unfinished = fmt::format("line {} was cut short (a run stopped while writing it): dropped, its run runs again", n);
      break;
    }
    if (f.size() != width || open_quote)
      throw Error(path, fmt::format("line {}: {} fields, the header has {} (a truncated row?)", n, f.size(), width));
    long index = -1;
    try {
      std::size_t used = 0;
      index = std::stol(f[0], &used);
      if (used != f[0].size() || index < 0) index = -1;
    } catch (const std::exception&) {
    }
    if (index < 0) throw Error(path, fmt::format("line {}: '{}' is not a run index", n, f[0]));
    if (line_of.count(index))
      throw Error(path, fmt::format("line {}: run {} is already on line {}", n, index, line_of[index]));
    line_of[index] = n;
    t.rows[index] = line;
  }
  return t;
}

std::string sweepTableText(const SweepTable& t) {
  std::string out = t.header + "\n";
  for (const auto& [i, row] : t.rows) out += row + "\n";
  return out;
}

namespace {
std::size_t columnIndex(const SweepTable& t, const std::string& column) {
  const std::vector<std::string> h = csvFields(t.header);
  for (std::size_t i = 0; i < h.size(); ++i)
    if (h[i] == column) return i;
  throw Error("runs.csv", "no column '" + column + "'");
}
}  // namespace

std::vector<double> sweepColumn(const SweepTable& t, const std::string& column) {
  const std::size_t c = columnIndex(t, column);
  std::vector<double> out;
  for (const auto& [i, row] : t.rows) {
    const std::string f = csvFields(row)[c];
    double v = std::numeric_limits<double>::quiet_NaN();
    if (!f.empty()) {
      try {
        v = std::stod(f);
      } catch (const std::exception&) {
      }
    }
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> sweepTextColumn(const SweepTable& t, const std::string& column) {
  const std::size_t c = columnIndex(t, column);
  std::vector<std::string> out;
  for (const auto& [i, row] : t.rows) out.push_back(csvFields(row)[c]);
  return out;
}

}  // namespace omniwbc
