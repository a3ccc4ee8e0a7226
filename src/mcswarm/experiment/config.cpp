#include "mcswarm/experiment/config.hpp"

#include <fmt/format.h>

#include <array>
#include <fstream>
#include <sstream>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/toml_reader.hpp"

namespace mcswarm {

namespace {

template <class Enum>
struct Named {
  std::string_view name;
  Enum value;
};

constexpr std::array<Named<Criticality>, 2> kCriticalityNames{{{"lo", Criticality::kLo}, {"hi", Criticality::kHi}}};
constexpr std::array<Named<ExpiryPolicy>, 2> kExpiryNames{{{"hi-only", ExpiryPolicy::kHiOnly},
                                                           {"always", ExpiryPolicy::kAlways}}};
constexpr std::array<Named<ObstacleShape>, 2> kShapeNames{{{"box", ObstacleShape::kBox},
                                                          {"cylinder", ObstacleShape::kCylinder}}};

// The explorer's enum tables list {value, name}; present them to read_choice as {name, value}.
template <class Enum, std::size_t N>
std::array<Named<Enum>, N> by_name(const std::array<EnumName<Enum>, N>& table) {
  std::array<Named<Enum>, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = {table[i].name, table[i].value};
  return out;
}

Ticks read_ticks(TomlReader& reader, std::string_view key, Ticks value, NumberRange range) {
  std::int64_t count = value.count();
  reader.read(key, count, range);
  return Ticks(count);
}

void read_experiment(TomlReader& reader, ExperimentConfig& config) {
  std::int64_t duration_s = config.duration.count() / kTicksPerSecond;
  reader.read("duration_s", duration_s, NumberRange::closed(1, 1e7));
  config.duration = seconds_to_ticks(duration_s);
  reader.read("seed", config.seed);
  reader.finish();
}

void read_arena(TomlReader& reader, ArenaGeneratorSettings& arena) {
  reader.read("robot_count", arena.robot_count, NumberRange::closed(1, 64));
  reader.read("cluster_centre_limit", arena.cluster_centre_limit, NumberRange::non_negative());
  reader.read("robot_offset_limit", arena.robot_offset_limit, NumberRange::non_negative());
  reader.read("robot_retry_offset_limit", arena.robot_retry_offset_limit, NumberRange::non_negative());
  reader.read("min_robot_spacing", arena.min_robot_spacing, NumberRange::non_negative());
  reader.read("max_robot_retries", arena.max_robot_retries, NumberRange::non_negative());
  reader.read("obstacle_centre_limit", arena.obstacle_centre_limit, NumberRange::non_negative());
  reader.read("obstacle_gap", arena.obstacle_gap, NumberRange::non_negative());
  reader.read("obstacle_max_redraws", arena.obstacle_max_redraws, NumberRange::non_negative());
  reader.read("half_extent", arena.half_extent, NumberRange::positive());
  reader.read("wall_thickness", arena.wall_thickness, NumberRange::positive());
  if (reader.has("obstacle_groups")) {
    arena.obstacle_groups.clear();
    for (auto& group_reader : reader.array_of_tables("obstacle_groups")) {
      ObstacleGroupSettings group;
      group_reader.read("id_prefix", group.id_prefix);
      group_reader.read_choice("shape", group.shape, kShapeNames);
      group_reader.read("size_x", group.size.x, NumberRange::positive());
      group_reader.read("size_y", group.size.y, NumberRange::positive());
      group_reader.read("radius", group.radius, NumberRange::positive());
      group_reader.read("min_count", group.min_count, NumberRange::non_negative());
      group_reader.read("max_count", group.max_count, NumberRange::non_negative());
      group_reader.finish();
      arena.obstacle_groups.push_back(std::move(group));
    }
  }
  reader.finish();
  arena.validate();
}

LinkModel read_link(TomlReader& reader) {
  std::string model = std::string(PaperLinkModel::kName);
  reader.read("model", model);
  LinkModel link;
  if (model == PaperLinkModel::kName) {
    PaperLinkModel paper;
    reader.read("pdr_max", paper.pdr_max, {0.0, 1.0, true, false});
    reader.read("d0", paper.d0, NumberRange::non_negative());
    if (reader.has("k") && reader.has("dropoff_factor")) {
      reader.fail_at("dropoff_factor", "give either k or dropoff_factor (= 1/k), not both");
    }
    double k = 1.0 / paper.dropoff_factor;
    reader.read("k", k, NumberRange::positive());
    paper.dropoff_factor = 1.0 / k;
    reader.read("dropoff_factor", paper.dropoff_factor, NumberRange::positive());
    link = LinkModel{paper};
  } else if (model == PerfectLink::kName) {
    link = LinkModel{PerfectLink{}};
  } else if (model == UnitDiscLink::kName) {
    UnitDiscLink disc;
    reader.read("range", disc.range, NumberRange::non_negative());
    reader.read("pdr", disc.pdr, {0.0, 1.0, true, false});
    link = LinkModel{disc};
  } else {
    reader.fail_at("model", fmt::format("'{}' is not one of: {}, {}, {} (see `mcswarm list`)", model,
                                        PaperLinkModel::kName, PerfectLink::kName, UnitDiscLink::kName));
  }
  reader.finish();
  link.validate("radio.link");
  return link;
}

BufferSettings read_buffer(TomlReader& reader) {
  BufferSettings buffer;
  if (!reader.has("name")) reader.fail_at("name", "every buffer needs a name");
  reader.read("name", buffer.name);
  reader.read_choice("criticality", buffer.criticality, kCriticalityNames);
  if (const toml::node* ttl = reader.raw("ttl_ticks")) {
    if (const auto* text = ttl->as_string()) {
      if (text->get() != "never") reader.fail_at("ttl_ticks", "expected a number of ticks or \"never\"");
      buffer.ttl.reset();
    } else if (const auto* count = ttl->as_integer(); count != nullptr && count->get() >= 1) {
      buffer.ttl = Ticks(count->get());
    } else {
      reader.fail_at("ttl_ticks", "expected a number of ticks >= 1 or \"never\"");
    }
  }
  std::int64_t target_acks = buffer.target_acks;
  reader.read("target_acks", target_acks, NumberRange::closed(1, 64));
  buffer.target_acks = static_cast<std::uint32_t>(target_acks);
  reader.finish();
  return buffer;
}

MacSettings read_mac(TomlReader& reader) {
  std::string protocol = std::string(MixedCriticalityMac::kName);
  reader.read("protocol", protocol);
  MacSettings mac;
  if (protocol == MixedCriticalityMac::kName) {
    MixedCriticalitySettings mixed;
    reader.read("switch_threshold_a", mixed.threshold_a, NumberRange::non_negative());
    reader.read("switch_threshold_b", mixed.threshold_b, NumberRange::non_negative());
    reader.read_choice("expiry", mixed.expiry, kExpiryNames);
    if (const toml::node* rows = reader.raw("slot_table")) {
      const auto* array = rows->as_array();
      std::vector<std::string> text;
      if (array != nullptr) {
        for (const auto& row : *array) {
          if (!row.is_string()) reader.fail_at("slot_table", "expected an array of strings of '0'/'1'");
          text.push_back(row.as_string()->get());
        }
      } else {
        reader.fail_at("slot_table", "expected an array of strings of '0'/'1', one per node");
      }
      mixed.slot_table = SlotTable::parse(text, reader.path_of("slot_table"));
    }
    if (reader.has("buffers")) {
      mixed.buffers.clear();
      for (auto& buffer_reader : reader.array_of_tables("buffers")) mixed.buffers.push_back(read_buffer(buffer_reader));
    }
    mac = std::move(mixed);
  } else if (protocol == NaiveBroadcastMac::kName) {
    NaiveBroadcastSettings naive;
    std::int64_t repeats = naive.repeats;
    reader.read("repeats", repeats, NumberRange::closed(0, 1000));
    naive.repeats = static_cast<std::uint32_t>(repeats);
    if (reader.has("buffers")) {
      naive.buffers.clear();
      for (auto& buffer_reader : reader.array_of_tables("buffers")) {
        std::string name;
        buffer_reader.read("name", name);
        buffer_reader.finish();
        naive.buffers.push_back(std::move(name));
      }
    }
    mac = std::move(naive);
  } else {
    reader.fail_at("protocol", fmt::format("'{}' is not one of: {}, {} (see `mcswarm list`)", protocol,
                                           MixedCriticalityMac::kName, NaiveBroadcastMac::kName));
  }
  reader.finish();
  return mac;
}

void read_separation(TomlReader& reader, SeparationPenalties& separation) {
  const toml::node* node = reader.raw("separation");
  if (node == nullptr) return;
  if (const auto* name = node->as_string()) {
    if (name->get() == "code") {
      separation = kReferenceSeparation;
    } else if (name->get() == "paper") {
      separation = kPaperSeparation;
    } else {
      reader.fail_at("separation", fmt::format("'{}' is not one of: code, paper (or an array of 7 numbers)", name->get()));
    }
    return;
  }
  const auto* array = node->as_array();
  if (array == nullptr || array->size() != separation.size()) {
    reader.fail_at("separation", "expected \"code\", \"paper\" or an array of 7 penalties for distances 0..6");
  }
  for (std::size_t i = 0; i < separation.size(); ++i) {
    const auto value = (*array)[i].value<double>();
    if (!value || *value < 0.0) reader.fail_at("separation", fmt::format("element {} must be a number >= 0", i));
    separation[i] = *value;
  }
}

void read_explorer(TomlReader& reader, ExplorerSettings& explorer, CohesionPolicy& cohesion) {
  if (reader.has("cohesion")) {
    std::string name;
    reader.read("cohesion", name);
    try {
      cohesion = parse_cohesion_policy(name);
    } catch (const Error& e) {
      reader.fail_at("cohesion", e.what());
    }
  }
  // The window belongs to the mixed policy; other policies accept and ignore it, so one file can
  // sweep over every policy.
  if (auto* mixed = std::get_if<MixedCriticalityCohesion>(&cohesion)) {
    mixed->window = read_ticks(reader, "mixed_window_ticks", mixed->window, NumberRange::closed(1, 1e9));
  } else {
    Ticks ignored{300};
    read_ticks(reader, "mixed_window_ticks", ignored, NumberRange::closed(1, 1e9));
  }
  // The same for the predictive policy's threshold (issue 13).
  if (auto* predictive = std::get_if<PredictiveCohesion>(&cohesion)) {
    reader.read("predictive_threshold", predictive->threshold, NumberRange::closed(0.0, 1.0));
  } else {
    double ignored = 0.01;
    reader.read("predictive_threshold", ignored, NumberRange::closed(0.0, 1.0));
  }
  read_separation(reader, explorer.separation);
  reader.read_choice("frontier_distance", explorer.frontier_distance, by_name(kFrontierDistanceNames));
  reader.read_choice("centroid", explorer.centroid, by_name(kCentroidSourceNames));
  reader.read_choice("empty_centroid", explorer.empty_centroid, by_name(kEmptyCentroidNames));
  reader.read("diagonal_penalty", explorer.diagonal_penalty);
  reader.read("previous_cell_penalty", explorer.previous_cell_penalty);
  reader.read("unexplored_bonus", explorer.unexplored_bonus);
  reader.read("occupied_penalty", explorer.occupied_penalty);
  reader.read("dwell_divisor", explorer.dwell_divisor, NumberRange::positive());
  reader.read("obstacle_range", explorer.obstacle_range, NumberRange::positive());
  reader.read("arrival_radius", explorer.arrival_radius, NumberRange::positive());
  explorer.stuck_after = read_ticks(reader, "stuck_after_ticks", explorer.stuck_after, NumberRange::closed(1, 1e9));
  explorer.very_stuck_after =
      read_ticks(reader, "very_stuck_after_ticks", explorer.very_stuck_after, NumberRange::closed(1, 1e9));
  reader.read("steering_horizon", explorer.steering_horizon, NumberRange::positive());
  explorer.position_expiry =
      read_ticks(reader, "position_expiry_ticks", explorer.position_expiry, NumberRange::closed(0, 1e12));
  reader.finish();
  validate(explorer);
}

SweepValue to_sweep_value(const toml::node& node, TomlReader& reader, std::string_view key) {
  if (const auto* b = node.as_boolean()) return b->get();
  if (const auto* i = node.as_integer()) return i->get();
  if (const auto* f = node.as_floating_point()) return f->get();
  if (const auto* s = node.as_string()) return s->get();
  reader.fail_at(key, "sweep values must be booleans, numbers or strings");
}

std::vector<SweepAxis> read_sweep(TomlReader& reader) {
  std::vector<SweepAxis> axes;
  for (auto& axis_reader : reader.array_of_tables("axes")) {
    SweepAxis axis;
    if (!axis_reader.has("key")) axis_reader.fail_at("key", "every sweep axis needs a key (a dotted key path)");
    axis_reader.read("key", axis.key);
    const toml::node* values = axis_reader.raw("values");
    const toml::node* range = axis_reader.raw("range");
    if ((values == nullptr) == (range == nullptr)) {
      axis_reader.fail_at("values", "give either values = [...] or range = [first, last]");
    }
    if (values != nullptr) {
      const auto* array = values->as_array();
      if (array == nullptr) axis_reader.fail_at("values", "expected an array");
      for (const auto& value : *array) axis.values.push_back(to_sweep_value(value, axis_reader, "values"));
    } else {
      const auto* array = range->as_array();
      if (array == nullptr || array->size() != 2 || !(*array)[0].is_integer() || !(*array)[1].is_integer()) {
        axis_reader.fail_at("range", "expected [first, last] with two integers");
      }
      const auto first = (*array)[0].as_integer()->get();
      const auto last = (*array)[1].as_integer()->get();
      if (last < first) axis_reader.fail_at("range", fmt::format("last ({}) is below first ({})", last, first));
      axis = SweepAxis::integers(axis.key, first, last);
    }
    axis_reader.finish();
    axes.push_back(std::move(axis));
  }
  reader.finish();
  return axes;
}

toml::table parse_document(const ConfigSource& source, std::span<const Assignment> run_assignments) {
  toml::table document;
  try {
    document = toml::parse(source.text, source.name);
  } catch (const toml::parse_error& e) {
    fail("{}:{}:{}: invalid TOML: {}", source.name, e.source().begin.line, e.source().begin.column, e.description());
  }
  const auto apply = [&](const Assignment& assignment, std::string_view what) {
    set_toml_value(document, assignment.key, toml_literal(assignment.value), what);
  };
  for (const auto& assignment : source.overrides) apply(assignment, "override");
  for (const auto& assignment : run_assignments) apply(assignment, "sweep assignment");
  return document;
}

}  // namespace

ConfigSource builtin_config_source() { return {std::string(builtin_config_text()), "<built-in paper.toml>", {}}; }

ConfigSource read_config_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read config file '{}'", path);
  std::ostringstream text;
  text << in.rdbuf();
  return {text.str(), path, {}};
}

ExperimentConfig parse_config(const ConfigSource& source, std::span<const Assignment> run_assignments) {
  const toml::table document = parse_document(source, run_assignments);
  TomlReader root(document, "", source.name);
  ExperimentConfig config;
  if (auto section = root.section("experiment")) read_experiment(*section, config);
  if (auto section = root.section("arena")) read_arena(*section, config.arena);
  if (auto radio = root.section("radio")) {
    if (auto section = radio->section("link")) config.link = read_link(*section);
    if (auto section = radio->section("mac")) config.mac = read_mac(*section);
    radio->finish();
  }
  validate(config.mac, static_cast<std::size_t>(config.arena.robot_count), "radio.mac");
  if (auto section = root.section("explorer")) read_explorer(*section, config.explorer, config.cohesion);
  if (auto section = root.section("sweep")) config.sweep = read_sweep(*section);
  root.finish();
  return config;
}

std::string resolved_config_text(const ConfigSource& source) {
  std::ostringstream out;
  out << parse_document(source, {});
  return out.str();
}

Assignment parse_assignment(std::string_view text) {
  const auto equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0) {
    fail("'{}' is not an assignment: expected key.path=value, e.g. radio.link.k=0.5", text);
  }
  const std::string_view key = text.substr(0, equals);
  const std::string_view value_text = text.substr(equals + 1);
  toml::table parsed;
  try {
    parsed = toml::parse(fmt::format("value = {}", value_text));
  } catch (const toml::parse_error&) {
    return {std::string(key), std::string(value_text)};  // a bare word: a string
  }
  const toml::node& node = *parsed.get("value");
  if (const auto* b = node.as_boolean()) return {std::string(key), b->get()};
  if (const auto* i = node.as_integer()) return {std::string(key), i->get()};
  if (const auto* f = node.as_floating_point()) return {std::string(key), f->get()};
  if (const auto* s = node.as_string()) return {std::string(key), s->get()};
  fail("'{}': only booleans, numbers and strings can be assigned", text);
}

}  // namespace mcswarm
