// `mcswarm merge OUT IN1 IN2 ...`: the stores of a job array's shards (or any stores of one study)
// into one.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "command.hpp"
#include "mcswarm/experiment/result_store.hpp"

namespace mcswarm::cli {
namespace {

struct MergeOptions {
  std::string output;
  std::vector<std::string> inputs;
  bool allow_mixed_versions = false;
};

void add_merge_command(CLI::App& app) {
  auto options = std::make_shared<MergeOptions>();
  CLI::App* command = app.add_subcommand(
      "merge",
      "Merge result stores of one study (e.g. the shards of `mcswarm sweep --shard I/N`) into OUT (created if "
      "missing): their base configs and behaviour versions must agree; runs stored twice with identical results are "
      "skipped, with different results the merge is refused; all or nothing");
  command->add_option("out", options->output, "The merged store (SQLite)")->required();
  command->add_option("inputs", options->inputs, "The stores to merge into it")->required();
  command->add_flag("--allow-mixed-versions", options->allow_mixed_versions,
                    "Merge stores holding runs of different behaviour versions");
  command->callback([options] {
    std::vector<std::filesystem::path> inputs(options->inputs.begin(), options->inputs.end());
    const MergeOutcome outcome =
        merge_stores(options->output, inputs, {.allow_mixed_versions = options->allow_mixed_versions});
    fmt::print("merged {} stores into {}: {} runs copied, {} already there with identical results\n", inputs.size(),
               options->output, outcome.copied, outcome.duplicates);
  });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(55, mcswarm::cli::add_merge_command)
