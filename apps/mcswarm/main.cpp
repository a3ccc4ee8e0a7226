// mcswarm: the command-line front end of libmcswarm. Subcommands live in command_*.cpp; the
// program itself (parsing, errors, exit statuses) is cli_app.cpp.
#include <string>
#include <vector>

#include "cli_app.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + (argc > 0 ? 1 : 0), argv + argc);
  return mcswarm::cli::run_cli(args);
}
