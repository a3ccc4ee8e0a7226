#include "mcswarm/app/explorer_settings.hpp"

#include <fmt/format.h>

#include <string>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

template <class Enum, std::size_t N>
Enum parse_name(const std::array<EnumName<Enum>, N>& names, std::string_view text, std::string_view what) {
  std::string valid;
  for (const auto& entry : names) {
    if (entry.name == text) return entry.value;
    valid += valid.empty() ? "" : ", ";
    valid += entry.name;
  }
  fail("unknown {} \"{}\"; valid values: {}", what, text, valid);
}

template <class Enum, std::size_t N>
std::string_view name_of(const std::array<EnumName<Enum>, N>& names, Enum value) {
  for (const auto& entry : names)
    if (entry.value == value) return entry.name;
  MCSWARM_ASSERT(false, "enum value without a name");
  return {};
}

}  // namespace

FrontierDistance parse_frontier_distance(std::string_view name) {
  return parse_name(kFrontierDistanceNames, name, "frontier distance");
}
CentroidSource parse_centroid_source(std::string_view name) {
  return parse_name(kCentroidSourceNames, name, "centroid source");
}
EmptyCentroid parse_empty_centroid(std::string_view name) {
  return parse_name(kEmptyCentroidNames, name, "empty-centroid rule");
}
std::string_view to_string(FrontierDistance value) { return name_of(kFrontierDistanceNames, value); }
std::string_view to_string(CentroidSource value) { return name_of(kCentroidSourceNames, value); }
std::string_view to_string(EmptyCentroid value) { return name_of(kEmptyCentroidNames, value); }

ExplorerSettings paper_wording() {
  ExplorerSettings settings;
  settings.separation = kPaperSeparation;
  settings.frontier_distance = FrontierDistance::kPath;
  settings.centroid = CentroidSource::kPositions;
  settings.empty_centroid = EmptyCentroid::kSkipCohesion;
  return settings;
}

void validate(const ExplorerSettings& s) {
  for (std::size_t d = 0; d < s.separation.size(); ++d)
    if (!(s.separation[d] >= 0.0)) fail("explorer separation[{}] must be >= 0 (got {})", d, s.separation[d]);
  const auto non_negative = [](double value, std::string_view name) {
    if (!(value >= 0.0)) fail("explorer {} must be >= 0 (got {})", name, value);
  };
  non_negative(s.diagonal_penalty, "diagonal_penalty");
  non_negative(s.previous_cell_penalty, "previous_cell_penalty");
  non_negative(s.unexplored_bonus, "unexplored_bonus");
  non_negative(s.occupied_penalty, "occupied_penalty");
  if (!(s.dwell_divisor > 0.0)) fail("explorer dwell_divisor must be > 0 (got {})", s.dwell_divisor);
  if (!(s.obstacle_range > 0.0)) fail("explorer obstacle_range must be > 0 m (got {})", s.obstacle_range);
  if (!(s.arrival_radius > 0.0)) fail("explorer arrival_radius must be > 0 m (got {})", s.arrival_radius);
  if (!(s.steering_horizon > 0.0)) fail("explorer steering_horizon must be > 0 s (got {})", s.steering_horizon);
  if (s.stuck_after.count() < 1) fail("explorer stuck_after must be >= 1 tick (got {})", s.stuck_after.count());
  if (s.very_stuck_after <= s.stuck_after + Ticks{1})
    fail("explorer very_stuck_after ({} ticks) must exceed stuck_after + 1 ({} ticks)", s.very_stuck_after.count(),
         s.stuck_after.count() + 1);
  if (s.position_expiry.count() < 0)
    fail("explorer position_expiry must be >= 0 ticks (got {})", s.position_expiry.count());
}

}  // namespace mcswarm
