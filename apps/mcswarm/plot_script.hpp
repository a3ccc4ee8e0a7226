// Running tools/plot_results.py, the matplotlib script that draws the figures from a result store.
//
// The script needs Debian's python3-matplotlib, which Debian's own /usr/bin/python3 sees (another
// python3 on PATH may not): it is used unless MCSWARM_PYTHON names another interpreter. The script
// is looked up in MCSWARM_TOOLS_DIR, then in the source tree the program was built from.
#pragma once

#include <filesystem>
#include <optional>

namespace mcswarm::cli {

/// Draws every figure and table of `database` into `out` (maps from `maps`, if given). The script
/// is started with posix_spawn and an argument list (no shell, so no quoting). Throws a runtime
/// Error if the script cannot be found, started, or fails.
void run_plot_script(const std::filesystem::path& database, const std::filesystem::path& out,
                     const std::optional<std::filesystem::path>& maps);

}  // namespace mcswarm::cli
