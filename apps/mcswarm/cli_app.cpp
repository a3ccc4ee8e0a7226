#include "cli_app.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>
#include <string_view>
#include <system_error>
#include <vector>

#include "command.hpp"
#include "interrupt.hpp"
#include "mcswarm/core/closest_match.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::cli {

std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}

namespace {

std::vector<std::string_view> subcommand_names(const CLI::App& app) {
  std::vector<std::string_view> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

CLI::App* find_subcommand(CLI::App& app, const std::string& word) {
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(word)) return sub;
  }
  return nullptr;
}

// A level that needs a command must be given one it knows, checked before CLI11 parses (CLI11
// would say only "A subcommand is required").
void check_commands(CLI::App& app, std::span<const std::string> args, const std::string& prefix) {
  const std::vector<std::string_view> names = subcommand_names(app);
  if (names.empty()) return;
  const std::string commands = fmt::format("{}", fmt::join(names, ", "));
  if (args.empty()) fail("'{}' needs a command: {} (see '{} --help')", prefix, commands, prefix);
  const std::string& word = args.front();
  if (!word.empty() && word.front() == '-') return;  // --help, --version
  CLI::App* sub = find_subcommand(app, word);
  if (sub == nullptr) {
    fail("unknown command '{}'{} for '{}'; the commands are: {} (see '{} --help')", word, did_you_mean(word, names),
         prefix, commands, prefix);
  }
  check_commands(*sub, args.subspan(1), prefix + " " + word);
}

// The deepest subcommand that was parsed, and the command line that names it ("mcswarm run").
std::pair<CLI::App*, std::string> active_command(CLI::App& app) {
  CLI::App* active = &app;
  std::string name = "mcswarm";
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (CLI::App* sub : active->get_subcommands([](const CLI::App*) { return true; })) {
      if (sub->parsed()) {
        active = sub;
        name += " " + sub->get_name();
        deeper = true;
        break;
      }
    }
  }
  return {active, name};
}

// " (did you mean '--seed'?)" for the first unknown flag of `command` that is a near miss.
std::string suggest_option(CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  const std::vector<std::string_view> candidates(names.begin(), names.end());
  for (const std::string& word : command.remaining()) {
    if (word.size() > 2 && word.front() == '-') {
      const std::string flag = word.substr(0, word.find('='));
      if (const std::string hint = did_you_mean(flag, candidates); !hint.empty()) return hint;
    }
  }
  return {};
}

// Parse-only mode: thrown by the app's parse-complete callback, which CLI11 runs after every
// argument has been parsed and checked and before any command's callback. (Replacing the commands'
// callbacks instead would destroy the options they keep alive, which CLI11 still writes to.)
struct ParsedWithoutRunning {};

}  // namespace

std::unique_ptr<CLI::App> make_app() {
  auto app = std::make_unique<CLI::App>(
      "mcswarm " MCSWARM_VERSION
      ": a deterministic simulator of Pi-Puck swarms exploring an arena over a mixed-criticality TDMA radio\n"
      "(Signer & Gray, \"Adaptive Application Behaviour for Robot Swarms using Mixed-Criticality\", AREA 2023).");
  app->set_version_flag("--version", MCSWARM_VERSION);
  app->require_subcommand(1);
  app->fallthrough(false);
  app->footer("Exit status: 0 success, 1 a run or I/O failure, 2 a usage, config or input error, 130 interrupted.");

  std::vector<Command> commands = command_registry();
  std::stable_sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const Command& command : commands) command.add(*app);
  return app;
}

int run_cli(std::span<const std::string> args, CliMode mode, std::FILE* err) {
  std::unique_ptr<CLI::App> app;
  try {
    app = make_app();
    if (mode == CliMode::kParseOnly) app->parse_complete_callback([] { throw ParsedWithoutRunning{}; });
    check_commands(*app, args, "mcswarm");
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes the arguments last first
    try {
      app->parse(reversed);
    } catch (const ParsedWithoutRunning&) {
      return kExitSuccess;
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() != static_cast<int>(CLI::ExitCodes::Success)) {
        const auto [command, name] = active_command(*app);
        const std::string hint = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ? suggest_option(*command) : "";
        fmt::print(err, "{}: error: {}{}\nRun '{} --help' for the options.\n", name, e.what(), hint, name);
        return kExitUsage;
      }
      app->exit(e);  // --help, --version: printed to standard output
    }
  } catch (const Error& e) {
    fmt::print(err, "mcswarm: error: {}\n", e.what());
    if (interrupted()) return kExitInterrupted;
    return e.kind() == ErrorKind::kUsage ? kExitUsage : kExitFailure;
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(err, "mcswarm: error: {}\n", e.what());
    return kExitFailure;
  } catch (const std::bad_alloc&) {
    fmt::print(err, "mcswarm: error: out of memory\n");
    return kExitFailure;
  } catch (const std::system_error& e) {  // e.g. fmt's "cannot write to file" on a full standard output
    fmt::print(err, "mcswarm: error: {}\n", e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    fmt::print(err, "mcswarm: internal error (please report it): {}\n", e.what());
    if (mode == CliMode::kParseOnly) std::abort();  // a finding for the fuzzer
    return kExitFailure;
  }
  if (mode == CliMode::kRun && (std::fflush(stdout) != 0 || std::ferror(stdout) != 0)) {
    fmt::print(err, "mcswarm: error: cannot write to standard output: {}\n", std::strerror(errno));
    return kExitFailure;
  }
  return kExitSuccess;
}

}  // namespace mcswarm::cli
