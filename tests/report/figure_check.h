// For tests of code that renders figures (the studies): checks the three files that
// report::render_figure writes for a stem — <stem>.svg well-formed with at least one plotted
// series drawn as path data, <stem>.png with the PNG signature and a plausible size, <stem>.csv
// with the header and at least one data row. Returns an empty string if all is well, else what is
// wrong (use: EXPECT_EQ(quadlab::testing::figure_files_problem(dir / "fig15_step"), "")).
#pragma once

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "report/xml_check.h"

namespace quadlab::testing {

inline std::string figure_files_problem(const std::filesystem::path& stem) {
  auto slurp = [](const std::filesystem::path& p, bool* ok) {
    std::ifstream in(p, std::ios::binary);
    *ok = static_cast<bool>(in);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  bool ok = false;
  const std::string base = stem.string();
  const std::string svg = slurp(base + ".svg", &ok);
  if (!ok) return base + ".svg is missing";
  if (const std::string e = xml_wellformed_error(svg); !e.empty()) return base + ".svg: " + e;
  if (svg.find("id=\"gnuplot_plot_1") == std::string::npos) return base + ".svg plots no series";
  static const std::regex path_el("<path[^>]* d='M[0-9.]+,[0-9.]+ L");
  if (!std::regex_search(svg, path_el)) return base + ".svg has no drawn path";
  const std::string png = slurp(base + ".png", &ok);
  if (!ok) return base + ".png is missing";
  if (png.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) return base + ".png is not a PNG";
  if (png.size() < 4000) return base + ".png is only " + std::to_string(png.size()) + " bytes";
  const std::string csv = slurp(base + ".csv", &ok);
  if (!ok) return base + ".csv is missing";
  if (csv.rfind("subplot,series,x,y", 0) != 0) return base + ".csv has no header";
  const auto first_newline = csv.find('\n');
  if (first_newline == std::string::npos || first_newline + 1 >= csv.size()) return base + ".csv has no data";
  return {};
}

}  // namespace quadlab::testing
