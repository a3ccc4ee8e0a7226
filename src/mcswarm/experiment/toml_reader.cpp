#include "mcswarm/experiment/toml_reader.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mcswarm/core/error.hpp"

namespace mcswarm {

bool NumberRange::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above = min_exclusive ? v > min : v >= min;
  const bool below = max_exclusive ? v < max : v <= max;
  return above && below;
}

std::string NumberRange::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return fmt::format("must be in {}{}, {}{}", min_exclusive ? "(" : "[", min, max, max_exclusive ? ")" : "]");
  }
  if (has_min) return fmt::format("must be {} {}", min_exclusive ? ">" : ">=", min);
  if (has_max) return fmt::format("must be {} {}", max_exclusive ? "<" : "<=", max);
  return "must be a finite number";
}

TomlReader::TomlReader(const toml::table& table, std::string path, std::string source)
    : table_(&table), path_(std::move(path)), source_(std::move(source)) {}

bool TomlReader::has(std::string_view key) const { return table_->contains(key); }

std::string TomlReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string TomlReader::join(std::span<const std::string_view> names) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

void TomlReader::fail_at(std::string_view key, const std::string& message) const {
  const toml::node* node = table_->get(key);
  const auto& where = node != nullptr ? node->source() : table_->source();
  if (where.begin.line > 0) fail("{}:{}: {}: {}", source_, where.begin.line, path_of(key), message);
  fail("{}: {}: {}", source_, path_of(key), message);
}

const toml::node* TomlReader::lookup(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node != nullptr) read_keys_.emplace(key);
  return node;
}

const toml::node* TomlReader::raw(std::string_view key) { return lookup(key); }

namespace {

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

}  // namespace

double TomlReader::read_number(std::string_view key, const toml::node& node, NumberRange range, bool integral) {
  double value = 0.0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point(); f != nullptr && !integral) {
    value = f->get();
  } else {
    fail_at(key, fmt::format("expected {}, got {}", integral ? "an integer" : "a number", type_name(node)));
  }
  if (!range.contains(value)) fail_at(key, fmt::format("{} is out of range: {}", value, range.describe()));
  return value;
}

void TomlReader::read(std::string_view key, double& out, NumberRange range) {
  if (const auto* node = lookup(key)) out = read_number(key, *node, range, false);
}

void TomlReader::read(std::string_view key, std::int64_t& out, NumberRange range) {
  if (const auto* node = lookup(key)) {
    read_number(key, *node, range, true);
    out = node->as_integer()->get();
  }
}

void TomlReader::read(std::string_view key, int& out, NumberRange range) {
  if (const auto* node = lookup(key)) {
    range.min = std::max(range.min, static_cast<double>(std::numeric_limits<int>::min()));
    range.max = std::min(range.max, static_cast<double>(std::numeric_limits<int>::max()));
    read_number(key, *node, range, true);
    out = static_cast<int>(node->as_integer()->get());
  }
}

void TomlReader::read(std::string_view key, std::uint64_t& out, NumberRange range) {
  if (const auto* node = lookup(key)) {
    range.min = std::max(range.min, 0.0);
    read_number(key, *node, range, true);
    out = static_cast<std::uint64_t>(node->as_integer()->get());
  }
}

void TomlReader::read(std::string_view key, bool& out) {
  if (const auto* node = lookup(key)) {
    const auto* b = node->as_boolean();
    if (b == nullptr) fail_at(key, fmt::format("expected a boolean, got {}", type_name(*node)));
    out = b->get();
  }
}

void TomlReader::read(std::string_view key, std::string& out) {
  if (const auto* node = lookup(key)) {
    const auto* s = node->as_string();
    if (s == nullptr) fail_at(key, fmt::format("expected a string, got {}", type_name(*node)));
    out = s->get();
  }
}

std::optional<TomlReader> TomlReader::section(std::string_view key) {
  const auto* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) fail_at(key, fmt::format("expected a table, got {}", type_name(*node)));
  return TomlReader(*table, path_of(key), source_);
}

std::vector<TomlReader> TomlReader::array_of_tables(std::string_view key) {
  std::vector<TomlReader> tables;
  const auto* node = lookup(key);
  if (node == nullptr) return tables;
  const auto* array = node->as_array();
  if (array == nullptr) fail_at(key, fmt::format("expected an array of tables ([[{}]]), got {}", key, type_name(*node)));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* table = (*array)[i].as_table();
    if (table == nullptr) fail_at(key, fmt::format("element {} is {}, expected a table", i, type_name((*array)[i])));
    tables.emplace_back(*table, fmt::format("{}[{}]", path_of(key), i), source_);
  }
  return tables;
}

void TomlReader::finish() const {
  for (const auto& [key, node] : *table_) {
    if (read_keys_.contains(key.str())) continue;
    std::vector<std::string_view> known(read_keys_.begin(), read_keys_.end());
    const auto line = node.source().begin.line;
    const std::string where = line > 0 ? fmt::format("{}:{}", source_, line) : source_;
    fail("{}: unknown key '{}'{}", where, path_of(key.str()),
         known.empty() ? std::string() : fmt::format(" (known keys here: {})", join(known)));
  }
}

void set_toml_value(toml::table& root, std::string_view dotted_path, std::string_view value_text,
                    std::string_view what) {
  if (dotted_path.empty()) fail("{}: empty key path", what);
  // A value is TOML ("0.25", "true", "\"text\"", "[1, 2]"); a bare word that is not valid TOML is
  // taken as a string, so `--set explorer.cohesion=mixed` works without shell-quoted quotes.
  toml::table parsed;
  try {
    parsed = toml::parse(fmt::format("value = {}", value_text));
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("value", std::string(value_text));
  }
  const toml::node& value = *parsed.get("value");

  toml::table* table = &root;
  std::string_view rest = dotted_path;
  for (;;) {
    const auto dot = rest.find('.');
    const std::string_view part = rest.substr(0, dot);
    if (part.empty()) fail("{}: malformed key path '{}'", what, dotted_path);
    if (dot == std::string_view::npos) {
      value.visit([&](const auto& v) { table->insert_or_assign(part, v); });
      return;
    }
    toml::node* next = table->get(part);
    if (next == nullptr) {
      table->insert(part, toml::table{});
      next = table->get(part);
    }
    table = next->as_table();
    if (table == nullptr) fail("{}: '{}' in key path '{}' is not a table", what, part, dotted_path);
    rest = rest.substr(dot + 1);
  }
}

}  // namespace mcswarm
