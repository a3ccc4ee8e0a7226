#include "mcswarm/core/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace mcswarm::detail {

void assertion_failed(const char* condition, const char* file, int line, const char* message) {
  std::fprintf(stderr, "mcswarm: internal error: %s (%s) at %s:%d\n", message, condition, file, line);
  std::abort();
}

}  // namespace mcswarm::detail
