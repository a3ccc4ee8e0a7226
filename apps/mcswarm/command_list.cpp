// `mcswarm list`: every extension point (link models, MAC protocols, cohesion policies), its
// alternatives, and the values of each alternative's keys that a run of the given config would use
// with that alternative selected. All of it comes from the key table (experiment/config_reference.hpp).
#include <fmt/core.h>

#include <memory>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/experiment/config_reference.hpp"

namespace mcswarm::cli {
namespace {

void add_list_command(CLI::App& app) {
  auto options = std::make_shared<ConfigOptions>();
  CLI::App* command = app.add_subcommand(
      "list",
      "List every extension point (link models, MAC protocols, cohesion policies), its alternatives, and the values "
      "of their keys that a run of the config would use (* marks the selected one). Select one with --set, e.g. "
      "--set radio.link.model=unit-disc");
  options->add_config_and_set(*command);
  command->callback([options] { fmt::print("{}", extension_list_text(options->source())); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(90, mcswarm::cli::add_list_command)
