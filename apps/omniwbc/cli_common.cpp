#include "cli_common.hpp"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/io/robot_loader.hpp"

namespace omniwbc::cli {

Eigen::VectorXd parseVector(const std::string& text, Eigen::Index expected, const std::string& option) {
  std::string t = text;
  for (char& c : t)
    if (c == ',' || c == ';' || c == '[' || c == ']') c = ' ';
  std::istringstream in(t);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(token, &used);
    } catch (...) {
      used = 0;
    }
    if (used != token.size()) throw UsageError(fmt::format("{}: '{}' is not a number", option, token));
    if (!std::isfinite(v)) throw UsageError(fmt::format("{}: value {} is {} (must be finite)", option,
                                                        values.size() + 1, token));
    if (std::abs(v) > kMaxOptionValue)
      throw UsageError(fmt::format("{}: value {} is {} (must be within +-1e6)", option, values.size() + 1, token));
    values.push_back(v);
  }
  if (static_cast<Eigen::Index>(values.size()) != expected)
    throw UsageError(fmt::format("{}: expected {} values, got {}", option, expected, values.size()));
  return Eigen::Map<Eigen::VectorXd>(values.data(), expected);
}

Model loadRobotOption(const std::string& path) {
  try {
    return path.empty() ? loadDefaultRobot() : loadRobot(path);
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

int frameOption(const Model& model, const std::string& name) {
  if (name.empty()) return model.tool_frame;
  const int id = model.frameId(name);
  if (id < 0) throw UsageError(fmt::format("--frame: unknown frame '{}' (known: {})", name, model.frameNames()));
  return id;
}

nlohmann::json toJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json toJsonVector(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace omniwbc::cli
