// MCSWARM_ASSERT: checks of internal invariants inside the simulation.
//
// Unlike `Error`, a failed assertion is a bug in mcswarm, not bad input. Assertions are on in every
// build type (they guard results, and the hot loop keeps them cheap), and abort with the condition,
// file and line.
#pragma once

namespace mcswarm::detail {
[[noreturn]] void assertion_failed(const char* condition, const char* file, int line, const char* message);
}  // namespace mcswarm::detail

#define MCSWARM_ASSERT(condition, message)                                             \
  do {                                                                                 \
    if (!(condition)) [[unlikely]]                                                     \
      ::mcswarm::detail::assertion_failed(#condition, __FILE__, __LINE__, (message));  \
  } while (false)
