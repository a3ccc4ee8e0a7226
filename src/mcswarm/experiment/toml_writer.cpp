#include "mcswarm/experiment/toml_writer.hpp"

#include <algorithm>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {

void TomlWriter::value(std::string_view key, std::string literal) {
  MCSWARM_ASSERT(std::none_of(values_.begin(), values_.end(), [key](const auto& v) { return v.first == key; }),
                 "a config key is written twice");
  values_.emplace_back(std::string(key), std::move(literal));
  order_.emplace_back(key);
}

TomlWriter::Child& TomlWriter::child(std::string_view key, bool is_array) {
  for (Child& existing : children_) {
    if (existing.key == key) {
      MCSWARM_ASSERT(existing.is_array == is_array, "a config key is both a table and an array of tables");
      return existing;
    }
  }
  children_.push_back({std::string(key), is_array, {}});
  order_.emplace_back(key);
  return children_.back();
}

TomlWriter& TomlWriter::table(std::string_view key) {
  Child& entry = child(key, false);
  if (entry.tables.empty()) entry.tables.push_back(std::make_unique<TomlWriter>());
  return *entry.tables.front();
}

TomlWriter& TomlWriter::array_element(std::string_view key) {
  Child& entry = child(key, true);
  entry.tables.push_back(std::make_unique<TomlWriter>());
  return *entry.tables.back();
}

void TomlWriter::write(std::string& out, const std::string& path) const {
  for (const auto& [key, literal] : values_) out += key + " = " + literal + "\n";
  for (const Child& entry : children_) {
    const std::string sub = path.empty() ? entry.key : path + "." + entry.key;
    for (const auto& table : entry.tables) {
      if (entry.is_array) {
        out += "\n[[" + sub + "]]\n";
      } else if (!table->values_.empty() || table->children_.empty()) {
        out += "\n[" + sub + "]\n";
      }
      table->write(out, sub);
    }
  }
}

std::string TomlWriter::text() const {
  std::string out;
  write(out, "");
  const auto start = out.find_first_not_of('\n');
  return start == std::string::npos ? std::string() : out.substr(start);
}

std::string TomlWriter::inline_text() const {
  std::string out = "{";
  for (const auto& [key, text] : inline_entries()) out += (out.size() > 1 ? ", " : "") + key + " = " + text;
  return out + "}";
}

std::vector<std::pair<std::string, std::string>> TomlWriter::inline_entries() const {
  std::vector<std::pair<std::string, std::string>> entries;
  for (const std::string& key : order_) {
    const auto value = std::find_if(values_.begin(), values_.end(), [&](const auto& v) { return v.first == key; });
    if (value != values_.end()) {
      entries.emplace_back(key, value->second);
      continue;
    }
    const auto entry = std::find_if(children_.begin(), children_.end(), [&](const Child& c) { return c.key == key; });
    if (!entry->is_array) {
      entries.emplace_back(key, entry->tables.front()->inline_text());
      continue;
    }
    std::string array = "[";
    for (const auto& table : entry->tables) array += (array.size() > 1 ? ", " : "") + table->inline_text();
    entries.emplace_back(key, array + "]");
  }
  return entries;
}

std::optional<std::string> TomlWriter::find(std::string_view dotted_path) const {
  const auto dot = dotted_path.find('.');
  const std::string_view head = dotted_path.substr(0, dot);
  if (dot == std::string_view::npos) {
    for (const auto& [key, text] : inline_entries()) {
      if (key == head) return text;
    }
    return std::nullopt;
  }
  for (const Child& entry : children_) {
    if (entry.key == head && !entry.is_array) return entry.tables.front()->find(dotted_path.substr(dot + 1));
  }
  return std::nullopt;
}

}  // namespace mcswarm
