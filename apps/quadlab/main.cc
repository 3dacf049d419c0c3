// quadlab command-line entry point: builds the command tree from the registered families,
// parses, runs the selected action and prints its JSON result.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <utility>
#include <vector>

#include "command.h"
#include "quadlab/core/error.h"

namespace quadlab::cli {
namespace {

std::vector<std::pair<int, Registrar>>& registry() {
  static std::vector<std::pair<int, Registrar>> r;
  return r;
}

std::map<CLI::App*, Action>& actions() {
  static std::map<CLI::App*, Action> a;
  return a;
}

}  // namespace

bool register_commands(int order, Registrar fn) {
  registry().emplace_back(order, fn);
  return true;
}

void set_action(CLI::App* cmd, Action action) { actions()[cmd] = std::move(action); }

lti::StateSpace read_system(const std::string& path) {
  const Json j = io::read_json_file(path);
  try {
    return io::state_space_from_json(j);
  } catch (const InputError& e) {
    throw with_context(e, path == "-" ? "<stdin>" : path);
  }
}

Json read_object(const std::string& path) {
  Json j = io::read_json_file(path);
  if (!j.is_object()) {
    throw InputError(fmt::format("{}: expected a JSON object but found {}",
                                 path == "-" ? "<stdin>" : path, j.type_name()));
  }
  return j;
}

}  // namespace quadlab::cli

int main(int argc, char** argv) {
  using namespace quadlab;
  CLI::App app{
      "quadlab — quadrotor identification, control design, simulation and firmware.\n"
      "Every command reads files or inline JSON and prints one JSON object on standard output.\n"
      "Exit codes: 0 success, 1 numerical failure, 2 input error.",
      "quadlab"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(QUADLAB_VERSION));
  cli::GlobalOptions global;
  app.add_flag("--pretty", global.pretty, "Indent the JSON output");

  auto& reg = cli::registry();
  std::stable_sort(reg.begin(), reg.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, fn] : reg) fn(app, global);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  // The deepest selected subcommand that has an action.
  CLI::App* selected = &app;
  while (true) {
    auto subs = selected->get_subcommands();
    if (subs.empty()) break;
    selected = subs.front();
  }
  const auto it = cli::actions().find(selected);
  if (it == cli::actions().end()) {
    std::cerr << "quadlab: '" << selected->get_name()
              << "' needs a subcommand; see quadlab " << selected->get_name() << " --help\n";
    return 2;
  }
  try {
    const io::Json result = it->second();
    if (!result.is_null()) {
      std::cout << result.dump(global.pretty ? 2 : -1) << '\n';
      std::cout.flush();
    }
    return 0;
  } catch (const InputError& e) {
    std::cerr << "quadlab: error: " << e.what() << '\n';
    return 2;
  } catch (const NumericalError& e) {
    std::cerr << "quadlab: numerical failure: " << e.what() << '\n';
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "quadlab: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "quadlab: internal error: " << e.what() << '\n';
    return 1;
  }
}
