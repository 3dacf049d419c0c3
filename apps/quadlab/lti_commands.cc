// `quadlab lti ...`: analysis, discretization and time responses of state-space systems.
#include <fmt/format.h>

#include "command.h"
#include "quadlab/lti/analysis.h"

namespace quadlab::cli {
namespace {

Json rank_json(const Matrix& M, const Eigen::Index n) {
  const auto r = lti::numerical_rank(M);
  return Json{{"rank", r.rank},
              {"n", n},
              {"tolerance", r.tolerance},
              {"singular_values", io::vector_to_json(r.singular_values)},
              {"matrix", io::matrix_to_json(M)}};
}

void register_lti(CLI::App& app, GlobalOptions&) {
  auto* lti = app.add_subcommand("lti", "Linear time-invariant systems: analysis, c2d, responses");
  lti->require_subcommand(1);
  static std::string in;  // options outlive registration: CLI11 binds by reference

  auto* poles = lti->add_subcommand("poles", "Poles of a system (eigenvalues of A) as [re, im]");
  poles->add_option("--in", in, "System JSON file {A, B, C, D, Ts} ('-' for stdin)")->required();
  set_action(poles, [] {
    const auto sys = read_system(in);
    return Json{{"poles", io::complex_to_json(lti::poles(sys))}};
  });

  auto* dcgain = lti->add_subcommand("dcgain", "Steady-state gain (Inf where an integrator is excited)");
  dcgain->add_option("--in", in, "System JSON file ('-' for stdin)")->required();
  set_action(dcgain, [] {
    const auto sys = read_system(in);
    return Json{{"dcgain", io::matrix_to_json(lti::dc_gain(sys))}};
  });

  auto* ctrb = lti->add_subcommand(
      "ctrb", "Controllability matrix [B AB ... A^(n-1)B] and its numerical rank (SVD, tol = max(size)·σmax·eps)");
  ctrb->add_option("--in", in, "System JSON file ('-' for stdin)")->required();
  set_action(ctrb, [] {
    const auto sys = read_system(in);
    return rank_json(lti::ctrb(sys.A(), sys.B()), sys.nx());
  });

  auto* obsv = lti->add_subcommand(
      "obsv", "Observability matrix [C; CA; ...; CA^(n-1)] and its numerical rank");
  obsv->add_option("--in", in, "System JSON file ('-' for stdin)")->required();
  set_action(obsv, [] {
    const auto sys = read_system(in);
    return rank_json(lti::obsv(sys.A(), sys.C()), sys.nx());
  });
}

}  // namespace

QUADLAB_REGISTER_COMMANDS(10, register_lti);

}  // namespace quadlab::cli
