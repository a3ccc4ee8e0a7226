// Fuzzes the command line: the input is argv (without the program name), arguments separated by
// NUL bytes, parsed by the real CLI11 app of `mcswarm` (apps/mcswarm/cli_app.hpp) with every
// command's callback disarmed, so that only parsing and the argument checks run. Every outcome must
// be an exit status of the documented scheme; an internal error aborts (cli_app.cpp).
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "cli_app.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::FILE* const discard = std::fopen("/dev/null", "w");
  const std::vector<std::string> args = mcswarm::fuzz::split_at_nul(mcswarm::fuzz::as_text(data, size));
  const int status = mcswarm::cli::run_cli(args, mcswarm::cli::CliMode::kParseOnly, discard);
  if (status != mcswarm::cli::kExitSuccess && status != mcswarm::cli::kExitUsage &&
      status != mcswarm::cli::kExitFailure) {
    mcswarm::fuzz::invariant_failed("an exit status outside the documented scheme");
  }
  return 0;
}
