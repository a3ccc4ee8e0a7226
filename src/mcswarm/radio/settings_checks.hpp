// Range checks of settings values that fail with an Error naming the key ("radio.link.sigma_db
// must be ..."), shared by the link models and MAC protocols so that every message reads the same.
#pragma once

#include <cmath>
#include <string_view>

#include "mcswarm/core/error.hpp"

namespace mcswarm::checks {

/// value in (0, 1] (a PDR that must let something through).
inline void probability_above_zero(double value, std::string_view key_path, std::string_view field) {
  if (!(value > 0.0 && value <= 1.0)) fail("{}.{} must be in (0, 1], not {}", key_path, field, value);
}

/// value in [0, 1].
inline void probability(double value, std::string_view key_path, std::string_view field) {
  if (!(value >= 0.0 && value <= 1.0)) fail("{}.{} must be in [0, 1], not {}", key_path, field, value);
}

/// A finite number of `unit` (any sign).
inline void finite(double value, std::string_view key_path, std::string_view field, std::string_view unit) {
  if (!std::isfinite(value)) fail("{}.{} must be a finite number of {}, not {}", key_path, field, unit, value);
}

/// A finite number of `unit` > 0.
inline void positive(double value, std::string_view key_path, std::string_view field, std::string_view unit) {
  if (!(std::isfinite(value) && value > 0.0)) fail("{}.{} must be a finite number of {} > 0, not {}", key_path, field, unit, value);
}

/// A finite number of `unit` >= 0.
inline void non_negative(double value, std::string_view key_path, std::string_view field, std::string_view unit) {
  if (!(std::isfinite(value) && value >= 0.0)) fail("{}.{} must be a finite number of {} >= 0, not {}", key_path, field, unit, value);
}

}  // namespace mcswarm::checks
