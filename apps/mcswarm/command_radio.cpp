// `mcswarm radio`: the MAC protocol on its own, with static nodes and periodic traffic.
//
// Flags become a RadioExperimentConfig (experiment/radio_experiment.hpp), which does the work;
// this file only checks that the flags fit together and prints the report.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"
#include "mcswarm/robot/motion.hpp"

namespace mcswarm::cli {
namespace {

constexpr const char* kDefaultBuffers[] = {"position:hi:80:all:100", "coverage:hi:never:all:100"};

struct RadioOptions {
  std::size_t nodes = 10;
  std::string layout = "line";
  double spacing = 0.5;
  double radius = 1.0;
  std::string positions_file;

  std::string link = std::string(PaperLinkModel::kName);
  double k = 1.0 / PaperLinkModel{}.dropoff_factor;
  double dropoff_factor = PaperLinkModel{}.dropoff_factor;
  double pdr_max = PaperLinkModel{}.pdr_max;
  double d0 = PaperLinkModel{}.d0;
  double range = UnitDiscLink{}.range;
  double pdr = UnitDiscLink{}.pdr;

  std::string mac = std::string(MixedCriticalityMac::kName);
  double threshold_a = MixedCriticalitySettings{}.threshold_a;
  double threshold_b = MixedCriticalitySettings{}.threshold_b;
  std::string expiry = std::string(to_string(MixedCriticalitySettings{}.expiry));
  std::uint32_t repeats = NaiveBroadcastSettings{}.repeats;

  std::vector<std::string> buffers;
  double duration_s = 60.0;
  std::uint64_t seed = 1;
  std::string csv_path;

  // The options whose presence matters (to reject flags that do not apply).
  CLI::Option* nodes_option = nullptr;
  CLI::Option* layout_option = nullptr;
  CLI::Option* spacing_option = nullptr;
  CLI::Option* radius_option = nullptr;
  CLI::Option* k_option = nullptr;
  CLI::Option* dropoff_option = nullptr;
  CLI::Option* pdr_max_option = nullptr;
  CLI::Option* d0_option = nullptr;
  CLI::Option* range_option = nullptr;
  CLI::Option* pdr_option = nullptr;
  CLI::Option* threshold_a_option = nullptr;
  CLI::Option* threshold_b_option = nullptr;
  CLI::Option* expiry_option = nullptr;
  CLI::Option* repeats_option = nullptr;
};

// A probability in (0, 1], as the link models require.
const CLI::Validator kProbability(
    [](std::string& value) -> std::string {
      double p = 0.0;
      if (!CLI::detail::lexical_cast(value, p) || !(p > 0.0 && p <= 1.0)) return "must be a probability in (0, 1], not " + value;
      return {};
    },
    "(0, 1]", "probability");

void reject_unless(bool applies, const CLI::Option* option, std::string_view when) {
  if (!applies && option->count() > 0) fail("{} applies only {}", option->get_name(), when);
}

std::vector<Vec2> node_positions(const RadioOptions& o) {
  const std::string layout = o.positions_file.empty() || o.layout_option->count() > 0 ? o.layout : "file";
  reject_unless(layout == "line" || layout == "grid", o.spacing_option, "to --layout line or grid");
  reject_unless(layout == "circle", o.radius_option, "to --layout circle");
  if (layout == "file") {
    if (o.positions_file.empty()) fail("--layout file needs --positions FILE");
    std::vector<Vec2> positions = read_positions_csv(o.positions_file);
    if (o.nodes_option->count() > 0 && positions.size() != o.nodes) {
      fail("--nodes {} but {} has {} positions", o.nodes, o.positions_file, positions.size());
    }
    return positions;
  }
  if (!o.positions_file.empty()) fail("--positions applies only to --layout file");
  if (layout == "line" || layout == "grid") {
    if (!(o.spacing > 0.0 && std::isfinite(o.spacing))) fail("--spacing must be a distance > 0 m, not {}", o.spacing);
    return layout == "line" ? line_layout(o.nodes, o.spacing) : grid_layout(o.nodes, o.spacing);
  }
  if (!(o.radius > 0.0 && std::isfinite(o.radius))) fail("--radius must be a distance > 0 m, not {}", o.radius);
  return circle_layout(o.nodes, o.radius);
}

LinkModel link_model(const RadioOptions& o) {
  const bool paper = o.link == PaperLinkModel::kName;
  const bool disc = o.link == UnitDiscLink::kName;
  for (const CLI::Option* option : {o.k_option, o.dropoff_option, o.pdr_max_option, o.d0_option}) {
    reject_unless(paper, option, "to --link paper");
  }
  for (const CLI::Option* option : {o.range_option, o.pdr_option}) reject_unless(disc, option, "to --link unit-disc");
  LinkModel link;
  if (paper) {
    const double factor = o.k_option->count() > 0 ? 1.0 / o.k : o.dropoff_factor;
    link = PaperLinkModel{.pdr_max = o.pdr_max, .d0 = o.d0, .dropoff_factor = factor};
  } else if (disc) {
    link = UnitDiscLink{.range = o.range, .pdr = o.pdr};
  } else {
    link = PerfectLink{};
  }
  link.validate("radio.link");  // backstop: the flags' own checks should have caught everything
  return link;
}

RadioExperimentConfig make_config(const RadioOptions& o) {
  RadioExperimentConfig config;
  config.positions = node_positions(o);
  config.link = link_model(o);

  std::vector<TrafficBuffer> traffic;
  const std::vector<std::string> specs =
      o.buffers.empty() ? std::vector<std::string>(std::begin(kDefaultBuffers), std::end(kDefaultBuffers)) : o.buffers;
  for (const std::string& spec : specs) traffic.push_back(parse_traffic_buffer(spec, config.positions.size()));
  config.periods.clear();
  for (const TrafficBuffer& t : traffic) config.periods.push_back(t.period);

  const bool mixed = o.mac == MixedCriticalityMac::kName;
  for (const CLI::Option* option : {o.threshold_a_option, o.threshold_b_option, o.expiry_option}) {
    reject_unless(mixed, option, "to --mac mixed-criticality");
  }
  reject_unless(!mixed, o.repeats_option, "to --mac naive-broadcast");
  if (mixed) {
    MixedCriticalitySettings settings;
    settings.buffers.clear();
    for (const TrafficBuffer& t : traffic) settings.buffers.push_back(t.settings);
    settings.threshold_a = o.threshold_a;
    settings.threshold_b = o.threshold_b;
    settings.expiry = parse_expiry_policy(o.expiry, "--expiry");
    config.mac = settings;
  } else {
    NaiveBroadcastSettings settings{.repeats = o.repeats, .buffers = {}};
    for (const TrafficBuffer& t : traffic) settings.buffers.push_back(t.settings.name);
    config.mac = settings;
  }

  const double ticks = std::round(o.duration_s * kTicksPerSecond);
  if (!(ticks >= 1.0 && ticks <= 1e10)) fail("--duration must be between 0.01 s and 1e8 s, not {}", o.duration_s);
  config.duration = Ticks(static_cast<std::int64_t>(ticks));
  config.seed = o.seed;
  return config;
}

void run_radio(const RadioOptions& options) {
  const RadioExperimentConfig config = make_config(options);
  if (!options.csv_path.empty()) prepare_output_file(options.csv_path, "--csv file");
  const RadioExperimentReport report = run_radio_experiment(config);
  fmt::print("{}", format_radio_report(report));
  if (!options.csv_path.empty()) {
    std::ostringstream csv;
    write_radio_report_csv(report, csv);
    write_file_atomically(options.csv_path, csv.str(), "--csv file");
    fmt::print("\nwrote the per-buffer numbers to {}\n", options.csv_path);
  }
}

void add_radio_command(CLI::App& app) {
  auto o = std::make_shared<RadioOptions>();
  CLI::App* command = app.add_subcommand(
      "radio",
      "Run the radio alone: N static nodes, a link model, a MAC protocol and periodic traffic per buffer, "
      "no robots. Prints, per buffer, how many messages were queued, confirmed (delivery ratio) and expired, "
      "the latency from queueing to confirmation at the sender (median / 95th percentile / max, in ticks of "
      "10 ms), what the receivers actually got, the fraction of node-time in HI, and per node the HI fraction "
      "and share of messages heard. Example: mcswarm radio --nodes 10 --spacing 0.5 --k 0.5");
  command->footer(
      "Traffic: each --buffer NAME:CRIT:TTL:ACKS:PERIOD adds one MAC buffer, in priority order (first = highest):\n"
      "  CRIT lo|hi, TTL in ticks or 'never', ACKS = distinct peers that must acknowledge (a number or 'all' =\n"
      "  nodes - 1), PERIOD = every node queues one message into this buffer every PERIOD ticks, node i first at\n"
      "  tick 1 + floor(i PERIOD / N) so that the nodes are spread over the period.\n"
      "  Default: the paper's two buffers, position:hi:80:all:100 and coverage:hi:never:all:100 (one message\n"
      "  per node per second in each, about what an exploring robot sends: one position message per cell\n"
      "  move and a few coverage messages).\n"
      "  With --mac naive-broadcast only the names and periods are used (one FIFO, no acks, no criticality).\n"
      "Latency: from the tick a message is queued to the tick the sender removes it as confirmed; a message\n"
      "  sent in the sender's first own slot after queueing and acknowledged by every peer in the following\n"
      "  table round takes one round (N ticks) plus the wait for the first own slot.");

  const auto* nodes_group = "Nodes";
  // The radio takes kMaxRadioNodes nodes, but this experiment runs on the simulation's tick, whose
  // bodies are limited to kMaxBodies.
  o->nodes_option = command->add_option("--nodes", o->nodes,
                                        fmt::format("Number of nodes, 2..{} (with --positions: must match the file)",
                                                    kMaxBodies))
                        ->capture_default_str()
                        ->check(CLI::Range(std::size_t{2}, kMaxBodies))
                        ->group(nodes_group);
  o->layout_option = command->add_option("--layout", o->layout,
                                         "Where the nodes are: line (node i at (i * spacing, 0)), grid (rows of "
                                         "ceil(sqrt(N)) nodes, spacing apart), circle (evenly on a circle round the "
                                         "origin), or file (--positions)")
                         ->capture_default_str()
                         ->check(CLI::IsMember({"line", "grid", "circle", "file"}))
                         ->group(nodes_group);
  o->spacing_option = command->add_option("--spacing", o->spacing, "line, grid: distance between neighbours (m)")
                          ->capture_default_str()
                          ->check(positive_number())
                          ->group(nodes_group);
  o->radius_option = command->add_option("--radius", o->radius, "circle: radius (m)")
                         ->capture_default_str()
                         ->check(positive_number())
                         ->group(nodes_group);
  command->add_option("--positions", o->positions_file,
                      "CSV file with one 'x,y' (m) per node and line; '#' comments, blank lines and a first line "
                      "'x,y' are skipped. Implies --layout file")
      ->type_name("FILE")
      ->group(nodes_group);

  const auto* link_group = "Link model";
  command->add_option("--link", o->link,
                      "paper: PDR = pdr_max / (1 + (k (d - d0))^2) beyond d0, pdr_max below; perfect: every frame "
                      "arrives; unit-disc: PDR --pdr up to --range, 0 beyond")
      ->capture_default_str()
      ->check(CLI::IsMember({std::string(PaperLinkModel::kName), std::string(PerfectLink::kName),
                             std::string(UnitDiscLink::kName)}))
      ->group(link_group);
  o->k_option = command->add_option("--k", o->k, "paper: fall-off k (1/m); the paper sweeps 1/8, 1/4, 1/2, 1")
                    ->capture_default_str()
                    ->check(positive_number())
                    ->group(link_group);
  o->dropoff_option = command->add_option("--dropoff-factor", o->dropoff_factor,
                                          "paper: F = 1/k (m), the reference's dropoffFactor; the PDR halves at d0 + F")
                          ->capture_default_str()
                          ->check(positive_number())
                          ->excludes(o->k_option)
                          ->group(link_group);
  o->pdr_max_option = command->add_option("--pdr-max", o->pdr_max, "paper: PDR up to d0, in (0, 1]")
                          ->capture_default_str()
                          ->check(kProbability)
                          ->group(link_group);
  o->d0_option = command->add_option("--d0", o->d0, "paper: distance where the fall-off starts (m)")
                     ->capture_default_str()
                     ->check(non_negative_number())
                     ->group(link_group);
  o->range_option = command->add_option("--range", o->range, "unit-disc: range (m)")
                        ->capture_default_str()
                        ->check(non_negative_number())
                        ->group(link_group);
  o->pdr_option = command->add_option("--pdr", o->pdr, "unit-disc: PDR inside the range, in (0, 1]")
                      ->capture_default_str()
                      ->check(kProbability)
                      ->group(link_group);

  const auto* mac_group = "MAC protocol";
  command->add_option("--mac", o->mac,
                      "mixed-criticality: the paper's TDMA broadcast with delayed acks and LO/HI modes (node i owns "
                      "slot i of N); naive-broadcast: the earlier paper's baseline (repeats, listen before talk)")
      ->capture_default_str()
      ->check(CLI::IsMember({std::string(MixedCriticalityMac::kName), std::string(NaiveBroadcastMac::kName)}))
      ->group(mac_group);
  o->threshold_a_option = command->add_option("--threshold-a", o->threshold_a,
                                              "mixed-criticality: switch to HI when failed > a + b * busy")
                              ->capture_default_str()
                              ->check(non_negative_number())
                              ->group(mac_group);
  o->threshold_b_option = command->add_option("--threshold-b", o->threshold_b, "mixed-criticality: b of the threshold")
                              ->capture_default_str()
                              ->check(non_negative_number())
                              ->group(mac_group);
  o->expiry_option = command->add_option("--expiry", o->expiry,
                                         "mixed-criticality: when TTLs apply: hi-only (the reference code) or always "
                                         "(the paper's wording)")
                         ->capture_default_str()
                         ->check(CLI::IsMember({"hi-only", "always"}))
                         ->group(mac_group);
  o->repeats_option = command->add_option("--repeats", o->repeats, "naive-broadcast: extra copies of every message")
                          ->capture_default_str()
                          ->check(CLI::Range(0, 1000))
                          ->group(mac_group);

  const auto* run_group = "Traffic and run";
  command->add_option("--buffer", o->buffers, "A MAC buffer and its traffic, NAME:CRIT:TTL:ACKS:PERIOD (repeatable; see below)")
      ->type_name("SPEC")
      ->group(run_group);
  command->add_option("--duration", o->duration_s, "Simulated seconds (100 ticks per second)")
      ->capture_default_str()
      ->group(run_group);
  command->add_option("--seed", o->seed, "Seed of the link draws")->capture_default_str()->group(run_group);
  command->add_option("--csv", o->csv_path, "Also write the per-buffer numbers to this CSV file (one row per buffer)")
      ->type_name("FILE")
      ->group(run_group);

  command->callback([o] { run_radio(*o); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(40, mcswarm::cli::add_radio_command)
