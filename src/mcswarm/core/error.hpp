// The one exception type mcswarm throws for failures a user can cause or meet.
//
// Errors at the boundary name what is wrong and where (a key path, a flag, a file and line); the
// CLI prints `what()` and exits with the status of the error's kind (README, "Exit status"):
//
//   kUsage    2  what the user gave is wrong: a flag, a config key or value, the contents of an
//                input file (a config, a positions file, a trace, a result store)
//   kRuntime  1  what the user asked for could not be done: a write that failed (full disk, no
//                permission), a database that stayed locked, a run that failed
//
// Broken internal invariants are assertions (core/assert.hpp), not Errors.
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace mcswarm {

enum class ErrorKind : std::uint8_t {
  kUsage,    ///< bad input: flags, config, input files (exit status 2)
  kRuntime,  ///< the environment or a run failed: I/O, locks, resources (exit status 1)
};

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ErrorKind kind = ErrorKind::kUsage)
      : std::runtime_error(message), kind_(kind) {}

  [[nodiscard]] ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

/// Throws a usage Error (bad input) formatted with fmt, e.g. `fail("{}: unknown key", path)`.
template <class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...), ErrorKind::kUsage);
}

/// Throws a runtime Error (I/O, locks, a failed run), e.g. `fail_runtime("cannot write '{}'", path)`.
template <class... Args>
[[noreturn]] void fail_runtime(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...), ErrorKind::kRuntime);
}

/// User text as a message quotes it: at most `max_length` characters; longer text is cut and marked
/// with its length ("a.a.a.a... (80001 characters)"), so that a huge input gives a short message.
[[nodiscard]] inline std::string abbreviated(std::string_view text, std::size_t max_length = 100) {
  if (text.size() <= max_length) return std::string(text);
  return fmt::format("{}... ({} characters)", text.substr(0, max_length), text.size());
}

}  // namespace mcswarm
