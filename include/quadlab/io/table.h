/// \file
/// Numeric tables from delimited text files: thrust-stand data, experiment logs, serial captures.
///
/// Accepted: a header line or none; comma, tab, semicolon or whitespace separators (detected from
/// the first data lines); CRLF line ends; a UTF-8 byte-order mark; comment lines starting with '#'
/// or '%'; blank lines. Columns are named by header name or by 1-based number ("3").
///
/// Layout detection (when TableReadOptions::delimiter is 0) looks at the first 32 non-blank,
/// non-comment lines ("lookahead"):
///  * Delimiter: for each candidate (tab, ';', ',', runs of blanks, in this order of preference)
///    the field count of every lookahead line is computed; the candidate under which the most
///    all-numeric lines share one field count of at least 2 wins. No winner: one column.
///  * Column count: the most frequent field count among the all-numeric lookahead lines, so a
///    capture whose first line was cut at the start still gets the right width.
///  * Header: the first lookahead line that has a non-numeric field, is printable UTF-8 and has
///    that column count, if no numeric line comes before it. A non-numeric line of another width
///    before the data (a boot message of the firmware, garbage after a reset) is a bad line.
/// The 1-DOF rig's firmware log (SPEC.md: time s, r, PWM_4, PWM_2, gyro rate, angle;
/// tab-separated, no header, CRLF from Serial.println) loads as is.
///
/// Numbers are parsed with std::from_chars (a leading '+' and surrounding blanks or double quotes
/// are accepted); decimal commas, thousands separators and quoted fields containing the delimiter
/// are not. Every cell must be a finite double: NaN, Inf and values
/// beyond ±1.8e308 are rejected (values that underflow become 0 or subnormal, as strtod).
///
/// Bad data lines (a non-numeric or non-finite cell, a wrong number of fields, a line longer than
/// TableReadOptions::max_line_bytes) are an InputError "FILE:LINE: ..." unless skip_bad_lines, in
/// which case they are skipped, counted, and summarised in one warning naming the first one.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "quadlab/core/types.h"

namespace quadlab::io {

/// How read_table, parse_table_text and TableStream read a file (see the file comment for the
/// layout detection).
struct TableReadOptions {
  /// 0: detect from the data. Otherwise the delimiter character: comma, tab (\\t), semicolon, or
  /// space (which stands for any run of blanks).
  char delimiter = 0;
  /// Lines that do not parse as numbers (after the header) are skipped and counted with a warning
  /// (serial captures: garbage after a board reset, a line cut mid-way). When false they are an
  /// InputError naming file:line.
  bool skip_bad_lines = false;
  /// A line longer than this many bytes (without its line end) is a bad line; it is never held
  /// in memory whole, which keeps the streaming reader in constant memory on binary garbage.
  std::size_t max_line_bytes = std::size_t{1} << 20;
};

/// A whole numeric table in memory: the data with the file line of every row, for messages.
struct Table {
  std::string source;              ///< file name, used in every message
  std::vector<std::string> names;  ///< header names; empty when the file has no header
  Matrix data;                     ///< rows × columns, every entry finite
  std::vector<std::size_t> line_of_row;  ///< 1-based file line of each data row
  std::vector<std::string> warnings;     ///< e.g. "skipped 3 malformed lines (first at line 17)"
  std::size_t skipped_lines = 0;         ///< bad lines skipped (only with skip_bad_lines)

  Eigen::Index rows() const { return data.rows(); }  ///< number of data rows
  Eigen::Index cols() const { return data.cols(); }  ///< number of columns
  /// Index of a column given by header name or 1-based number; throws InputError
  /// "FILE: no column 'x' (columns: a, b, c)". A header name takes precedence over a number;
  /// a name that appears twice in the header is an InputError (ambiguous).
  Eigen::Index column_index(const std::string& spec) const;
  /// A column given by name or 1-based number.
  Vector column(const std::string& spec) const;
  /// "column 'angle'" with a header, "column 3" without (for messages); `index` 0-based.
  std::string column_label(Eigen::Index index) const;
};

/// Reads a whole numeric table. Throws InputError "FILE:LINE: ..." on a non-numeric cell (unless
/// skipped), a row with the wrong number of fields, NaN/Inf, or an empty file, a file with only
/// comments, a header without data rows, or no valid row at all. `path` "-" reads standard input.
Table read_table(const std::string& path, const TableReadOptions& options = {});

/// Same as read_table on the bytes `text`; `name` is used in messages in place of a file name.
Table parse_table_text(std::string_view text, const std::string& name,
                       const TableReadOptions& options = {});

/// Checks that `t` (a time column named `what`) is strictly increasing; throws InputError naming
/// the file line where time goes backwards or repeats (and the line of the sample before it).
/// Throws InputError if `time_column` is not a column of the table.
void require_increasing_time(const Table& table, Eigen::Index time_column);

// ---- dropped samples -----------------------------------------------------------------------

/// Options of detect_gaps.
struct GapOptions {
  /// An interval longer than ratio × the median interval is a gap (> 1, finite).
  double ratio = 1.5;
};

/// One interval of the time column that is longer than GapOptions::ratio × the median interval.
struct TimeGap {
  Eigen::Index row = 0;         ///< 0-based row just after the gap
  std::size_t line_before = 0;  ///< file line of the last sample before the gap
  std::size_t line_after = 0;   ///< file line of the first sample after it
  double t_before_s = 0.0;      ///< time of the last sample before the gap [s]
  double t_after_s = 0.0;       ///< time of the first sample after the gap [s]
  double interval_s = 0.0;      ///< t_after_s − t_before_s
  std::size_t missing = 0;      ///< estimated dropped samples: round(interval/median) − 1, ≥ 1
};

/// Result of detect_gaps.
struct GapReport {
  double median_interval_s = 0.0;     ///< median of the sampling intervals of the time column [s]
  std::vector<TimeGap> gaps;          ///< every gap, in file order (empty: no dropped samples)
  std::size_t missing_samples = 0;    ///< sum of TimeGap::missing
  std::vector<std::string> warnings;  ///< one summary line when there are gaps, else empty
};

/// Finds dropped samples in a time column: intervals longer than options.ratio × the median
/// interval. Requires strictly increasing time (require_increasing_time) and at least 2 rows;
/// throws InputError otherwise or on a bad ratio. Does not modify the data.
GapReport detect_gaps(const Table& table, Eigen::Index time_column, const GapOptions& options = {});

/// Options of resample_uniform.
struct ResampleOptions {
  /// Grid spacing [s]; 0 uses the median sampling interval of the time column.
  double dt_s = 0.0;
};

/// Returns the table resampled onto the uniform grid t0, t0 + dt, …, ≤ t_end of its time column,
/// every other column linearly interpolated between the two neighbouring samples. Only done when
/// a caller asks for it: read_table never resamples. line_of_row of a grid row is the line of the
/// sample at or before it. Requires strictly increasing time and ≥ 2 rows; throws InputError on a
/// non-positive or non-finite dt, or a grid of more than 1e8 cells.
Table resample_uniform(const Table& table, Eigen::Index time_column,
                       const ResampleOptions& options = {});

// ---- streaming ------------------------------------------------------------------------------

/// Row-by-row reader for captures too large to hold in memory (constant memory: a read buffer of
/// about 1 MiB plus the longest line up to max_line_bytes). Same parsing, detection, messages and
/// errors as read_table, which is built on it.
///
///     TableStream s("capture.tsv", {.skip_bad_lines = true});
///     while (s.next()) use(s.row(), s.line());
class TableStream {
 public:
  /// Opens `path` ("-": standard input) and detects the layout; throws InputError when the file
  /// cannot be read, is UTF-16 or has bare-CR line ends, is empty or has only comments. Bad
  /// lines are reported by next().
  explicit TableStream(const std::string& path, const TableReadOptions& options = {});
  /// Streams the bytes `text` (kept by reference: it must outlive the stream), read in pieces of
  /// `chunk_bytes` (tests and fuzzers use small pieces to exercise the buffer refills).
  static TableStream from_text(std::string_view text, const std::string& name,
                               const TableReadOptions& options = {},
                               std::size_t chunk_bytes = std::size_t{1} << 20);
  /// Takes over the open file and position of the other stream, which must not be used after.
  TableStream(TableStream&&) noexcept;
  /// Closes this stream's file and takes over the other's, which must not be used after.
  TableStream& operator=(TableStream&&) noexcept;
  ~TableStream();

  const std::string& source() const;  ///< the file name (or `name` of from_text), used in messages
  const std::vector<std::string>& names() const;  ///< header names; empty without a header
  std::size_t columns() const;  ///< number of columns of every data row (detected or from the header)
  char delimiter() const;  ///< comma, tab (\\t), semicolon, or space (any run of blanks)

  /// Advances to the next data row; false at the end of the file. Throws InputError on a bad line
  /// (unless skip_bad_lines), and at the end if the file had no valid data row.
  bool next();
  /// The current row (columns() finite values) after next() returned true; valid until the
  /// next call of next().
  std::span<const double> row() const;
  std::size_t line() const;  ///< 1-based file line of the current row
  std::size_t rows_read() const;      ///< data rows returned by next() so far
  std::size_t skipped_lines() const;  ///< bad lines skipped so far (only with skip_bad_lines)
  /// After the end: a summary of skipped lines (empty if none).
  std::vector<std::string> warnings() const;

 private:
  struct Impl;
  explicit TableStream(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// What for_each_row saw, at the end of the file (the TableStream accessors of the same names).
struct StreamSummary {
  std::vector<std::string> names;     ///< header names; empty without a header
  std::size_t columns = 0;            ///< number of columns of every row
  std::size_t rows = 0;               ///< data rows passed to the callback
  std::size_t skipped_lines = 0;      ///< bad lines skipped (only with skip_bad_lines)
  std::vector<std::string> warnings;  ///< summary of skipped lines (empty if none)
};

/// Calls `row(values, line)` for every data row of `path` in file order, in constant memory.
/// Exceptions thrown by `row` propagate. Throws like TableStream.
StreamSummary for_each_row(const std::string& path, const TableReadOptions& options,
                           const std::function<void(std::span<const double> values,
                                                    std::size_t line)>& row);

}  // namespace quadlab::io
