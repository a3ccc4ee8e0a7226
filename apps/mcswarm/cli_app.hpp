// The mcswarm program as a function: the command line is assembled from the registered
// subcommands (command.hpp), parsed, run, and every failure turned into a message and one exit
// status (README, "Exit status"):
//
//   0    success (also --help and --version)
//   1    a run or I/O failure: a write that failed (full disk, no permission), a failed run
//   2    a usage, config or input error: an unknown command or flag, a bad value, a bad config key,
//        an unreadable or malformed input file
//   130  interrupted (Ctrl-C, SIGTERM); what was finished is kept
//
// main() is `return run_cli(...)`; the fuzz harness of the command line builds the same app and
// only parses (`CliMode::kParseOnly`).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <span>
#include <string>

namespace mcswarm::cli {

/// The exit statuses above.
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

/// The whole program's command line: every registered subcommand with its options and callbacks.
std::unique_ptr<CLI::App> make_app();

enum class CliMode {
  kRun,        ///< parse and run the command
  kParseOnly,  ///< parse and check the arguments only; no command runs; an internal error aborts (for fuzzing)
};

/// Runs the program on `args` (argv without the program name); messages go to `err`. Returns the
/// exit status. Never throws.
int run_cli(std::span<const std::string> args, CliMode mode = CliMode::kRun, std::FILE* err = stderr);

}  // namespace mcswarm::cli
