// Numeric tables from delimited text files: thrust-stand data, experiment logs, serial captures.
//
// Accepted: a header line or none; comma, tab, semicolon or whitespace separators (detected from
// the first data lines); CRLF line ends; a UTF-8 byte-order mark; comment lines starting with '#'
// or '%'. Columns are named by header name or by 1-based number ("3").
#pragma once

#include <string>
#include <vector>

#include "quadlab/core/types.h"

namespace quadlab::io {

struct TableReadOptions {
  /// 0: detect from the data. Otherwise one of ',', '\t', ';', ' ' (any run of blanks).
  char delimiter = 0;
  /// Lines that do not parse as numbers (after the header) are skipped and counted with a warning
  /// (serial captures: garbage after a board reset, a line cut mid-way). When false they are an
  /// InputError naming file:line.
  bool skip_bad_lines = false;
};

struct Table {
  std::string source;              ///< file name, used in every message
  std::vector<std::string> names;  ///< header names; empty when the file has no header
  Matrix data;                     ///< rows × columns, every entry finite
  std::vector<std::size_t> line_of_row;  ///< 1-based file line of each data row
  std::vector<std::string> warnings;     ///< e.g. "skipped 3 malformed lines (first at line 17)"

  Eigen::Index rows() const { return data.rows(); }
  Eigen::Index cols() const { return data.cols(); }
  /// Index of a column given by header name or 1-based number; throws InputError
  /// "FILE: no column 'x' (columns: a, b, c)".
  Eigen::Index column_index(const std::string& spec) const;
  /// A column given by name or 1-based number.
  Vector column(const std::string& spec) const;
};

/// Reads a whole numeric table. Throws InputError "FILE:LINE: ..." on a non-numeric cell (unless
/// skipped), a row with the wrong number of fields, NaN/Inf, or an empty file.
Table read_table(const std::string& path, const TableReadOptions& options = {});

/// Checks that `t` (a time column named `what`) is strictly increasing; throws InputError naming
/// the file line where time goes backwards or repeats.
void require_increasing_time(const Table& table, Eigen::Index time_column);

}  // namespace quadlab::io
