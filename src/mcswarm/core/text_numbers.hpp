// Numbers in the text files mcswarm reads (positions CSV, measured PDR tables): exact and strict.
//
// std::from_chars gives the correctly rounded double of the text, independent of the locale and
// of the C library's strtod; a field is a number only if all of it (blanks around it aside) is one,
// and NaN or infinity is never a number here. The callers turn "not a number" into an Error that
// names the file and line.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>
#include <system_error>

namespace mcswarm {

/// `text` without leading and trailing blanks (spaces, tabs, carriage returns).
inline std::string_view trim_blanks(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

/// The finite number that `text` (blanks around it allowed) is, or nullopt.
inline std::optional<double> parse_finite_number(std::string_view text) {
  text = trim_blanks(text);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

/// The integer that `text` is exactly (no blanks, no sign but '-'), or nullopt (also if it does
/// not fit 64 bits).
inline std::optional<std::int64_t> parse_whole_integer(std::string_view text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace mcswarm
