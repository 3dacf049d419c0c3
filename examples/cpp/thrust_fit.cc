// Example: fit a motor's thrust curve thrust = slope·signal + intercept from a thrust-stand CSV.
//
//   Usage: thrust_fit FILE.csv [SIGNAL_COLUMN THRUST_COLUMN UNIT]
//   e.g.   thrust_fit examples/rig-1dof/thrust_motor4.csv signal_us thrust_mN mN
// The thesis's tables are labelled N but hold grams × 9.81, i.e. mN; the result is in N and N/µs.
#include <cstdio>
#include <exception>
#include <string>

#include "quadlab/core/error.h"
#include "quadlab/ident/thrust_curve.h"
#include "quadlab/io/table.h"

int main(int argc, char** argv) {
  using namespace quadlab;
  if (argc != 2 && argc != 5) {
    std::fprintf(stderr, "usage: %s FILE.csv [SIGNAL_COLUMN THRUST_COLUMN UNIT]\n", argv[0]);
    return 2;
  }
  try {
    const io::Table table = io::read_table(argv[1]);  // header, comments, delimiter detected
    const std::string signal_col = argc == 5 ? argv[2] : "1", thrust_col = argc == 5 ? argv[3] : "2";
    ident::ThrustCurveOptions options;
    options.unit = ident::parse_thrust_unit(argc == 5 ? argv[4] : "N");
    options.grouping = ident::Grouping::kNone;  // one mean per signal level: plain OLS (polyfit)
    const ident::ThrustCurve c =
        ident::fit_thrust_curve(table.column(signal_col), table.column(thrust_col), std::nullopt, options);
    std::printf("rows %zu method %s\n", c.rows, c.method.c_str());
    std::printf("slope_N_per_us %.12g intercept_N %.12g r2 %.12g\n", c.fit.slope, c.fit.intercept, c.fit.r2);
    std::printf("thrust_at_1300us_N %.12g\n", c.thrust_N(1300.0));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
