// The key table: every key of an experiment config, declared once.
//
// Each declaration gives the key's name, where its value lives in the settings, its type and range
// (the codec), its unit, one line of meaning and, where the paper's text says something other
// than the code, a note. The defaults are those of the settings structs (the paper's experiment as
// the reference code runs it), so they are stated nowhere else. Reading, writing (config show, the
// effective config text), docs/config.md and `mcswarm list` all walk this table.
//
// Adding an alternative (a link model, a MAC protocol, a cohesion policy) is one declaration in its
// choice below: `alternative<Holder, Settings>(name, aliases, description, {its keys})`. Its keys
// live in the choice's table next to the other alternatives' keys; when it is not selected they
// are accepted and ignored.
#include "mcswarm/experiment/config_keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/app/explorer_settings.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {
namespace {

using namespace config_schema;

// ------------------------------------------------------------------------- codecs of this table

Real real(NumberRange range) { return Real{range}; }
template <class Int>
Integer<Int> integer(double lo, double hi) {
  return Integer<Int>{NumberRange::closed(lo, hi)};
}
TickCount ticks(double lo, double hi) { return TickCount{NumberRange::closed(lo, hi)}; }

/// A name from one of the explorer's {value, name} tables.
template <class Enum, std::size_t N>
OneOf<Enum> one_of(const std::array<EnumName<Enum>, N>& table) {
  OneOf<Enum> codec;
  for (const auto& entry : table) codec.names.emplace_back(entry.name, entry.value);
  return codec;
}

/// A required number (obstacle sizes): there is no sensible default.
struct RequiredReal {
  using Value = double;
  static constexpr bool required = true;
  NumberRange range;
  void read(TomlReader& table, std::string_view key, double& out) const {
    if (!table.has(key)) table.fail_at(key, "is required (there is no default)");
    out = *table.number(key, range);
  }
  [[nodiscard]] std::string literal(double value) const { return toml_literal(SweepValue{value}); }
  [[nodiscard]] std::string type() const { return "float"; }
  [[nodiscard]] std::string range_text() const { return range.text() + ", required"; }
};

/// A buffer's time-to-live: ticks >= 1, or "never".
struct TimeToLive {
  using Value = std::optional<Ticks>;
  void read(TomlReader& table, std::string_view key, std::optional<Ticks>& out) const {
    const toml::node* node = table.raw(key);
    if (node == nullptr) return;
    if (const auto* text = node->as_string(); text != nullptr && text->get() == "never") {
      out.reset();
    } else if (const auto* count = node->as_integer(); count != nullptr && count->get() >= 1 &&
                                                       static_cast<double>(count->get()) <= kMaxTickCount) {
      out = Ticks(count->get());
    } else {
      table.fail_at(key, fmt::format("expected a number of ticks in [1, {}] or \"never\"", compact_number(kMaxTickCount)));
    }
  }
  [[nodiscard]] std::string literal(const std::optional<Ticks>& value) const {
    return value ? fmt::format("{}", value->count()) : "\"never\"";
  }
  [[nodiscard]] std::string type() const { return "integer | \"never\""; }
  [[nodiscard]] std::string range_text() const { return fmt::format("in [1, {}]", compact_number(kMaxTickCount)); }
};

/// The slot table: one string of '0'/'1' per node (commas and spaces ignored); [] = one slot per node.
struct SlotRows {
  using Value = SlotTable;
  void read(TomlReader& table, std::string_view key, SlotTable& out) const {
    const toml::node* node = table.raw(key);
    if (node == nullptr) return;
    const auto* array = node->as_array();
    if (array == nullptr) table.fail_at(key, "expected an array of strings of '0'/'1', one per node");
    if (array->size() > static_cast<std::size_t>(kMaxRobots)) {
      table.fail_at(key, fmt::format("{} rows; at most {} (one per node)", array->size(), kMaxRobots));
    }
    std::vector<std::string> rows;
    for (const auto& row : *array) {
      if (!row.is_string()) table.fail_at(key, "expected an array of strings of '0'/'1', one per node");
      rows.push_back(row.as_string()->get());
    }
    try {
      out = SlotTable::parse(rows, table.path_of(key));
    } catch (const Error& e) {
      table.fail_at(key, e.what());
    }
  }
  [[nodiscard]] std::string literal(const SlotTable& value) const {
    std::vector<std::string> rows;
    for (const SlotBits& bits : value.own_slots) {
      std::string row;
      for (std::size_t slot = 0; slot < value.length; ++slot) row += bits.test(slot) ? '1' : '0';
      rows.push_back(toml_literal(SweepValue{row}));
    }
    return fmt::format("[{}]", fmt::join(rows, ", "));
  }
  [[nodiscard]] std::string type() const { return "array of strings"; }
  [[nodiscard]] std::string range_text() const { return fmt::format("one row per node, 1..{} slots", kMaxSlots); }
};

/// The separation penalties: "code", "paper" or 7 numbers >= 0.
struct Separation {
  using Value = SeparationPenalties;
  void read(TomlReader& table, std::string_view key, SeparationPenalties& out) const {
    const toml::node* node = table.raw(key);
    if (node == nullptr) return;
    if (const auto* name = node->as_string()) {
      if (name->get() == "code") {
        out = kReferenceSeparation;
      } else if (name->get() == "paper") {
        out = kPaperSeparation;
      } else {
        table.fail_at(key, fmt::format("'{}' is not one of: code, paper (or an array of 7 numbers)", name->get()));
      }
      return;
    }
    const auto* array = node->as_array();
    if (array == nullptr || array->size() != out.size()) {
      table.fail_at(key, "expected \"code\", \"paper\" or an array of 7 penalties for distances 0..6");
    }
    SeparationPenalties penalties{};
    for (std::size_t i = 0; i < penalties.size(); ++i) {
      const auto value = (*array)[i].value<double>();
      if (!value || !std::isfinite(*value) || *value < 0.0) {
        table.fail_at(key, fmt::format("element {} must be a finite number >= 0", i));
      }
      penalties[i] = *value;
    }
    out = penalties;
  }
  [[nodiscard]] std::string literal(const SeparationPenalties& value) const {
    if (value == kReferenceSeparation) return "\"code\"";
    if (value == kPaperSeparation) return "\"paper\"";
    std::vector<std::string> numbers;
    for (const double penalty : value) numbers.push_back(toml_literal(SweepValue{penalty}));
    return fmt::format("[{}]", fmt::join(numbers, ", "));
  }
  [[nodiscard]] std::string type() const { return "\"code\" | \"paper\" | 7 floats"; }
  [[nodiscard]] std::string range_text() const { return ">= 0"; }
};

/// A unicast buffer's recipient: a node index, or "all" (one copy to every other node).
struct Recipient {
  using Value = std::optional<NodeId>;
  void read(TomlReader& table, std::string_view key, std::optional<NodeId>& out) const {
    const toml::node* node = table.raw(key);
    if (node == nullptr) return;
    if (const auto* text = node->as_string(); text != nullptr && text->get() == "all") {
      out.reset();
    } else if (const auto* index = node->as_integer(); index != nullptr && index->get() >= 0 && index->get() < kMaxRobots) {
      out = NodeId(static_cast<NodeId::rep_type>(index->get()));
    } else {
      table.fail_at(key, fmt::format("expected a node index in [0, {}] or \"all\"", kMaxRobots - 1));
    }
  }
  [[nodiscard]] std::string literal(const std::optional<NodeId>& value) const {
    return value ? fmt::format("{}", value->index()) : "\"all\"";
  }
  [[nodiscard]] std::string type() const { return "integer | \"all\""; }
  [[nodiscard]] std::string range_text() const { return fmt::format("in [0, {}]", kMaxRobots - 1); }
};

/// The trace model's default table: the paper's law at k = 1/4, 0.95 / (1 + (0.25 (d - 0.5))^2), at
/// a few distances (rounded to 3 digits), so that `model = "trace"` works out of the box.
const MeasuredTraceLink kExampleTrace{
    .source = "",
    .points = {{0.5, 0.95}, {1, 0.935}, {2, 0.833}, {3, 0.683}, {4, 0.538}, {6, 0.329}, {8, 0.21}, {10, 0.143}, {15, 0.067}}};

/// The measured trace's table: `points = [[distance_m, pdr], ...]` inline, or `file` = a CSV of
/// "distance_m,pdr" lines (trace_link.hpp), not both. The canonical text always writes the points,
/// so a run's effective config (its identity) carries the table itself, not a path.
class TraceTable final : public Member<MeasuredTraceLink> {
 public:
  void read(TomlReader& table, MeasuredTraceLink& trace) const override {
    if (table.has("points") && table.has("file")) table.fail_at("file", "give either points or file, not both");
    if (const auto file = table.string("file")) {
      try {
        trace = MeasuredTraceLink::from_csv(*file);
      } catch (const Error& e) {
        table.fail_at("file", e.what());
      }
    }
    const toml::node* node = table.raw("points");
    if (node == nullptr) return;
    const auto* array = node->as_array();
    if (array == nullptr) table.fail_at("points", "expected an array of [distance_m, pdr] pairs");
    MeasuredTraceLink read{.source = "", .points = {}};
    for (std::size_t i = 0; i < array->size(); ++i) {
      const auto* pair = (*array)[i].as_array();
      const auto distance = pair != nullptr && pair->size() == 2 ? (*pair)[0].value<double>() : std::nullopt;
      const auto pdr = pair != nullptr && pair->size() == 2 ? (*pair)[1].value<double>() : std::nullopt;
      if (!distance || !pdr) table.fail_at("points", fmt::format("element {} is not a [distance_m, pdr] pair of numbers", i));
      read.points.push_back({.distance_m = *distance, .pdr = *pdr});
    }
    try {
      read.validate("the table");
    } catch (const Error& e) {
      table.fail_at("points", e.what());
    }
    trace = std::move(read);
  }
  void discard(TomlReader& table) const override {
    table.consume("points");
    table.consume("file");
  }
  void write(TomlWriter& out, const MeasuredTraceLink& trace) const override {
    std::vector<std::string> pairs;
    for (const TracePoint& p : trace.points) {
      pairs.push_back(fmt::format("[{}, {}]", toml_literal(SweepValue{p.distance_m}), toml_literal(SweepValue{p.pdr})));
    }
    out.value("points", fmt::format("[{}]", fmt::join(pairs, ", ")));
  }
  void document(DocBuilder& docs, const MeasuredTraceLink& defaults) const override {
    TomlWriter values;
    write(values, defaults);
    ConfigKeyInfo& points = docs.add(ConfigKeyInfo::Kind::kKey, docs.path("points"));
    points.type = "array of [float, float]";
    points.unit = "m, PDR";
    points.range = "distances >= 0, increasing; PDRs in [0, 1]";
    points.default_value = values.inline_entries().front().second;
    points.description = "the table [[distance_m, pdr], ...], linear between points, held at the ends (default: the "
                         "paper's law at k = 1/4, sampled)";
    ConfigKeyInfo& file = docs.add(ConfigKeyInfo::Kind::kKey, docs.path("file"));
    file.type = "string";
    file.description = "instead of points: a CSV file of \"distance_m,pdr\" lines ('#' comments, an optional header), "
                       "relative to the working directory";
  }
  void names(std::vector<std::string_view>& out) const override {
    out.push_back("points");
    out.push_back("file");
  }
};

/// The radio experiment's queueing periods: one number of ticks for every MAC buffer, or an array
/// of one per buffer (radio_experiment_settings.hpp).
struct Periods {
  using Value = std::vector<Ticks>;
  void read(TomlReader& table, std::string_view key, std::vector<Ticks>& out) const {
    const toml::node* node = table.raw(key);
    if (node == nullptr) return;
    const auto period = [&](const toml::node& value) {
      const auto* count = value.as_integer();
      if (count == nullptr || count->get() < 1 || static_cast<double>(count->get()) > kMaxTickCount) {
        table.fail_at(key, fmt::format("expected a number of ticks in [1, {}], or an array of them (one per buffer)",
                                       compact_number(kMaxTickCount)));
      }
      return Ticks(count->get());
    };
    std::vector<Ticks> periods;
    if (const auto* array = node->as_array()) {
      if (array->empty() || array->size() > kMaxBuffers) {
        table.fail_at(key, fmt::format("{} periods; give 1..{} (one per buffer)", array->size(), kMaxBuffers));
      }
      for (const toml::node& element : *array) periods.push_back(period(element));
    } else {
      periods.push_back(period(*node));
    }
    out = std::move(periods);
  }
  [[nodiscard]] std::string literal(const std::vector<Ticks>& value) const {
    std::vector<std::string> counts;
    for (const Ticks period : value) counts.push_back(fmt::format("{}", period.count()));
    return counts.size() == 1 ? counts.front() : fmt::format("[{}]", fmt::join(counts, ", "));
  }
  [[nodiscard]] std::string type() const { return "integer | array of integers"; }
  [[nodiscard]] std::string range_text() const { return fmt::format("in [1, {}]", compact_number(kMaxTickCount)); }
};

// ------------------------------------------------------------------------------------ [sweep]

bool is_sweepable_key(std::string_view path);

SweepValue sweep_value(TomlReader& axis, const toml::node& node) {
  if (const auto* b = node.as_boolean()) return b->get();
  if (const auto* i = node.as_integer()) return i->get();
  if (const auto* f = node.as_floating_point()) {
    if (!std::isfinite(f->get())) axis.fail_at("values", "sweep values must be finite numbers");
    return f->get();
  }
  if (const auto* s = node.as_string()) return s->get();
  axis.fail_at("values", "sweep values must be booleans, numbers or strings");
}

/// [[sweep.axes]]: which keys the study varies. Not part of a run's effective config.
class SweepSection final : public Member<ExperimentConfig> {
 public:
  void read(TomlReader& table, ExperimentConfig& config) const override {
    auto sweep = table.section("sweep");
    if (!sweep) return;
    static constexpr std::array<std::string_view, 1> kSweepKeys{"axes"};
    static constexpr std::array<std::string_view, 3> kAxisKeys{"key", "values", "range"};
    sweep->declare(kSweepKeys);
    std::vector<SweepAxis> axes;
    std::size_t runs = 1;
    for (TomlReader& axis_table : sweep->array_of_tables("axes", kMaxSweepAxes)) {
      axis_table.declare(kAxisKeys);
      SweepAxis axis;
      if (!axis_table.has("key")) axis_table.fail_at("key", "every sweep axis needs a key (a dotted key path)");
      axis.key = *axis_table.string("key");
      if (axis.key.starts_with("radio_experiment.")) {
        axis_table.fail_at("key", fmt::format("'{}' is a key of mcswarm radio, which runs no sweep; the runs of a sweep "
                                              "do not read [radio_experiment]",
                                              axis.key));
      }
      if (!is_sweepable_key(axis.key)) {
        std::vector<std::string_view> keys;
        for (const ConfigKeyInfo& row : config_key_table()) keys.push_back(row.path);
        axis_table.fail_at("key", fmt::format("'{}' is not a config key{} (any key of docs/config.md outside arrays of "
                                              "tables can be swept)",
                                              axis.key, did_you_mean(axis.key, keys)));
      }
      const toml::node* values = axis_table.raw("values");
      const toml::node* range = axis_table.raw("range");
      if ((values == nullptr) == (range == nullptr)) {
        axis_table.fail_at("values", "give either values = [...] or range = [first, last]");
      }
      if (values != nullptr) {
        const auto* array = values->as_array();
        if (array == nullptr) axis_table.fail_at("values", "expected an array");
        if (array->size() > kMaxSweepRuns) {
          axis_table.fail_at("values", fmt::format("{} values; a sweep has at most {} runs", array->size(), kMaxSweepRuns));
        }
        for (const auto& value : *array) axis.values.push_back(sweep_value(axis_table, value));
      } else {
        const auto* array = range->as_array();
        if (array == nullptr || array->size() != 2 || !(*array)[0].is_integer() || !(*array)[1].is_integer()) {
          axis_table.fail_at("range", "expected [first, last] with two integers");
        }
        const std::int64_t first = (*array)[0].as_integer()->get();
        const std::int64_t last = (*array)[1].as_integer()->get();
        if (last < first) axis_table.fail_at("range", fmt::format("last ({}) is below first ({})", last, first));
        if (static_cast<std::uint64_t>(last) - static_cast<std::uint64_t>(first) >= kMaxSweepRuns) {
          axis_table.fail_at("range", fmt::format("{}..{} has more than {} values; a sweep has at most {} runs", first,
                                                  last, kMaxSweepRuns, kMaxSweepRuns));
        }
        axis = SweepAxis::integers(axis.key, first, last);
      }
      if (axis.values.size() > kMaxSweepRuns / runs) {
        sweep->fail_at("axes", fmt::format("the sweep has more than {} runs (at axis '{}'); split it into several sweeps",
                                           kMaxSweepRuns, axis.key));
      }
      runs *= std::max<std::size_t>(axis.values.size(), 1);
      axes.push_back(std::move(axis));
    }
    config.sweep = std::move(axes);
  }
  void discard(TomlReader& table) const override { table.consume("sweep"); }
  void write(TomlWriter& out, const ExperimentConfig& config) const override {
    if (config.sweep.empty()) return;
    TomlWriter& sweep = out.table("sweep");
    for (const SweepAxis& axis : config.sweep) {
      TomlWriter& entry = sweep.array_element("axes");
      entry.value("key", toml_literal(SweepValue{axis.key}));
      if (const auto range = consecutive_integers(axis)) {
        entry.value("range", fmt::format("[{}, {}]", range->first, range->second));
      } else {
        std::vector<std::string> values;
        for (const SweepValue& value : axis.values) values.push_back(toml_literal(value));
        entry.value("values", fmt::format("[{}]", fmt::join(values, ", ")));
      }
    }
  }
  void document(DocBuilder& docs, const ExperimentConfig& /*defaults*/) const override {
    {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kSection, "sweep");
      row.type = "table";
      row.description = "the study: which keys vary over which values; not part of a run's config";
    }
    {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kTableArray, "sweep.axes");
      row.type = "array of tables";
      row.range = fmt::format("at most {} axes, {} runs", kMaxSweepAxes, kMaxSweepRuns);
      row.default_value = "[]";
      row.description = "the axes, first slowest: runs are their cartesian product, a run's id its "
                                        "position in that order";
    }
    {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kKey, "sweep.axes[].key");
      row.type = "string";
      row.range = "required";
      row.description = "the dotted key path swept, e.g. \"radio.link.k\"";
    }
    {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kKey, "sweep.axes[].values");
      row.type = "array";
      row.description = "the values, all of one type (write 1.0, not 1, among floats); or range";
    }
    {
      ConfigKeyInfo& row = docs.add(ConfigKeyInfo::Kind::kKey, "sweep.axes[].range");
      row.type = "[integer, integer]";
      row.description = "[first, last]: the integers first..last, inclusive (e.g. seeds 1..100)";
    }
  }
  void names(std::vector<std::string_view>& out) const override { out.push_back("sweep"); }

 private:
  // [first, last] when the axis is three or more consecutive ascending integers (written as a range).
  static std::optional<std::pair<std::int64_t, std::int64_t>> consecutive_integers(const SweepAxis& axis) {
    if (axis.values.size() < 3) return std::nullopt;
    for (std::size_t i = 0; i < axis.values.size(); ++i) {
      const auto* value = std::get_if<std::int64_t>(&axis.values[i]);
      if (value == nullptr) return std::nullopt;
      if (i > 0 && *value != std::get<std::int64_t>(axis.values[i - 1]) + 1) return std::nullopt;
    }
    return std::pair{std::get<std::int64_t>(axis.values.front()), std::get<std::int64_t>(axis.values.back())};
  }
};

// ---------------------------------------------------------------------------- the declarations

/// The cohesion policy T with the name, alias and description of its row in kCohesionPolicies.
template <class T>
AlternativePtr<CohesionPolicy> cohesion_alternative(Members<T> members) {
  const CohesionPolicyInfo& info = *cohesion_policy_info(CohesionPolicy{T{}});
  return alternative<CohesionPolicy, T>(info.name, {info.alias}, info.description, std::move(members));
}

Members<ExperimentConfig> declare_experiment() {
  using S = SimulationSettings;
  return {
      key<ExperimentConfig>("duration_s", &S::duration,
                            WholeSeconds{NumberRange::closed(1, static_cast<double>(kMaxDurationSeconds))},
                            {"s", "simulated seconds per run (100 ticks of 10 ms each)"}),
      key<ExperimentConfig>("seed", &S::seed, Integer<std::uint64_t>{NumberRange::non_negative()},
                            {"", "selects the arena (reference generator) and seeds every random stream"}),
  };
}

Members<ArenaGeneratorSettings> declare_arena() {
  using A = ArenaGeneratorSettings;
  using G = ObstacleGroupSettings;
  const NumberRange distance = NumberRange::closed(0, kMaxArenaHalfExtent);
  const Members<G> box{
      key<G>("size_x", Access<G, double>([](G& g) -> double& { return g.size.x; }),
             RequiredReal{NumberRange::positive_up_to(kMaxObstacleSize)}, {"m", "full side length along x (boxes)"}),
      key<G>("size_y", Access<G, double>([](G& g) -> double& { return g.size.y; }),
             RequiredReal{NumberRange::positive_up_to(kMaxObstacleSize)}, {"m", "full side length along y (boxes)"}),
  };
  const Members<G> cylinder{
      key<G>("radius", &G::radius, RequiredReal{NumberRange::positive_up_to(kMaxObstacleSize)}, {"m", "radius (cylinders)"}),
  };
  const Members<G> group{
      key<G>("id_prefix", &G::id_prefix, Text{.max_length = 64, .required = true},
             {"", "obstacle ids are \"<id_prefix>-<i>\", i = the loop index (a skipped obstacle's id is missing)"}),
      choice<G, G>("shape", "", "boxes also draw a yaw, cylinders do not", &itself<G>,
                   {enum_alternative<G, ObstacleShape>("box", "a box of size_x by size_y, turned by a random yaw",
                                                       &G::shape, ObstacleShape::kBox, box),
                    enum_alternative<G, ObstacleShape>("cylinder", "a cylinder of the given radius", &G::shape,
                                                       ObstacleShape::kCylinder, cylinder)}),
      key<G>("min_count", &G::min_count, integer<int>(0, kMaxObstacles),
             {"", "the group's count is randint(min_count, max_count), drawn just before its obstacles"}),
      key<G>("max_count", &G::max_count, integer<int>(0, kMaxObstacles), {"", "see min_count"}),
  };
  return {
      key<A>("robot_count", &A::robot_count, integer<int>(1, kMaxRobots), {"", "robots node0 .. node{N-1}; in mcswarm radio the static nodes"}),
      key<A>("cluster_centre_limit", &A::cluster_centre_limit, real(distance),
             {"m", "the robot cluster centre is drawn from U(-limit, +limit)^2"}),
      key<A>("robot_offset_limit", &A::robot_offset_limit, real(distance),
             {"m", "first placement try of a robot within +-limit of the cluster centre, per axis",
              "the paper says the robots start in a 1.8 m square (+-0.9); the code's first try uses +-0.8"}),
      key<A>("robot_retry_offset_limit", &A::robot_retry_offset_limit, real(distance),
             {"m", "retries (robot too close to an earlier one) within +-limit"}),
      key<A>("min_robot_spacing", &A::min_robot_spacing, real(distance),
             {"m", "a robot is redrawn while closer than this to an earlier one"}),
      key<A>("max_robot_retries", &A::max_robot_retries, integer<int>(0, kMaxPlacementRetries),
             {"", "a robot still too close after this many retries fails the seed"}),
      key<A>("obstacle_centre_limit", &A::obstacle_centre_limit, real(distance),
             {"m", "obstacle centres are drawn from U(-limit, +limit)^2"}),
      key<A>("obstacle_gap", &A::obstacle_gap, real(distance),
             {"m", "minimum centre distance of an obstacle to the robot starts and earlier obstacles"}),
      key<A>("obstacle_max_redraws", &A::obstacle_max_redraws, integer<int>(0, kMaxPlacementRetries),
             {"", "an obstacle still in conflict after the first try and this many redraws is skipped"}),
      key<A>("half_extent", &A::half_extent, real(NumberRange::positive_up_to(kMaxArenaHalfExtent)),
             {"m", "the walls stand on x = +-half_extent and y = +-half_extent"}),
      key<A>("wall_thickness", &A::wall_thickness, real(NumberRange::positive_up_to(kMaxWallThickness)), {"m", "wall thickness"}),
      table_array<A, G>("obstacle_groups",
                        "groups of obstacles of one shape and size, drawn in this order; changing any generator key "
                        "changes the arenas (the defaults reproduce the reference's)",
                        static_cast<std::size_t>(kMaxObstacles), &A::obstacle_groups, G{}, group),
  };
}

Members<LinkModel> declare_link() {
  const Members<PaperLinkModel> paper{
      key<PaperLinkModel>("pdr_max", &PaperLinkModel::pdr_max, real(NumberRange::positive_up_to(1)),
                          {"", "PDR at distances below d0 (the reference's pdrModifier)"}),
      key<PaperLinkModel>("d0", &PaperLinkModel::d0, real(NumberRange::non_negative()),
                          {"m", "where the fall-off starts (dropoffStart)"}),
      reciprocal<PaperLinkModel>(
          "k", "dropoff_factor", &PaperLinkModel::dropoff_factor, NumberRange::positive(),
          {"1/m", "fall-off: PDR = pdr_max / (1 + (k (d - d0))^2) beyond d0; the paper sweeps 1/8, 1/4, 1/2, 1"},
          {"m", "= 1/k, the reference's dropoffFactor (the PDR halves at d0 + dropoff_factor); give k or this"}),
  };
  const Members<UnitDiscLink> disc{
      key<UnitDiscLink>("range", &UnitDiscLink::range, real(NumberRange::non_negative()),
                        {"m", "receivers at distance <= range can hear the sender"}),
      key<UnitDiscLink>("pdr", &UnitDiscLink::pdr, real(NumberRange::positive_up_to(1)), {"", "PDR inside the range"}),
  };
  using L = LogDistanceLink;
  const NumberRange any{};  // any finite number
  const Members<L> propagation{
      key<L>("tx_power_dbm", &L::tx_power_dbm, real(any), {"dBm", "P_tx, the transmit power (-25: the CC2420's lowest)"}),
      key<L>("reference_loss_db", &L::reference_loss_db, real(any),
             {"dB", "PL(d_ref), the path loss at the reference distance (40.05: free space at 1 m, 2.4 GHz)"}),
      key<L>("reference_distance_m", &L::reference_distance_m, real(NumberRange::positive()),
             {"m", "d_ref; closer links have the loss PL(d_ref)"}),
      key<L>("exponent", &L::exponent, real(NumberRange::positive()),
             {"", "n: PL(d) = PL(d_ref) + 10 n log10(d / d_ref) (2 free space, 4 near the floor)"}),
      key<L>("noise_floor_dbm", &L::noise_floor_dbm, real(any), {"dBm", "N: SNR = P_tx - PL(d) - shadowing - attenuation - N"}),
      key<L>("packet_bytes", &L::packet_bytes, integer<std::uint32_t>(1, 127),
             {"bytes", "L: PDR = (1 - BER_O-QPSK(SNR))^(8 L), IEEE 802.15.4 at 2.4 GHz"}),
      key<L>("shadowing_sigma_db", &L::shadowing_sigma_db, real(NumberRange::non_negative()),
             {"dB", "sigma of the log-normal shadowing per link pair (0: none)"}),
      key<L>("correlation_distance_m", &L::correlation_distance_m, real(NumberRange::positive()),
             {"m", "the shadowing's lattice step over the link midpoint: decorrelated within two steps"}),
      key<L>("correlation_time_s", &L::correlation_time_s, real(NumberRange::positive()),
             {"s", "the shadowing's lattice step in time: decorrelated within two steps"}),
  };
  using O = ObstacleLink;
  const Members<O> obstacle{
      part<O, L>(&O::propagation, propagation),
      key<O>("wall_loss_db", &O::wall_loss_db, real(NumberRange::non_negative()),
             {"dB", "loss per arena wall met by the straight line between the two robots"}),
      key<O>("obstacle_loss_db", &O::obstacle_loss_db, real(NumberRange::non_negative()),
             {"dB", "loss per obstacle met by that line"}),
  };
  using GE = GilbertElliottLink;
  const Members<GE> bursty{
      part<GE, PaperLinkModel>(&GE::good, paper),
      key<GE>("bad_pdr_factor", &GE::bad_pdr_factor, real(NumberRange::closed(0, 1)),
              {"", "the bad state's PDR as a fraction of the good state's (the paper's law)"}),
      key<GE>("mean_good_s", &GE::mean_good_s, real(NumberRange::closed(0.01, 1e9)),
              {"s", "mean sojourn in the good state (geometric, per link pair)"}),
      key<GE>("mean_bad_s", &GE::mean_bad_s, real(NumberRange::closed(0.01, 1e9)),
              {"s", "mean burst: sojourn in the bad state (geometric, per link pair)"}),
  };
  return {
      choice<LinkModel, LinkModel>(
          "model", "Link models", "the radio propagation model: the probability that a frame reaches a receiver",
          &itself<LinkModel>,
          {
              alternative<LinkModel, PaperLinkModel>(
                  PaperLinkModel::kName, {}, "the paper's: PDR = pdr_max / (1 + (k (d - d0))^2) for d >= d0, pdr_max below",
                  paper),
              alternative<LinkModel, PerfectLink>(PerfectLink::kName, {}, "every frame arrives, at any distance (PDR 1)",
                                                  {}),
              alternative<LinkModel, UnitDiscLink>(UnitDiscLink::kName, {}, "PDR pdr up to range, 0 beyond", disc),
              alternative<LinkModel, LogDistanceLink>(
                  LogDistanceLink::kName, {},
                  "log-distance path loss, log-normal shadowing correlated in space and time, the 802.15.4 O-QPSK curve",
                  propagation),
              alternative<LinkModel, ObstacleLink>(
                  ObstacleLink::kName, {}, "log-distance plus a loss in dB per wall and obstacle on the line of sight",
                  obstacle),
              alternative<LinkModel, GilbertElliottLink>(
                  GilbertElliottLink::kName, {},
                  "bursty losses: a two-state Gilbert-Elliott channel per link pair over the paper's law", bursty),
              alternative<LinkModel, MeasuredTraceLink>(
                  MeasuredTraceLink::kName, {}, "a measured table of PDR against distance, interpolated linearly",
                  {std::make_shared<TraceTable>()}, kExampleTrace),
          }),
  };
}

Members<MacSettings> declare_mac() {
  using M = MixedCriticalitySettings;
  using N = NaiveBroadcastSettings;
  const Members<BufferSettings> buffer{
      key<BufferSettings>("name", &BufferSettings::name, Text{.max_length = 64, .required = true},
                          {"", "unique; what the application queues into (the explorer uses position and coverage)"}),
      key<BufferSettings>("criticality", &BufferSettings::criticality,
                          OneOf<Criticality>{{{"lo", Criticality::kLo}, {"hi", Criticality::kHi}}},
                          {"", "LO buffers are emptied on the switch to HI and refused while in HI"}),
      key<BufferSettings>("ttl_ticks", &BufferSettings::ttl, TimeToLive{},
                          {"ticks", "time-to-live from queueing (see expiry), or \"never\""}),
      key<BufferSettings>("target_acks", &BufferSettings::target_acks, integer<std::uint32_t>(1, kMaxRobots - 1),
                          {"", "distinct peers that must acknowledge a message (at most robot_count - 1)"}),
  };
  const Members<M> mixed{
      key<M>("switch_threshold_a", &M::threshold_a, real(NumberRange::non_negative()),
             {"", "switch to HI when failed > a + b * busy (failed, busy: counts of the current busy period)"}),
      key<M>("switch_threshold_b", &M::threshold_b, real(NumberRange::non_negative()),
             {"", "failures allowed per payload transmission, b of the threshold above"}),
      key<M>("expiry", &M::expiry,
             OneOf<ExpiryPolicy>{{{"hi-only", ExpiryPolicy::kHiOnly}, {"always", ExpiryPolicy::kAlways}}},
             {"", "when TTLs are enforced: only in HI (the reference code) or always",
              "the paper's wording (positions are retried for at most 0.8 s) is \"always\""}),
      key<M>("slot_table", &M::slot_table, SlotRows{},
             {"", "the TDMA table: one string of '0'/'1' per node, e.g. [\"10\", \"01\"]; [] = node i owns slot i of N"}),
      table_array<M, BufferSettings>("buffers", "the MAC buffers in priority order, highest first", kMaxBuffers,
                                     &M::buffers, BufferSettings{}, buffer),
  };
  const Members<N> naive{
      key<N>("repeats", &N::repeats, integer<std::uint32_t>(0, static_cast<double>(kMaxRepeats)),
             {"", "extra copies of every message (numRepeats)"}),
      table_array<N, std::string>("buffers", "buffer names the application may queue into; all share one FIFO",
                                  kMaxBuffers, &N::buffers, std::string{},
                                  {key<std::string>("name", &itself<std::string>, Text{.max_length = 64, .required = true},
                                                    {"", "a buffer name (the other keys of a buffer are ignored)"})}),
  };
  using AT = AirTightSettings;
  using AB = AirTightBufferSettings;
  using F = FloodingSettings;
  const Members<AB> airtight_buffer{
      key<AB>("name", &AB::name, Text{.max_length = 64, .required = true}, {"", "unique; what the application queues into"}),
      key<AB>("criticality", &AB::criticality, OneOf<Criticality>{{{"lo", Criticality::kLo}, {"hi", Criticality::kHi}}},
              {"", "LO buffers are emptied on the switch to HI and refused while in HI"}),
      key<AB>("period_ticks", &AB::period, ticks(1, kMaxTickCount),
              {"ticks", "release jitter control: at most one message per period; the analysis' T"}),
      key<AB>("recipient", &AB::recipient, Recipient{},
              {"", "the node every message goes to, or \"all\": one unicast copy to every other node"}),
  };
  const NumberRange probability_open = NumberRange::above_up_to(0, 1);
  const NumberRange open_unit{.min = 0.0, .max = 1.0, .min_exclusive = true, .max_exclusive = true};
  const Members<AT> airtight{
      key<AT>("slot_table", &AT::slot_table, SlotRows{},
              {"", "the TDMA table as for mixed-criticality; [] = node i owns slot i of N"}),
      table_array<AT, AB>("buffers", "the unicast buffers in priority order, highest first", kMaxBuffers, &AT::buffers,
                          AB{}, airtight_buffer),
      key<AT>("lo_assumed_pdr", &AT::lo_assumed_pdr, real(probability_open),
              {"", "p of FaultModel(n, LO): at most m of n transmissions fail if data and ack each arrive with p"}),
      key<AT>("lo_confidence", &AT::lo_confidence, real(open_unit), {"", "confidence of FaultModel(n, LO)"}),
      key<AT>("hi_assumed_pdr", &AT::hi_assumed_pdr, real(probability_open), {"", "p of FaultModel(n, HI)"}),
      key<AT>("hi_confidence", &AT::hi_confidence, real(open_unit), {"", "confidence of FaultModel(n, HI)"}),
  };
  const Members<F> flooding{
      key<F>("slot_table", &F::slot_table, SlotRows{},
             {"", "who initiates each round's flood; [] = node i owns round i of N"}),
      table_array<F, std::string>("buffers", "buffer names in priority order, each its own FIFO", kMaxBuffers, &F::buffers,
                                  std::string{},
                                  {key<std::string>("name", &itself<std::string>, Text{.max_length = 64, .required = true},
                                                    {"", "a buffer name"})}),
      key<F>("repeats", &F::repeats, integer<std::uint32_t>(0, static_cast<double>(kMaxRepeats)),
             {"", "extra floods of every message in later rounds"}),
      key<F>("transmissions", &F::transmissions, integer<std::uint32_t>(1, 100),
             {"", "N_TX: transmissions of every node in a flood (Glossy)"}),
      key<F>("relay_steps", &F::relay_steps, integer<std::uint32_t>(1, 200),
             {"", "synchronous transmission steps within the round's slot"}),
      key<F>("alignment", &F::alignment, real(NumberRange::closed(0, 1)),
             {"", "c: chance that each concurrent relay beyond the first stays constructive"}),
  };
  return {
      choice<MacSettings, MacSettings>(
          "protocol", "MAC protocols", "the medium access protocol of every node", &itself<MacSettings>,
          {
              alternative<MacSettings, M>(MixedCriticalityMac::kName, {},
                                          "the paper's TDMA broadcast with delayed acks; switches to HI when "
                                          "transmissions keep failing",
                                          mixed),
              alternative<MacSettings, N>(NaiveBroadcastMac::kName, {},
                                          "the earlier paper's baseline: repeats + 1 copies, listen before talk, no "
                                          "acks, always LO",
                                          naive),
              alternative<MacSettings, AT>(AirTightMac::kName, {},
                                           "AirTight's point-to-point variant: unicast with MAC acks, the binomial "
                                           "fault model's switch to HI, release jitter control",
                                           airtight),
              alternative<MacSettings, F>(FloodingMac::kName, {},
                                          "Glossy/LWB-style flooding: one flood per round, synchronous relays within "
                                          "the slot, no acks, always LO",
                                          flooding),
          }),
  };
}

Members<ExperimentConfig> declare_explorer() {
  using E = ExplorerSettings;
  using S = SimulationSettings;
  const NumberRange points = NumberRange::non_negative();
  const Members<CohesionPolicy> cohesion{
      choice<CohesionPolicy, CohesionPolicy>(
          "cohesion", "Cohesion policies",
          "when, and how strongly, a robot is pulled towards the others: a candidate cell d m from their centroid "
          "loses coefficient * d^3 points",
          &itself<CohesionPolicy>,
          {
              cohesion_alternative<NoCohesion>({}),
              cohesion_alternative<ConstantCohesion>(
                  {key<ConstantCohesion>("constant_coefficient", &ConstantCohesion::coefficient, real(points),
                                         {"points/m^3", "constant: the cohesion coefficient"})}),
              cohesion_alternative<HalfCohesion>(
                  {key<HalfCohesion>("half_coefficient", &HalfCohesion::coefficient, real(points),
                                     {"points/m^3", "half: the cohesion coefficient",
                                      "the paper's \"half the centroid distance\": 8 (d/2)^3 = d^3"})}),
              cohesion_alternative<MixedCriticalityCohesion>({
                  key<MixedCriticalityCohesion>("mixed_coefficient", &MixedCriticalityCohesion::coefficient, real(points),
                                                {"points/m^3", "mixed: the cohesion coefficient while active"}),
                  key<MixedCriticalityCohesion>("mixed_window_ticks", &MixedCriticalityCohesion::window, ticks(1, 1e9),
                                                {"ticks", "mixed: active while the MAC was in HI at some tick of the "
                                                          "last this many ticks"}),
              }),
              cohesion_alternative<PredictiveCohesion>({
                  key<PredictiveCohesion>("predictive_coefficient", &PredictiveCohesion::coefficient, real(points),
                                          {"points/m^3", "predictive: the cohesion coefficient while active"}),
                  key<PredictiveCohesion>("predictive_threshold", &PredictiveCohesion::threshold,
                                          real(NumberRange::closed(0.0, 1.0)),
                                          {"", "predictive: active while the predicted probability that the robot's "
                                               "position messages miss their TTL exceeds this (docs/analysis.md section 5)"}),
              }),
          }),
  };
  const Members<E> explorer{
      key<E>("separation", &E::separation, Separation{},
             {"points", "penalty per other robot whose target is 0..6 cells away: \"code\" 40000/20000/10000/4/1/0.25/0.1",
              "the paper's text has 400000/200000/100000/4/1/0.25/0.1: \"paper\""}),
      key<E>("frontier_distance", &E::frontier_distance, one_of(kFrontierDistanceNames),
             {"", "distance to the nearest unexplored cell: Chebyshev to the nearest Frontier cell (the code)",
              "the paper's \"closest reachable unexplored cell\" is \"path\": fewest steps over cells not Occupied"}),
      key<E>("centroid", &E::centroid, one_of(kCentroidSourceNames),
             {"", "the cohesion centroid: the other robots' announced targets (the code)",
              "the paper's \"most recent position information\" is \"positions\": their current cells"}),
      key<E>("empty_centroid", &E::empty_centroid, one_of(kEmptyCentroidNames),
             {"", "with no other robot known: NaN scores make candidate 0 win (the code), or skip the cohesion term",
              "the paper says nothing; \"skip\" is the natural reading"}),
      key<E>("diagonal_penalty", &E::diagonal_penalty, real(points), {"points", "for each of the four diagonal candidates"}),
      key<E>("previous_cell_penalty", &E::previous_cell_penalty, real(points), {"points", "for the cell the robot came from"}),
      key<E>("unexplored_bonus", &E::unexplored_bonus, real(points), {"points", "for an Unknown or Frontier candidate"}),
      key<E>("occupied_penalty", &E::occupied_penalty, real(points), {"points", "for an Occupied candidate"}),
      key<E>("dwell_divisor", &E::dwell_divisor, real(NumberRange::positive()),
             {"", "staying in the goal cell costs (consecutive stay decisions) / dwell_divisor points"}),
      key<E>("obstacle_range", &E::obstacle_range, real(NumberRange::positive()),
             {"m", "a rangefinder reading below this marks its hit cell Occupied"}),
      key<E>("arrival_radius", &E::arrival_radius, real(NumberRange::positive()),
             {"m", "the goal is reached within this distance of its centre"}),
      key<E>("stuck_after_ticks", &E::stuck_after, ticks(1, 1e9),
             {"ticks", "no arrival for this long: mark the goal Occupied and back off"}),
      key<E>("very_stuck_after_ticks", &E::very_stuck_after, ticks(1, 1e9),
             {"ticks", "no arrival for this long: blacklist the goal and re-plan (> stuck_after_ticks + 1)"}),
      key<E>("steering_horizon", &E::steering_horizon, real(NumberRange::positive()),
             {"s", "the turn term would remove the heading error in this time"}),
      key<E>("position_expiry_ticks", &E::position_expiry, ticks(0, kMaxTickCount),
             {"ticks", "receivers ignore position messages older than this"}),
  };
  return {part<ExperimentConfig, CohesionPolicy>(&S::cohesion, cohesion),
          part<ExperimentConfig, ExplorerSettings>(&S::explorer, explorer)};
}

Members<RadioExperimentSettings> declare_radio_experiment() {
  using R = RadioExperimentSettings;
  const auto spacing = key<R>("spacing", &R::spacing, real(NumberRange::positive_up_to(kMaxArenaHalfExtent)),
                              {"m", "distance between neighbours (nodes stand at least two body radii apart)"});
  return {
      choice<R, R>(
          "layout", "Node layouts of mcswarm radio",
          "where the nodes stand (arena.robot_count of them, no walls); every node is a Pi-Puck body",
          &itself<R>,
          {enum_alternative<R, NodeLayout>("line", "node i at (i * spacing, 0)", &R::layout, NodeLayout::kLine, {spacing}),
           enum_alternative<R, NodeLayout>("grid", "a square grid filled row by row, ceil(sqrt(N)) nodes a row",
                                           &R::layout, NodeLayout::kGrid, {spacing}),
           enum_alternative<R, NodeLayout>(
               "circle", "evenly on a circle round the origin, node i at angle 2 pi i / N", &R::layout,
               NodeLayout::kCircle,
               {key<R>("radius", &R::radius, real(NumberRange::positive_up_to(kMaxArenaHalfExtent)),
                       {"m", "the circle's radius"})}),
           enum_alternative<R, NodeLayout>(
               "file", "one node per line of a CSV file", &R::layout, NodeLayout::kFile,
               {key<R>("positions_file", &R::positions_file, Text{.max_length = 4096},
                       {"", "a CSV of \"x,y\" lines in metres, one per node ('#' comments, blank lines and a first "
                            "line \"x,y\" skipped), relative to the working directory; as many lines as "
                            "arena.robot_count"})})}),
      key<R>("period_ticks", &R::periods, Periods{},
             {"ticks", "every node queues one message into each MAC buffer (radio.mac.buffers) every this many ticks, "
                       "node i first at tick 1 + floor(i P / N); one period for every buffer, or an array of one per "
                       "buffer"}),
  };
}

Members<ExperimentConfig> declare_run() {
  using C = ExperimentConfig;
  using S = SimulationSettings;
  return {
      section<C, C>("experiment", "the run", &itself<C>, declare_experiment()),
      section<C, ArenaGeneratorSettings>("arena", "the reference arena generator (gen_frontier_config.py)", &S::arena,
                                         declare_arena()),
      section<C, C>("radio", "the radio", &itself<C>,
                    {section<C, LinkModel>("link", "the link model", &S::link, declare_link()),
                     section<C, MacSettings>("mac", "the MAC protocol and its buffers", &S::mac, declare_mac())}),
      section<C, C>("explorer", "the explorer application and its cohesion policy", &itself<C>, declare_explorer()),
  };
}

// ------------------------------------------------------------------------------- cross-key checks

bool is_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}

// The key paths of the table that `message` mentions as whole words, with the document's location
// of each one that the document sets.
std::vector<std::string> locations_mentioned(std::string_view message, const ConfigDocument& document) {
  std::vector<std::pair<std::size_t, std::string>> found;
  for (const ConfigKeyInfo& row : config_key_table()) {
    if (row.path.find('[') != std::string::npos) continue;
    for (std::size_t at = message.find(row.path); at != std::string_view::npos; at = message.find(row.path, at + 1)) {
      const std::size_t end = at + row.path.size();
      if ((at > 0 && is_key_char(message[at - 1])) || (end < message.size() && is_key_char(message[end]))) continue;
      if (const auto location = document.location_of_path(row.path)) found.emplace_back(at, *location);
      break;
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> locations;
  for (auto& [at, location] : found) {
    if (std::find(locations.begin(), locations.end(), location) == locations.end()) locations.push_back(std::move(location));
  }
  return locations;
}

template <class Check>
void located(const ConfigDocument& document, Check&& check) {
  try {
    check();
  } catch (const Error& e) {
    const std::vector<std::string> locations = locations_mentioned(e.what(), document);
    if (locations.empty()) fail("{}: {}", document.describe_sources(), e.what());
    fail("{}: {}", fmt::join(locations, ", "), e.what());
  }
}

void check_obstacle_total(const ArenaGeneratorSettings& arena) {
  int total = 0;
  for (const ObstacleGroupSettings& group : arena.obstacle_groups) total += group.max_count;
  if (total > kMaxObstacles) {
    fail("arena.obstacle_groups: the groups' max_count add up to {} obstacles; at most {} are allowed", total,
         kMaxObstacles);
  }
}

}  // namespace

const config_schema::Members<ExperimentConfig>& run_schema() {
  static const Members<ExperimentConfig> schema = declare_run();
  return schema;
}

const config_schema::Members<ExperimentConfig>& config_schema_root() {
  static const Members<ExperimentConfig> schema = [] {
    Members<ExperimentConfig> members = run_schema();
    members.push_back(section<ExperimentConfig, RadioExperimentSettings>(
        "radio_experiment",
        "the static nodes of `mcswarm radio` and their traffic (the node count is arena.robot_count; the link, the MAC "
        "and its buffers, the duration and the seed are the keys above); runs of the exploration ignore this table",
        &ExperimentConfig::radio_experiment, declare_radio_experiment()));
    members.push_back(std::make_shared<SweepSection>());
    return members;
  }();
  return schema;
}

const std::vector<ConfigKeyInfo>& config_key_table() {
  static const std::vector<ConfigKeyInfo> rows = [] {
    DocBuilder docs;
    const ExperimentConfig defaults;
    document_members(docs, config_schema_root(), defaults);
    return std::move(docs.rows);
  }();
  return rows;
}

namespace {

bool is_sweepable_key(std::string_view path) {
  return std::any_of(config_key_table().begin(), config_key_table().end(), [path](const ConfigKeyInfo& row) {
    return (row.kind == ConfigKeyInfo::Kind::kKey || row.kind == ConfigKeyInfo::Kind::kChoice) && row.path == path &&
           row.path.find('[') == std::string::npos;
  });
}

}  // namespace

void check_located(const ConfigDocument& document, const std::function<void()>& check) { located(document, check); }

void check_settings(const ExperimentConfig& config, const ConfigDocument& document) {
  located(document, [&] {
    check_obstacle_total(config.arena);
    config.arena.validate();
  });
  located(document, [&] { config.link.validate("radio.link"); });
  located(document, [&] { validate(config.mac, static_cast<std::size_t>(config.arena.robot_count), "radio.mac"); });
  located(document, [&] { validate(config.explorer); });
}

}  // namespace mcswarm
