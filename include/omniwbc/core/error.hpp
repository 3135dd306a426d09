#pragma once
// Errors of the set-up path (loading files, building models). The control
// path never throws; it returns omniwbc::Status instead.
#include <stdexcept>
#include <string>

namespace omniwbc {

/// An error naming where (file, field path, link) and what went wrong.
class Error : public std::runtime_error {
 public:
  Error(std::string where, std::string problem)
      : std::runtime_error(where.empty() ? problem : where + ": " + problem),
        where_(std::move(where)), problem_(std::move(problem)) {}
  const std::string& where() const noexcept { return where_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string where_;
  std::string problem_;
};

}  // namespace omniwbc
