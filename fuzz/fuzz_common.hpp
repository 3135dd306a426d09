#pragma once
// Shared by the libFuzzer targets of fuzz/ (docs/reliability.md, "Fuzzing").
//
// A reader's contract: it returns a valid value or throws omniwbc::Error. Any
// other exception (std::out_of_range, std::bad_alloc, a yaml-cpp exception)
// would reach the CLI as "internal error", so it is a finding: the target
// aborts (__builtin_trap) and libFuzzer reports the input. Crashes and UB are
// caught by ASan/UBSan (the targets are built with -fsanitize=fuzzer,address,undefined).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include <Eigen/Core>

#include "omniwbc/core/error.hpp"

namespace omniwbc::fuzz {

/// A broken contract: print why and trap, so libFuzzer saves the input.
[[noreturn]] inline void fail(const char* what, const char* detail = "") {
  std::fprintf(stderr, "omniwbc fuzz: contract broken: %s %s\n", what, detail);
  std::fflush(stderr);
  __builtin_trap();
}

inline void require(bool ok, const char* what, const char* detail = "") {
  if (!ok) fail(what, detail);
}

/// Runs `f`; omniwbc::Error is an accepted answer (a refused input), any other exception a finding.
template <class F>
bool onlyOmniwbcErrors(F&& f) {
  try {
    f();
    return true;
  } catch (const omniwbc::Error&) {
    return false;
  } catch (const std::exception& e) {
    fail("an exception other than omniwbc::Error escaped:", e.what());
  } catch (...) {
    fail("a non-std exception escaped");
  }
}

/// The source tree (seeds, the shipped robots a scenario names).
inline std::string sourceDir() { return OMNIWBC_SOURCE_DIR; }

/// A temporary file holding the input, for readers that take a path only; removed on destruction.
class TempFile {
 public:
  TempFile(const std::uint8_t* data, std::size_t size, const char* suffix) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    path_ = (dir / ("omniwbc_fuzz_" + std::to_string(::getpid()) + suffix)).string();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Reads the fuzzer's bytes as a stream of choices and numbers. Past the end
/// every read gives its nominal value, so the empty input is the nominal case
/// and the fuzzer mutates away from it. A number is, by its first byte: one of
/// the hostile values (NaN, +-inf, +-1e308, 1e155, the smallest denormal, 0),
/// 8 raw bytes, or the nominal value plus a small offset.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool empty() const { return p_ >= end_; }
  std::uint8_t byte(std::uint8_t nominal = 0) { return empty() ? nominal : *p_++; }
  /// A choice in [0, n).
  int choice(int n, int nominal = 0) { return empty() ? nominal : byte() % n; }

  double number(double nominal, double scale = 1.0) {
    if (empty()) return nominal;
    const std::uint8_t b = byte();
    constexpr double kInf = std::numeric_limits<double>::infinity();
    switch (b) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return kInf;
      case 2: return -kInf;
      case 3: return 1e308;
      case 4: return -1e308;
      case 5: return 1e155;
      case 6: return -1e155;
      case 7: return std::numeric_limits<double>::denorm_min();
      case 8: return 0.0;
      case 9: return -nominal;
      case 10: return nominal * 1e6;
      case 11: {
        double v = 0;
        std::uint8_t raw[8] = {};
        for (auto& r : raw) r = byte();
        std::memcpy(&v, raw, sizeof v);
        return v;
      }
      default: {
        // 12..255: nominal + offset in about [-2, 2] * scale, steps of scale/61.
        const int k = static_cast<int>(b) - 134;
        return nominal + scale * (k / 61.0);
      }
    }
  }

  template <class Vec>
  void perturb(Vec& v, double scale = 1.0) {
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = number(v[i], scale);
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

template <class Derived>
bool finite(const Eigen::DenseBase<Derived>& v) {
  return v.size() == 0 || v.allFinite();
}

}  // namespace omniwbc::fuzz
