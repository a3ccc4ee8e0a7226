// Strict reading of TOML tables into settings structs, for config parsing (config.cpp).
//
// A TomlReader wraps one table and remembers which keys were read. Every read checks the type and
// the allowed range and leaves the destination at its in-class default when the key is absent;
// `finish()` then rejects every key that nothing read. Errors name the source, line and full key
// path and say what was allowed, e.g.
//   configs/paper.toml:27: radio.link.k = -1 is out of range: must be > 0
//   configs/paper.toml:3: unknown key 'experiment.durration_s' (known keys: duration_s, seed)
// Only config.cpp includes this header, so toml++ is compiled into as few translation units as
// possible.
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mcswarm {

/// Allowed values of a number: [min, max], each bound optionally exclusive.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static NumberRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static NumberRange non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  [[nodiscard]] bool contains(double v) const;
  [[nodiscard]] std::string describe() const;  ///< e.g. "must be > 0", "must be in [0, 1]"
};

class TomlReader {
 public:
  /// `path` is the dotted key path of `table` ("" for the root), `source` the file name for messages.
  TomlReader(const toml::table& table, std::string path, std::string source);

  [[nodiscard]] bool has(std::string_view key) const;

  void read(std::string_view key, double& out, NumberRange range = {});
  void read(std::string_view key, std::int64_t& out, NumberRange range = {});
  void read(std::string_view key, int& out, NumberRange range = {});
  void read(std::string_view key, std::uint64_t& out, NumberRange range = NumberRange::non_negative());
  void read(std::string_view key, bool& out);
  void read(std::string_view key, std::string& out);

  /// Reads a string that must be the `name` of one element of `choices` (any range of structs with
  /// `name` and `value` members) and stores that element's value; the error lists the names.
  template <class Enum, class Choices>
  void read_choice(std::string_view key, Enum& out, const Choices& choices) {
    if (!has(key)) return;
    std::string text;
    read(key, text);
    std::vector<std::string_view> names;
    for (const auto& choice : choices) {
      if (choice.name == text) {
        out = choice.value;
        return;
      }
      names.push_back(choice.name);
    }
    fail_at(key, "'" + text + "' is not one of: " + join(names));
  }

  /// The sub-table at `key`, or nothing if absent (an error if `key` is not a table).
  std::optional<TomlReader> section(std::string_view key);
  /// The tables of an array of tables (`[[key]]`); empty if absent.
  std::vector<TomlReader> array_of_tables(std::string_view key);
  /// The raw node at `key` for values with their own shape (arrays of mixed values), marking it read.
  const toml::node* raw(std::string_view key);

  /// Fails on every key of the table that was not read.
  void finish() const;

  /// Throws an Error located at `key`: "<source>:<line>: <path.key>: <message>".
  [[noreturn]] void fail_at(std::string_view key, const std::string& message) const;
  /// The full dotted path of `key` in this table.
  [[nodiscard]] std::string path_of(std::string_view key) const;
  [[nodiscard]] const std::string& source() const { return source_; }

  static std::string join(std::span<const std::string_view> names);

 private:
  const toml::node* lookup(std::string_view key);
  double read_number(std::string_view key, const toml::node& node, NumberRange range, bool integral);

  const toml::table* table_;
  std::string path_;
  std::string source_;
  std::set<std::string, std::less<>> read_keys_;
};

/// Sets `dotted_path` (e.g. "radio.link.k") in `root` to the TOML value written in `value_text`
/// (e.g. "0.25", "\"mixed\"", or a bare word, which is taken as a string), creating tables on the way.
/// Used for command-line overrides and sweep axes, so both work for every key of the config.
/// `what` names the origin of the value for error messages (e.g. "--set", "sweep axis 2").
void set_toml_value(toml::table& root, std::string_view dotted_path, std::string_view value_text,
                    std::string_view what);

}  // namespace mcswarm
