// ResultStore::export_csv and run selection (--where): the store as tidy CSV.
//
// Which config keys get a column: a run's effective config is canonical TOML; flattened to dotted
// keys (tables opened, arrays kept whole as inline TOML), a key gets a column in runs.csv when its
// value differs between the store's runs. The first run's flattened config is the reference and
// every other run keeps only its differences from it, so memory stays small for large studies.
// The columns depend on the stored runs only, never on how they were stored or on the selection.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <sstream>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/experiment/config.hpp"
#include "mcswarm/experiment/result_store.hpp"
#include "mcswarm/experiment/result_store_internal.hpp"
#include "mcswarm/experiment/toml_reader.hpp"

namespace mcswarm {

using store_detail::Statement;

namespace {

constexpr std::array<std::string_view, 4> kShortNames{"policy", "k", "seed", "behaviour_version"};

// RFC 4180: quote a field that contains a comma, a quote or a line break.
std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

// A value of the flattened config as runs.csv shows it: strings bare, numbers in the shortest
// text that reads back to the same value (as display_text), arrays and dates as TOML.
std::string display_node(const toml::node& node) {
  if (const auto* text = node.as_string()) return text->get();
  if (const auto* integer = node.as_integer()) return fmt::format("{}", integer->get());
  if (const auto* number = node.as_floating_point()) return fmt::format("{}", number->get());
  if (const auto* flag = node.as_boolean()) return flag->get() ? "true" : "false";
  std::ostringstream out;
  out << toml::toml_formatter(node, toml::format_flags::none);
  return out.str();
}

using FlatConfig = std::map<std::string, std::string, std::less<>>;

void flatten(const toml::table& table, const std::string& prefix, FlatConfig& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = node.as_table())
      flatten(*sub, path, out);
    else
      out.emplace(path, display_node(node));
  }
}

const toml::node* find_dotted(const toml::table& root, std::string_view dotted) {
  const toml::table* table = &root;
  for (;;) {
    const auto dot = dotted.find('.');
    const toml::node* node = table->get(dotted.substr(0, dot));
    if (node == nullptr || dot == std::string_view::npos) return node;
    table = node->as_table();
    if (table == nullptr) return nullptr;
    dotted.remove_prefix(dot + 1);
  }
}

std::string_view kind_of(const SweepValue& value) {
  if (std::holds_alternative<std::int64_t>(value) || std::holds_alternative<double>(value)) return "a number";
  if (std::holds_alternative<bool>(value)) return "a boolean";
  return "a string";
}

std::string condition_text(const RunCondition& condition) {
  return fmt::format("{}={}", condition.key, display_text(condition.value));
}

[[noreturn]] void fail_type(const RunCondition& condition, std::string_view stored_kind) {
  fail("--where {}: {} is {} in the stored runs, and {} is {}", condition_text(condition), condition.key, stored_kind,
       display_text(condition.value), kind_of(condition.value));
}

bool number_equals(const RunCondition& condition, double stored) {
  if (const auto* integer = std::get_if<std::int64_t>(&condition.value)) return static_cast<double>(*integer) == stored;
  if (const auto* number = std::get_if<double>(&condition.value)) return *number == stored;
  fail_type(condition, "a number");
}

bool integer_equals(const RunCondition& condition, std::int64_t stored) {
  if (const auto* integer = std::get_if<std::int64_t>(&condition.value)) return *integer == stored;
  fail_type(condition, "an integer");
}

// Whether a config value meets the condition; fails on a value of another type.
bool node_equals(const RunCondition& condition, const toml::node& node) {
  if (const auto* integer = node.as_integer()) {
    if (std::holds_alternative<double>(condition.value))
      return std::get<double>(condition.value) == static_cast<double>(integer->get());
    return integer_equals(condition, integer->get());
  }
  if (const auto* number = node.as_floating_point()) return number_equals(condition, number->get());
  if (const auto* text = node.as_string()) {
    if (const auto* wanted = std::get_if<std::string>(&condition.value)) return *wanted == text->get();
    fail_type(condition, "a string");
  }
  if (const auto* flag = node.as_boolean()) {
    if (const auto* wanted = std::get_if<bool>(&condition.value)) return *wanted == flag->get();
    fail_type(condition, "a boolean");
  }
  if (node.is_table())
    fail("--where {}: {} is a table of the config; name one of its keys", condition_text(condition), condition.key);
  fail("--where {}: {} is {} in the stored runs; --where compares single values (strings, numbers, booleans)",
       condition_text(condition), condition.key, node.is_array() ? "an array" : "not a single value");
}

struct SelectedRun {
  std::string run_id;
  std::string policy;
  double k = 0.0;
  std::uint64_t seed = 0;
  int behaviour_version = 0;
  FlatConfig differences;  ///< keys whose text differs from the reference run's ("" for a key it lacks)
};

}  // namespace

RunFilter RunFilter::parse(std::string_view text) {
  RunFilter filter;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string_view part = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    const auto equals = part.find('=');
    if (equals == std::string_view::npos || equals == 0)
      fail("--where: '{}' is not a condition; expected key=value[,key=value...], e.g. policy=mixed,k=0.25", part);
    try {
      Assignment assignment = parse_scalar_assignment(part);
      filter.conditions.push_back({std::move(assignment.key), std::move(assignment.value)});
    } catch (const Error& bad) {
      fail("--where: {}", bad.what());
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return filter;
}

std::size_t ResultStore::export_csv(const std::filesystem::path& dir, const RunFilter& filter) const {
  prepare_output_directory(dir, "export folder");
  OutputFile runs_file(dir / "runs.csv", "export file");
  OutputFile series_file(dir / "series.csv", "export file");

  // One pass over the runs: select them, and find the config keys whose values differ.
  std::vector<SelectedRun> selected;
  std::optional<FlatConfig> reference;
  std::set<std::string, std::less<>> varying;
  std::set<std::string, std::less<>> seen_keys;  // every key of every run's config
  Statement select(database(),
                   "SELECT run_id, policy, k, seed, behaviour_version, config FROM runs ORDER BY policy, k, seed, run_id",
                   "reading the runs");
  while (select.step()) {
    SelectedRun run;
    run.run_id = select.column_text(0);
    run.policy = select.column_text(1);
    run.k = select.column_double(2);
    run.seed = static_cast<std::uint64_t>(select.column_int64(3));
    run.behaviour_version = static_cast<int>(select.column_int64(4));
    toml::table config;
    try {
      config = parse_toml(select.column_text(5));
    } catch (const toml::parse_error& parse_error) {
      fail("{}: run {} has a config that is not valid TOML ({}); the store is damaged", path_.string(), run.run_id,
           parse_error.description());
    }
    FlatConfig flat;
    flatten(config, "", flat);
    for (const auto& entry : flat) seen_keys.insert(entry.first);
    if (!reference) {
      reference = flat;
    } else {
      for (const auto& [key, text] : flat) {
        const auto same = reference->find(key);
        if (same == reference->end() || same->second != text) run.differences.emplace(key, text);
      }
      for (const auto& [key, text] : *reference)
        if (!flat.contains(key)) run.differences.emplace(key, "");
      for (const auto& entry : run.differences) varying.insert(entry.first);
    }

    bool keep = true;
    for (const RunCondition& condition : filter.conditions) {
      bool meets = false;
      if (condition.key == "policy") {
        const auto* wanted = std::get_if<std::string>(&condition.value);
        if (wanted == nullptr) fail_type(condition, "a string");
        meets = *wanted == run.policy;
      } else if (condition.key == "k") {
        meets = number_equals(condition, run.k);
      } else if (condition.key == "seed") {
        meets = integer_equals(condition, static_cast<std::int64_t>(run.seed));
      } else if (condition.key == "behaviour_version") {
        meets = integer_equals(condition, run.behaviour_version);
      } else if (const toml::node* node = find_dotted(config, condition.key)) {
        meets = node_equals(condition, *node);
      }
      keep = keep && meets;
    }
    if (keep) selected.push_back(std::move(run));
  }
  for (const RunCondition& condition : filter.conditions) {
    const bool short_name = std::find(kShortNames.begin(), kShortNames.end(), condition.key) != kShortNames.end();
    bool config_key = seen_keys.contains(condition.key);
    // A table (e.g. radio.link) is no single value, but a prefix of keys.
    const std::string prefix = condition.key + ".";
    const auto below = seen_keys.lower_bound(prefix);
    const bool table_key = below != seen_keys.end() && below->starts_with(prefix);
    if (table_key && !config_key)
      fail("--where {}: {} is a table of the config; name one of its keys, e.g. {}", condition_text(condition),
           condition.key, *below);
    if (!short_name && !config_key)
      fail(
          "--where {}: '{}' is neither a short name ({}) nor a key of the stored runs' configs{}",
          condition_text(condition), condition.key, fmt::join(kShortNames, ", "),
          seen_keys.empty() ? std::string(" (the store has no runs)") : std::string(" (e.g. radio.link.k)"));
  }

  // runs.csv
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "run_id,policy,k,seed,behaviour_version");
  for (const std::string& key : varying) fmt::format_to(std::back_inserter(out), ",{}", csv_field(key));
  out.push_back('\n');
  for (const SelectedRun& run : selected) {
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{}", run.run_id, csv_field(run.policy), run.k, run.seed,
                   run.behaviour_version);
    for (const std::string& key : varying) {
      const auto own = run.differences.find(key);
      const auto common = reference->find(key);
      const std::string_view text = own != run.differences.end() ? std::string_view(own->second)
                                    : common != reference->end() ? std::string_view(common->second)
                                                                 : std::string_view();
      fmt::format_to(std::back_inserter(out), ",{}", csv_field(text));
    }
    out.push_back('\n');
  }
  runs_file.write({out.data(), out.size()});
  out.clear();

  // series.csv: each selected run's samples by time (the primary key's order).
  fmt::format_to(std::back_inserter(out), "run_id,{}\n", metric_csv_header());
  Statement series(database(),
                   fmt::format("SELECT {} FROM series WHERE run_id = ? ORDER BY time_s", store_detail::series_column_list()),
                   "reading the series");
  for (const SelectedRun& run : selected) {
    series.bind(1, run.run_id);
    while (series.step()) {
      fmt::format_to(std::back_inserter(out), "{},{}\n", run.run_id, metric_csv_fields(store_detail::read_sample(series, 0)));
      if (out.size() > (1U << 20)) {
        series_file.write({out.data(), out.size()});
        out.clear();
      }
    }
    series.reset();
  }
  series_file.write({out.data(), out.size()});

  // Both files or neither: if the second rename fails, the first file goes too.
  runs_file.commit();
  try {
    series_file.commit();
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(dir / "runs.csv", ignored);
    throw;
  }
  return selected.size();
}

}  // namespace mcswarm
