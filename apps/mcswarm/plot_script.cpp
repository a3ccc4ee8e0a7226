#include "plot_script.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "mcswarm/core/error.hpp"

#ifndef MCSWARM_SOURCE_TOOLS_DIR
#error "MCSWARM_SOURCE_TOOLS_DIR must be defined by the build"
#endif

extern char** environ;  // NOLINT: POSIX, for posix_spawn

namespace mcswarm::cli {
namespace {

std::filesystem::path plot_script_path() {
  const char* tools = std::getenv("MCSWARM_TOOLS_DIR");
  const std::filesystem::path directory = tools != nullptr ? tools : MCSWARM_SOURCE_TOOLS_DIR;
  const std::filesystem::path script = directory / "plot_results.py";
  if (!std::filesystem::exists(script)) {
    fail_runtime("cannot find the plotting script {} (set MCSWARM_TOOLS_DIR to the folder holding plot_results.py)",
                 script.string());
  }
  return script;
}

std::string python_interpreter() {
  if (const char* python = std::getenv("MCSWARM_PYTHON")) return python;
  return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

// Runs `arguments` (the program first, looked up on PATH if it has no '/') and waits for it.
// Returns its exit status; fails if it could not be started or was killed.
int run_program(const std::vector<std::string>& arguments) {
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, argv[0], nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    fail_runtime("cannot start the plotting script with {}: {} (set MCSWARM_PYTHON to a python3 with matplotlib)",
                 arguments.front(), std::strerror(spawned));
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) fail_runtime("waiting for the plotting script failed: {}", std::strerror(errno));
  }
  if (WIFSIGNALED(status)) fail_runtime("the plotting script was killed by signal {}", WTERMSIG(status));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

void run_plot_script(const std::filesystem::path& database, const std::filesystem::path& out,
                     const std::optional<std::filesystem::path>& maps) {
  std::vector<std::string> arguments{python_interpreter(), plot_script_path().string(), "--db", database.string(),
                                     "--out", out.string()};
  if (maps) {
    arguments.emplace_back("--maps");
    arguments.push_back(maps->string());
  }
  const int status = run_program(arguments);
  if (status != 0) {
    fail_runtime("the plotting script failed (exit status {}: {}); its own message is above. It needs Debian's "
                 "python3-matplotlib (make deps installs it)",
                 status, fmt::join(arguments, " "));
  }
}

}  // namespace mcswarm::cli
