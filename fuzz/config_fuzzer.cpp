// Fuzzes the config reader: a config file's text, then (after a NUL byte) --set assignments
// separated by NUL bytes, as `mcswarm run --config FILE --set A --set B` would read them.
//
// Beyond "no crash, only mcswarm::Error": when a config is accepted, its effective text must read
// back to the same effective text (the result store's run identity), and `config show` must read
// back as a config.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mcswarm;
  const std::vector<std::string> parts = fuzz::split_at_nul(fuzz::as_text(data, size));
  ConfigSource source{parts.front(), "fuzz.toml", {}};
  std::string effective;
  try {
    for (std::size_t i = 1; i < parts.size(); ++i) source.overrides.push_back(parse_assignment(parts[i]));
    effective = effective_config_text(source, {});
  } catch (const Error&) {
    return 0;  // refused with a message: fine
  }
  try {
    if (effective_config_text(ConfigSource{effective, "effective.toml", {}}, {}) != effective) {
      fuzz::invariant_failed("the effective config text does not read back to itself");
    }
    (void)parse_config(ConfigSource{config_show_text(source), "shown.toml", {}});
  } catch (const Error& e) {
    fuzz::invariant_failed(e.what());
  }
  return 0;
}
