// Strict reading of a TOML config document, with every error located where its value came from.
//
// A `ConfigDocument` is one config's TOML text parsed, with the overrides (command-line flags,
// --set, a sweep run's assignments) merged in, plus the bookkeeping of one read: which values have
// been read and which keys each table declares. A `TomlReader` reads one table of it. Reading is
// strict in three steps (config.cpp):
//
//  1. every declared key is read with its type and range checked (absent keys keep their defaults),
//  2. `check_unknown_keys` rejects every value nothing read, with the valid keys and a did-you-mean,
//  3. cross-key checks run on the settings (e.g. the arena's robots inside its walls).
//
// Errors name where the value came from and the full key path, and what was allowed:
//
//   configs/mine.toml:27: radio.link.k: -1 is out of range: must be > 0
//   --set radio.link.k=-1: radio.link.k: -1 is out of range: must be > 0
//   configs/mine.toml:3: unknown key 'experiment.durration_s' (did you mean 'duration_s'?); valid keys in [experiment]: duration_s, seed
//
// The document is guarded before toml++ sees it: a text larger than kMaxConfigBytes or nested
// deeper than kMaxConfigNesting (dotted keys, table headers, arrays, inline tables) is refused
// with its line, since toml++ builds and destroys nested tables recursively and a 40 000-deep
// config would overflow the stack.
//
// Only the config implementation includes this header, so toml++ is compiled into as few
// translation units as possible.
#pragma once

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "mcswarm/experiment/config_limits.hpp"

namespace mcswarm {

/// Allowed values of a number: [min, max], each bound optionally exclusive. Numbers must also be
/// finite, always.
struct NumberRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static NumberRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static NumberRange non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static NumberRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi]
  static NumberRange above_up_to(double lo, double hi) { return {lo, hi, true, false}; }
  /// (0, hi]
  static NumberRange positive_up_to(double hi) { return above_up_to(0.0, hi); }
  [[nodiscard]] bool contains(double v) const;
  /// The range in words with compact numbers: "> 0", ">= 0", "in [1, 64]", "in (0, 1]", "any".
  [[nodiscard]] std::string text() const;
  /// "must be > 0", "must be in [0, 1]", "must be a finite number".
  [[nodiscard]] std::string describe() const;
};

/// A number as messages and docs print it: integers in full up to 1e15, otherwise the shortest text
/// that reads back to the same double (1e+300, never 309 digits).
[[nodiscard]] std::string compact_number(double value);

/// A parsed config with its overrides merged in, and the bookkeeping of one read.
class ConfigDocument {
 public:
  /// Parses `text` (checked against kMaxConfigBytes and kMaxConfigNesting first); `name` is the
  /// file name for messages. Throws Error with the line on invalid TOML.
  ConfigDocument(std::string_view text, std::string name);
  // Readers and the bookkeeping point into the document: it stays where it was made.
  ConfigDocument(const ConfigDocument&) = delete;
  ConfigDocument& operator=(const ConfigDocument&) = delete;

  /// Sets `key_path` (bare keys joined by dots) to the TOML value `value_text` (any TOML value:
  /// scalar, array, inline table), creating tables on the way. A value that is not valid TOML but
  /// a bare word (`mixed`, `naive-broadcast`) is taken as a string. `origin` names where the value
  /// came from, e.g. "--set radio.link.k=0.5"; errors about it are located there.
  void set(std::string_view key_path, std::string_view value_text, const std::string& origin);

  [[nodiscard]] const toml::table& root() const { return root_; }
  [[nodiscard]] const std::string& name() const { return name_; }

  /// Where `node` came from: "file:line", the origin of an override, or the file name.
  [[nodiscard]] std::string location(const toml::node& node) const;
  /// Where the values of the key path came from, if the path names a value in the document.
  [[nodiscard]] std::optional<std::string> location_of_path(std::string_view dotted_path) const;
  /// The file name followed by every override's origin: "<built-in paper.toml> with --k 0.5".
  [[nodiscard]] std::string describe_sources() const;

  // Bookkeeping of a read (TomlReader and check_unknown_keys).
  void mark_read(const toml::node& node) { read_.insert(&node); }
  [[nodiscard]] bool was_read(const toml::node& node) const { return read_.contains(&node); }
  void declare(const toml::table& table, std::span<const std::string_view> keys);
  [[nodiscard]] std::vector<std::string_view> declared(const toml::table& table) const;

 private:
  toml::table root_;
  std::string name_;
  std::vector<std::string> origins_;
  std::unordered_set<const toml::node*> read_;
  std::unordered_map<const toml::table*, std::vector<std::string_view>> declared_;
};

/// Reads one table of a ConfigDocument. Every read checks type and range, marks the value read,
/// and leaves the destination alone when the key is absent.
class TomlReader {
 public:
  /// `path` is the dotted key path of `table` ("" for the root).
  TomlReader(ConfigDocument& document, const toml::table& table, std::string path);

  [[nodiscard]] bool has(std::string_view key) const;

  [[nodiscard]] std::optional<double> number(std::string_view key, NumberRange range);
  [[nodiscard]] std::optional<std::int64_t> integer(std::string_view key, NumberRange range);
  [[nodiscard]] std::optional<bool> boolean(std::string_view key);
  [[nodiscard]] std::optional<std::string> string(std::string_view key);

  /// The sub-table at `key`, or nothing if absent (an error if `key` is not a table).
  [[nodiscard]] std::optional<TomlReader> section(std::string_view key);
  /// The tables of an array of tables (`[[key]]`, or `key = [{...}, ...]`, or `key = []`); at most
  /// `max_count` of them. Empty if absent.
  [[nodiscard]] std::vector<TomlReader> array_of_tables(std::string_view key, std::size_t max_count);
  /// The raw node at `key` for values with their own shape (e.g. "code" or 7 numbers), marked read.
  [[nodiscard]] const toml::node* raw(std::string_view key);
  /// Marks the value at `key` read without reading it (a key of an alternative not selected).
  void consume(std::string_view key);
  /// Records the keys this table may hold, for the unknown-key message.
  void declare(std::span<const std::string_view> keys);

  /// Throws an Error located at `key` (or at this table when absent): "<where>: <path.key>: <message>".
  [[noreturn]] void fail_at(std::string_view key, const std::string& message) const;
  /// The full dotted path of `key` in this table.
  [[nodiscard]] std::string path_of(std::string_view key) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const toml::table& table() const { return *table_; }
  [[nodiscard]] ConfigDocument& document() const { return *document_; }

 private:
  const toml::node* lookup(std::string_view key);

  ConfigDocument* document_;
  const toml::table* table_;
  std::string path_;
};

/// Step 2 above: fails on the first value (in document order) that nothing read.
void check_unknown_keys(const ConfigDocument& document);

/// What a scan of a TOML text finds before it is parsed: the deepest nesting (see
/// kMaxConfigNesting) and the line where it is reached, and the first byte outside strings and
/// comments that is not ASCII.
struct TomlScan {
  struct Position {
    std::size_t line = 1;
    std::size_t column = 1;  ///< in bytes, from 1
  };
  std::size_t depth = 0;
  std::size_t line = 1;
  std::optional<Position> non_ascii;
};
/// Scans `text` without parsing it; linear, and safe on malformed input (toml++ then reports the
/// syntax error). Stops as soon as the nesting exceeds `limit`.
[[nodiscard]] TomlScan scan_toml(std::string_view text, std::size_t limit = kMaxConfigNesting);

/// toml::parse, but refusing first what toml++ 3.3 (Debian 12) must not be given: a non-ASCII
/// character where a key or bare value is being read reaches an "unreachable" branch of its
/// whitespace test (undefined behaviour; found by fuzzing). Such text is never valid TOML, so it
/// is refused with a toml::parse_error at its line and column like any other syntax error. Every
/// TOML text mcswarm reads goes through here.
[[nodiscard]] toml::table parse_toml(std::string_view text, std::string_view source = {});

/// True for bare TOML keys joined by single dots: "radio.link.k".
[[nodiscard]] bool is_dotted_key(std::string_view key);

}  // namespace mcswarm
