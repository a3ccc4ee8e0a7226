// `mcswarm export`: a result store as tidy CSV (runs.csv, series.csv) for pandas and R.
#include <fmt/format.h>

#include <memory>

#include "command.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/result_store.hpp"

namespace mcswarm::cli {
namespace {

struct ExportOptions {
  std::string database;
  std::string directory;
};

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* command = app.add_subcommand(
      "export",
      "Write a result store as CSV: runs.csv (run_id, policy, k, seed, every swept parameter) and series.csv "
      "(run_id, time_s and the metric columns of `mcswarm run`), sorted by run and time");
  command->add_option("--db", options->database, "The result store (SQLite)")->required()->check(CLI::ExistingFile);
  command->add_option("--csv", options->directory, "Folder to write runs.csv and series.csv into (created)")
      ->required();
  command->callback([options] {
    prepare_output_directory(options->directory, "--csv folder");
    const ResultStore store = ResultStore::open_existing(options->database);
    store.export_csv(options->directory);
    fmt::print("wrote {}/runs.csv and {}/series.csv ({} runs)\n", options->directory, options->directory,
               store.finished_run_ids().size());
  });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(50, mcswarm::cli::add_export_command)
