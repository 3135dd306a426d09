#pragma once
// Shared helpers of the omniwbc command-line tool.
#include <stdexcept>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "omniwbc/core/status.hpp"
#include "omniwbc/model/model.hpp"

namespace omniwbc::cli {

/// Bad user input: the tool prints "omniwbc: <message>" and exits with status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A library call on the user's input: anything but Ok (a non-finite result,
/// a singular configuration) is a UsageError naming the call and the status.
inline void check(Status s, const char* call) {
  if (s != Status::Ok) throw UsageError(std::string(call) + " failed on this input: " + toString(s));
}

/// The largest magnitude of a number given on the command line (docs/cli.md): keeps
/// every product the commands form (C(q, qd) qd, M qdd) finite.
inline constexpr double kMaxOptionValue = 1e6;
/// Parses "v1 v2 ..." (spaces or commas) into exactly `expected` finite numbers within +-kMaxOptionValue.
Eigen::VectorXd parseVector(const std::string& text, Eigen::Index expected, const std::string& option);

/// Loads --robot (YAML or URDF), or the embedded default when empty.
Model loadRobotOption(const std::string& path);

/// Frame index by name (the tool frame when empty); UsageError listing the names otherwise.
int frameOption(const Model& model, const std::string& name);

nlohmann::json toJson(const Eigen::MatrixXd& m);  ///< array of rows
nlohmann::json toJsonVector(const Eigen::VectorXd& v);

}  // namespace omniwbc::cli
