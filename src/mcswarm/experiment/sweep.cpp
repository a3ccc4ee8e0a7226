#include "mcswarm/experiment/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/toml_reader.hpp"

namespace mcswarm {
namespace {

// Far beyond any study (the paper's has 1600 runs), small enough that expanding it cannot exhaust
// memory; a larger product is almost certainly a typo in a range.
constexpr std::size_t kMaxRuns = 10'000'000;

void check_axis(const SweepAxis& axis) {
  if (!is_dotted_key(axis.key))
    fail("sweep axis '{}': not a dotted key path (bare keys of letters, digits, '_' and '-' joined by '.')", axis.key);
  if (axis.values.empty()) fail("sweep axis '{}' has no values", axis.key);
  for (const SweepValue& value : axis.values) {
    if (value.index() != axis.values.front().index())
      fail("sweep axis '{}' mixes {} and {} values ({} and {}); write all values of one axis with one type", axis.key,
           type_name(axis.values.front()), type_name(value), toml_literal(axis.values.front()), toml_literal(value));
    if (const double* number = std::get_if<double>(&value); number != nullptr && std::isnan(*number))
      fail("sweep axis '{}': nan is not a sweep value", axis.key);
  }
  // Duplicates are neighbours once sorted (one type, no NaN: a total order; -0.0 and 0.0 are equal).
  std::vector<const SweepValue*> sorted;
  sorted.reserve(axis.values.size());
  for (const SweepValue& value : axis.values) sorted.push_back(&value);
  std::stable_sort(sorted.begin(), sorted.end(), [](const SweepValue* a, const SweepValue* b) { return *a < *b; });
  const auto duplicate = std::adjacent_find(sorted.begin(), sorted.end(),
                                            [](const SweepValue* a, const SweepValue* b) { return *a == *b; });
  if (duplicate != sorted.end())
    fail("sweep axis '{}' lists the value {} twice", axis.key, toml_literal(**std::next(duplicate)));  // the later one
}

std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          out += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
        else
          out += c;
    }
  }
  out += '"';
  return out;
}

}  // namespace

std::string display_text(const SweepValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>)
          return v;
        else
          return fmt::format("{}", v);  // bool as true/false; double as shortest round-trip text
      },
      value);
}

std::string toml_literal(const SweepValue& value) {
  if (const auto* text = std::get_if<std::string>(&value)) return toml_string(*text);
  std::string text = display_text(value);
  // fmt writes 1.0 as "1", which TOML would read as an integer.
  if (std::holds_alternative<double>(value) && text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

std::string_view type_name(const SweepValue& value) {
  static constexpr std::string_view kNames[] = {"bool", "integer", "float", "string"};
  static_assert(std::variant_size_v<SweepValue> == std::size(kNames));
  return kNames[value.index()];
}

SweepAxis SweepAxis::integers(std::string key, std::int64_t first, std::int64_t last) {
  if (last < first) fail("sweep axis '{}': empty integer range {}..{}", key, first, last);
  if (static_cast<std::uint64_t>(last) - static_cast<std::uint64_t>(first) >= kMaxRuns)
    fail("sweep axis '{}': the range {}..{} has more than {} values", key, first, last, kMaxRuns);
  SweepAxis axis{std::move(key), {}};
  for (std::int64_t i = first;; ++i) {
    axis.values.emplace_back(i);
    if (i == last) break;
  }
  return axis;
}

std::string RunSpec::key() const {
  std::string text;
  for (const Assignment& assignment : assignments) {
    if (!text.empty()) text += ';';
    text += assignment.key;
    text += '=';
    text += display_text(assignment.value);
  }
  return text;
}

const SweepValue* RunSpec::find(std::string_view key) const {
  for (const Assignment& assignment : assignments)
    if (assignment.key == key) return &assignment.value;
  return nullptr;
}

std::vector<RunSpec> expand_sweep(const std::vector<SweepAxis>& axes) {
  std::size_t total = 1;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    check_axis(axes[a]);
    for (std::size_t b = 0; b < a; ++b)
      if (axes[b].key == axes[a].key) fail("sweep axis '{}' is listed twice", axes[a].key);
    if (axes[a].values.size() > kMaxRuns / total)
      fail("the sweep has more than {} runs (at axis '{}'); split it into several sweeps", kMaxRuns, axes[a].key);
    total *= axes[a].values.size();
  }

  std::vector<RunSpec> runs(total);
  for (std::size_t id = 0; id < total; ++id) {
    RunSpec& run = runs[id];
    run.position = id;
    run.assignments.resize(axes.size());
    // Decode id as a mixed-radix number whose last digit is the last axis.
    std::size_t rest = id;
    for (std::size_t a = axes.size(); a-- > 0;) {
      const std::size_t n = axes[a].values.size();
      run.assignments[a] = {axes[a].key, axes[a].values[rest % n]};
      rest /= n;
    }
  }
  return runs;
}

std::string describe_sweep(const std::vector<SweepAxis>& axes) {
  std::string text;
  for (const SweepAxis& axis : axes) {
    text += axis.key;
    text += " = [";
    for (std::size_t i = 0; i < axis.values.size(); ++i) {
      if (i > 0) text += ", ";
      text += toml_literal(axis.values[i]);
    }
    text += "]\n";
  }
  return text;
}

}  // namespace mcswarm
