// Motion logs for inertial identification (docs/identification.md): CSV with
// a header row naming the columns.
#include "omniwbc/io/motion_log.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "omniwbc/core/error.hpp"
#include "omniwbc/core/text.hpp"
#include "omniwbc/kinematics/mecanum.hpp"

namespace omniwbc {

std::vector<MotionSample> loadMotionLog(const Model& model, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "cannot open motion log");
  std::string line;
  if (!std::getline(in, line)) throw Error(path, "empty log");
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string h;
    while (std::getline(ss, h, ',')) header.push_back(h.substr(std::min(h.find_first_not_of(' '), h.size())));
  }
  auto column = [&](const std::string& name) -> int {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int n = model.nv, nw = static_cast<int>(model.wheels.size());
  std::vector<int> cq, cqd, cqdd, ctau, cw;
  for (int j = 0; j < n; ++j) {
    for (auto [vec, prefix] : {std::pair{&cq, "q"}, {&cqd, "qd"}, {&cqdd, "qdd"}}) {
      const int c = column(prefix + std::to_string(j));
      if (c < 0) throw Error(path + ": header", cat("column '", prefix, j, "' is missing"));
      vec->push_back(c);
    }
    ctau.push_back(column("tau" + std::to_string(j)));
  }
  for (int w = 0; w < nw; ++w) cw.push_back(column("w" + std::to_string(w)));
  const bool wheels = nw > 0 && std::all_of(cw.begin(), cw.end(), [](int c) { return c >= 0; });
  for (int j = 0; j < n; ++j)
    if (ctau[j] < 0 && !(wheels && j < 3))
      throw Error(path + ": header", cat("column 'tau", j, "' is missing"));
  std::vector<MotionSample> log;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(cell, &used));
      } catch (...) {
        throw Error(cat(path, ":", lineno), "'" + cell + "' is not a number");
      }
    }
    if (v.size() != header.size()) throw Error(cat(path, ":", lineno), "wrong number of values");
    MotionSample s{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int j = 0; j < n; ++j) {
      s.q[j] = v[cq[j]];
      s.qd[j] = v[cqd[j]];
      s.qdd[j] = v[cqdd[j]];
      s.tau[j] = ctau[j] >= 0 ? v[ctau[j]] : 0.0;
    }
    if (wheels && ctau[0] < 0) {
      // Virtual work: tau_v = H(phi)^T tau_w with H(phi) = H(0) R(phi)^T (eq. 2.27).
      Eigen::VectorXd tw(nw);
      for (int w = 0; w < nw; ++w) tw[w] = v[cw[w]];
      Eigen::MatrixXd H(nw, 3);
      if (wheelMatrixAt(model, s.q[2], H) != Status::Ok) throw Error(cat(path, ":", lineno), "the robot has no wheel matrix");
      s.tau.head<3>() = H.transpose() * tw;
    }
    if (!s.q.allFinite() || !s.qd.allFinite() || !s.qdd.allFinite() || !s.tau.allFinite())
      throw Error(cat(path, ":", lineno), "non-finite value");
    log.push_back(s);
  }
  return log;
}

}  // namespace omniwbc
