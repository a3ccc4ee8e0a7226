// mcswarm: the command-line front end of libmcswarm.
//
// Subcommands live in command_*.cpp; this file only assembles them and turns errors into a message
// on stderr and a non-zero exit status.
#include <algorithm>
#include <cstdio>
#include <exception>

#include <fmt/core.h>

#include "command.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::cli {

std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}

}  // namespace mcswarm::cli

int main(int argc, char** argv) {
  CLI::App app{
      "mcswarm " MCSWARM_VERSION
      ": a deterministic simulator of Pi-Puck swarms exploring an arena over a mixed-criticality TDMA radio\n"
      "(Signer & Gray, \"Adaptive Application Behaviour for Robot Swarms using Mixed-Criticality\", AREA 2023)."};
  app.set_version_flag("--version", MCSWARM_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto& registry = mcswarm::cli::command_registry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& command : registry) command.add(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const mcswarm::Error& e) {
    fmt::print(stderr, "mcswarm: error: {}\n", e.what());
    return e.kind() == mcswarm::ErrorKind::kUsage ? 2 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mcswarm: unexpected error: {}\n", e.what());
    return 2;
  }
  return 0;
}
