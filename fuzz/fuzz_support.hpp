// What every fuzz harness shares: how one input is split into parts, and what counts as a finding.
//
// A harness is one file fuzz/<name>_fuzzer.cpp defining LLVMFuzzerTestOneInput, plus a seed
// corpus in fuzz/corpus/<name>/ and one line in fuzz/CMakeLists.txt (mcswarm_add_fuzzer); `make
// fuzz` then runs it (scripts/fuzz.sh). Bad input must end in an mcswarm::Error: any other
// exception escapes the harness and libFuzzer reports it (with the input) as a crash, as it does
// every sanitizer report, leak and timeout. A finding becomes a regression test with the input
// (tests/experiment/fuzz_regression_test.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mcswarm::fuzz {

/// The input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// The input split at NUL bytes: "a\0b\0c" is {"a", "b", "c"}.
inline std::vector<std::string> split_at_nul(std::string_view text) {
  std::vector<std::string> parts;
  while (true) {
    const auto nul = text.find('\0');
    parts.emplace_back(text.substr(0, nul));
    if (nul == std::string_view::npos) break;
    text.remove_prefix(nul + 1);
  }
  return parts;
}

/// A broken invariant of the code under test: abort, so that libFuzzer keeps the input.
[[noreturn]] void invariant_failed(const char* what);

}  // namespace mcswarm::fuzz
