// The rig-1dof study's figures and report.html (issue 6): every expected figure exists as valid
// SVG (well-formed XML with a plotted series), PNG and CSV; the figures' data CSV holds the same
// numbers as results.json and the series CSVs; the report is self-contained and carries the result
// tables. Also: the shipped synthetic log is byte-identical to a regeneration (issue 4 evidence).
//
// The study runs once with short scenarios (schedule cut to 8 s, comparison 2 s) to stay fast.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "quadlab/studies/rig_1dof.h"
#include "report/figure_check.h"
#include "report/xml_check.h"

namespace quadlab::studies {
namespace {

namespace fs = std::filesystem;
using io::Json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string study_path() { return std::string(QUADLAB_SOURCE_DIR) + "/examples/rig-1dof/study.yaml"; }

Rig1DofStudy short_study() {
  Rig1DofStudy s = load_rig_1dof(io::ConfigNode::load_file(study_path()));
  for (auto& sc : s.scenarios) sc.duration_s = std::min(sc.duration_s, sc.reference_kind == "schedule" ? 8.0 : 3.0);
  s.comparison_duration_s = 2.0;
  return s;
}

struct ReportRun {
  StudyOutput out;
  fs::path dir;
};

const ReportRun& run() {
  static const ReportRun r = [] {
    ReportRun x;
    RigRunOptions o;
    o.report = true;
    x.out = run_rig_1dof_study(short_study(), o);
    x.dir = fs::temp_directory_path() / ("quadlab-rig-report-test-" + std::to_string(::getpid()));
    fs::remove_all(x.dir);
    write_study_output(x.out, x.dir);
    return x;
  }();
  return r;
}

// Rows of a figure CSV ("subplot,series,x,y") of one series, as (x, y). Series names are quoted
// by the writer when they contain a comma or a quote.
std::vector<std::pair<double, double>> csv_series(const std::string& csv, int subplot, const std::string& prefix) {
  std::vector<std::pair<double, double>> o;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto c1 = line.find(',');
    if (std::stoi(line.substr(0, c1)) != subplot) continue;
    std::string rest = line.substr(c1 + 1), name;
    if (!rest.empty() && rest[0] == '"') {
      std::size_t i = 1;
      for (; i < rest.size(); ++i) {
        if (rest[i] == '"' && i + 1 < rest.size() && rest[i + 1] == '"') {
          name += '"';
          ++i;
        } else if (rest[i] == '"') {
          break;
        } else {
          name += rest[i];
        }
      }
      rest = rest.substr(i + 2);
    } else {
      const auto c = rest.find(',');
      name = rest.substr(0, c);
      rest = rest.substr(c + 1);
    }
    if (name.rfind(prefix, 0) != 0) continue;
    const auto c = rest.find(',');
    o.emplace_back(std::stod(rest.substr(0, c)), std::stod(rest.substr(c + 1)));
  }
  return o;
}

const std::vector<std::string> kFigures = {
    "fig12_motor_curves", "fig13_fit_lines",          "fig14_open_loop",         "pole_zero_maps",
    "fig15_closed_loop",  "published_vs_physical",    "fig16_discrete",          "fig17_manual_disturbances",
    "fig18_reference_schedule", "fig19_schedule_response", "sim_step_25deg",     "sim_impulse_25deg",
    "fig19_log_vs_model", "controllers_compared"};

TEST(RigReport, EveryFigureIsValidSvgPngAndCsv) {
  const ReportRun& r = run();
  for (const auto& stem : kFigures) {
    EXPECT_EQ(quadlab::testing::figure_files_problem(r.dir / "figures" / stem), "") << stem;
  }
  // nothing else under figures/ (3 files per figure)
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(r.dir / "figures")) n += e.is_regular_file();
  EXPECT_EQ(n, 3 * kFigures.size());
}

TEST(RigReport, ThrustFigureDataMatchesTheIdentification) {
  const ReportRun& r = run();
  const Json& m = r.out.results["identification"]["motors"];
  const std::string csv = slurp(r.dir / "figures" / "fig13_fit_lines.csv");
  for (int i = 0; i < 2; ++i) {
    // subplot i+1: the LS line drawn in mN must have the fitted slope and intercept.
    const auto line = csv_series(csv, i + 1, "LS line");
    ASSERT_GE(line.size(), 2u);
    const double slope = (line.back().second - line.front().second) / (line.back().first - line.front().first);
    // 17 significant digits in the CSV; the slope from two points of a line at ~1e3 mN is exact
    // to ~1e-12 relative.
    EXPECT_NEAR(slope, m[i]["slope_mN_per_us"].get<double>(), 1e-9);
    EXPECT_NEAR(line.front().second - slope * line.front().first, m[i]["intercept_mN"].get<double>(), 1e-6);
    // residual subplot (i+3): the residuals of results.json, converted to mN
    const auto res = csv_series(csv, i + 3, "residual");
    const Json& rn = m[i]["residuals_N"];
    ASSERT_EQ(res.size(), rn.size());
    for (std::size_t k = 0; k < res.size(); ++k) EXPECT_NEAR(res[k].second, 1e3 * rn[k].get<double>(), 1e-9);
  }
}

TEST(RigReport, DiscreteAndClosedLoopFigureDataMatchTheSeries) {
  const ReportRun& r = run();
  const std::string csv = slurp(r.dir / "figures" / "fig16_discrete.csv");
  // The Tustin 0.01 s series (subplot 1) is the discretization CSV's discrete response.
  const auto fig = csv_series(csv, 1, "Ts = 0.01 s");
  std::istringstream series(slurp(r.dir / "discretization" / "tustin_0.01.csv"));
  std::string line;
  std::getline(series, line);
  std::size_t k = 0;
  while (std::getline(series, line) && k < fig.size()) {
    const double t = std::stod(line.substr(0, line.find(',')));
    const double y = std::stod(line.substr(line.find(',') + 1));
    EXPECT_NEAR(fig[k].first, t, 1e-12);
    EXPECT_NEAR(fig[k].second, y, 1e-8 * std::max(1.0, std::abs(y)));  // series CSV: 10 digits
    ++k;
  }
  EXPECT_EQ(k, fig.size());
  EXPECT_EQ(k, 201u);  // 2 s at 0.01 s
  // The legend carries the thesis error metric of results.json.
  EXPECT_NE(csv.find("Ts = 0.01 s: MAE 0.06329"), std::string::npos);
  // Figure 15: the unit step ends at 1 and peaks at 1.01 (1 % overshoot).
  const auto step = csv_series(slurp(r.dir / "figures" / "fig15_closed_loop.csv"), 1, "unit step");
  ASSERT_GT(step.size(), 1000u);
  double peak = 0.0;
  for (const auto& p : step) peak = std::max(peak, p.second);
  EXPECT_NEAR(peak, r.out.results["design"]["stepinfo"]["peak"].get<double>(), 1e-5);
  EXPECT_NEAR(step.back().second, 1.0, 1e-4);
}

TEST(RigReport, ReportIsSelfContainedWithResultTables) {
  const ReportRun& r = run();
  const std::string html = slurp(r.dir / "report.html");
  ASSERT_FALSE(html.empty());
  for (const char* s : {"Identification (Figures 12–13)", "4.026559", "0.2461", "Discretization (Figure 16)",
                        "Controllers compared on the same rig", "SYNTHETIC", "Explaining the experiment",
                        "figures/fig13_fit_lines.png", "figures/fig19_schedule_response.csv", "study: rig-1dof",
                        "✔ reproduced"}) {
    EXPECT_NE(html.find(s), std::string::npos) << s;
  }
  EXPECT_EQ(html.find("<script"), std::string::npos);
  // no external resource (the SVG namespace URIs are names, not requests)
  for (const char* ext : {"src=\"http", "href=\"http", "url(http", "@import"})
    EXPECT_EQ(html.find(ext), std::string::npos) << ext;
  // one inline SVG per figure, each well-formed XML on its own
  std::size_t count = 0, pos = 0;
  while ((pos = html.find("<svg", pos)) != std::string::npos) {
    const auto end = html.find("</svg>", pos);
    ASSERT_NE(end, std::string::npos);
    EXPECT_EQ(quadlab::testing::xml_wellformed_error(html.substr(pos, end + 6 - pos)), "") << "svg " << count;
    ++count;
    pos = end;
  }
  EXPECT_EQ(count, kFigures.size());
}

TEST(RigReport, WithoutTheOptionNoFigures) {
  const StudyOutput o = run_rig_1dof_study(short_study());
  for (const auto& [name, content] : o.files) {
    EXPECT_NE(name.rfind("figures/", 0), 0u) << name;
    EXPECT_NE(name, "report.html");
  }
}

TEST(RigSyntheticLog, RegeneratedLogIsByteIdenticalToTheShippedOne) {
  const Rig1DofStudy s = load_rig_1dof(io::ConfigNode::load_file(study_path()));
  const std::string a = make_synthetic_log(s);
  const std::string b = make_synthetic_log(s);
  EXPECT_EQ(a, b);  // same seed, same bytes
  const std::string shipped = slurp(std::string(QUADLAB_SOURCE_DIR) + "/examples/rig-1dof/synthetic_log.tsv");
  ASSERT_EQ(a.size(), shipped.size());
  EXPECT_TRUE(a == shipped) << "regenerate with `quadlab rig-log examples/rig-1dof/study.yaml --out "
                               "examples/rig-1dof/synthetic_log.tsv` and say why in the commit";
}

}  // namespace
}  // namespace quadlab::studies
