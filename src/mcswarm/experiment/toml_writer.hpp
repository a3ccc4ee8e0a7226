// Writing a config back as TOML in one canonical form: `mcswarm config show`, the effective
// config text that identifies a run (config.hpp), and the values `mcswarm list` prints.
//
// The writer collects values and tables in the order they are written (the key table's order)
// and prints each table's values before its sub-tables, so the text is valid TOML whatever the
// order of the calls:
//
//   [radio.link]            <- a table with values gets a header; one with only sub-tables not
//   model = "paper"
//   k = 0.25
//
//   [[radio.mac.buffers]]   <- each element of an array of tables; an empty array is `key = []`
//   name = "position"
//
// Values are TOML literals made by `literal()`: numbers in the shortest text that reads back to
// the same value (floats always with a '.' or an exponent), strings quoted and escaped. Same
// values written in the same order give the same bytes.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcswarm/experiment/sweep.hpp"

namespace mcswarm {

class TomlWriter {
 public:
  /// `key = literal` in this table.
  void value(std::string_view key, std::string literal);
  /// The sub-table `key` (created on first use, then the same one).
  TomlWriter& table(std::string_view key);
  /// A new table at the end of the array of tables `key`.
  TomlWriter& array_element(std::string_view key);
  /// The array of tables `key` with no elements (`key = []`).
  void empty_array(std::string_view key) { value(key, "[]"); }

  /// The document, starting with this table's values (no header for the root).
  [[nodiscard]] std::string text() const;
  /// Each entry of this table on one line's worth of text: values as written, sub-tables and
  /// arrays of tables as inline TOML ({a = 1}, [{...}, {...}]), in writing order.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> inline_entries() const;
  /// The text of the value at `dotted_path` below this table (tables and arrays inline), if written.
  [[nodiscard]] std::optional<std::string> find(std::string_view dotted_path) const;

 private:
  struct Child {
    std::string key;
    bool is_array = false;
    std::vector<std::unique_ptr<TomlWriter>> tables;  // one for a table, the elements for an array
  };
  void write(std::string& out, const std::string& path) const;
  [[nodiscard]] std::string inline_text() const;
  Child& child(std::string_view key, bool is_array);

  std::vector<std::pair<std::string, std::string>> values_;
  std::vector<Child> children_;
  std::vector<std::string> order_;  // every key in writing order, for inline_entries
};

/// A TOML literal: `true`, `3`, `0.25`, `1.0`, `"text"` (see sweep.hpp's toml_literal).
[[nodiscard]] inline std::string literal(const SweepValue& value) { return toml_literal(value); }

}  // namespace mcswarm
