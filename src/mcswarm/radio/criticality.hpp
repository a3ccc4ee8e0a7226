// Criticality levels of the mixed-criticality MAC (Vestal's LO/HI model, applied to radio traffic).
#pragma once

#include <cstdint>
#include <string_view>

namespace mcswarm {

/// LO: normal operation, every buffer is served. HI: the network has been found unable to deliver;
/// only HI buffers are served and LO traffic is dropped and refused.
enum class Criticality : std::uint8_t { kLo = 0, kHi = 1 };

constexpr std::string_view to_string(Criticality c) { return c == Criticality::kHi ? "HI" : "LO"; }

}  // namespace mcswarm
