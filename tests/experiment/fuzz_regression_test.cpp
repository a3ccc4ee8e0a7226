// Regression tests for the inputs the fuzz harnesses (fuzz/) found to crash, each with the
// harness's input as it was found (fuzz/<name>_fuzzer.cpp says how an input is split).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/config.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

// What the config harness does with an input: the config text, then --set assignments, NUL-separated.
std::string config_harness_error(std::string_view input) {
  std::vector<std::string> parts;
  while (true) {
    const auto nul = input.find('\0');
    parts.emplace_back(input.substr(0, nul));
    if (nul == std::string_view::npos) break;
    input.remove_prefix(nul + 1);
  }
  ConfigSource source{parts.front(), "fuzz.toml", {}};
  for (std::size_t i = 1; i < parts.size(); ++i) source.overrides.push_back(parse_assignment(parts[i]));
  return testing::failure_of([&] { (void)effective_config_text(source, {}); });
}

TEST(FuzzRegression, ASetValueThatIsNotUtf8IsAnErrorNotACrash) {
  // config harness, crash-24775f86: --set radio.link.model=perf\x85ct. The value is not TOML, and
  // quoting it as a bare word still is not (invalid UTF-8): toml++'s parse_error escaped as an
  // unexpected exception.
  static constexpr char kInput[] =
      "[radio.mink]\nk = 0.5\n\0radio.link.model=perf\x85" "ct\0explorer.cohesion=none\0"
      "radio.mac.buffers=[{name=\"iopstion\"}, {name=\"cover.gg\"}]";
  const std::string input(kInput, sizeof(kInput) - 1);
  EXPECT_THAT(config_harness_error(input), HasSubstr("--set radio.link.model=perf\x85" "ct: perf\x85" "ct is not a TOML value"));
}

TEST(FuzzRegression, ANonAsciiCharacterInATableHeaderIsASyntaxErrorNotUndefinedBehaviour) {
  // config harness, crash-ba1b5f78 (UBSan): [radio.mac\uFEBF] reached an unreachable branch of
  // toml++ 3.3's whitespace test; any character from U+00A1 to U+0499 did too (toml_reader.hpp,
  // parse_toml). Now refused before toml++ sees it, at its line and column.
  const std::string input = "[radio.mac\xEF\xBA\xBF]\nprotocol = \"naive-broadcast\"\nrepeats = 2\n";
  EXPECT_THAT(config_harness_error(input),
              HasSubstr("fuzz.toml:1:11: invalid TOML: a non-ASCII character outside a quoted string or comment"));
  EXPECT_THAT(config_harness_error("caf\xC3\xA9 = 1\n"), HasSubstr("fuzz.toml:1:4: invalid TOML: a non-ASCII character"));
  // In strings and comments they are fine.
  EXPECT_THAT(config_harness_error("# caf\xC3\xA9\n[explorer]\ncohesion = \"caf\xC3\xA9\"\n"),
              HasSubstr("explorer.cohesion"));
}

}  // namespace
}  // namespace mcswarm
