#include "quadlab/report/html_report.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <ctime>
#include <regex>

#include "process.h"
#include "quadlab/core/error.h"
#include "quadlab/io/output.h"

namespace quadlab::report {
namespace {

namespace fs = std::filesystem;

// Clean, print-friendly CSS; no external fonts (system sans-serif stack).
constexpr const char* kCss = R"css(
:root { color-scheme: light; }
* { box-sizing: border-box; }
body { margin: 0; background: #f5f6f8; color: #1d2330;
  font: 15px/1.5 system-ui, -apple-system, "Segoe UI", "DejaVu Sans", "Liberation Sans", Arial, sans-serif; }
main { max-width: 1120px; margin: 0 auto; padding: 24px 28px 48px; background: #fff;
  min-height: 100vh; box-shadow: 0 0 0 1px #e3e6eb; }
header.top h1 { margin: 0 0 4px; font-size: 26px; }
header.top p.sub { margin: 0 0 8px; color: #4a5263; }
p.meta { margin: 0 0 16px; color: #5b6475; font-size: 13px; }
h2 { margin: 32px 0 10px; padding-bottom: 4px; border-bottom: 2px solid #e3e6eb; font-size: 21px; }
h3 { margin: 22px 0 8px; font-size: 17px; }
h4 { margin: 18px 0 6px; font-size: 15px; }
p { margin: 8px 0; max-width: 80ch; overflow-wrap: anywhere; }
nav.toc { margin: 12px 0 18px; padding: 10px 16px; background: #f7f8fa; border: 1px solid #e3e6eb; border-radius: 6px; }
nav.toc ol { margin: 4px 0; padding-left: 20px; columns: 2; }
nav.toc a { color: #0b5cad; text-decoration: none; }
.summary { display: flex; flex-wrap: wrap; gap: 10px; margin: 10px 0 16px; }
.summary span { padding: 4px 10px; border-radius: 12px; font-size: 13px; background: #eef1f5; }
.summary .ok { background: #e3f4e8; color: #175c2c; }
.summary .bad { background: #fbe7e6; color: #8a1c14; }
.summary .warn { background: #fff4d6; color: #6b4b00; }
.warnings { margin: 12px 0 18px; padding: 10px 16px; background: #fff8e1; border: 1px solid #f0d27a;
  border-left: 5px solid #e0a800; border-radius: 6px; }
.warnings h2 { margin: 0 0 6px; border: none; font-size: 17px; color: #6b4b00; }
.warnings ul { margin: 0; padding-left: 20px; }
.warnings li { margin: 4px 0; overflow-wrap: anywhere; }
.table-wrap { overflow-x: auto; margin: 8px 0 16px; max-width: 100%; }
table { border-collapse: collapse; font-size: 14px; min-width: 50%; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: 4px 0 6px; }
th, td { border: 1px solid #d9dde3; padding: 5px 9px; vertical-align: top; text-align: left; }
th { background: #f0f2f5; font-weight: 600; }
tbody tr:nth-child(even) td { background: #fafbfc; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.verdict { white-space: nowrap; font-weight: 600; }
td.verdict.ok { color: #175c2c; }
td.verdict.bad { color: #a3261c; }
td.verdict.none { color: #6b7280; font-weight: 400; }
td.note { color: #4a5263; font-size: 13px; }
figure { margin: 16px 0 24px; padding: 8px; border: 1px solid #e3e6eb; border-radius: 6px; background: #fff; }
figure svg { display: block; max-width: 100%; height: auto; margin: 0 auto; }
figcaption { margin-top: 6px; color: #374151; font-size: 14px; }
figcaption .files { color: #6b7280; font-size: 13px; }
figcaption a { color: #0b5cad; }
pre { margin: 6px 0 16px; padding: 10px 12px; background: #f7f8fa; border: 1px solid #e3e6eb;
  border-radius: 6px; overflow: auto; max-height: 560px; font: 13px/1.45 "DejaVu Sans Mono", Menlo, Consolas, monospace; }
.code-caption { font-weight: 600; margin-top: 12px; }
dl.info { display: grid; grid-template-columns: max-content 1fr; gap: 4px 16px; margin: 8px 0 16px; }
dl.info dt { font-weight: 600; color: #374151; }
dl.info dd { margin: 0; overflow-wrap: anywhere; }
footer { margin-top: 36px; color: #6b7280; font-size: 12px; }
@media print { body { background: #fff; } main { box-shadow: none; max-width: none; }
  figure, table { break-inside: avoid; } pre { max-height: none; } }
)css";

bool looks_numeric(const std::string& s) {
  if (s.empty() || s.size() > 40) return false;
  std::size_t i = 0;
  // Allow a leading sign (ASCII or the Unicode minus), then digits, '.', 'e', '±', spaces, '%'.
  if (s.compare(0, 3, "\xE2\x88\x92") == 0) i = 3;
  else if (s[0] == '-' || s[0] == '+') i = 1;
  bool digit = false;
  for (; i < s.size(); ++i) {
    const char c = s[i];
    if (std::isdigit(static_cast<unsigned char>(c))) digit = true;
    else if (c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+' || c == ' ' || c == '%') continue;
    else return false;
  }
  return digit;
}

std::string slug(const std::string& text, std::size_t n) {
  std::string s;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!s.empty() && s.back() != '-') s += '-';
    if (s.size() > 40) break;
  }
  while (!s.empty() && s.back() == '-') s.pop_back();
  return fmt::format("s{}-{}", n, s);
}

std::string paragraphs(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find("\n\n", start);
    if (end == std::string::npos) end = text.size();
    std::string part = text.substr(start, end - start);
    const auto a = part.find_first_not_of(" \n\t");
    if (a != std::string::npos) {
      part = part.substr(a, part.find_last_not_of(" \n\t") - a + 1);
      out += "<p>" + html_escape(part) + "</p>\n";
    }
    start = end + 2;
  }
  return out;
}

std::string relative_link(const fs::path& target, const fs::path& base) {
  std::error_code ec;
  const fs::path abs_t = fs::absolute(target, ec);
  const fs::path abs_b = fs::absolute(base.empty() ? fs::path(".") : base, ec);
  fs::path rel = abs_t.lexically_normal().lexically_relative(abs_b.lexically_normal());
  if (rel.empty()) rel = target.filename();
  std::string s = rel.generic_string();
  // Percent-encode what would break a URL path.
  std::string enc;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') enc += static_cast<char>(c);
    else enc += fmt::format("%{:02X}", c);
  }
  return enc;
}

std::string html_unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '&') {
      static const std::pair<const char*, char> ents[] = {{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'},
                                                          {"&quot;", '"'}, {"&#39;", '\''}};
      bool done = false;
      for (const auto& [e, c] : ents) {
        if (s.compare(i, std::strlen(e), e) == 0) {
          out += c;
          i += std::strlen(e) - 1;
          done = true;
          break;
        }
      }
      if (done) continue;
    }
    out += s[i];
  }
  return out;
}

std::string between(const std::string& s, const std::string& a, const std::string& b) {
  const auto i = s.find(a);
  if (i == std::string::npos) return {};
  const auto j = s.find(b, i + a.size());
  if (j == std::string::npos) return {};
  return s.substr(i + a.size(), j - i - a.size());
}

std::string page_head(const std::string& title, const std::string& summary) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n"
      "<meta name=\"generator\" content=\"quadlab {}\"/>\n"
      "<meta name=\"quadlab-summary\" content=\"{}\"/>\n"
      "<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n<main>\n",
      QUADLAB_VERSION, html_escape(summary), html_escape(title), kCss);
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> default_versions() {
  std::vector<std::pair<std::string, std::string>> v;
  v.emplace_back("quadlab", QUADLAB_VERSION);
#if defined(__clang__)
  v.emplace_back("compiler", fmt::format("clang {}", __clang_version__));
#elif defined(__GNUC__)
  v.emplace_back("compiler", fmt::format("g++ {}", __VERSION__));
#endif
  v.emplace_back("Eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION));
  const std::string gp = gnuplot_version();
  v.emplace_back("gnuplot", gp.empty() ? "not found" : gp);
  return v;
}

std::string utc_timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string inline_svg(const std::string& svg, const std::string& id_prefix, const std::string& label) {
  const auto start = svg.find("<svg");
  const auto end = svg.rfind("</svg>");
  if (start == std::string::npos || end == std::string::npos || end < start) {
    throw NumericalError("figure file is not an SVG document (no <svg> element)");
  }
  std::string body = svg.substr(start, end + 6 - start);
  for (const char* bad : {"<script", "href=\"http", "href='http", "href=\"file:", "href='file:", "url(http"}) {
    if (body.find(bad) != std::string::npos) {
      throw NumericalError(fmt::format("figure SVG contains \"{}\": it would not be self-contained", bad));
    }
  }
  // Prefix ids and the references to them so that several gnuplot SVGs (which all use ids such
  // as "gpPt0" and "gnuplot_canvas") can live in one document.
  static const std::regex id_attr(R"((\sid=)(["']))");
  static const std::regex href_attr(R"((href=)(["'])#)");
  static const std::regex url_ref(R"(url\(#)");
  body = std::regex_replace(body, id_attr, "$1$2" + id_prefix);
  body = std::regex_replace(body, href_attr, "$1$2#" + id_prefix);
  body = std::regex_replace(body, url_ref, "url(#" + id_prefix);
  body.insert(4, fmt::format(" role=\"img\" aria-label=\"{}\"", html_escape(label)));
  return body;
}

HtmlReport::HtmlReport(std::string title, std::string subtitle)
    : title_(std::move(title)), subtitle_(std::move(subtitle)) {}

HtmlReport& HtmlReport::heading(std::string text, int level) {
  if (level < 2 || level > 4) throw InputError(fmt::format("heading \"{}\": level must be 2, 3 or 4", text));
  blocks_.emplace_back(Heading{std::move(text), level});
  return *this;
}

HtmlReport& HtmlReport::paragraph(std::string text) {
  blocks_.emplace_back(Paragraph{std::move(text)});
  return *this;
}

HtmlReport& HtmlReport::warning(std::string text) {
  warnings_.push_back(std::move(text));
  return *this;
}

HtmlReport& HtmlReport::results(ResultTable table) {
  blocks_.emplace_back(std::move(table));
  return *this;
}

HtmlReport& HtmlReport::table(Table table) {
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r].size() != table.header.size()) {
      throw InputError(fmt::format("table \"{}\": row {} has {} cells but the header has {}",
                                   table.caption, r + 1, table.rows[r].size(), table.header.size()));
    }
  }
  blocks_.emplace_back(std::move(table));
  return *this;
}

HtmlReport& HtmlReport::figure(const RenderedFigure& figure, std::string caption) {
  if (figure.svg.empty()) throw InputError(fmt::format("figure \"{}\" has no SVG to embed", figure.title));
  blocks_.emplace_back(FigureBlock{figure, std::move(caption)});
  return *this;
}

HtmlReport& HtmlReport::code(std::string caption, std::string text) {
  blocks_.emplace_back(Code{std::move(caption), std::move(text)});
  return *this;
}

HtmlReport& HtmlReport::run_info(RunInfo info) {
  info_ = std::move(info);
  return *this;
}

HtmlReport::Counts HtmlReport::counts() const {
  Counts c;
  c.warnings = warnings_.size();
  for (const auto& b : blocks_) {
    if (const auto* t = std::get_if<ResultTable>(&b)) {
      for (const auto& r : t->rows) {
        if (r.verdict == Verdict::kReproduced) ++c.reproduced;
        else if (r.verdict == Verdict::kNotReproduced) ++c.not_reproduced;
        else ++c.no_reference;
      }
    }
  }
  return c;
}

std::string HtmlReport::html(const fs::path& report_dir) const {
  const Counts c = counts();
  const std::string summary = fmt::format("{} reproduced, {} not reproduced, {} without thesis value, {} warning{}",
                                          c.reproduced, c.not_reproduced, c.no_reference, c.warnings,
                                          c.warnings == 1 ? "" : "s");
  std::string h = page_head(title_, summary);
  h += "<header class=\"top\">\n<h1>" + html_escape(title_) + "</h1>\n";
  if (!subtitle_.empty()) h += "<p class=\"sub\">" + html_escape(subtitle_) + "</p>\n";
  if (info_) {
    std::string meta = "Run " + (info_->date.empty() ? std::string("(date not recorded)") : info_->date);
    meta += info_->seed ? fmt::format(" · seed {}", *info_->seed) : std::string(" · no random seed");
    if (!info_->study_name.empty()) meta += " · study " + info_->study_name;
    h += "<p class=\"meta\">" + html_escape(meta) + "</p>\n";
  }
  h += "</header>\n";
  h += "<div class=\"summary\">";
  h += fmt::format("<span class=\"ok\">✔ {} reproduced</span>", c.reproduced);
  h += fmt::format("<span class=\"bad\">✘ {} not reproduced</span>", c.not_reproduced);
  h += fmt::format("<span>{} without thesis value</span>", c.no_reference);
  h += fmt::format("<span class=\"warn\">⚠ {} warning{}</span>", c.warnings, c.warnings == 1 ? "" : "s");
  h += "</div>\n";

  if (!warnings_.empty()) {
    h += "<section class=\"warnings\" role=\"note\">\n<h2>Warnings</h2>\n<ul>\n";
    for (const auto& w : warnings_) h += "<li>" + html_escape(w) + "</li>\n";
    h += "</ul>\n</section>\n";
  }

  // Contents: the level-2 headings.
  std::vector<std::string> ids;
  std::size_t nsec = 0;
  std::string toc;
  for (const auto& b : blocks_) {
    if (const auto* hd = std::get_if<Heading>(&b)) {
      ids.push_back(slug(hd->text, ++nsec));
      if (hd->level == 2) toc += fmt::format("<li><a href=\"#{}\">{}</a></li>", ids.back(), html_escape(hd->text));
    }
  }
  if (!toc.empty()) h += "<nav class=\"toc\" aria-label=\"Contents\"><strong>Contents</strong><ol>" + toc + "</ol></nav>\n";

  std::size_t heading_index = 0, figure_index = 0;
  for (const auto& b : blocks_) {
    if (const auto* hd = std::get_if<Heading>(&b)) {
      h += fmt::format("<h{0} id=\"{1}\">{2}</h{0}>\n", hd->level, ids[heading_index++], html_escape(hd->text));
    } else if (const auto* p = std::get_if<Paragraph>(&b)) {
      h += paragraphs(p->text);
    } else if (const auto* rt = std::get_if<ResultTable>(&b)) {
      h += "<div class=\"table-wrap\"><table class=\"results\">\n";
      if (!rt->caption.empty()) h += "<caption>" + html_escape(rt->caption) + "</caption>\n";
      h += "<thead><tr><th scope=\"col\">quantity</th><th scope=\"col\">ours</th><th scope=\"col\">thesis</th>"
           "<th scope=\"col\">reproduced?</th><th scope=\"col\">note</th></tr></thead>\n<tbody>\n";
      for (const auto& r : rt->rows) {
        const char* cls = r.verdict == Verdict::kReproduced ? "ok" : r.verdict == Verdict::kNotReproduced ? "bad" : "none";
        const char* mark = r.verdict == Verdict::kReproduced ? "✔ reproduced"
                           : r.verdict == Verdict::kNotReproduced ? "✘ not reproduced" : "— no thesis value";
        h += fmt::format("<tr><th scope=\"row\">{}</th><td{}>{}</td><td{}>{}</td><td class=\"verdict {}\">{}</td><td class=\"note\">{}</td></tr>\n",
                         html_escape(r.quantity), looks_numeric(r.ours) ? " class=\"num\"" : "", html_escape(r.ours),
                         looks_numeric(r.thesis) ? " class=\"num\"" : "", html_escape(r.thesis), cls, mark,
                         html_escape(r.note));
      }
      h += "</tbody></table></div>\n";
    } else if (const auto* t = std::get_if<Table>(&b)) {
      h += "<div class=\"table-wrap\"><table>\n";
      if (!t->caption.empty()) h += "<caption>" + html_escape(t->caption) + "</caption>\n";
      h += "<thead><tr>";
      for (const auto& col : t->header) h += "<th scope=\"col\">" + html_escape(col) + "</th>";
      h += "</tr></thead>\n<tbody>\n";
      for (const auto& row : t->rows) {
        h += "<tr>";
        for (const auto& cell : row) {
          h += fmt::format("<td{}>{}</td>", t->numeric_right_aligned && looks_numeric(cell) ? " class=\"num\"" : "",
                           html_escape(cell));
        }
        h += "</tr>\n";
      }
      h += "</tbody></table></div>\n";
    } else if (const auto* f = std::get_if<FigureBlock>(&b)) {
      ++figure_index;
      std::string svg;
      try {
        svg = inline_svg(detail::read_file_bytes(f->figure.svg), fmt::format("f{}-", figure_index), f->figure.title);
      } catch (const NumericalError& e) {
        throw with_context(e, f->figure.svg.string());
      }
      h += "<figure>\n" + svg + "\n<figcaption><strong>Figure " + std::to_string(figure_index) + ".</strong> ";
      h += html_escape(f->caption.empty() ? f->figure.title : f->caption);
      std::string files;
      if (!f->figure.png.empty()) files += fmt::format("<a href=\"{}\">PNG</a>", relative_link(f->figure.png, report_dir));
      if (!f->figure.csv.empty()) {
        if (!files.empty()) files += " · ";
        files += fmt::format("<a href=\"{}\">data (CSV)</a>", relative_link(f->figure.csv, report_dir));
      }
      if (!files.empty()) h += " <span class=\"files\">[" + files + "]</span>";
      h += "</figcaption>\n</figure>\n";
    } else if (const auto* cd = std::get_if<Code>(&b)) {
      if (!cd->caption.empty()) h += "<div class=\"code-caption\">" + html_escape(cd->caption) + "</div>\n";
      h += "<pre>" + html_escape(cd->text) + "</pre>\n";
    }
  }

  if (info_) {
    h += "<h2 id=\"run\">Run</h2>\n<dl class=\"info\">\n";
    h += "<dt>date</dt><dd>" + html_escape(info_->date.empty() ? "not recorded" : info_->date) + "</dd>\n";
    h += "<dt>seed</dt><dd>" + (info_->seed ? std::to_string(*info_->seed) : std::string("none (deterministic run)")) + "</dd>\n";
    if (!info_->command.empty()) h += "<dt>command</dt><dd><code>" + html_escape(info_->command) + "</code></dd>\n";
    for (const auto& [name, version] : info_->versions) {
      h += "<dt>" + html_escape(name) + "</dt><dd>" + html_escape(version) + "</dd>\n";
    }
    h += "</dl>\n";
    if (!info_->study_text.empty() || !info_->study_name.empty()) {
      h += "<h2 id=\"study-file\">Study file" + (info_->study_name.empty() ? std::string() : ": " + html_escape(info_->study_name)) + "</h2>\n";
      h += "<pre>" + html_escape(info_->study_text) + "</pre>\n";
    }
  }
  h += "<footer>Generated by quadlab " QUADLAB_VERSION ". Self-contained page: figures are inline SVG; "
       "PNG and CSV files of each figure are beside this file.</footer>\n";
  h += "</main>\n</body>\n</html>\n";
  return h;
}

fs::path HtmlReport::write(const fs::path& path) const {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  io::write_file_atomic(path, html(dir));
  return path;
}

std::vector<IndexEntry> write_index(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("{}: not a directory (expected the output directory of the studies)", dir.string()));
  }
  std::vector<IndexEntry> entries;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory()) continue;
    const fs::path report = e.path() / "report.html";
    if (!fs::is_regular_file(report)) continue;
    std::string text;
    try {
      text = detail::read_file_bytes(report);
    } catch (const NumericalError&) {
      continue;
    }
    IndexEntry entry;
    entry.name = e.path().filename().string();
    entry.title = html_unescape(between(text, "<title>", "</title>"));
    if (entry.title.empty()) entry.title = entry.name;
    entry.summary = html_unescape(between(text, "<meta name=\"quadlab-summary\" content=\"", "\""));
    entry.href = relative_link(report, dir);
    entries.push_back(std::move(entry));
  }
  std::sort(entries.begin(), entries.end(), [](const IndexEntry& a, const IndexEntry& b) { return a.name < b.name; });

  std::string h = page_head("quadlab — study reports", fmt::format("{} reports", entries.size()));
  h += "<header class=\"top\"><h1>quadlab — study reports</h1>\n";
  h += "<p class=\"meta\">" + html_escape("Index written " + utc_timestamp()) + "</p></header>\n";
  if (entries.empty()) {
    h += "<p>No report was found in this directory (expected <code>*/report.html</code>).</p>\n";
  } else {
    h += "<div class=\"table-wrap\"><table>\n<thead><tr><th scope=\"col\">study</th><th scope=\"col\">report</th>"
         "<th scope=\"col\">summary</th></tr></thead>\n<tbody>\n";
    for (const auto& en : entries) {
      h += fmt::format("<tr><td>{}</td><td><a href=\"{}\">{}</a></td><td>{}</td></tr>\n", html_escape(en.name),
                       en.href, html_escape(en.title), html_escape(en.summary));
    }
    h += "</tbody></table></div>\n";
  }
  h += "<footer>Generated by quadlab " QUADLAB_VERSION ".</footer>\n</main>\n</body>\n</html>\n";
  io::write_file_atomic(dir / "index.html", h);
  return entries;
}

}  // namespace quadlab::report
