/// \file
/// One self-contained HTML report per study (DIR/report.html) and the index of several
/// (DIR/index.html). A report is built from blocks in order — headings, paragraphs, result tables
/// with the thesis value beside ours, generic tables, figures, code — plus a warnings box and the
/// run information (study file echoed, versions, date, seed). Figures are embedded as inline SVG;
/// the page needs no network, no script and no external font. All text is HTML-escaped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "quadlab/report/figure.h"

namespace quadlab::report {

/// Whether one of our numbers reproduces the thesis's.
enum class Verdict {
  kReproduced,     ///< "✔ reproduced"
  kNotReproduced,  ///< "✘ not reproduced"
  kNoReference,    ///< "—" the thesis gives no value (ours only)
};

/// A row of a result table: a quantity, our value, the thesis's value (as printed, text) and the
/// verdict; `note` says why (e.g. "thesis truncates digits", "Table 4.2 uses 0–100 % rise").
struct ResultRow {
  std::string quantity;  ///< what is compared, with its unit, e.g. "settling time [s]"
  std::string ours;      ///< our value as text (right-aligned when it parses as a number)
  std::string thesis;    ///< the thesis's value as printed there; empty with kNoReference
  Verdict verdict = Verdict::kNoReference;  ///< shown in the "reproduced?" column and counted
  std::string note;      ///< why, or where the thesis value comes from; may be empty
};

/// A result table: columns quantity | ours | thesis | reproduced? | note.
struct ResultTable {
  std::string caption;          ///< shown above the table
  std::vector<ResultRow> rows;  ///< in display order
};

/// A generic table of text cells (e.g. a requirements check or gain matrices). Every row has
/// header.size() cells (checked when the report is built).
struct Table {
  std::string caption;                         ///< shown above the table
  std::vector<std::string> header;             ///< column headings
  std::vector<std::vector<std::string>> rows;  ///< cells as text, header.size() per row
  bool numeric_right_aligned = true;  ///< cells that parse as numbers are right-aligned
};

/// Information about the run shown at the end of the report (and the date and seed at the top).
struct RunInfo {
  std::string date;                  ///< ISO 8601, e.g. from utc_timestamp()
  std::optional<std::uint64_t> seed;  ///< random seed of the run, if any
  std::vector<std::pair<std::string, std::string>> versions;  ///< e.g. default_versions()
  std::string command;               ///< the command line that produced the report, if known
  std::string study_name;            ///< file name of the study, e.g. "examples/1dof/study.yaml"
  std::string study_text;            ///< the study file's content, echoed verbatim (preformatted)
};

/// quadlab, compiler, Eigen and gnuplot versions, as (name, version) pairs.
std::vector<std::pair<std::string, std::string>> default_versions();

/// The current UTC time as "YYYY-MM-DDThh:mm:ssZ".
std::string utc_timestamp();

/// Escapes & < > " ' for HTML text and attribute values.
std::string html_escape(const std::string& text);

/// Turns gnuplot SVG output into an element that can be inlined in HTML: drops the XML prolog
/// and DOCTYPE, prefixes every id (and its `#id` references) with `id_prefix` so that several
/// figures can share one page, and adds role="img" and an aria-label. Throws NumericalError if
/// `svg` has no `<svg>` element or contains a `<script>` or an external reference (http:, https:,
/// file:).
std::string inline_svg(const std::string& svg, const std::string& id_prefix,
                       const std::string& label);

/// A report under construction. Blocks appear in the order they are added.
class HtmlReport {
 public:
  /// `title` is the page title and first heading; `subtitle` an optional line under it.
  explicit HtmlReport(std::string title, std::string subtitle = {});

  /// A section heading; level 2 (section, listed in the contents) to 4.
  HtmlReport& heading(std::string text, int level = 2);
  /// A paragraph of plain text (escaped; blank lines start new paragraphs).
  HtmlReport& paragraph(std::string text);
  /// A warning: shown in the warnings box at the top of the report (in the order added).
  HtmlReport& warning(std::string text);
  /// A result table (quantity | ours | thesis | reproduced? | note).
  HtmlReport& results(ResultTable table);
  /// A generic table. Throws InputError if a row's length differs from the header's.
  HtmlReport& table(Table table);
  /// A rendered figure: its SVG inlined, with links to the PNG and CSV beside it (relative to
  /// the report's directory when written). The SVG is read when the report is built (html()).
  HtmlReport& figure(const RenderedFigure& figure, std::string caption = {});
  /// Preformatted text (a matrix, a log excerpt) with a caption.
  HtmlReport& code(std::string caption, std::string text);
  /// Run information (date, seed, versions, study file).
  HtmlReport& run_info(RunInfo info);

  /// Number of result rows with each verdict, for summaries.
  struct Counts {
    ///@{
    /// Result rows (over every results() table) with kReproduced, kNotReproduced and
    /// kNoReference; `warnings` is the number of warning() calls.
    std::size_t reproduced = 0, not_reproduced = 0, no_reference = 0, warnings = 0;
    ///@}
  };
  /// The counts of the blocks added so far.
  Counts counts() const;

  /// The complete HTML document. `report_dir` is the directory the file will be written to
  /// (links to PNG/CSV files are made relative to it). Throws NumericalError if a figure's SVG
  /// cannot be read or is not usable (see inline_svg).
  std::string html(const std::filesystem::path& report_dir) const;

  /// Writes html(path.parent_path()) to `path` atomically and returns `path`.
  std::filesystem::path write(const std::filesystem::path& path) const;

 private:
  struct Heading {
    std::string text;
    int level;
  };
  struct Paragraph {
    std::string text;
  };
  struct FigureBlock {
    RenderedFigure figure;
    std::string caption;
  };
  struct Code {
    std::string caption, text;
  };
  using Block = std::variant<Heading, Paragraph, ResultTable, Table, FigureBlock, Code>;

  std::string title_, subtitle_;
  std::vector<Block> blocks_;
  std::vector<std::string> warnings_;
  std::optional<RunInfo> info_;
};

/// One report found by write_index.
struct IndexEntry {
  std::string name;     ///< the report's directory name (e.g. "1dof")
  std::string title;    ///< the report's page title (its `<title>` element)
  std::string summary;  ///< the report's summary line (reproduced / not reproduced / warnings)
  std::string href;     ///< relative link, e.g. "1dof/report.html"
};

/// Scans `dir`/*/report.html (one level, sorted by name) and writes `dir`/index.html linking
/// them, with each report's title and summary. Writes an index that says so when there is no
/// report. Returns the entries. Throws InputError if `dir` is not a directory.
std::vector<IndexEntry> write_index(const std::filesystem::path& dir);

}  // namespace quadlab::report
