// Ctrl-C for long commands: the first SIGINT asks the running sweep to stop handing out runs (the
// runs in progress finish and are stored); a second one ends the process at once, which loses
// nothing either, since every stored run is a committed transaction.
#pragma once

#include <atomic>

namespace mcswarm::cli {

/// Installs the handler (idempotent) and returns the flag it sets.
const std::atomic<bool>& interrupt_flag();

/// Whether SIGINT or SIGTERM arrived since the handler was installed (exit status 130).
bool interrupted();

}  // namespace mcswarm::cli
