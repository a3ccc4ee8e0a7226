// `mcswarm reproduce`: the main job. The paper's whole study from the built-in config, then every
// figure and table, in one folder:
//   <out>/results.sqlite   the result store (resumable: run the command again after an interruption)
//   <out>/csv/             runs.csv and series.csv
//   <out>/maps/            Figure 1's map snapshots (CSV, SVG) and the arena they ran on
//   <out>/figures/         the figures (PNG, PDF) and coverage_table.{md,csv}
#include <fmt/format.h>

#include <memory>

#include "arena_json.hpp"
#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/map_snapshots.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "plot_script.hpp"
#include "sweep_options.hpp"

namespace mcswarm::cli {
namespace {

struct ReproduceOptions {
  ConfigOptions config;
  StudyCliOptions study;
  std::string out = "results";
};

void write_arena_json(const std::filesystem::path& path, const Arena& arena) {
  write_file_atomically(path, arena_to_json(arena).dump(1) + '\n', "arena file");
}

void reproduce(const ReproduceOptions& options) {
  const std::filesystem::path out = options.out;
  prepare_output_directory(out, "--out folder");
  const ConfigSource source = options.config.source();
  const std::string database = (out / "results.sqlite").string();

  fmt::print("1/4 study: every run of the sweep into {}\n", database);
  std::fflush(stdout);
  report_study(run_study_with_progress(source, options.study, database), database);

  fmt::print("2/4 export: CSV into {}\n", (out / "csv").string());
  ResultStore::open_existing(database).export_csv(out / "csv");

  fmt::print("3/4 maps: Figure 1 (constant and no cohesion, perfect network, 95 s) into {}\n", (out / "maps").string());
  const ExperimentConfig config = parse_config(options.study.apply(source));
  write_arena_json(out / "maps" / "arena.json", write_map_snapshots(config, out / "maps"));

  fmt::print("4/4 figures and tables into {}\n", (out / "figures").string());
  std::fflush(stdout);
  run_plot_script(database, out / "figures", out / "maps");
  fmt::print("done: {}/figures/coverage_table.md has the medians and quartiles\n", out.string());
}

void add_reproduce_command(CLI::App& app) {
  auto options = std::make_shared<ReproduceOptions>();
  CLI::App* command = app.add_subcommand(
      "reproduce",
      "The main job: run the paper's study (4 cohesion policies x k in {1/8, 1/4, 1/2, 1} x 100 arenas x 1200 s) from "
      "the built-in config and draw every figure and table into one folder; resumable");
  options->config.add_to(*command, /*run_overrides=*/false);
  command->add_option("--out", options->out, "Results folder")->capture_default_str();
  options->study.add_to(*command);
  command->callback([options] { reproduce(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(5, mcswarm::cli::add_reproduce_command)
