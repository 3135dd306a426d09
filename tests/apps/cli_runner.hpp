#pragma once
// Runs the omniwbc tool like a user, capturing stdout, stderr and the exit status.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

namespace omniwbc {

struct CliResult {
  int status;
  std::string out, err;
};

/// An empty folder under the test temp dir, unique to this process.
inline std::string freshDir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::path(::testing::TempDir()) / ("omniwbc_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  return d.string();
}

inline CliResult run(const std::string& args) {
  static int calls = 0;
  const std::string err_file =
      ::testing::TempDir() + "omniwbc_cli_stderr_" + std::to_string(getpid()) + "_" + std::to_string(++calls);
  const std::string cmd = std::string(OMNIWBC_CLI) + " " + args + " 2>" + err_file;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int rc = pclose(p);
  std::ifstream e(err_file);
  std::string err((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  std::remove(err_file.c_str());
  return {WEXITSTATUS(rc), out, err};
}

}  // namespace omniwbc
