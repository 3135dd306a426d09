#include "omniwbc/io/csv_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>

#include <unistd.h>

#include <fmt/format.h>

#include "omniwbc/io/run_files.hpp"

namespace omniwbc::report {
namespace {

void appendRow(std::string& line, const double* row, int width) {
  line.clear();
  for (int c = 0; c < width; ++c) {
    if (c) line += ',';
    fmt::format_to(std::back_inserter(line), "{:.9g}", row[c]);
  }
  line += '\n';
}

std::string header(const SimLog& layout) {
  std::string h;
  for (std::size_t i = 0; i < layout.names.size(); ++i) h += (i ? "," : "") + layout.names[i];
  return h + '\n';
}

}  // namespace

CsvRowPicker::CsvRowPicker(double rate_hz, double dt)
    : period_(static_cast<double>(std::max(1L, std::lround(1.0 / (rate_hz * dt)))) * dt), half_dt_(0.5 * dt) {}

bool CsvRowPicker::keep(double t) {
  if (t + half_dt_ < next_) return false;
  next_ = (std::floor((t + half_dt_) / period_) + 1.0) * period_;
  return true;
}

CsvLogStream::CsvLogStream(std::string path, const SimLog& layout, double rate_hz, double dt)
    : path_(std::move(path)), tmp_(path_ + ".tmp"), width_(layout.width), t_col_(layout.t.at), picker_(rate_hz, dt),
      last_(static_cast<std::size_t>(layout.width), 0.0) {
  file_ = std::fopen(tmp_.c_str(), "we");
  if (!file_) throw WriteError(path_, std::string("cannot create ") + tmp_ + ": " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
  const std::string h = header(layout);
  if (std::fwrite(h.data(), 1, h.size(), file_) != h.size()) fail("write failed");
}

CsvLogStream::~CsvLogStream() {
  if (!file_) return;
  std::fclose(file_);
  ::unlink(tmp_.c_str());
}

void CsvLogStream::fail(const std::string& what) {
  const int e = errno;
  std::fclose(file_);
  file_ = nullptr;
  ::unlink(tmp_.c_str());
  throw WriteError(path_, what + ": " + std::strerror(e));
}

void CsvLogStream::write(const double* row) {
  appendRow(line_, row, width_);
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size()) fail("write failed");
  ++written_;
}

void CsvLogStream::add(const double* row) {
  if (!file_) return;
  last_written_ = picker_.keep(row[t_col_]);
  if (last_written_) write(row);
  else std::memcpy(last_.data(), row, sizeof(double) * static_cast<std::size_t>(width_));
}

void CsvLogStream::close() {
  if (!file_) return;
  if (!last_written_) write(last_.data());
  if (std::fflush(file_) != 0) fail("write failed");
  if (std::fclose(file_) != 0) {  // a full disk may be reported only here
    file_ = nullptr;
    const int e = errno;
    ::unlink(tmp_.c_str());
    throw WriteError(path_, std::string("write failed: ") + std::strerror(e));
  }
  file_ = nullptr;
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp_.c_str());
    throw WriteError(path_, std::string("cannot rename ") + tmp_ + " to it: " + std::strerror(e));
  }
}

std::string csvText(const SimLog& log, double rate_hz, double dt) {
  std::string out = header(log), line;
  CsvRowPicker picker(rate_hz, dt);
  const int n = log.rows();
  for (int r = 0; r < n; ++r) {
    const double* row = &log.values[static_cast<std::size_t>(r) * log.width];
    if (!picker.keep(row[log.t.at]) && r != n - 1) continue;
    appendRow(line, row, log.width);
    out += line;
  }
  return out;
}

}  // namespace omniwbc::report
