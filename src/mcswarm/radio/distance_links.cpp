#include "mcswarm/radio/distance_links.hpp"

#include "mcswarm/radio/settings_checks.hpp"

namespace mcswarm {

void PaperLinkModel::validate(std::string_view key_path) const {
  checks::probability_above_zero(pdr_max, key_path, "pdr_max");
  checks::non_negative(d0, key_path, "d0", "metres");
  checks::positive(dropoff_factor, key_path, "dropoff_factor", "metres (F = 1/k)");
}

void UnitDiscLink::validate(std::string_view key_path) const {
  checks::non_negative(range, key_path, "range", "metres");
  checks::probability_above_zero(pdr, key_path, "pdr");
}

}  // namespace mcswarm
