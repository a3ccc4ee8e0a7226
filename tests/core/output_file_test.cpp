// Tests of core/output_file.hpp: output files are complete or absent, every failure is an Error
// naming the file, and no temporary file is left behind.
#include "mcswarm/core/output_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_support.hpp"

namespace mcswarm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mcswarm-output-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string contents(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }
  // The names in the folder, to see that no temporary is left.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

TEST_F(OutputFileTest, WritesTheWholeFileAndNothingElse) {
  write_file_atomically(dir_ / "a.csv", "x,y\n1,2\n");
  EXPECT_EQ(contents(dir_ / "a.csv"), "x,y\n1,2\n");
  write_file_atomically(dir_ / "a.csv", "replaced\n");
  EXPECT_EQ(contents(dir_ / "a.csv"), "replaced\n");
  EXPECT_EQ(entries(), (std::vector<std::string>{"a.csv"}));
}

TEST_F(OutputFileTest, AnUncommittedFileLeavesTheOldOneAndNoTemporary) {
  write_file_atomically(dir_ / "a.csv", "old\n");
  {
    OutputFile file(dir_ / "a.csv");
    file.write("half of the new");
    EXPECT_EQ(entries().size(), 2u);  // the temporary exists while writing
  }
  EXPECT_EQ(contents(dir_ / "a.csv"), "old\n");
  EXPECT_EQ(entries(), (std::vector<std::string>{"a.csv"}));
}

TEST_F(OutputFileTest, AFullDeviceIsAnError) {
  const std::string error = testing::failure_of([] { write_file_atomically("/dev/full", "data\n", "--out file"); });
  EXPECT_EQ(error, "--out file '/dev/full': cannot write: No space left on device");
  EXPECT_TRUE(fs::is_character_file("/dev/full"));  // written in place, never replaced
}

TEST_F(OutputFileTest, AWriteThatFailsHalfwayLeavesNoFile) {
  // A file-size limit makes the write fail after 1 kB as a full file system would (EFBIG instead of
  // ENOSPC), without needing one.
  const auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit original{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &original), 0);
  rlimit small = original;
  small.rlim_cur = 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string error = testing::failure_of([&] { write_file_atomically(dir_ / "big.csv", std::string(100000, 'x')); });
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &original), 0);
  std::signal(SIGXFSZ, previous_handler);
  EXPECT_THAT(error, StartsWith("output file '" + (dir_ / "big.csv").string() + "': cannot write: File too large"));
  EXPECT_TRUE(entries().empty());
}

TEST_F(OutputFileTest, FoldersAndMissingFoldersAreRefusedClearly) {
  EXPECT_EQ(testing::failure_of([&] { write_file_atomically(dir_, "x", "--out file"); }),
            "--out file '" + dir_.string() + "' is a directory");
  EXPECT_THAT(testing::failure_of([&] { write_file_atomically(dir_ / "no" / "a.csv", "x"); }),
              HasSubstr("cannot create a file there: No such file or directory"));
  EXPECT_THAT(testing::failure_of([] { prepare_output_file("/proc/x/a.csv", "--out file"); }),
              StartsWith("cannot create the folder '/proc/x' for --out file '/proc/x/a.csv'"));
}

TEST_F(OutputFileTest, PreparingCreatesTheFoldersAndChecksThemWritable) {
  prepare_output_file(dir_ / "a" / "b" / "c.csv", "--out file");
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  EXPECT_FALSE(fs::exists(dir_ / "a" / "b" / "c.csv"));
  EXPECT_TRUE(fs::is_empty(dir_ / "a" / "b"));
  prepare_output_directory(dir_ / "out", "--csv folder");
  EXPECT_TRUE(fs::is_directory(dir_ / "out"));
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
  write_file_atomically(dir_ / "file", "x");
  EXPECT_EQ(testing::failure_of([&] { prepare_output_directory(dir_ / "file", "--csv folder"); }),
            "--csv folder '" + (dir_ / "file").string() + "' exists and is not a folder");
  prepare_output_file("/dev/null", "--out file");  // a device is fine
}

TEST_F(OutputFileTest, ASymbolicLinkIsFollowed) {
  write_file_atomically(dir_ / "target.csv", "old\n");
  fs::create_symlink("target.csv", dir_ / "link.csv");
  write_file_atomically(dir_ / "link.csv", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(contents(dir_ / "target.csv"), "new\n");
}

}  // namespace
}  // namespace mcswarm
