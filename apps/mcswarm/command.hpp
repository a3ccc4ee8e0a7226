// How a subcommand plugs into the mcswarm program.
//
// Each command_*.cpp file defines one subcommand and registers it with MCSWARM_COMMAND; main()
// builds the CLI11 application from the registry, sorted by `order` so that `mcswarm --help` lists
// the commands in a sensible reading order rather than link order.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace mcswarm::cli {

struct Command {
  int order;                           ///< position in --help
  std::function<void(CLI::App&)> add;  ///< adds the subcommand (options and callback) to the app
};

std::vector<Command>& command_registry();

struct CommandRegistration {
  CommandRegistration(int order, std::function<void(CLI::App&)> add) {
    command_registry().push_back({order, std::move(add)});
  }
};

}  // namespace mcswarm::cli

#define MCSWARM_CONCAT_INNER(a, b) a##b
#define MCSWARM_CONCAT(a, b) MCSWARM_CONCAT_INNER(a, b)
/// Registers `add_function(CLI::App&)` as a subcommand at position `order`.
#define MCSWARM_COMMAND(order, add_function)                                                   \
  namespace {                                                                                  \
  const ::mcswarm::cli::CommandRegistration MCSWARM_CONCAT(mcswarm_command_, __LINE__){order, \
                                                                                 add_function}; \
  }
