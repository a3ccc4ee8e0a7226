#include "interrupt.hpp"

#include <csignal>
#include <cstdlib>

namespace mcswarm::cli {
namespace {

std::atomic<bool> interrupted_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is written from a signal handler");

extern "C" void on_interrupt(int) {
  if (interrupted_flag.exchange(true)) std::_Exit(130);
}

}  // namespace

const std::atomic<bool>& interrupt_flag() {
  static const bool installed = [] {
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    return true;
  }();
  (void)installed;
  return interrupted_flag;
}

bool interrupted() { return interrupted_flag.load(); }

}  // namespace mcswarm::cli
