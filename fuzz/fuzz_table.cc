// libFuzzer target for the table reader (include/quadlab/io/table.h).
//
// Input: byte 0 selects the options (skip_bad_lines, forced delimiter, a small max_line_bytes),
// byte 1 the size of the pieces the text is streamed in; the rest is the file. Checks beyond
// "no crash, no sanitizer report, only InputError":
//  * streaming the text in small pieces gives exactly the same table (or the same message) as
//    reading it in one piece (buffer refills, lines across piece boundaries);
//  * a loaded table is non-empty, all finite, with increasing line numbers and one name per
//    column when there is a header;
//  * the time helpers (require_increasing_time, detect_gaps, resample_uniform) and column lookup
//    throw nothing but InputError.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <string_view>

#include "quadlab/core/error.h"
#include "quadlab/io/table.h"

using quadlab::InputError;
namespace io = quadlab::io;

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_table: invariant violated: %s\n", what);
    std::abort();
  }
}

struct Outcome {
  bool ok = false;
  std::string error;
  io::Table table;
};

Outcome load(std::string_view text, const io::TableReadOptions& opt, std::size_t chunk) {
  Outcome o;
  try {
    io::TableStream s = io::TableStream::from_text(text, "fuzz.csv", opt, chunk);
    std::vector<double> values;
    while (s.next()) {
      const auto r = s.row();
      check(r.size() == s.columns(), "row width");
      values.insert(values.end(), r.begin(), r.end());
      o.table.line_of_row.push_back(s.line());
    }
    o.table.names = s.names();
    o.table.source = s.source();
    o.table.warnings = s.warnings();
    o.table.skipped_lines = s.skipped_lines();
    const auto rows = static_cast<Eigen::Index>(o.table.line_of_row.size());
    const auto cols = static_cast<Eigen::Index>(s.columns());
    o.table.data.resize(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j)
        o.table.data(i, j) = values[static_cast<std::size_t>(i * cols + j)];
    o.ok = true;
  } catch (const InputError& e) {
    o.error = e.what();
    check(!o.error.empty(), "empty message");
  }
  return o;
}

bool same_bits(const quadlab::Matrix& a, const quadlab::Matrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (a.data()[i] != b.data()[i]) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::uint8_t mode = data[0];
  const std::size_t chunk = 1 + data[1] % 97;
  const std::string_view text(reinterpret_cast<const char*>(data + 2), size - 2);

  io::TableReadOptions opt;
  opt.skip_bad_lines = (mode & 1) != 0;
  static constexpr char kDelims[] = {0, 0, 0, ',', '\t', ';', ' ', 0};
  opt.delimiter = kDelims[(mode >> 1) & 7];
  if (mode & 16) opt.max_line_bytes = 1 + (mode >> 5) * 9;

  const Outcome whole = load(text, opt, std::size_t{1} << 20);
  const Outcome pieces = load(text, opt, chunk);
  check(whole.ok == pieces.ok, "piecewise streaming changes success");
  check(whole.error == pieces.error, "piecewise streaming changes the message");
  if (!whole.ok) return 0;
  check(same_bits(whole.table.data, pieces.table.data), "piecewise streaming changes the data");
  check(whole.table.line_of_row == pieces.table.line_of_row, "piecewise streaming changes lines");
  check(whole.table.names == pieces.table.names, "piecewise streaming changes names");
  check(whole.table.warnings == pieces.table.warnings, "piecewise streaming changes warnings");

  // parse_table_text must agree with the stream.
  const io::Table t = io::parse_table_text(text, "fuzz.csv", opt);
  check(same_bits(t.data, whole.table.data), "parse_table_text differs from the stream");

  check(t.rows() > 0 && t.cols() > 0, "empty table loaded");
  check(t.data.allFinite(), "non-finite value loaded");
  check(static_cast<Eigen::Index>(t.line_of_row.size()) == t.rows(), "line_of_row size");
  for (std::size_t i = 1; i < t.line_of_row.size(); ++i)
    check(t.line_of_row[i] > t.line_of_row[i - 1], "line numbers not increasing");
  check(t.names.empty() || static_cast<Eigen::Index>(t.names.size()) == t.cols(), "names width");
  check((t.skipped_lines > 0) == !t.warnings.empty(), "warning iff skipped");
  check(opt.skip_bad_lines || t.skipped_lines == 0, "skipped without skip_bad_lines");

  try {
    check(t.column_index("1") == 0 || (!t.names.empty() && t.names[0] != "1"), "column 1");
    if (!t.names.empty()) (void)t.column(t.names.back());
  } catch (const InputError&) {
    // ambiguous names
  }
  try {
    (void)t.column_index("no such column");
  } catch (const InputError&) {
  }
  try {
    io::require_increasing_time(t, 0);
    if (t.rows() >= 2) {
      const io::GapReport g = io::detect_gaps(t, 0);
      check(g.median_interval_s > 0.0, "median interval");
      check(g.gaps.empty() == g.warnings.empty(), "gap warning iff gaps");
      const double span = t.data(t.rows() - 1, 0) - t.data(0, 0);
      if (std::isfinite(span) && span / g.median_interval_s < 5000.0) {
        const io::Table r = io::resample_uniform(t, 0);
        check(r.rows() >= 1 && r.data.allFinite(), "resampled table");
        check(r.data(0, 0) == t.data(0, 0), "grid starts at t0");
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}
