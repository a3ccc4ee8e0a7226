#include "mcswarm/core/version.hpp"

// Generated at build time by cmake/git_version.cmake (only rewritten when the text changes).
#include "mcswarm_git_version.hpp"

namespace mcswarm {

std::string_view program_version() { return MCSWARM_GIT_VERSION; }

}  // namespace mcswarm
