// The CLI is a thin shell over the library: each command family lives in its own file in this
// folder and registers itself with QUADLAB_REGISTER_COMMANDS. A command callback reads its
// inputs, calls the library, and returns one JSON object; main() prints it and maps errors to
// exit codes (InputError → 2, NumericalError → 1).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "quadlab/io/json.h"

namespace quadlab::cli {

using io::Json;

/// Options shared by every command.
struct GlobalOptions {
  bool pretty = false;  ///< indent the JSON output
};

/// What a command returns: the JSON to print on standard output.
using Action = std::function<Json()>;

/// Adds `action` as the callback of subcommand `cmd`: main runs it after parsing and prints its
/// result.
void set_action(CLI::App* cmd, Action action);

/// A registration function adds one command family (e.g. "lti") to the top-level app.
using Registrar = void (*)(CLI::App& app, GlobalOptions& global);

/// Registers `fn`, ordered by `order` in --help. Called at static-initialisation time by
/// QUADLAB_REGISTER_COMMANDS.
bool register_commands(int order, Registrar fn);

/// Reads a system from `--in` (a file or "-"), adding the file name to error messages.
lti::StateSpace read_system(const std::string& path);

/// Reads a JSON object from a file ("-" for stdin).
Json read_object(const std::string& path);

}  // namespace quadlab::cli

#define QUADLAB_CLI_CONCAT2(a, b) a##b
#define QUADLAB_CLI_CONCAT(a, b) QUADLAB_CLI_CONCAT2(a, b)
#define QUADLAB_REGISTER_COMMANDS(order, fn)                                           \
  static const bool QUADLAB_CLI_CONCAT(quadlab_registered_, __LINE__) [[maybe_unused]] = \
      ::quadlab::cli::register_commands(order, fn)
