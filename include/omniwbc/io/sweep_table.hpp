#pragma once
// runs.csv of a sweep (docs/sweeps.md): one row per run, sorted by index;
// numbers written with 17 significant digits so a row is the same wherever
// it was computed, and shards merge byte for byte into the one-machine file.
#include <map>
#include <string>
#include <vector>

#include "omniwbc/sim/sweep.hpp"

namespace omniwbc {

/// index,seed,<parameter columns>,end,success,<metric columns>,message
std::string sweepHeader(const SweepSpec& spec);
/// One row (no line break); NaN is written as an empty field.
std::string sweepRow(const SweepOutcome& outcome);

/// A runs.csv as read back: its header and each row by run index (the row's text).
struct SweepTable {
  std::string header;
  std::map<long, std::string> rows;
};

/// Reads a runs.csv; throws omniwbc::Error naming the file and line on a
/// malformed row, and on a run index given twice (the line of each). With
/// `unfinished` given, a last row cut short (no line break at its end, an
/// open quote or too few fields: a run killed while writing) is dropped and
/// described there instead (--resume runs it again).
SweepTable readSweepTable(const std::string& path, std::string* unfinished = nullptr);
/// The table's text: the header, then the rows by index.
std::string sweepTableText(const SweepTable& table);

/// One named column of a table as numbers (NaN for empty fields, 1/0 for
/// success), in index order; throws omniwbc::Error for an unknown column.
std::vector<double> sweepColumn(const SweepTable& table, const std::string& column);
/// A text column (end, message), in index order.
std::vector<std::string> sweepTextColumn(const SweepTable& table, const std::string& column);
/// The fields of a CSV line (quotes undone).
std::vector<std::string> csvFields(const std::string& line);

}  // namespace omniwbc
