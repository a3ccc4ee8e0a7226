// Running the mcswarm program from a test: one command line in, exit code and both output streams
// out.
//
// CLI tests exercise the real binary (MCSWARM_CLI_PATH) through /bin/sh, with stdout and stderr sent
// to two fresh temporary files, so the test sees exactly what a user's terminal or script would.
// Header only; POSIX.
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
inline std::filesystem::path make_temp_file(std::string_view stem) {
  std::string pattern = (std::filesystem::temp_directory_path() / (std::string(stem) + "-XXXXXX")).string();
  const int fd = mkstemp(pattern.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file from " + pattern);
  close(fd);
  return pattern;
}

/// Runs `command_line` with /bin/sh and collects its exit code, stdout and stderr.
inline CliResult run_command(const std::string& command_line) {
  const auto out_path = make_temp_file("mcswarm-cli-out");
  const auto err_path = make_temp_file("mcswarm-cli-err");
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
