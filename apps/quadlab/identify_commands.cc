// `quadlab identify ...`: system identification from bench data.
#include <fmt/format.h>

#include <optional>

#include "command.h"
#include "quadlab/core/error.h"
#include "quadlab/ident/thrust_curve.h"
#include "quadlab/io/table.h"

namespace quadlab::cli {
namespace {

// The unit a column name announces by its suffix ("thrust_mN" → mN), if any.
std::optional<std::string> unit_suffix(const std::string& column) {
  for (const char* u : {"mN", "gf", "N", "g"}) {
    const std::string s = std::string("_") + u;
    if (column.size() > s.size() && column.compare(column.size() - s.size(), s.size(), s) == 0) {
      return std::string(u);
    }
  }
  return std::nullopt;
}

void register_identify(CLI::App& app, GlobalOptions&) {
  auto* identify = app.add_subcommand("identify", "System identification from bench data");
  identify->require_subcommand(1);

  static std::string data, signal_col, thrust_col, sigma_col, thrust_unit;
  static bool no_grouping = false;
  auto* thrust = identify->add_subcommand(
      "thrust",
      "Thrust curve of one motor: thrust = slope·signal + intercept by least squares (OLS; WLS as "
      "eq. 2.38 with a sigma column; repeated signals grouped into mean ± sd/√n and weighted). "
      "Output in N and N/us.");
  thrust->add_option("--data", data, "CSV/TSV file with the thrust-stand data")->required();
  thrust->add_option("--signal", signal_col, "Signal column [us] (header name or 1-based number)")
      ->required();
  thrust->add_option("--thrust", thrust_col, "Thrust column (header name or 1-based number)")
      ->required();
  thrust->add_option("--sigma", sigma_col,
                     "Column of per-point standard deviations (same unit as thrust): weighted LS");
  thrust->add_option("--thrust-unit", thrust_unit,
                     "Unit of the thrust (and sigma) column: mN, N, g or gf. Default: the column "
                     "name's suffix (thrust_mN → mN), else N")
      ->check(CLI::IsMember({"mN", "N", "g", "gf"}));
  thrust->add_flag("--no-grouping", no_grouping, "Do not group repeated signals (plain OLS)");
  set_action(thrust, [] {
    const io::Table t = io::read_table(data);
    const Vector x = t.column(signal_col);
    const Vector y = t.column(thrust_col);
    std::optional<Vector> s;
    if (!sigma_col.empty()) s = t.column(sigma_col);
    std::string unit = thrust_unit;
    if (unit.empty()) {
      const auto idx = t.column_index(thrust_col);
      const auto suffix = t.names.empty() ? std::nullopt
                                          : unit_suffix(t.names[static_cast<std::size_t>(idx)]);
      unit = suffix.value_or("N");
    }
    ident::ThrustCurveOptions opt;
    opt.unit = ident::parse_thrust_unit(unit);
    opt.grouping = no_grouping ? ident::Grouping::kNone : ident::Grouping::kAuto;
    ident::ThrustCurve c;
    try {
      c = ident::fit_thrust_curve(x, y, s, opt);
    } catch (const InputError& e) {
      throw with_context(e, data);
    }
    Json groups = Json::array();
    for (const auto& g : c.groups) {
      groups.push_back({{"signal_us", g.signal_us},
                        {"mean_N", g.mean_N},
                        {"sigma_N", g.sigma_N},
                        {"count", g.count}});
    }
    return Json{{"slope", c.fit.slope},
                {"intercept", c.fit.intercept},
                {"slope_se", io::number_or_null(c.fit.slope_se)},
                {"intercept_se", io::number_or_null(c.fit.intercept_se)},
                {"r2", c.fit.r2},
                {"n", c.fit.n},
                {"rows", c.rows},
                {"unit", "N"},
                {"slope_unit", "N/us"},
                {"input_unit", ident::to_string(opt.unit)},
                {"method", c.method},
                {"residuals_N", io::vector_to_json(c.fit.residuals)},
                {"groups", groups},
                {"warnings", t.warnings}};
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(30, register_identify);

}  // namespace quadlab::cli
