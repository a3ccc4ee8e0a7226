// `mcswarm plot`: the paper's figures and the coverage table from a result store.
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "command.hpp"
#include "mcswarm/core/output_file.hpp"
#include "plot_script.hpp"

namespace mcswarm::cli {
namespace {

struct PlotOptions {
  std::string database;
  std::string out;
  std::optional<std::string> maps;
};

void add_plot_command(CLI::App& app) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* command = app.add_subcommand(
      "plot",
      "Draw the figures (PNG and PDF) from a result store: coverage over time per k (the paper's Figures 4 and 5, "
      "median and interquartile range), PDR against distance (Figure 3), time in HI, and the coverage table");
  command->add_option("--db", options->database, "The result store (SQLite)")->required()->check(CLI::ExistingFile);
  command->add_option("--out", options->out, "Folder for the figures and tables (created)")->required();
  command->add_option("--maps", options->maps,
                      "Folder of map snapshots (map_<label>.csv, arena.json) for Figure 1, as `mcswarm reproduce` "
                      "writes them")
      ->check(CLI::ExistingDirectory);
  command->callback([options] {
    prepare_output_directory(options->out, "--out folder");
    std::optional<std::filesystem::path> maps;
    if (options->maps) maps = *options->maps;
    run_plot_script(options->database, options->out, maps);
    fmt::print("figures and tables in {}\n", options->out);
  });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(60, mcswarm::cli::add_plot_command)
