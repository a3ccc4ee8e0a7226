#include "scratch_cleanup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "cli_runner.hpp"

namespace mcswarm::test {

void clean_up_scratch_paths(bool made_by_test, bool passed, std::ostream& report) {
  auto& paths = scratch_paths();
  const auto cleaned = std::stable_partition(paths.begin(), paths.end(),
                                             [&](const ScratchPath& p) { return p.made_by_test != made_by_test; });
  for (auto it = cleaned; it != paths.end(); ++it) {
    if (!passed) {
      report << "kept for inspection: " << it->path.string() << '\n';
      continue;
    }
    std::error_code error;
    std::filesystem::remove_all(it->path, error);
    if (error) report << "cannot remove " << it->path.string() << ": " << error.message() << '\n';
  }
  paths.erase(cleaned, paths.end());
}

namespace {

/// Hooks clean_up_scratch_paths into every test and suite of the binary.
class ScratchCleanup : public ::testing::EmptyTestEventListener {
  void OnTestEnd(const ::testing::TestInfo& test) override {
    clean_up_scratch_paths(true, !test.result()->Failed(), std::cerr);
  }
  void OnTestSuiteEnd(const ::testing::TestSuite& suite) override {
    clean_up_scratch_paths(false, !suite.Failed(), std::cerr);
  }
};

// Registered before gtest_main's RUN_ALL_TESTS; the listener list owns it.
[[maybe_unused]] const bool registered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new ScratchCleanup);
  return true;
}();

}  // namespace
}  // namespace mcswarm::test
