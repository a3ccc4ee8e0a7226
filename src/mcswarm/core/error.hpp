// The one exception type mcswarm throws for bad input (configs, flags, files).
//
// Errors at the boundary name what is wrong and where (a key path, a flag, a file and line); the
// CLI prints `what()` and exits non-zero. Broken internal invariants are assertions, not Errors.
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace mcswarm {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Throws an Error whose message is formatted with fmt, e.g. `fail("{}: unknown key", path)`.
template <class... Args>
[[noreturn]] void fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace mcswarm
