// Regression tests for command lines the fuzz harness of the command line (fuzz/cli_fuzzer.cpp)
// found to crash: the real app, parsing only, in this process.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "cli_app.hpp"

namespace mcswarm::cli {
namespace {

int parse_only(const std::vector<std::string>& args) {
  std::FILE* discard = std::fopen("/dev/null", "w");
  const int status = run_cli(args, CliMode::kParseOnly, discard);
  std::fclose(discard);
  return status;
}

TEST(FuzzRegressionCli, ParsingOnlyKeepsTheOptionsAlive) {
  // cli harness, crash-ae9654a5: parse-only mode once replaced each command's callback, which
  // destroyed the options struct the callback kept alive while CLI11 still wrote the parsed
  // --seed into it (heap-use-after-free, seen by AddressSanitizer).
  EXPECT_EQ(parse_only({"arena", "--seed", "47", "--json"}), kExitSuccess);
  EXPECT_EQ(parse_only({"run", "--k", "0.5", "--robot", "3"}), kExitSuccess);
  EXPECT_EQ(parse_only({"arena", "--seed", "-1"}), kExitUsage);
}

}  // namespace
}  // namespace mcswarm::cli
