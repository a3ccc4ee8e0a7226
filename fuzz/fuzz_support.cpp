#include "fuzz_support.hpp"

#include <cstdio>
#include <cstdlib>

namespace mcswarm::fuzz {

void invariant_failed(const char* what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

}  // namespace mcswarm::fuzz
