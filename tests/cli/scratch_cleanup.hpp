// Cleaning up the files and folders the CLI tests make in the temporary directory (make_temp_file,
// fresh_dir in cli_runner.hpp): a passing test's are removed, a failing test's are kept and named
// on stderr, so that `make test` leaves nothing behind and a failure can still be looked at.
#pragma once

#include <ostream>

namespace mcswarm::test {

/// Removes (when `passed`) or names on `report` (when not) every scratch path made by a test
/// (`made_by_test`) or by a suite's set-up (not), and forgets them.
void clean_up_scratch_paths(bool made_by_test, bool passed, std::ostream& report);

}  // namespace mcswarm::test
