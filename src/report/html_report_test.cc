#include "quadlab/report/html_report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "quadlab/core/error.h"
#include "quadlab/report/plots.h"
#include "report/xml_check.h"

namespace quadlab::report {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::current_path() / "report_test_out" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

RenderedFigure small_figure(const fs::path& dir, const std::string& name) {
  Figure f = time_response_figure(name, {0.0, 0.5, 1.0}, {{"y", {0.0, 0.8, 1.0}}}, "y [m]");
  return render_figure(f, dir / "figures" / name);
}

TEST(HtmlReport, EscapesEveryTextAndEchoesTheStudyFile) {
  const fs::path dir = fresh_dir("escape");
  HtmlReport r("Study <1> & \"friends\"", "sub <i>");
  r.heading("Results & <b>more</b>");
  r.paragraph("a < b and c > d & 'e'\n\nsecond paragraph");
  r.warning("<script>alert(1)</script>");
  r.results({"Table <x>", {{"K<sub>", "1.79 & 0.18", "1.7964", Verdict::kReproduced, "<note>"}}});
  r.table({"gains", {"col<1>", "value"}, {{"a&b", "−2.08"}}});
  r.code("matrix <A>", "[0 1; -260 <-26>]");
  RunInfo info;
  info.date = "2026-12-13T12:00:00Z";
  info.seed = 42;
  info.study_name = "study<>.yaml";
  info.study_text = "plant:\n  name: \"<rig> & co\"\n";
  info.versions = {{"quadlab", "0.1.0"}};
  r.run_info(info);
  const std::string html = r.html(dir);
  for (const char* raw : {"<1>", "<b>more", "<script>", "<x>", "K<sub>", "<note>", "col<1>", "a&b", "<A>",
                          "<-26>", "<rig>", "study<>", "<i>"}) {
    EXPECT_EQ(html.find(raw), std::string::npos) << raw << " appears unescaped";
  }
  EXPECT_NE(html.find("Study &lt;1&gt; &amp; &quot;friends&quot;"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("name: &quot;&lt;rig&gt; &amp; co&quot;"), std::string::npos);
  EXPECT_EQ(count(html, "<p>"), 2u);  // the paragraph split at the blank line
  EXPECT_NE(html.find("✔ reproduced"), std::string::npos);
  EXPECT_NE(html.find("seed 42"), std::string::npos);
  EXPECT_NE(html.find("2026-12-13T12:00:00Z"), std::string::npos);
  // The document is well formed as XML too (it is written as XHTML-compatible HTML, apart from
  // the HTML5 doctype, which the checker accepts).
  EXPECT_EQ(quadlab::testing::xml_wellformed_error(html), "");
}

TEST(HtmlReport, IsSelfContainedWithInlineSvgFiguresAndUniqueIds) {
  const fs::path dir = fresh_dir("selfcontained");
  const auto f1 = small_figure(dir, "first");
  const auto f2 = small_figure(dir, "second");
  HtmlReport r("Two figures");
  r.heading("Figures").figure(f1, "The first").figure(f2);
  const fs::path path = r.write(dir / "report.html");
  const std::string html = slurp(path);
  EXPECT_EQ(quadlab::testing::xml_wellformed_error(html), "");
  EXPECT_EQ(count(html, "<svg"), 2u);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("src=\""), std::string::npos);
  EXPECT_EQ(html.find("http://www.w3.org/1999/xlink\" href"), std::string::npos);
  // Every id is unique in the page (gnuplot reuses the same ids in every SVG).
  const std::regex id_re(R"re(\sid=["']([^"']+)["'])re");
  std::set<std::string> ids;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), id_re); it != std::sregex_iterator(); ++it) {
    EXPECT_TRUE(ids.insert((*it)[1]).second) << "duplicate id " << (*it)[1];
  }
  EXPECT_TRUE(ids.count("f1-gnuplot_canvas"));
  EXPECT_TRUE(ids.count("f2-gnuplot_canvas"));
  // Every #reference points at an id of the page.
  const std::regex ref_re(R"re(href=["']#([^"']+)["'])re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref_re); it != std::sregex_iterator(); ++it) {
    EXPECT_TRUE(ids.count((*it)[1])) << "dangling reference #" << (*it)[1];
  }
  // Links to the PNG and CSV beside it, relative to the report.
  EXPECT_NE(html.find("href=\"figures/first.png\""), std::string::npos);
  EXPECT_NE(html.find("href=\"figures/first.csv\""), std::string::npos);
  EXPECT_NE(html.find("Figure 1.</strong> The first"), std::string::npos);
  EXPECT_NE(html.find("Figure 2.</strong> second"), std::string::npos);
}

TEST(HtmlReport, CountsVerdictsAndRejectsRaggedTables) {
  HtmlReport r("counts");
  r.results({"t", {{"a", "1", "1", Verdict::kReproduced, ""},
                   {"b", "2", "3", Verdict::kNotReproduced, ""},
                   {"c", "4", "", Verdict::kNoReference, ""}}});
  r.warning("w");
  const auto c = r.counts();
  EXPECT_EQ(c.reproduced, 1u);
  EXPECT_EQ(c.not_reproduced, 1u);
  EXPECT_EQ(c.no_reference, 1u);
  EXPECT_EQ(c.warnings, 1u);
  const std::string html = r.html(".");
  EXPECT_NE(html.find("content=\"1 reproduced, 1 not reproduced, 1 without thesis value, 1 warning\""),
            std::string::npos);
  EXPECT_NE(html.find("✘ not reproduced"), std::string::npos);
  EXPECT_THROW(r.table({"ragged", {"a", "b"}, {{"1"}}}), InputError);
  EXPECT_THROW(r.heading("h", 1), InputError);
  EXPECT_THROW(r.figure(RenderedFigure{}), InputError);
}

TEST(HtmlReport, MissingOrForeignSvgIsANumericalError) {
  const fs::path dir = fresh_dir("badsvg");
  RenderedFigure f;
  f.svg = dir / "missing.svg";
  HtmlReport r("bad");
  r.figure(f);
  EXPECT_THROW(r.html(dir), NumericalError);
  EXPECT_THROW(inline_svg("<svg><script>x()</script></svg>", "p-", "x"), NumericalError);
  EXPECT_THROW(inline_svg("<svg><image href=\"https://example.org/a.png\"/></svg>", "p-", "x"), NumericalError);
  EXPECT_THROW(inline_svg("not an svg", "p-", "x"), NumericalError);
  const std::string s = inline_svg("<?xml version=\"1.0\"?>\n<svg id='a'><use href=\"#a\"/><g fill=\"url(#a)\"/></svg>", "p-", "lbl");
  EXPECT_EQ(s, "<svg role=\"img\" aria-label=\"lbl\" id='p-a'><use href=\"#p-a\"/><g fill=\"url(#p-a)\"/></svg>");
}

TEST(HtmlReport, IndexLinksTheReportsOfTheSubdirectories) {
  const fs::path dir = fresh_dir("index");
  EXPECT_TRUE(write_index(dir).empty());
  EXPECT_NE(slurp(dir / "index.html").find("No report was found"), std::string::npos);

  HtmlReport a("1-DOF rig <study>");
  a.results({"t", {{"K", "1", "1", Verdict::kReproduced, ""}}});
  a.write(dir / "1dof" / "report.html");
  HtmlReport b("6-DOF quadrotor");
  b.warning("not stabilizable");
  b.write(dir / "6dof" / "report.html");
  fs::create_directories(dir / "empty");  // no report: not listed

  const auto entries = write_index(dir);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].name, "1dof");
  EXPECT_EQ(entries[0].title, "1-DOF rig <study>");
  EXPECT_EQ(entries[0].href, "1dof/report.html");
  EXPECT_EQ(entries[0].summary, "1 reproduced, 0 not reproduced, 0 without thesis value, 0 warnings");
  EXPECT_EQ(entries[1].summary, "0 reproduced, 0 not reproduced, 0 without thesis value, 1 warning");
  const std::string index = slurp(dir / "index.html");
  EXPECT_EQ(quadlab::testing::xml_wellformed_error(index), "");
  EXPECT_NE(index.find("<a href=\"1dof/report.html\">1-DOF rig &lt;study&gt;</a>"), std::string::npos);
  EXPECT_NE(index.find("<a href=\"6dof/report.html\">"), std::string::npos);
  EXPECT_THROW(write_index(dir / "nonexistent"), InputError);
}

TEST(HtmlReport, VersionsAndTimestamp) {
  const auto v = default_versions();
  ASSERT_GE(v.size(), 3u);
  EXPECT_EQ(v[0].first, "quadlab");
  EXPECT_EQ(v[0].second, QUADLAB_VERSION);
  EXPECT_TRUE(std::regex_match(utc_timestamp(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
}

}  // namespace
}  // namespace quadlab::report
