// The clean-up of the CLI tests' scratch files: removed after a pass, kept and named after a
// failure, and a test's never taken with a suite's (or the other way round).
#include "scratch_cleanup.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cli_runner.hpp"

namespace mcswarm::test {
namespace {

using ::testing::HasSubstr;

/// Takes every scratch path registered so far out of the list, so a test starts from none of them
/// (and puts them back at its end, for the listener).
class ScratchCleanupTest : public ::testing::Test {
 protected:
  void SetUp() override { std::swap(saved_, scratch_paths()); }
  void TearDown() override {
    for (const ScratchPath& path : saved_) scratch_paths().push_back(path);
  }

 private:
  std::vector<ScratchPath> saved_;
};

TEST_F(ScratchCleanupTest, APassingTestsFilesAndFoldersAreRemoved) {
  const auto file = make_temp_file("scratch-file");
  const auto dir = fresh_dir("scratch-dir");
  std::ofstream(dir / "inside.txt") << "x";
  ASSERT_TRUE(std::filesystem::exists(file));
  std::ostringstream report;
  clean_up_scratch_paths(true, true, report);
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_EQ(report.str(), "");
  EXPECT_TRUE(scratch_paths().empty());
}

TEST_F(ScratchCleanupTest, AFailingTestsFilesAreKeptAndNamed) {
  const auto dir = fresh_dir("scratch-kept");
  std::ostringstream report;
  clean_up_scratch_paths(true, false, report);
  EXPECT_TRUE(std::filesystem::exists(dir));
  EXPECT_THAT(report.str(), HasSubstr("kept for inspection: " + dir.string()));
  EXPECT_TRUE(scratch_paths().empty());
  std::filesystem::remove_all(dir);
}

TEST_F(ScratchCleanupTest, ASuitesPathsOutliveItsTestsAndGoWithTheSuite) {
  const auto test_file = make_temp_file("scratch-test");
  const auto suite_dir = unique_temp_file("scratch-suite");
  scratch_paths().push_back({suite_dir, false});  // as SetUpTestSuite's fresh_dir registers it
  std::ostringstream report;
  clean_up_scratch_paths(true, true, report);
  EXPECT_FALSE(std::filesystem::exists(test_file));
  EXPECT_TRUE(std::filesystem::exists(suite_dir));
  clean_up_scratch_paths(false, true, report);
  EXPECT_FALSE(std::filesystem::exists(suite_dir));
  EXPECT_EQ(report.str(), "");
}

}  // namespace
}  // namespace mcswarm::test
