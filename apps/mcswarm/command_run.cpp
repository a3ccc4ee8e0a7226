// `mcswarm run`: one whole run of the exploration experiment, its per-second series as CSV, a
// summary, optionally a snapshot of one robot's map and a trace of the whole run.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/run.hpp"
#include "mcswarm/sim/map_picture.hpp"
#include "mcswarm/world/svg.hpp"

namespace mcswarm::cli {
namespace {

struct CommandOptions {
  ConfigOptions config;
  std::string out_csv;
  std::string trace;
  std::optional<double> trace_block_s;
  std::optional<double> snapshot_s;
  std::string snapshot_svg;
  std::string snapshot_csv;
  std::int64_t robot = 0;
  bool quiet = false;
};

void write_series_csv(const std::string& path, const std::vector<SecondSample>& series) {
  std::string text = metric_csv_header() + '\n';
  for (const SecondSample& sample : series) text += metric_csv_fields(sample) + '\n';
  write_file_atomically(path, text, "--out file");
}

void take_snapshot(const CommandOptions& options, const Simulation& simulation) {
  const auto& state = simulation.state();
  const ExplorationMap* robot_map = state.controller->map(NodeId(static_cast<NodeId::rep_type>(options.robot)));
  if (robot_map == nullptr) fail("--snapshot: the run's controller keeps no map");
  const ExplorationMap& map = *robot_map;
  if (!options.snapshot_svg.empty()) {
    const std::string title = fmt::format("seed {}  node{}  t = {} s  ({} cells known)", simulation.spec().settings.seed,
                                          options.robot, simulation.now().seconds(), map.known_count());
    write_svg_file(options.snapshot_svg, map_svg(simulation.spec().arena, map, state.bodies, options.robot, title));
  }
  if (!options.snapshot_csv.empty()) write_map_csv(options.snapshot_csv, map);
}

void print_summary(const ExperimentConfig& config, const Simulation& simulation) {
  const RunSummary summary = summarise(simulation);
  fmt::print("run: policy {}, k {}, seed {}, {} s simulated\n", cohesion_policy_name(config.cohesion), link_k(config.link),
             config.seed, simulation.now().seconds());
  fmt::print("coverage:");
  for (int second : {95, 300, 600, 1200}) {
    if (const auto value = coverage_at(simulation.series(), second)) fmt::print("  {} s {:.4f}", second, *value);
  }
  fmt::print("\n");
  if (!simulation.series().empty()) {
    fmt::print("coverage (union of free cells) at the end: {:.4f}\n", simulation.series().back().coverage_union);
  }
  fmt::print("time in HI: {:.2f}% of robot-time, {} switches to HI\n", 100.0 * summary.hi_time_fraction,
             summary.switches_to_hi);
  fmt::print("messages: {} payload frames sent, {} confirmed, {} expired\n", summary.messages_sent,
             summary.messages_confirmed, summary.messages_expired);
}

// Every flag checked and every output path prepared before the run starts, so that a long run
// never ends in an error that was known at its start.
void check_options(const CommandOptions& options, const ExperimentConfig& config) {
  const bool snapshot = !options.snapshot_svg.empty() || !options.snapshot_csv.empty();
  if (snapshot != options.snapshot_s.has_value()) {
    fail("--snapshot T needs --svg FILE or --map-csv FILE, and they need --snapshot T");
  }
  if (options.robot >= config.arena.robot_count) {
    fail("--robot {} does not exist: the run has robots 0..{}", options.robot, config.arena.robot_count - 1);
  }
  if (options.snapshot_s) {
    const double t = *options.snapshot_s;
    const double end = static_cast<double>(config.duration.count()) / kTicksPerSecond;
    if (!(std::isfinite(t) && t >= 0.0)) fail("--snapshot {}: expected a time in seconds >= 0", t);
    if (t > end) fail("--snapshot {} is after the end of the run ({} s)", t, end);
  }
  if (options.trace_block_s) {
    const double s = *options.trace_block_s;
    if (options.trace.empty()) fail("--trace-block needs --trace FILE");
    const double ticks = s * kTicksPerSecond;
    if (!(std::isfinite(s) && s > 0.0 && ticks <= std::numeric_limits<std::int32_t>::max() &&
          std::fabs(ticks - std::round(ticks)) < 1e-6 * std::max(1.0, ticks)))
      fail("--trace-block {}: expected seconds > 0 in whole ticks of 0.01 s, e.g. 60", s);
  }
  if (!options.out_csv.empty()) prepare_output_file(options.out_csv, "--out file");
  if (!options.snapshot_svg.empty()) prepare_output_file(options.snapshot_svg, "--svg file");
  if (!options.snapshot_csv.empty()) prepare_output_file(options.snapshot_csv, "--map-csv file");
  if (!options.trace.empty()) prepare_output_file(options.trace, "--trace file");
}

void run_command(const CommandOptions& options) {
  const ConfigSource source = options.config.source();
  const ExperimentConfig config = parse_config(source);
  check_options(options, config);
  RunOptions run;
  if (options.snapshot_s) {
    const Tick tick(static_cast<std::int64_t>(std::llround(*options.snapshot_s * kTicksPerSecond)));
    run.observer = [&options, tick](const Simulation& simulation) {
      if (simulation.now() == tick) take_snapshot(options, simulation);
    };
  }
  if (!options.trace.empty()) {
    TraceSettings settings;
    if (options.trace_block_s) settings.block_length = Ticks(std::llround(*options.trace_block_s * kTicksPerSecond));
    run.trace = TraceRequest{.path = options.trace, .config_text = effective_config_text(source, {}), .settings = settings};
  }
  const Simulation simulation = run_experiment(config, run);
  if (!options.out_csv.empty()) write_series_csv(options.out_csv, simulation.series());
  if (!options.quiet) print_summary(config, simulation);
  if (!options.trace.empty() && !options.quiet) fmt::print("trace: {} (watch it with: mcswarm view {})\n", options.trace, options.trace);
}

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<CommandOptions>();
  CLI::App* command = app.add_subcommand(
      "run", "Run the exploration experiment once (default 1200 s) and write its per-second metrics");
  options->config.add_to(*command);
  command->add_option("--out", options->out_csv,
                      "Write the per-second series as CSV (header row; columns time_s, coverage, coverage_union, "
                      "hi_fraction, messages_sent, messages_confirmed, messages_expired, false_occupied)");
  command->add_option("--trace", options->trace,
                      "Record the run into a trace file (docs/trace-format.md) to watch with `mcswarm view FILE`");
  command->add_option("--trace-block", options->trace_block_s,
                      "With --trace: simulated seconds per block of the trace file (default 60); shorter blocks take "
                      "less memory while recording, longer ones load faster in the viewer")
      ->type_name("S");
  command->add_option("--snapshot", options->snapshot_s, "Simulated time T in seconds at which to snapshot a robot's map")
      ->type_name("T");
  command->add_option("--svg", options->snapshot_svg,
                      "With --snapshot: draw the map (Unknown green, Frontier red, Free grey, Occupied black) over the arena");
  command->add_option("--map-csv", options->snapshot_csv, "With --snapshot: write the map as CSV (cx,cy,status)");
  command->add_option("--robot", options->robot, "Robot whose map --snapshot shows (0-based)")
      ->capture_default_str()
      ->check(integer_in(0, std::numeric_limits<int>::max()));
  command->add_flag("--quiet,-q", options->quiet, "Print no summary");
  command->callback([options] { run_command(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(20, mcswarm::cli::add_run_command)
