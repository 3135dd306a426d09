#pragma once
// The CSV log of a simulated run, written as the run goes (docs/simulator.md
// "Long runs"): a header of the log's column names, then one row every
// 1 / rate_hz simulated seconds and the run's last row, into `path.tmp`,
// renamed to `path` when closed. Memory does not grow with the run.
#include <cstdio>
#include <string>
#include <vector>

#include "omniwbc/sim/sim_log.hpp"

namespace omniwbc::report {

/// Which rows a log at rate_hz keeps: those at or past the next multiple of
/// the period (a whole number of plant steps, at least one).
class CsvRowPicker {
 public:
  CsvRowPicker(double rate_hz, double dt);
  bool keep(double t);

 private:
  double period_, half_dt_, next_ = 0;
};

class CsvLogStream {
 public:
  /// Creates path + ".tmp" and writes the header; throws WriteError.
  CsvLogStream(std::string path, const SimLog& layout, double rate_hz, double dt);
  /// Removes the temporary file unless close() renamed it.
  ~CsvLogStream();
  CsvLogStream(const CsvLogStream&) = delete;
  CsvLogStream& operator=(const CsvLogStream&) = delete;

  /// The next row (layout.width values): written if the picker keeps it;
  /// throws WriteError when the disk refuses it.
  void add(const double* row);
  /// Writes the last row given to add() if it was not kept, flushes, closes
  /// and renames the file to its final name; throws WriteError.
  void close();
  long rowsWritten() const { return written_; }

 private:
  void write(const double* row);
  [[noreturn]] void fail(const std::string& what);

  std::string path_, tmp_;
  int width_, t_col_;
  CsvRowPicker picker_;
  std::FILE* file_ = nullptr;
  std::vector<double> last_;
  bool last_written_ = true;
  long written_ = 0;
  std::string line_;
};

/// The CSV text of the rows an in-memory log holds, at rate_hz (as CsvLogStream picks them).
std::string csvText(const SimLog& log, double rate_hz, double dt);

}  // namespace omniwbc::report
