#include "mcswarm/experiment/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mcswarm/core/closest_match.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {

// ---------------------------------------------------------------------------------------- numbers

std::string compact_number(double value) {
  if (std::isfinite(value) && value == std::trunc(value) && std::fabs(value) < 1e15) return fmt::format("{:.0f}", value);
  return fmt::format("{}", value);
}

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = min_exclusive ? v > min : v >= min;
  const bool below = max_exclusive ? v < max : v <= max;
  return above && below;
}

std::string NumberRange::text() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return fmt::format("in {}{}, {}{}", min_exclusive ? "(" : "[", compact_number(min), compact_number(max),
                       max_exclusive ? ")" : "]");
  }
  if (has_min) return fmt::format("{} {}", min_exclusive ? ">" : ">=", compact_number(min));
  if (has_max) return fmt::format("{} {}", max_exclusive ? "<" : "<=", compact_number(max));
  return "any";
}

std::string NumberRange::describe() const {
  const std::string range = text();
  return range == "any" ? "must be a finite number" : "must be " + range;
}

// ------------------------------------------------------------------------------------ key paths

namespace {

bool is_bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> parts;
  while (true) {
    const auto dot = path.find('.');
    parts.push_back(path.substr(0, dot));
    if (dot == std::string_view::npos) break;
    path.remove_prefix(dot + 1);
  }
  return parts;
}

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

// A word given without quotes (`mixed`, `naive-broadcast`, `data/pdr.csv`) that TOML cannot read:
// taken as a string. Anything that looks like a number, a quoted string or a structure is not.
bool is_bare_word(std::string_view text) {
  if (text.empty()) return false;
  const char first = text.front();
  if ((first >= '0' && first <= '9') || first == '+' || first == '-') return false;
  return std::all_of(text.begin(), text.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u > ' ' && u != 0x7f && c != '"' && c != '\'' && c != '#' && c != '=' && c != '[' && c != ']' &&
           c != '{' && c != '}' && c != ',' && c != '\\';
  });
}

// Digits with an optional sign (and TOML's '_' separators): an integer, if it fits in 64 bits.
bool is_decimal_integer(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) { return (c >= '0' && c <= '9') || c == '_'; });
}

std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

}  // namespace

bool is_dotted_key(std::string_view key) {
  bool segment_empty = true;
  for (const char c : key) {
    if (c == '.') {
      if (segment_empty) return false;
      segment_empty = true;
    } else if (is_bare_key_char(c)) {
      segment_empty = false;
    } else {
      return false;
    }
  }
  return !segment_empty;
}

// ---------------------------------------------------------------------------------- the guard

TomlScan scan_toml(std::string_view text, std::size_t limit) {
  enum class Mode { kLineStart, kHeader, kAfterHeader, kKey, kValue };
  struct Container {
    char kind;          // '[' an array, '{' an inline table
    std::size_t depth;  // nesting of the container itself
  };
  TomlScan deepest;
  std::size_t line = 1;
  std::size_t line_start = 0;  // index of the current line's first byte
  std::vector<Container> stack;
  Mode mode = Mode::kLineStart;
  std::size_t header_depth = 0;  // depth of the table the current [header] opened
  std::size_t key_base = 0;      // depth of the table a key is being defined in
  std::size_t segments = 0;      // dotted parts of the key or header being read
  bool array_header = false;
  std::size_t value_depth = 0;   // depth of the value after the latest '='
  const std::size_t n = text.size();

  const auto reach = [&](std::size_t depth) {
    if (depth > deepest.depth) {
      deepest.depth = depth;
      deepest.line = line;
    }
    return depth > limit;
  };
  // Skips a string starting at i (a quote); counts its newlines. Returns the index after it.
  const auto skip_string = [&](std::size_t i) {
    const char quote = text[i];
    const bool multiline = i + 2 < n && text[i + 1] == quote && text[i + 2] == quote;
    i += multiline ? 3 : 1;
    while (i < n) {
      const char c = text[i];
      if (c == '\n') {
        if (!multiline) return i;  // unterminated: let toml++ say so
        ++line;
        line_start = i + 1;
      } else if (c == '\\' && quote == '"') {
        ++i;
        if (i < n && text[i] == '\n') {
          ++line;
          line_start = i + 1;
        }
      } else if (c == quote) {
        if (!multiline) return i + 1;
        if (i + 2 < n && text[i + 1] == quote && text[i + 2] == quote) return i + 3;
      }
      ++i;
    }
    return i;
  };

  std::size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      if (stack.empty() || mode == Mode::kHeader || mode == Mode::kAfterHeader) {
        stack.clear();
        mode = Mode::kLineStart;
      }
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    if (static_cast<unsigned char>(c) >= 0x80 && !deepest.non_ascii) {
      // Outside strings and comments: never valid TOML, and toml++ 3.3 must not see it (above).
      deepest.non_ascii = TomlScan::Position{line, i - line_start + 1};
    }
    switch (mode) {
      case Mode::kLineStart:
        if (c == '[') {
          array_header = i + 1 < n && text[i + 1] == '[';
          i += array_header ? 2 : 1;
          mode = Mode::kHeader;
          segments = 1;
        } else {
          mode = Mode::kKey;
          key_base = header_depth;
          segments = 1;
        }
        continue;
      case Mode::kHeader:
        if (c == '"' || c == '\'') {
          i = skip_string(i);
          continue;
        }
        if (c == '.' && reach(++segments)) return deepest;
        if (c == ']') {
          header_depth = segments + (array_header ? 1 : 0);
          if (reach(header_depth)) return deepest;
          mode = Mode::kAfterHeader;
        }
        ++i;
        continue;
      case Mode::kAfterHeader:
        if (c == '"' || c == '\'') {
          i = skip_string(i);
          continue;
        }
        ++i;
        continue;
      case Mode::kKey:
        if (c == '"' || c == '\'') {
          i = skip_string(i);
          continue;
        }
        if (c == '.' && reach(key_base + ++segments)) return deepest;
        if (c == '=') {
          value_depth = key_base + segments;
          if (reach(value_depth)) return deepest;
          mode = Mode::kValue;
        }
        if (c == '}' && !stack.empty()) {  // an empty inline table: {}
          stack.pop_back();
          mode = Mode::kValue;
        }
        ++i;
        continue;
      case Mode::kValue:
        if (c == '"' || c == '\'') {
          i = skip_string(i);
          continue;
        }
        if (c == '[' || c == '{') {
          // A container is the value of a key (at that key's depth) or an element of an array (one
          // deeper than the array).
          const std::size_t depth =
              (stack.empty() || stack.back().kind == '{') ? value_depth : stack.back().depth + 1;
          if (reach(depth)) return deepest;
          stack.push_back({c, depth});
          if (c == '{') {
            mode = Mode::kKey;
            key_base = depth;
            segments = 1;
          }
        } else if (c == ']' || c == '}') {
          if (!stack.empty()) stack.pop_back();
        } else if (c == ',' && !stack.empty() && stack.back().kind == '{') {
          mode = Mode::kKey;
          key_base = stack.back().depth;
          segments = 1;
        }
        ++i;
        continue;
    }
  }
  return deepest;
}

toml::table parse_toml(std::string_view text, std::string_view source) {
  if (const auto at = scan_toml(text, std::numeric_limits<std::size_t>::max()).non_ascii) {
    throw toml::parse_error("a non-ASCII character outside a quoted string or comment (TOML allows them only there)",
                            toml::source_position{static_cast<toml::source_index>(at->line),
                                                  static_cast<toml::source_index>(at->column)},
                            std::make_shared<const std::string>(source));
  }
  return toml::parse(text, source);
}

// ---------------------------------------------------------------------------------- the document

ConfigDocument::ConfigDocument(std::string_view text, std::string name) : name_(std::move(name)) {
  if (text.size() > kMaxConfigBytes) {
    fail("{}: the config is {} bytes; at most {} are read (a config is a few kilobytes)", name_, text.size(),
         kMaxConfigBytes);
  }
  if (const TomlScan scan = scan_toml(text); scan.depth > kMaxConfigNesting) {
    fail("{}:{}: tables, arrays and dotted keys nested more than {} levels deep", name_, scan.line, kMaxConfigNesting);
  }
  try {
    root_ = parse_toml(text, name_);
  } catch (const toml::parse_error& e) {
    fail("{}:{}:{}: invalid TOML: {}", name_, e.source().begin.line, e.source().begin.column, e.description());
  }
}

void ConfigDocument::set(std::string_view key_path, std::string_view value_text, const std::string& origin) {
  if (!is_dotted_key(key_path)) {
    fail("{}: '{}' is not a key path (bare keys of letters, digits, '_' and '-' joined by '.', e.g. radio.link.k)",
         origin, abbreviated(key_path));
  }
  const std::vector<std::string_view> parts = split_path(key_path);
  if (value_text.size() > kMaxConfigBytes) {
    fail("{}: the value is {} bytes; at most {} are read", origin, value_text.size(), kMaxConfigBytes);
  }
  const std::string text = fmt::format("{} = {}", key_path, value_text);
  if (scan_toml(text).depth > kMaxConfigNesting) {
    fail("{}: tables, arrays and dotted keys nested more than {} levels deep", origin, kMaxConfigNesting);
  }
  toml::table parsed;
  try {
    parsed = parse_toml(text, origin);
  } catch (const toml::parse_error& e) {
    if (is_decimal_integer(value_text)) {
      fail("{}: {}: {} is out of range: integers must be in [{}, {}]", origin, abbreviated(key_path), abbreviated(value_text),
           std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
    }
    const auto not_a_value = [&] {
      fail("{}: {} is not a TOML value ({}); write strings in quotes, e.g. '\"text\"'", origin, abbreviated(value_text),
           e.description());
    };
    if (!is_bare_word(value_text)) not_a_value();
    try {
      parsed = parse_toml(fmt::format("{} = {}", key_path, quoted(value_text)), origin);
    } catch (const toml::parse_error&) {
      not_a_value();  // not even as a string, e.g. invalid UTF-8
    }
  }
  // The text must hold exactly this one key: a newline in the value could smuggle in others.
  const toml::table* chain = &parsed;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (chain->size() != 1) fail("{}: the value must be one TOML value, not several assignments", origin);
    if (i + 1 < parts.size()) chain = chain->get(parts[i])->as_table();
  }
  origins_.push_back(origin);

  toml::table* target = &root_;
  toml::table* source = &parsed;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    toml::node* value = source->get(parts[i]);
    toml::node* existing = target->get(parts[i]);
    const bool last = i + 1 == parts.size();
    if (last || existing == nullptr) {
      // Moved, not copied, so that the value keeps its origin for messages.
      value->visit([&](auto& v) { target->insert_or_assign(parts[i], std::move(v)); });
      return;
    }
    if (!existing->is_table()) {
      const std::string prefix(key_path.substr(0, static_cast<std::size_t>(parts[i].data() + parts[i].size() - key_path.data())));
      fail("{}: cannot set '{}': '{}' is {} ({}), not a table", origin, abbreviated(key_path), abbreviated(prefix), type_name(*existing),
           location(*existing));
    }
    target = existing->as_table();
    source = value->as_table();
  }
}

std::string ConfigDocument::location(const toml::node& node) const {
  if (&node == &root_) return name_;
  const toml::source_region& where = node.source();
  if (where.path && where.path == root_.source().path) {
    return where.begin.line > 0 ? fmt::format("{}:{}", name_, where.begin.line) : name_;
  }
  if (where.path) return *where.path;
  return name_;
}

std::optional<std::string> ConfigDocument::location_of_path(std::string_view dotted_path) const {
  if (!is_dotted_key(dotted_path)) return std::nullopt;
  const toml::node* node = &root_;
  for (const std::string_view part : split_path(dotted_path)) {
    const toml::table* table = node->as_table();
    if (table == nullptr) return std::nullopt;
    node = table->get(part);
    if (node == nullptr) return std::nullopt;
  }
  return location(*node);
}

std::string ConfigDocument::describe_sources() const {
  std::string text = name_;
  for (std::size_t i = 0; i < origins_.size(); ++i) text += (i == 0 ? " with " : ", ") + origins_[i];
  return text;
}

void ConfigDocument::declare(const toml::table& table, std::span<const std::string_view> keys) {
  auto& names = declared_[&table];
  for (const std::string_view key : keys) {
    if (std::find(names.begin(), names.end(), key) == names.end()) names.push_back(key);
  }
}

std::vector<std::string_view> ConfigDocument::declared(const toml::table& table) const {
  const auto found = declared_.find(&table);
  return found == declared_.end() ? std::vector<std::string_view>{} : found->second;
}

// ------------------------------------------------------------------------------------ the reader

TomlReader::TomlReader(ConfigDocument& document, const toml::table& table, std::string path)
    : document_(&document), table_(&table), path_(std::move(path)) {}

bool TomlReader::has(std::string_view key) const { return table_->contains(key); }

std::string TomlReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TomlReader::fail_at(std::string_view key, const std::string& message) const {
  const toml::node* node = table_->get(key);
  fail("{}: {}: {}", document_->location(node != nullptr ? *node : *table_), path_of(key), message);
}

const toml::node* TomlReader::lookup(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node != nullptr) document_->mark_read(*node);
  return node;
}

const toml::node* TomlReader::raw(std::string_view key) { return lookup(key); }

void TomlReader::consume(std::string_view key) { lookup(key); }

void TomlReader::declare(std::span<const std::string_view> keys) { document_->declare(*table_, keys); }

std::optional<double> TomlReader::number(std::string_view key, NumberRange range) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  double value = 0.0;
  std::string text;
  if (const auto* i = node->as_integer()) {
    value = static_cast<double>(i->get());
    text = fmt::format("{}", i->get());
  } else if (const auto* f = node->as_floating_point()) {
    value = f->get();
    text = compact_number(value);
    if (!std::isfinite(value)) fail_at(key, fmt::format("{} is not allowed: must be a finite number", text));
  } else {
    fail_at(key, fmt::format("expected a number, got {}", type_name(*node)));
  }
  if (!range.contains(value)) fail_at(key, fmt::format("{} is out of range: {}", text, range.describe()));
  return value;
}

std::optional<std::int64_t> TomlReader::integer(std::string_view key, NumberRange range) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  const auto* i = node->as_integer();
  if (i == nullptr) fail_at(key, fmt::format("expected an integer, got {}", type_name(*node)));
  if (!range.contains(static_cast<double>(i->get()))) {
    fail_at(key, fmt::format("{} is out of range: {}", i->get(), range.describe()));
  }
  return i->get();
}

std::optional<bool> TomlReader::boolean(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  const auto* b = node->as_boolean();
  if (b == nullptr) fail_at(key, fmt::format("expected a boolean, got {}", type_name(*node)));
  return b->get();
}

std::optional<std::string> TomlReader::string(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  const auto* s = node->as_string();
  if (s == nullptr) fail_at(key, fmt::format("expected a string, got {}", type_name(*node)));
  return s->get();
}

std::optional<TomlReader> TomlReader::section(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) fail_at(key, fmt::format("expected a table, got {}", type_name(*node)));
  return TomlReader(*document_, *table, path_of(key));
}

std::vector<TomlReader> TomlReader::array_of_tables(std::string_view key, std::size_t max_count) {
  std::vector<TomlReader> tables;
  const toml::node* node = lookup(key);
  if (node == nullptr) return tables;
  const auto* array = node->as_array();
  if (array == nullptr) {
    fail_at(key, fmt::format("expected an array of tables ([[{}]]), got {}", path_of(key), type_name(*node)));
  }
  if (array->size() > max_count) fail_at(key, fmt::format("{} tables; at most {} are allowed", array->size(), max_count));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const auto* table = (*array)[i].as_table();
    if (table == nullptr) fail_at(key, fmt::format("element {} is {}, expected a table", i, type_name((*array)[i])));
    document_->mark_read(*table);
    tables.emplace_back(*document_, *table, fmt::format("{}[{}]", path_of(key), i));
  }
  return tables;
}

// --------------------------------------------------------------------------------- unknown keys

namespace {

void check_table(const ConfigDocument& document, const toml::table& table, const std::string& path);

void check_node(const ConfigDocument& document, const toml::node& node, const std::string& path) {
  if (const auto* table = node.as_table()) {
    check_table(document, *table, path);
  } else if (const auto* array = node.as_array()) {
    for (std::size_t i = 0; i < array->size(); ++i) check_node(document, (*array)[i], fmt::format("{}[{}]", path, i));
  }
}

void check_table(const ConfigDocument& document, const toml::table& table, const std::string& path) {
  for (const auto& [key, node] : table) {
    const std::string full = path.empty() ? std::string(key.str()) : path + "." + std::string(key.str());
    if (!document.was_read(node)) {
      const std::vector<std::string_view> names = document.declared(table);
      const std::string where = path.empty() ? "at the top level" : "in [" + path + "]";
      fail("{}: unknown key '{}'{}{}", document.location(node), full, did_you_mean(key.str(), names),
           names.empty() ? std::string() : fmt::format("; valid keys {}: {}", where, fmt::join(names, ", ")));
    }
    check_node(document, node, full);
  }
}

}  // namespace

void check_unknown_keys(const ConfigDocument& document) { check_table(document, document.root(), ""); }

}  // namespace mcswarm
