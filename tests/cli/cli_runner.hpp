// Running the mcswarm program from a test: one command line in, exit code and both output streams
// out.
//
// CLI tests exercise the real binary (MCSWARM_CLI_PATH) through /bin/sh, with stdout and stderr sent
// to two fresh temporary files, so the test sees exactly what a user's terminal or script would.
// Also the tests' scratch files and folders, which scratch_cleanup.cpp removes when a test passes.
// POSIX.
#pragma once

#include <stdlib.h>    // mkstemp
#include <sys/wait.h>  // WIFEXITED, WEXITSTATUS
#include <unistd.h>    // close

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

namespace mcswarm::test {

struct CliResult {
  int exit_code = -1;   ///< the program's exit status; -1 if it did not exit normally
  std::string out;      ///< everything written to stdout
  std::string err;      ///< everything written to stderr
};

/// The whole content of a file (empty if it cannot be read).
inline std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

/// `text` as one word for /bin/sh: in single quotes, with each ' written as '\''.
inline std::string shell_quote(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

/// A new empty file in the temporary directory, named from `stem`; the caller removes it.
inline std::filesystem::path unique_temp_file(std::string_view stem) {
  std::string pattern = (std::filesystem::temp_directory_path() / (std::string(stem) + "-XXXXXX")).string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file from " + pattern);
  close(fd);
  return pattern;
}

/// A file or folder a test made in the temporary directory, and whether it was made by a test
/// (rather than by a suite's SetUpTestSuite, for all of the suite's tests).
struct ScratchPath {
  std::filesystem::path path;
  bool made_by_test = true;
};

/// Every scratch path not yet cleaned up. scratch_cleanup.cpp removes a test's paths when the
/// test passes and a suite's when the suite passes, and keeps (and names) them when it fails, so a
/// passing `make test` leaves the temporary directory as it found it and a failure can be looked at.
inline std::vector<ScratchPath>& scratch_paths() {
  static std::vector<ScratchPath> paths;
  return paths;
}

/// A new empty file in the temporary directory, named from `stem`: removed when the test passes.
inline std::filesystem::path make_temp_file(std::string_view stem) {
  auto path = unique_temp_file(stem);
  scratch_paths().push_back({path, ::testing::UnitTest::GetInstance()->current_test_info() != nullptr});
  return path;
}

/// A new empty folder in the temporary directory, named from `stem`: removed with everything in it
/// when the test (or, made in SetUpTestSuite, the suite) passes.
inline std::filesystem::path fresh_dir(std::string_view stem) {
  auto path = make_temp_file(stem);
  std::filesystem::remove(path);
  std::filesystem::create_directories(path);
  return path;
}

/// Runs `command_line` with /bin/sh and collects its exit code, stdout and stderr.
inline CliResult run_command(const std::string& command_line) {
  const auto out_path = unique_temp_file("mcswarm-cli-out");
  const auto err_path = unique_temp_file("mcswarm-cli-err");
  const std::string redirected = command_line + " >" + shell_quote(out_path.string()) + " 2>" +
                                 shell_quote(err_path.string()) + " </dev/null";
  const int status = std::system(redirected.c_str());
  CliResult result;
  result.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  result.out = read_whole_file(out_path);
  result.err = read_whole_file(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

/// Runs the built mcswarm program with `arguments`, each passed as one word.
inline CliResult run_mcswarm(std::initializer_list<std::string_view> arguments) {
  std::string command_line = shell_quote(MCSWARM_CLI_PATH);
  for (const auto argument : arguments) {
    command_line += ' ';
    command_line += shell_quote(argument);
  }
  return run_command(command_line);
}

}  // namespace mcswarm::test
