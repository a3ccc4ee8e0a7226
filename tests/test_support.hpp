// Small helpers shared by test files of several modules.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "mcswarm/core/error.hpp"

namespace mcswarm::testing {

/// The message of the mcswarm::Error that `action` throws, or "(no error)".
inline std::string failure_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& error) {
    return error.what();
  }
  return "(no error)";
}

/// How often `what` occurs in `text`, without overlaps.
inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++count;
  return count;
}

}  // namespace mcswarm::testing
