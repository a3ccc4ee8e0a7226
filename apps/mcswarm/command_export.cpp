// `mcswarm export`: a result store as tidy CSV (runs.csv, series.csv) for pandas and R, optionally
// only the runs that --where selects.
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "command.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/result_store.hpp"

namespace mcswarm::cli {
namespace {

struct ExportOptions {
  std::string database;
  std::string directory;
  std::vector<std::string> where;
};

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* command = app.add_subcommand(
      "export",
      "Write a result store as CSV: runs.csv (run_id, policy, k, seed, behaviour_version, every config key whose "
      "value differs between runs) and series.csv (run_id, time_s and the metric columns of `mcswarm run`)");
  command->add_option("--db", options->database, "The result store (SQLite)")->required()->check(CLI::ExistingFile);
  command->add_option("--csv", options->directory, "Folder to write runs.csv and series.csv into (created)")
      ->required();
  command->add_option("--where", options->where,
                      "Only the runs with these values, e.g. policy=mixed,k=0.25: short names policy, k, seed, "
                      "behaviour_version, or any dotted key of the runs' config (repeatable: all must hold)");
  command->callback([options] {
    prepare_output_directory(options->directory, "--csv folder");
    const ResultStore store = ResultStore::open_existing(options->database);
    for (const std::string& warning : store.warnings()) fmt::print(stderr, "mcswarm: warning: {}\n", warning);
    RunFilter filter;
    for (const std::string& text : options->where)
      for (RunCondition& condition : RunFilter::parse(text).conditions) filter.conditions.push_back(std::move(condition));
    const std::size_t runs = store.export_csv(options->directory, filter);
    fmt::print("wrote {}/runs.csv and {}/series.csv ({} runs)\n", options->directory, options->directory, runs);
  });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(50, mcswarm::cli::add_export_command)
