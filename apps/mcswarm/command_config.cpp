// `mcswarm config show`: the effective config as TOML (every key with the value a run would use);
// `mcswarm config docs`: the reference of every key (docs/config.md), both from the key table.
#include <fmt/core.h>

#include <memory>
#include <string>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/config_reference.hpp"

namespace mcswarm::cli {
namespace {

struct ConfigCommandOptions {
  ConfigOptions config;
  std::string out;
};

// To --out (complete or not at all) or to standard output.
void emit(const std::string& text, const std::string& out) {
  if (out.empty()) {
    fmt::print("{}", text);
  } else {
    write_file_atomically(out, text, "--out file");
  }
}

void add_config_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("config", "Show the effective config, or the reference of every key");
  command->require_subcommand(1);

  auto show = std::make_shared<ConfigCommandOptions>();
  CLI::App* show_command = command->add_subcommand(
      "show",
      "Print the effective config as TOML: every key with the value a run would use (defaults filled in, only the "
      "selected alternatives' keys), then the sweep. The output is a config: --config accepts it");
  show->config.add_to(*show_command);
  show_command->add_option("--out", show->out, "Write to this file instead of standard output")->type_name("FILE");
  show_command->callback([show] { emit(config_show_text(show->config.source()), show->out); });

  auto docs = std::make_shared<ConfigCommandOptions>();
  CLI::App* docs_command = command->add_subcommand(
      "docs", "Print the reference of every config key as Markdown (docs/config.md is this output; `make docs`)");
  docs_command->add_option("--out", docs->out, "Write to this file instead of standard output")->type_name("FILE");
  docs_command->callback([docs] { emit(config_reference_markdown(), docs->out); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(80, mcswarm::cli::add_config_command)
