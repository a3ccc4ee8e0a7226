// `mcswarm radio`: the MAC protocol on its own, with static nodes and periodic traffic.
//
// The experiment is set up from the experiment config like every other command (--config, --set;
// experiment/radio_experiment.hpp says which keys it reads). Every other flag is a shorthand that
// sets one config key, as `run --k` does, so a bad value is blamed on the flag and checked by the
// key's own rules; --buffer sets radio.mac.buffers and radio_experiment.period_ticks together.
// Flags that belong to an alternative (--k to the paper's link model, --repeats to the naive
// broadcast, --spacing to the line and grid layouts) are refused when another one is selected,
// which the key table says. This file checks the flags, builds the overrides and prints the report.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/core.h>
#include <fmt/format.h>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/core/text_numbers.hpp"
#include "mcswarm/experiment/config_limits.hpp"
#include "mcswarm/experiment/config_reference.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"

namespace mcswarm::cli {
namespace {

/// A flag that sets one config key.
struct KeyFlag {
  std::string_view name;       ///< e.g. "--k"
  std::string_view key;        ///< e.g. "radio.link.k"
  std::string_view value_name;  ///< in --help
  std::string_view group;
  std::string_view help;
  bool text = false;           ///< the value is a string (quoted for TOML), not a number
};

constexpr std::string_view kNodes = "Nodes";
constexpr std::string_view kLink = "Link model";
constexpr std::string_view kMac = "MAC protocol";
constexpr std::string_view kRun = "Traffic and run";

const std::vector<KeyFlag>& key_flags() {
  static const std::vector<KeyFlag> flags = {
      {"--nodes", "arena.robot_count", "N", kNodes, "Number of nodes (with --positions: must match the file)"},
      {"--layout", "radio_experiment.layout", "NAME", kNodes,
       "Where the nodes are: line (node i at (i * spacing, 0)), grid (rows of ceil(sqrt(N)) nodes, spacing apart), "
       "circle (evenly on a circle round the origin), or file (--positions)",
       true},
      {"--spacing", "radio_experiment.spacing", "M", kNodes, "line, grid: distance between neighbours (m)"},
      {"--radius", "radio_experiment.radius", "M", kNodes, "circle: radius (m)"},
      {"--positions", "radio_experiment.positions_file", "FILE", kNodes,
       "CSV file with one 'x,y' (m) per node and line; '#' comments, blank lines and a first line 'x,y' are skipped. "
       "Implies --layout file and, without --nodes, as many nodes as the file has lines",
       true},
      {"--link", "radio.link.model", "MODEL", kLink,
       "Any link model of `mcswarm list`, e.g. paper: PDR = pdr_max / (1 + (k (d - d0))^2) beyond d0, pdr_max below; "
       "perfect: every frame arrives; unit-disc: PDR --pdr up to --range, 0 beyond",
       true},
      {"--k", "radio.link.k", "K", kLink, "paper: fall-off k (1/m); the paper sweeps 1/8, 1/4, 1/2, 1"},
      {"--dropoff-factor", "radio.link.dropoff_factor", "M", kLink,
       "paper: F = 1/k (m), the reference's dropoffFactor; the PDR halves at d0 + F"},
      {"--pdr-max", "radio.link.pdr_max", "P", kLink, "paper: PDR up to d0, in (0, 1]"},
      {"--d0", "radio.link.d0", "M", kLink, "paper: distance where the fall-off starts (m)"},
      {"--range", "radio.link.range", "M", kLink, "unit-disc: range (m)"},
      {"--pdr", "radio.link.pdr", "P", kLink, "unit-disc: PDR inside the range, in (0, 1]"},
      {"--mac", "radio.mac.protocol", "NAME", kMac,
       "Any MAC protocol of `mcswarm list`, e.g. mixed-criticality: the paper's TDMA broadcast with delayed acks and "
       "LO/HI modes (node i owns slot i of N); naive-broadcast: the earlier paper's baseline (repeats, listen before "
       "talk)",
       true},
      {"--threshold-a", "radio.mac.switch_threshold_a", "A", kMac,
       "mixed-criticality: switch to HI when failed > a + b * busy"},
      {"--threshold-b", "radio.mac.switch_threshold_b", "B", kMac, "mixed-criticality: b of the threshold"},
      {"--expiry", "radio.mac.expiry", "WHEN", kMac,
       "mixed-criticality: when TTLs apply: hi-only (the reference code) or always (the paper's wording)", true},
      {"--repeats", "radio.mac.repeats", "N", kMac, "naive-broadcast: extra copies of every message"},
      {"--duration", "experiment.duration_s", "S", kRun, "Simulated seconds, a whole number (100 ticks per second)"},
      {"--seed", "experiment.seed", "N", kRun, "Seed of the link draws"},
  };
  return flags;
}

const KeyFlag& flag_named(std::string_view name) {
  for (const KeyFlag& flag : key_flags()) {
    if (flag.name == name) return flag;
  }
  MCSWARM_ASSERT(false, "every flag the command looks up is in key_flags()");
  return key_flags().front();
}

struct RadioOptions {
  ConfigOptions config;                                ///< --config, --set
  std::vector<std::optional<std::string>> values = std::vector<std::optional<std::string>>(key_flags().size());
  std::vector<std::string> buffers;                    ///< --buffer specs
  std::string csv_path;

  [[nodiscard]] const std::optional<std::string>& value(std::string_view flag) const {
    return values[static_cast<std::size_t>(&flag_named(flag) - key_flags().data())];
  }
};

// The value of a flag as the TOML text of its key: strings quoted, numbers as given (the key
// checks them); --duration must be whole seconds.
std::string toml_text(const KeyFlag& flag, const std::string& value) {
  if (flag.text) return toml_literal(SweepValue{value});
  if (flag.name == "--duration") {
    const std::optional<double> seconds = parse_finite_number(value);
    if (!seconds || *seconds != std::floor(*seconds) || *seconds < 1 ||
        *seconds > static_cast<double>(kMaxDurationSeconds)) {
      fail("--duration must be between 1 and {} whole seconds (it sets experiment.duration_s), not {}",
           kMaxDurationSeconds, abbreviated(value));
    }
    return fmt::format("{}", static_cast<std::int64_t>(*seconds));
  }
  return value;
}

// One MAC buffer table as radio.mac.buffers holds it for `mac`; only the name for the MACs whose
// buffers are names (naive broadcast, flooding).
std::string buffer_table(const TrafficBuffer& traffic, const MacSettings& mac) {
  const BufferSettings& b = traffic.settings;
  const std::string name = toml_literal(SweepValue{b.name});
  if (std::holds_alternative<NaiveBroadcastSettings>(mac) || std::holds_alternative<FloodingSettings>(mac)) {
    return fmt::format("{{name = {}}}", name);
  }
  if (!std::holds_alternative<MixedCriticalitySettings>(mac)) {
    fail("--buffer applies only to --mac mixed-criticality, naive-broadcast or flooding; the buffers of {} are "
         "radio.mac.buffers tables of their own (docs/config.md), e.g. --set 'radio.mac.buffers=[...]'",
         mac_name(mac));
  }
  return fmt::format("{{name = {}, criticality = \"{}\", ttl_ticks = {}, target_acks = {}}}", name,
                     b.criticality == Criticality::kHi ? "hi" : "lo",
                     b.ttl ? fmt::format("{}", b.ttl->count()) : std::string("\"never\""), b.target_acks);
}

// The --buffer flags as radio.mac.buffers for `mac` with `nodes` nodes (ACKS "all" = nodes - 1).
std::string buffers_text(const std::vector<std::string>& specs, const MacSettings& mac, std::size_t nodes) {
  std::vector<std::string> tables;
  for (const std::string& spec : specs) tables.push_back(buffer_table(parse_traffic_buffer(spec, nodes), mac));
  return fmt::format("[{}]", fmt::join(tables, ", "));
}

// The alternative of `selector` (radio.link.model, radio.mac.protocol, radio_experiment.layout)
// that `config` selected.
std::string selected_alternative(const ExperimentConfig& config, std::string_view selector) {
  if (selector == "radio.link.model") return std::string(config.link.name());
  if (selector == "radio.mac.protocol") return std::string(mac_name(config.mac));
  MCSWARM_ASSERT(selector == "radio_experiment.layout", "a flag of mcswarm radio belongs to an unexpected choice");
  return std::string(node_layout_name(config.radio_experiment.layout));
}

// A flag that sets a key of one or more alternatives (radio.link.k: paper and gilbert-elliott) is
// an error when none of them is selected: the key would be ignored.
void check_flags_apply(const RadioOptions& options, const ExperimentConfig& config) {
  for (std::size_t i = 0; i < key_flags().size(); ++i) {
    const KeyFlag& flag = key_flags()[i];
    if (!options.values[i]) continue;
    std::string selector;
    std::vector<std::string> alternatives;
    for (const ConfigKeyInfo& row : config_key_table()) {
      if (row.kind != ConfigKeyInfo::Kind::kKey || row.path != flag.key || row.alternative.empty()) continue;
      // `radio.link.model = "paper"`
      const auto equals = row.alternative.find(" = \"");
      selector = row.alternative.substr(0, equals);
      alternatives.push_back(row.alternative.substr(equals + 4, row.alternative.size() - equals - 5));
    }
    if (alternatives.empty()) continue;
    const std::string selected = selected_alternative(config, selector);
    if (std::find(alternatives.begin(), alternatives.end(), selected) != alternatives.end()) continue;
    std::string selector_flag = selector;
    for (const KeyFlag& other : key_flags()) {
      if (other.key == selector) selector_flag = other.name;
    }
    fail("{} applies only to {} {}", flag.name, selector_flag, fmt::join(alternatives, " or "));
  }
  if (options.value("--layout") && config.radio_experiment.layout == NodeLayout::kFile &&
      config.radio_experiment.positions_file.empty()) {
    fail("--layout file needs --positions FILE (or radio_experiment.positions_file)");
  }
}

// The config with every flag as an override, before the --set ones (as `run` does). The --buffer
// flags are radio.mac.buffers by name only: how they look in full depends on the MAC and the node
// count, which the config may set; `run_radio` fills them in once those are known.
ConfigSource config_with_flags(const RadioOptions& options, std::optional<std::size_t>& buffers_override) {
  ConfigSource source = options.config.source();
  std::vector<Override> flags;
  for (std::size_t i = 0; i < key_flags().size(); ++i) {
    const KeyFlag& flag = key_flags()[i];
    if (const auto& value = options.values[i]) {
      flags.emplace_back(std::string(flag.key), toml_text(flag, *value), fmt::format("{} {}", flag.name, abbreviated(*value)));
    }
  }
  if (const auto& positions = options.value("--positions")) {
    const std::string origin = fmt::format("--positions {}", abbreviated(*positions));
    if (const auto& layout = options.value("--layout"); layout && *layout != "file") {
      fail("--positions applies only to --layout file");
    }
    if (!options.value("--layout")) flags.emplace_back("radio_experiment.layout", "\"file\"", origin);
    if (!options.value("--nodes")) {
      flags.emplace_back("arena.robot_count", fmt::format("{}", read_positions_csv(*positions).size()), origin);
    }
  }
  if (!options.buffers.empty()) {
    std::vector<std::string> names;
    std::vector<std::string> periods;
    for (const std::string& spec : options.buffers) {
      const TrafficBuffer traffic = parse_traffic_buffer(spec, kMaxRadioNodes);  // the syntax; ACKS once N is known
      names.push_back(fmt::format("{{name = {}}}", toml_literal(SweepValue{traffic.settings.name})));
      periods.push_back(fmt::format("{}", traffic.period.count()));
    }
    const std::string origin = abbreviated(fmt::format("--buffer {}", fmt::join(options.buffers, " --buffer ")));
    buffers_override = flags.size();
    flags.emplace_back("radio.mac.buffers", fmt::format("[{}]", fmt::join(names, ", ")), origin);
    flags.emplace_back("radio_experiment.period_ticks", fmt::format("[{}]", fmt::join(periods, ", ")), origin);
  }
  source.overrides.insert(source.overrides.begin(), flags.begin(), flags.end());
  return source;
}

void run_radio(const RadioOptions& options) {
  std::optional<std::size_t> buffers_override;
  ConfigSource source = config_with_flags(options, buffers_override);
  const ExperimentConfig probe = parse_config(source);  // every key checked (the --buffer ones by name)
  check_flags_apply(options, probe);
  if (buffers_override) {
    source.overrides[*buffers_override].value_text =
        buffers_text(options.buffers, probe.mac, static_cast<std::size_t>(probe.arena.robot_count));
  }
  const RadioExperimentConfig config = parse_radio_experiment_config(source);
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
      "no robots, set up from the experiment config (--config, --set; the flags below set its keys). Prints, per "
      "buffer, how many messages were queued, confirmed (delivery ratio) and expired, the latency from queueing to "
      "confirmation at the sender (median / 95th percentile / max, in ticks of 10 ms), what the receivers actually "
      "got, the fraction of node-time in HI, and per node the HI fraction and share of messages heard. Example: "
      "mcswarm radio --nodes 10 --spacing 0.5 --k 0.5 --duration 60");
  command->footer(
      "Config: the nodes are arena.robot_count, placed by [radio_experiment] (layout, spacing, radius,\n"
      "  positions_file); the link is radio.link, the MAC and its buffers radio.mac, the queueing periods\n"
      "  radio_experiment.period_ticks, the length experiment.duration_s, the seed experiment.seed\n"
      "  (docs/config.md). Every flag above sets the key it names; --set any key, e.g.\n"
      "  --set radio.link.model=log-distance or --set radio.mac.protocol=flooding.\n"
      "Traffic: each --buffer NAME:CRIT:TTL:ACKS:PERIOD adds one MAC buffer, in priority order (first = highest):\n"
      "  CRIT lo|hi, TTL in ticks or 'never', ACKS = distinct peers that must acknowledge (a number or 'all' =\n"
      "  nodes - 1), PERIOD = every node queues one message into this buffer every PERIOD ticks, node i first at\n"
      "  tick 1 + floor(i PERIOD / N) so that the nodes are spread over the period.\n"
      "  Default: the config's radio.mac.buffers, in the built-in config the paper's two buffers,\n"
      "  position:hi:80:all:100 and coverage:hi:never:all:100 for 10 nodes (all = 9 acks; one message per node\n"
      "  per second in each, about what an exploring robot sends: one position message per cell move and a few\n"
      "  coverage messages).\n"
      "  With --mac naive-broadcast or flooding only the names and periods are used (no acks, no criticality).\n"
      "Latency: from the tick a message is queued to the tick the sender removes it as confirmed; a message\n"
      "  sent in the sender's first own slot after queueing and acknowledged by every peer in the following\n"
      "  table round takes one round (N ticks) plus the wait for the first own slot.");

  o->config.add_config_and_set(*command);
  for (std::size_t i = 0; i < key_flags().size(); ++i) {
    const KeyFlag& flag = key_flags()[i];
    CLI::Option* option = command->add_option(std::string(flag.name), o->values[i],
                                              fmt::format("{}; sets {}", flag.help, flag.key))
                              ->type_name(std::string(flag.value_name))
                              ->group(std::string(flag.group));
    // Checked here as well as by the key, for the message the flag has always given.
    if (flag.name == "--spacing" || flag.name == "--radius") option->check(positive_number());
  }
  command->get_option("--dropoff-factor")->excludes(command->get_option("--k"));
  command->add_option("--buffer", o->buffers,
                      "A MAC buffer and its traffic, NAME:CRIT:TTL:ACKS:PERIOD (repeatable; see below); sets "
                      "radio.mac.buffers and radio_experiment.period_ticks")
      ->type_name("SPEC")
      ->group(std::string(kRun));
  command->add_option("--csv", o->csv_path, "Also write the per-buffer numbers to this CSV file (one row per buffer)")
      ->type_name("FILE")
      ->group(std::string(kRun));

  command->callback([o] { run_radio(*o); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(40, mcswarm::cli::add_radio_command)
