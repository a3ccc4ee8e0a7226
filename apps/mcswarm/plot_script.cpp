#include "plot_script.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <string>
#include <sys/wait.h>

#include "mcswarm/core/error.hpp"

#ifndef MCSWARM_SOURCE_TOOLS_DIR
#error "MCSWARM_SOURCE_TOOLS_DIR must be defined by the build"
#endif

namespace mcswarm::cli {
namespace {

std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::filesystem::path plot_script_path() {
  const char* tools = std::getenv("MCSWARM_TOOLS_DIR");
  const std::filesystem::path directory = tools != nullptr ? tools : MCSWARM_SOURCE_TOOLS_DIR;
  const std::filesystem::path script = directory / "plot_results.py";
  if (!std::filesystem::exists(script)) {
    fail("cannot find the plotting script {} (set MCSWARM_TOOLS_DIR to the folder holding plot_results.py)",
         script.string());
  }
  return script;
}

std::string python_interpreter() {
  if (const char* python = std::getenv("MCSWARM_PYTHON")) return python;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

}  // namespace

void run_plot_script(const std::filesystem::path& database, const std::filesystem::path& out,
                     const std::optional<std::filesystem::path>& maps) {
  std::string command = fmt::format("{} {} --db {} --out {}", shell_quoted(python_interpreter()),
                                    shell_quoted(plot_script_path().string()), shell_quoted(database.string()),
                                    shell_quoted(out.string()));
  if (maps) command += " --maps " + shell_quoted(maps->string());
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fail("the plotting script failed ({}); it needs Debian's python3-matplotlib (make deps installs it)", command);
  }
}

}  // namespace mcswarm::cli
