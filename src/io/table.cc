#include "quadlab/io/table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <iostream>
#include <limits>
#include <system_error>
#include <utility>

#include "quadlab/core/error.h"

namespace quadlab::io {
namespace {

constexpr std::size_t kLookaheadLines = 32;
constexpr std::size_t kLookaheadBytes = std::size_t{4} << 20;
constexpr std::size_t kCellShown = 40;  // bytes of a bad cell quoted in a message

// ---- bytes in ---------------------------------------------------------------------------------

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Up to n bytes into dst; 0 at the end. Throws InputError on a read error.
  virtual std::size_t read(char* dst, std::size_t n) = 0;
};

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path) : name_(path) {
    if (path == "-") {
      f_ = stdin;
      owned_ = false;
      name_ = "<stdin>";
    } else {
      f_ = std::fopen(path.c_str(), "rb");
      if (f_ == nullptr) {
        throw InputError(
            fmt::format("{}: cannot open file for reading: {}", path, std::strerror(errno)));
      }
    }
  }
  ~FileSource() override {
    if (owned_ && f_ != nullptr) std::fclose(f_);
  }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;

  std::size_t read(char* dst, std::size_t n) override {
    const std::size_t got = std::fread(dst, 1, n, f_);
    if (got < n && std::ferror(f_)) {
      throw InputError(fmt::format("{}: cannot read file: {}", name_, std::strerror(errno)));
    }
    return got;
  }

 private:
  std::FILE* f_ = nullptr;
  bool owned_ = true;
  std::string name_;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(std::string_view text, std::size_t chunk)
      : text_(text), chunk_(std::max<std::size_t>(chunk, 1)) {}
  std::size_t read(char* dst, std::size_t n) override {
    const std::size_t k = std::min({n, chunk_, text_.size() - pos_});
    if (k > 0) std::memcpy(dst, text_.data() + pos_, k);
    pos_ += k;
    return k;
  }

 private:
  std::string_view text_;
  std::size_t chunk_;
  std::size_t pos_ = 0;
};

// ---- lines ------------------------------------------------------------------------------------

struct RawLine {
  std::string_view text;     // without '\n' and a trailing '\r'; a prefix only if overlong
  std::size_t number = 0;    // 1-based
  bool overlong = false;     // longer than max_line_bytes (text holds its first bytes)
  bool unterminated = false; // the last line of the file, without a line end
};

// Splits a byte source into lines in a bounded buffer.
class LineReader {
 public:
  /// `size_hint`: the total size when known (small in-memory texts get a small buffer); the
  /// buffer grows by doubling while a line does not fit, to at most about 2 × max_line_bytes.
  LineReader(std::unique_ptr<ByteSource> src, std::size_t max_line_bytes,
             std::size_t size_hint = kChunk)
      : src_(std::move(src)), max_line_(std::max<std::size_t>(max_line_bytes, 1)) {
    buf_.resize(std::clamp<std::size_t>(size_hint + 1, 64, kChunk));
  }

  /// The first bytes of the file (for BOM / UTF-16 checks) without consuming them.
  std::string_view peek(std::size_t n) {
    while (end_ - begin_ < n && !eof_) refill();
    return {buf_.data() + begin_, std::min(n, end_ - begin_)};
  }
  void skip(std::size_t n) { begin_ += std::min(n, end_ - begin_); scan_ = begin_; }

  bool next(RawLine& out) {
    for (;;) {
      const char* base = buf_.data();
      if (const void* nl = std::memchr(base + scan_, '\n', end_ - scan_)) {
        const std::size_t pos = static_cast<std::size_t>(static_cast<const char*>(nl) - base);
        const std::size_t len = pos - begin_;
        ++number_;
        out.number = number_;
        out.unterminated = false;
        if (len > max_line_) {  // can happen when the buffer is larger than max_line_
          shown_.assign(base + begin_, shown_bytes());
          out.text = shown_;
          out.overlong = true;
        } else {
          out.text = trim_cr({base + begin_, len});
          out.overlong = false;
        }
        begin_ = scan_ = pos + 1;
        return true;
      }
      scan_ = end_;
      if (end_ - begin_ > max_line_) return discard_overlong(out);
      if (eof_) {
        if (begin_ == end_) return false;
        ++number_;
        out.number = number_;
        out.unterminated = true;
        out.overlong = false;
        out.text = trim_cr({buf_.data() + begin_, end_ - begin_});
        begin_ = scan_ = end_;
        return true;
      }
      refill();
    }
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;

  // Bytes of an overlong line kept for its message: the same however the line was buffered
  // (at least max_line_ + 1 bytes of it are in the buffer when it is found to be too long).
  std::size_t shown_bytes() const { return std::min(kCellShown, max_line_ + 1); }

  static std::string_view trim_cr(std::string_view s) {
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    return s;
  }

  // Moves the unread bytes to the front (growing if full) and reads more.
  void refill() {
    if (begin_ > 0) {
      const std::size_t keep = end_ - begin_;
      std::memmove(buf_.data(), buf_.data() + begin_, keep);
      scan_ -= begin_;
      end_ = keep;
      begin_ = 0;
    }
    if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);
    const std::size_t got = src_->read(buf_.data() + end_, buf_.size() - end_);
    if (got == 0) eof_ = true;
    end_ += got;
  }

  // The line in the buffer is already longer than the limit: keep its first bytes for the
  // message and drop the rest up to the next '\n' without storing it.
  bool discard_overlong(RawLine& out) {
    shown_.assign(buf_.data() + begin_, shown_bytes());
    ++number_;
    out.number = number_;
    out.overlong = true;
    out.unterminated = false;
    out.text = shown_;
    begin_ = scan_ = end_ = 0;
    for (;;) {
      if (eof_) {
        out.unterminated = true;
        return true;
      }
      const std::size_t got = src_->read(buf_.data(), buf_.size());
      if (got == 0) {
        eof_ = true;
        continue;
      }
      if (const void* nl = std::memchr(buf_.data(), '\n', got)) {
        begin_ = scan_ = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data()) + 1;
        end_ = got;
        return true;
      }
    }
  }

  std::unique_ptr<ByteSource> src_;
  std::size_t max_line_;
  std::vector<char> buf_;
  std::size_t begin_ = 0, end_ = 0, scan_ = 0;
  bool eof_ = false;
  std::size_t number_ = 0;
  std::string shown_;
};

// ---- cells ------------------------------------------------------------------------------------

enum class Cell { kOk, kEmpty, kNotNumber, kNotFinite, kOutOfRange };

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_blank(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
    s = s.substr(1, s.size() - 2);
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  }
  return s;
}

Cell parse_number(std::string_view s, double& x) {
  if (s.empty()) return Cell::kEmpty;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') {
    ++b;
    if (b == e || *b == '-' || *b == '+') return Cell::kNotNumber;
  }
  const auto [p, ec] = std::from_chars(b, e, x);
  if (ec == std::errc::result_out_of_range) {
    if (p != e) return Cell::kNotNumber;
    // from_chars reports underflow as out of range; strtod rounds it to 0 or a subnormal.
    const std::string copy(b, e);
    x = std::strtod(copy.c_str(), nullptr);
    return std::isfinite(x) ? Cell::kOk : Cell::kOutOfRange;
  }
  if (ec != std::errc() || p != e) return Cell::kNotNumber;
  if (!std::isfinite(x)) return Cell::kNotFinite;
  return Cell::kOk;
}

// Calls f(field) for every field of `line` (trimmed); f returns false to stop. Returns the number
// of fields visited. delim 0: fields are runs of non-blanks.
template <class F>
std::size_t for_each_field(std::string_view line, char delim, F&& f) {
  std::size_t n = 0;
  if (delim == 0) {
    std::size_t i = 0;
    for (;;) {
      while (i < line.size() && (is_blank(line[i]) || line[i] == '\r')) ++i;
      if (i == line.size()) return n;
      const std::size_t start = i;
      while (i < line.size() && !is_blank(line[i]) && line[i] != '\r') ++i;
      ++n;
      if (!f(trim(line.substr(start, i - start)))) return n;
    }
  }
  std::size_t start = 0;
  for (;;) {
    const void* d = std::memchr(line.data() + start, delim, line.size() - start);
    const std::size_t stop =
        d ? static_cast<std::size_t>(static_cast<const char*>(d) - line.data()) : line.size();
    ++n;
    if (!f(trim(line.substr(start, stop - start)))) return n;
    if (d == nullptr) return n;
    start = stop + 1;
  }
}

std::size_t count_fields(std::string_view line, char delim) {
  return for_each_field(line, delim, [](std::string_view) { return true; });
}

// Length of the valid UTF-8 sequence at s[i], or 0.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  unsigned min = 0;
  if (c < 0x80) return 1;
  if ((c & 0xE0) == 0xC0) {
    n = 2;
    min = 0x80;
  } else if ((c & 0xF0) == 0xE0) {
    n = 3;
    min = 0x800;
  } else if ((c & 0xF8) == 0xF0) {
    n = 4;
    min = 0x10000;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  unsigned cp = c & (0xFF >> (n + 1));
  for (std::size_t k = 1; k < n; ++k) {
    const auto d = static_cast<unsigned char>(s[i + k]);
    if ((d & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (d & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

// Printable UTF-8 without control characters (a header line must be text).
bool is_text(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\t') {
      ++i;
      continue;
    }
    if (c < 0x20 || c == 0x7F) return false;
    const std::size_t n = utf8_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

// `s` quoted for a message: valid UTF-8 kept, control and invalid bytes as \xNN, cut at
// kCellShown bytes.
std::string shown(std::string_view s) {
  std::string out = "'";
  const bool cut = s.size() > kCellShown;
  if (cut) s = s.substr(0, kCellShown);
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = (c >= 0x20 && c != 0x7F) ? utf8_length(s, i) : 0;
    if (c == '\t') {
      out += "\\t";
      ++i;
    } else if (c == '\r') {
      out += "\\r";
      ++i;
    } else if (n == 0) {
      out += fmt::format("\\x{:02X}", c);
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  out += cut ? "'..." : "'";
  return out;
}

// ---- rows -------------------------------------------------------------------------------------

enum class Issue { kNone, kCell, kFieldCount, kOverlong };

struct RowResult {
  Issue issue = Issue::kNone;
  Cell cell = Cell::kOk;
  std::size_t field = 0;   // 1-based field of a bad cell
  std::string_view text;   // the bad cell
  std::size_t fields = 0;  // fields found (kFieldCount)
};

// Parses exactly `ncols` numbers of `line` into out[0..ncols).
RowResult parse_row(std::string_view line, char delim, std::size_t ncols, double* out) {
  RowResult r;
  std::size_t k = 0;
  const std::size_t visited = for_each_field(line, delim, [&](std::string_view f) {
    if (k == ncols) return false;  // one field too many: stop
    const Cell c = parse_number(f, out[k]);
    ++k;
    if (c != Cell::kOk && r.cell == Cell::kOk) {
      r.cell = c;
      r.field = k;
      r.text = f;
      return false;
    }
    return true;
  });
  const bool too_many = visited > ncols;
  if (r.cell == Cell::kOk && !too_many && k == ncols) return r;
  // Something is wrong: a wrong field count takes precedence over a bad cell.
  r.fields = count_fields(line, delim);
  r.issue = r.fields != ncols ? Issue::kFieldCount : Issue::kCell;
  return r;
}

bool numeric_line(std::string_view line, char delim, std::size_t* fields) {
  bool ok = true;
  double x = 0.0;
  *fields = for_each_field(line, delim, [&](std::string_view f) {
    const Cell c = parse_number(f, x);
    // NaN, Inf and out-of-range are numbers for layout purposes (rejected later, by name).
    if (c == Cell::kNotNumber || c == Cell::kEmpty) ok = false;
    return true;
  });
  return ok;
}

bool has_word(std::string_view line, char delim) {
  bool word = false;
  double x = 0.0;
  for_each_field(line, delim, [&](std::string_view f) {
    if (parse_number(f, x) == Cell::kNotNumber) word = true;
    return !word;
  });
  return word;
}

// Lines that carry no data.
enum class Kind { kData, kBlank, kComment };
Kind classify(std::string_view line) {
  for (const char c : line) {
    if (is_blank(c) || c == '\r' || c == '\f' || c == '\v') continue;
    return (c == '#' || c == '%') ? Kind::kComment : Kind::kData;
  }
  return Kind::kBlank;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

char sep_char(char d) { return d == 0 ? ' ' : d; }

}  // namespace

// ---- the stream -------------------------------------------------------------------------------

struct TableStream::Impl {
  struct Pending {
    std::string text;
    std::size_t number = 0;
    bool overlong = false;
    bool unterminated = false;
    bool bad = false;     // decided bad during detection (before the header)
    bool header = false;  // the header line
  };

  std::string source;
  TableReadOptions options;
  LineReader lines;
  std::vector<std::string> names;
  char delim = 0;
  std::size_t ncols = 0;
  std::size_t header_line = 0;
  std::deque<Pending> pending;
  std::vector<double> row;
  std::size_t line = 0;
  std::size_t rows = 0;
  std::size_t data_lines = 0;  // lines after the header that were data candidates
  // Skipped-line bookkeeping.
  std::size_t skipped = 0;
  std::size_t skipped_cell = 0, skipped_count = 0, skipped_long = 0, skipped_header = 0;
  std::size_t first_skipped_line = 0;
  std::string first_skipped_what;
  bool finished = false;

  Impl(std::string name, const TableReadOptions& opt, std::unique_ptr<ByteSource> src,
       std::size_t size_hint)
      : source(std::move(name)), options(opt), lines(std::move(src), opt.max_line_bytes, size_hint) {
    if (opt.delimiter != 0 && opt.delimiter != ',' && opt.delimiter != '\t' &&
        opt.delimiter != ';' && opt.delimiter != ' ') {
      throw InputError(fmt::format(
          "{}: unsupported delimiter {} (use ',', tab, ';' or ' ', or 0 to detect)", source,
          shown(std::string_view(&opt.delimiter, 1))));
    }
    check_encoding();
    detect();
  }

  void check_encoding() {
    const std::string_view head = lines.peek(3);
    if (head.size() >= 2 && ((head[0] == '\xFF' && head[1] == '\xFE') ||
                             (head[0] == '\xFE' && head[1] == '\xFF'))) {
      throw InputError(fmt::format(
          "{}: the file is UTF-16 encoded; save it as UTF-8 (or ASCII) text", source));
    }
    if (head == "\xEF\xBB\xBF") lines.skip(3);  // UTF-8 byte-order mark
  }

  std::string label(std::size_t field) const {
    if (!names.empty() && field >= 1 && field <= names.size()) {
      return fmt::format("column '{}' (field {})", names[field - 1], field);
    }
    return fmt::format("field {}", field);
  }

  std::string describe(const RowResult& r, bool unterminated) const {
    const bool cut = unterminated;
    switch (r.issue) {
      case Issue::kFieldCount:
        return fmt::format("the line has {} but the {} {}{}", plural(r.fields, "field", "fields"),
                           header_line ? "header (line " + std::to_string(header_line) + ") has"
                                       : "table has",
                           plural(ncols, header_line ? "name" : "column",
                                  header_line ? "names" : "columns"),
                           cut ? " (the last line, cut short?)" : "");
      case Issue::kCell:
        switch (r.cell) {
          case Cell::kEmpty:
            return fmt::format("{} is empty", label(r.field));
          case Cell::kNotFinite:
            return fmt::format("{}: {} is not a finite number", label(r.field), shown(r.text));
          case Cell::kOutOfRange:
            return fmt::format("{}: {} is out of the range of a double", label(r.field),
                               shown(r.text));
          default:
            return fmt::format("{}: {} is not a number", label(r.field), shown(r.text));
        }
      default:
        return "";
    }
  }

  // A bad line: throw, or count it.
  void bad_line(std::size_t number, const std::string& what, Issue issue, bool before_header) {
    if (!options.skip_bad_lines) {
      throw InputError(fmt::format("{}:{}: {}", source, number, what));
    }
    ++skipped;
    if (before_header) {
      ++skipped_header;
    } else if (issue == Issue::kCell) {
      ++skipped_cell;
    } else if (issue == Issue::kFieldCount) {
      ++skipped_count;
    } else {
      ++skipped_long;
    }
    if (first_skipped_line == 0) {
      first_skipped_line = number;
      first_skipped_what = what;
    }
  }

  void detect() {
    // Collect the first significant lines.
    std::size_t bytes = 0;
    std::size_t significant = 0;
    bool any_comment = false;
    RawLine raw;
    while (significant < kLookaheadLines && bytes < kLookaheadBytes && lines.next(raw)) {
      const Kind k = raw.overlong ? Kind::kData : classify(raw.text);
      if (k == Kind::kComment) any_comment = true;
      if (k != Kind::kData) continue;
      pending.push_back(Pending{std::string(raw.text), raw.number, raw.overlong, raw.unterminated,
                                false, false});
      bytes += raw.text.size();
      ++significant;
    }
    if (pending.empty()) {
      throw InputError(any_comment
                           ? fmt::format("{}: the file has only comment and blank lines, no data",
                                         source)
                           : fmt::format("{}: the file is empty (expected a table of numbers)",
                                         source));
    }

    // The whole file is one line with '\r' inside: classic Mac OS line ends.
    if (pending.size() == 1) {
      const Pending& p = pending.front();
      if (!p.overlong && p.unterminated && p.text.find('\r') != std::string::npos) {
        throw InputError(fmt::format(
            "{}:{}: the line contains a carriage return (\\r) that does not end it: bare CR "
            "line ends (classic Mac OS) are not supported; convert the file to LF or CRLF",
            source, p.number));
      }
    }

    // Delimiter.
    if (options.delimiter != 0) {
      delim = options.delimiter == ' ' ? 0 : options.delimiter;
    } else {
      static constexpr char kCandidates[] = {'\t', ';', ',', 0};
      std::size_t best_score = 0;
      delim = 0;
      for (const char d : kCandidates) {
        const std::size_t score = consistent_numeric_lines(d).second;
        if (score > best_score) {
          best_score = score;
          delim = d;
        }
      }
      if (best_score == 0) {
        // No numeric lines with ≥ 2 fields: decide on the first line (a header-only file).
        delim = 0;
        for (const char d : kCandidates) {
          if (d != 0 && !pending.front().overlong &&
              pending.front().text.find(d) != std::string::npos) {
            delim = d;
            break;
          }
        }
      }
    }

    // Column count: the most frequent width of the all-numeric lines.
    const auto [width, votes] = consistent_numeric_lines(delim, /*min_width=*/1);
    ncols = votes > 0 ? width : 0;

    // Header: the first line with a word, of the data width, before any numeric line.
    std::size_t header_at = pending.size();
    for (std::size_t i = 0; i < pending.size(); ++i) {
      Pending& p = pending[i];
      if (p.overlong) continue;  // a bad line, reported when reached
      std::size_t fields = 0;
      if (numeric_line(p.text, delim, &fields)) break;  // data started: no header
      if (!has_word(p.text, delim)) continue;           // e.g. an empty field: a bad data line
      if (is_text(p.text) && (ncols == 0 || fields == ncols)) {
        header_at = i;
        break;
      }
    }
    if (header_at < pending.size()) {
      Pending& h = pending[header_at];
      h.header = true;
      header_line = h.number;
      for_each_field(h.text, delim, [&](std::string_view f) {
        names.emplace_back(f);
        return true;
      });
      if (ncols == 0) ncols = names.size();
      // Non-numeric lines before the header are not data.
      for (std::size_t i = 0; i < header_at; ++i) pending[i].bad = true;
    }
    if (ncols == 0) {
      // Neither a header nor a numeric line: the width of the first line, so that its first
      // bad cell is the error reported.
      const Pending& p = pending.front();
      ncols = p.overlong ? 1 : count_fields(p.text, delim);
    }
    row.assign(ncols, 0.0);
  }

  // {most frequent width, number of all-numeric lines of that width} under delimiter d;
  // ties go to the wider. Widths below min_width do not count.
  std::pair<std::size_t, std::size_t> consistent_numeric_lines(char d,
                                                               std::size_t min_width = 2) const {
    std::vector<std::size_t> widths;
    for (const Pending& p : pending) {
      if (p.overlong) continue;
      std::size_t fields = 0;
      if (numeric_line(p.text, d, &fields) && fields >= min_width) widths.push_back(fields);
    }
    std::sort(widths.begin(), widths.end());
    std::size_t best = 0, best_n = 0;
    for (std::size_t i = 0; i < widths.size();) {
      std::size_t j = i;
      while (j < widths.size() && widths[j] == widths[i]) ++j;
      if (j - i >= best_n) {
        best_n = j - i;
        best = widths[i];
      }
      i = j;
    }
    return {best, best_n};
  }

  // Parses one candidate line; true if it became the current row.
  bool take(std::string_view text, std::size_t number, bool overlong, bool unterminated) {
    ++data_lines;
    if (overlong) {
      bad_line(number,
               fmt::format("the line is longer than {} bytes (starts with {}); not a text table?",
                           options.max_line_bytes, shown(text)),
               Issue::kOverlong, false);
      return false;
    }
    const RowResult r = parse_row(text, delim, ncols, row.data());
    if (r.issue != Issue::kNone) {
      bad_line(number, describe(r, unterminated), r.issue, false);
      return false;
    }
    line = number;
    ++rows;
    return true;
  }

  bool next() {
    if (finished) return false;
    while (!pending.empty()) {
      Pending p = std::move(pending.front());
      pending.pop_front();
      if (p.header) continue;
      if (p.bad) {
        bad_line(p.number,
                 fmt::format("{} comes before the header (line {}) and is not data", shown(p.text),
                             header_line),
                 Issue::kCell, true);
        continue;
      }
      if (take(p.text, p.number, p.overlong, p.unterminated)) return true;
    }
    RawLine raw;
    while (lines.next(raw)) {
      if (!raw.overlong && classify(raw.text) != Kind::kData) continue;
      if (take(raw.text, raw.number, raw.overlong, raw.unterminated)) return true;
    }
    finished = true;
    if (rows == 0) {
      if (skipped > 0) {
        throw InputError(fmt::format("{}: no valid data rows: {} skipped (first at line {}: {})",
                                     source, plural(skipped, "line was", "lines were"),
                                     first_skipped_line, first_skipped_what));
      }
      throw InputError(fmt::format("{}: the file has a header (line {}) but no data rows", source,
                                   header_line));
    }
    return false;
  }

  std::vector<std::string> warnings() const {
    std::vector<std::string> w;
    if (skipped == 0) return w;
    std::vector<std::string> parts;
    if (skipped_cell) parts.push_back(fmt::format("{} with a bad cell", skipped_cell));
    if (skipped_count) parts.push_back(fmt::format("{} with a wrong number of fields", skipped_count));
    if (skipped_long) parts.push_back(fmt::format("{} too long", skipped_long));
    if (skipped_header) parts.push_back(fmt::format("{} before the header or data", skipped_header));
    w.push_back(fmt::format("{}: skipped {} (first at line {}: {}; {})", source,
                            plural(skipped, "malformed line", "malformed lines"),
                            first_skipped_line, first_skipped_what, fmt::join(parts, ", ")));
    return w;
  }
};

TableStream::TableStream(const std::string& path, const TableReadOptions& options)
    : impl_(std::make_unique<Impl>(path == "-" ? std::string("<stdin>") : path, options,
                                   std::make_unique<FileSource>(path), std::size_t{1} << 20)) {}

TableStream::TableStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

TableStream TableStream::from_text(std::string_view text, const std::string& name,
                                   const TableReadOptions& options, std::size_t chunk_bytes) {
  return TableStream(
      std::make_unique<Impl>(name, options, std::make_unique<MemorySource>(text, chunk_bytes),
                             text.size()));
}

TableStream::TableStream(TableStream&&) noexcept = default;
TableStream& TableStream::operator=(TableStream&&) noexcept = default;
TableStream::~TableStream() = default;

const std::string& TableStream::source() const { return impl_->source; }
const std::vector<std::string>& TableStream::names() const { return impl_->names; }
std::size_t TableStream::columns() const { return impl_->ncols; }
char TableStream::delimiter() const { return sep_char(impl_->delim); }
bool TableStream::next() { return impl_->next(); }
std::span<const double> TableStream::row() const { return impl_->row; }
std::size_t TableStream::line() const { return impl_->line; }
std::size_t TableStream::rows_read() const { return impl_->rows; }
std::size_t TableStream::skipped_lines() const { return impl_->skipped; }
std::vector<std::string> TableStream::warnings() const { return impl_->warnings(); }

StreamSummary for_each_row(const std::string& path, const TableReadOptions& options,
                           const std::function<void(std::span<const double>, std::size_t)>& row) {
  TableStream s(path, options);
  while (s.next()) row(s.row(), s.line());
  return StreamSummary{s.names(), s.columns(), s.rows_read(), s.skipped_lines(), s.warnings()};
}

// ---- whole tables -----------------------------------------------------------------------------

namespace {

// Rows are gathered in fixed-size column-major blocks (no reallocation copies of a growing
// buffer, which dominated the time on 100 MB files) and copied once, column segment by column
// segment, into the column-major matrix.
Table collect(TableStream& s) {
  constexpr std::size_t kBlockRows = 8192;
  Table t;
  t.source = s.source();
  t.names = s.names();
  const std::size_t n = s.columns();
  std::vector<std::unique_ptr<double[]>> blocks;
  std::vector<std::size_t> lines;
  std::size_t rows = 0;
  double* block = nullptr;
  while (s.next()) {
    const std::size_t i = rows % kBlockRows;
    if (i == 0) {
      blocks.push_back(std::make_unique_for_overwrite<double[]>(kBlockRows * n));
      block = blocks.back().get();
    }
    const double* r = s.row().data();
    for (std::size_t c = 0; c < n; ++c) block[c * kBlockRows + i] = r[c];
    lines.push_back(s.line());
    ++rows;
  }
  t.data.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(n));
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::size_t r0 = b * kBlockRows;
    const std::size_t m = std::min(kBlockRows, rows - r0);
    for (std::size_t c = 0; c < n; ++c) {
      std::memcpy(t.data.col(static_cast<Eigen::Index>(c)).data() + r0,
                  blocks[b].get() + c * kBlockRows, m * sizeof(double));
    }
    blocks[b].reset();
  }
  t.line_of_row = std::move(lines);
  t.warnings = s.warnings();
  t.skipped_lines = s.skipped_lines();
  return t;
}

void require_column(const Table& t, Eigen::Index c, const char* what) {
  if (c < 0 || c >= t.cols()) {
    throw InputError(fmt::format("{}: {} column index {} is out of range (the table has {})",
                                 t.source, what, c, plural(static_cast<std::size_t>(t.cols()),
                                                           "column", "columns")));
  }
}

std::string line_of(const Table& t, Eigen::Index r) {
  const auto i = static_cast<std::size_t>(r);
  return i < t.line_of_row.size() ? std::to_string(t.line_of_row[i]) : "row " + std::to_string(r + 1);
}

double median_interval(const Vector& tc) {
  std::vector<double> d(static_cast<std::size_t>(tc.size() - 1));
  for (Eigen::Index i = 1; i < tc.size(); ++i) d[static_cast<std::size_t>(i - 1)] = tc(i) - tc(i - 1);
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  if (d.size() % 2 == 1) return *mid;
  const double upper = *mid;
  const double lower = *std::max_element(d.begin(), mid);
  return 0.5 * (lower + upper);
}

void require_rows(const Table& t, Eigen::Index time_column, const char* what) {
  if (t.rows() < 2) {
    throw InputError(fmt::format("{}: {} needs at least 2 samples of {} but the table has {}",
                                 t.source, what, t.column_label(time_column),
                                 plural(static_cast<std::size_t>(t.rows()), "row", "rows")));
  }
}

}  // namespace

Table read_table(const std::string& path, const TableReadOptions& options) {
  TableStream s(path, options);
  return collect(s);
}

Table parse_table_text(std::string_view text, const std::string& name,
                       const TableReadOptions& options) {
  TableStream s = TableStream::from_text(text, name, options);
  return collect(s);
}

std::string Table::column_label(Eigen::Index index) const {
  const auto i = static_cast<std::size_t>(index);
  if (index >= 0 && i < names.size()) return fmt::format("column '{}'", names[i]);
  return fmt::format("column {}", index + 1);
}

Eigen::Index Table::column_index(const std::string& spec) const {
  Eigen::Index found = -1;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != spec) continue;
    if (found >= 0) {
      throw InputError(fmt::format("{}: column name '{}' is ambiguous (columns {} and {}); name it "
                                   "by number",
                                   source, spec, found + 1, i + 1));
    }
    found = static_cast<Eigen::Index>(i);
  }
  if (found >= 0) return found;

  const auto list = [&] {
    if (names.empty()) {
      return fmt::format("the file has no header; columns are numbered 1 to {}", cols());
    }
    std::vector<std::string> shown_names;
    for (std::size_t i = 0; i < names.size() && i < 30; ++i) shown_names.push_back(names[i]);
    return fmt::format("columns: {}{}", fmt::join(shown_names, ", "),
                       names.size() > 30 ? ", ..." : "");
  };
  std::size_t number = 0;
  const char* b = spec.data();
  const char* e = b + spec.size();
  const auto [p, ec] = std::from_chars(b, e, number);
  if (!spec.empty() && ec == std::errc() && p == e) {
    if (number >= 1 && number <= static_cast<std::size_t>(cols())) {
      return static_cast<Eigen::Index>(number - 1);
    }
    throw InputError(fmt::format("{}: no column {} ({})", source, spec, list()));
  }
  throw InputError(fmt::format("{}: no column '{}' ({})", source, spec, list()));
}

Vector Table::column(const std::string& spec) const { return data.col(column_index(spec)); }

void require_increasing_time(const Table& table, Eigen::Index time_column) {
  require_column(table, time_column, "time");
  const auto t = table.data.col(time_column);
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    if (t(i) > t(i - 1)) continue;
    const bool repeat = t(i) == t(i - 1);
    throw InputError(fmt::format(
        "{}:{}: time ({}) {} {:.9g} {} {}; time must be strictly increasing", table.source,
        line_of(table, i), table.column_label(time_column),
        repeat ? "repeats:" : "goes backwards:", t(i),
        repeat ? "as at line" : fmt::format("after {:.9g} at line", t(i - 1)),
        line_of(table, i - 1)));
  }
}

GapReport detect_gaps(const Table& table, Eigen::Index time_column, const GapOptions& options) {
  if (!(options.ratio > 1.0) || !std::isfinite(options.ratio)) {
    throw InputError(fmt::format("gap ratio must be a finite number > 1 but is {}", options.ratio));
  }
  require_column(table, time_column, "time");
  require_rows(table, time_column, "gap detection");
  require_increasing_time(table, time_column);
  const Vector t = table.data.col(time_column);
  GapReport rep;
  rep.median_interval_s = median_interval(t);
  const double limit = options.ratio * rep.median_interval_s;
  for (Eigen::Index i = 1; i < t.size(); ++i) {
    const double dt = t(i) - t(i - 1);
    if (!(dt > limit)) continue;
    TimeGap g;
    g.row = i;
    const auto li = static_cast<std::size_t>(i);
    g.line_before = li - 1 < table.line_of_row.size() ? table.line_of_row[li - 1] : 0;
    g.line_after = li < table.line_of_row.size() ? table.line_of_row[li] : 0;
    g.t_before_s = t(i - 1);
    g.t_after_s = t(i);
    g.interval_s = dt;
    const double ratio = dt / rep.median_interval_s;
    g.missing = ratio > 1e15 ? std::size_t{1000000000000000}
                             : std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(ratio)) - 1);
    rep.missing_samples += g.missing;
    rep.gaps.push_back(g);
  }
  if (!rep.gaps.empty()) {
    std::vector<std::string> where;
    for (std::size_t k = 0; k < rep.gaps.size() && k < 5; ++k) {
      const TimeGap& g = rep.gaps[k];
      where.push_back(fmt::format("lines {}-{} (t {:.9g} to {:.9g} s, {} missing)", g.line_before,
                                  g.line_after, g.t_before_s, g.t_after_s, g.missing));
    }
    rep.warnings.push_back(fmt::format(
        "{}: {} in {} (median interval {:.9g} s, threshold {}x): {} missing in total: {}{}",
        table.source, plural(rep.gaps.size(), "gap", "gaps"), table.column_label(time_column),
        rep.median_interval_s, options.ratio, plural(rep.missing_samples, "sample", "samples"),
        fmt::join(where, "; "), rep.gaps.size() > 5 ? "; ..." : ""));
  }
  return rep;
}

Table resample_uniform(const Table& table, Eigen::Index time_column, const ResampleOptions& options) {
  require_column(table, time_column, "time");
  require_rows(table, time_column, "resampling");
  require_increasing_time(table, time_column);
  const Vector t = table.data.col(time_column);
  const double dt = options.dt_s == 0.0 ? median_interval(t) : options.dt_s;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw InputError(fmt::format("{}: resampling step dt must be a positive number of seconds "
                                 "but is {}",
                                 table.source, options.dt_s));
  }
  const double t0 = t(0);
  const double t_end = t(t.size() - 1);
  const double steps = std::floor((t_end - t0) / dt * (1.0 + 1e-12));
  const double max_cells = 1e8;
  if (!std::isfinite(steps) || (steps + 1.0) * static_cast<double>(table.cols()) > max_cells) {
    throw InputError(fmt::format("{}: resampling {} s of data at dt = {:.9g} s would give {:.3g} "
                                 "samples (more than {:.0e} cells)",
                                 table.source, t_end - t0, dt, steps + 1.0, max_cells));
  }
  const auto n = static_cast<Eigen::Index>(steps) + 1;
  Table out;
  out.source = table.source;
  out.names = table.names;
  out.warnings = table.warnings;
  out.skipped_lines = table.skipped_lines;
  out.data.resize(n, table.cols());
  out.line_of_row.resize(static_cast<std::size_t>(n));
  Eigen::Index seg = 0;  // t(seg) <= tg < t(seg + 1), or the last segment
  for (Eigen::Index k = 0; k < n; ++k) {
    const double tg = std::min(t0 + static_cast<double>(k) * dt, t_end);
    while (seg + 2 < t.size() && t(seg + 1) <= tg) ++seg;
    const double w = (tg - t(seg)) / (t(seg + 1) - t(seg));
    for (Eigen::Index c = 0; c < table.cols(); ++c) {
      const double a = table.data(seg, c);
      const double b = table.data(seg + 1, c);
      out.data(k, c) = c == time_column ? tg : a + w * (b - a);
    }
    const Eigen::Index at = w >= 1.0 ? seg + 1 : seg;
    const auto ai = static_cast<std::size_t>(at);
    out.line_of_row[static_cast<std::size_t>(k)] = ai < table.line_of_row.size() ? table.line_of_row[ai] : 0;
  }
  return out;
}

}  // namespace quadlab::io
