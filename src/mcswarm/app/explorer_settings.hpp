// The explorer's weights, thresholds and behaviour variants.
//
// The defaults reproduce the reference code (reference behaviour, sections 4.4-4.7), which produced
// the paper's figures. Where the paper's wording describes something else (section 8.1), the
// paper's version is a switch here, off by default; `paper_wording()` turns all of them on:
//
//   8.1 #1  separation weights 40000/20000/10000 (code) vs 400000/200000/100000 (paper)
//   8.1 #2  frontier distance: Chebyshev to the nearest frontier (code) vs shortest path over cells
//           that are not Occupied (paper: "closest reachable unexplored cell")
//   8.1 #5  cohesion centroid: other robots' announced targets (code) vs their current cells
//           (paper: "centroid of all robots using the most recent position information"); and with
//           no other robot known, a NaN centroid that makes candidate 0 win (code) vs no cohesion term
//   8.1 #6  the position TTL (HI only vs always) is a radio setting, not an explorer one.
//
// Scores follow the reference: the controller maximises a score, so a penalty is subtracted and a
// bonus added. All weights are in score points; the ordinary terms are O(1..1000) points.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "mcswarm/core/tick.hpp"

namespace mcswarm {

/// Penalty per other robot whose announced target is 0, 1, ..., 6 cells (Chebyshev) from a
/// candidate; farther robots cost nothing.
using SeparationPenalties = std::array<double, 7>;
inline constexpr SeparationPenalties kReferenceSeparation{40000.0, 20000.0, 10000.0, 4.0, 1.0, 0.25, 0.1};
inline constexpr SeparationPenalties kPaperSeparation{400000.0, 200000.0, 100000.0, 4.0, 1.0, 0.25, 0.1};

/// How the frontier-attraction term measures "distance to the nearest unexplored cell".
enum class FrontierDistance {
  kChebyshev,  ///< reference: Chebyshev distance to the nearest Frontier cell, obstacles ignored
  kPath,       ///< paper: fewest 8-neighbour steps through cells that are not Occupied
};

/// Which cell of each known robot the cohesion centroid uses.
enum class CentroidSource {
  kTargets,    ///< reference: the target cell of the robot's last position message
  kPositions,  ///< paper: the current cell of the robot's last position message
};

/// What the cohesion term does while no other robot is known (the centroid is 0/0).
enum class EmptyCentroid {
  kNanPicksFirst,  ///< reference: every valid score is NaN, so candidate 0 (the (-1, -1) diagonal) wins
  kSkipCohesion,   ///< paper-like: the cohesion term is left out until someone is known
};

/// One name of an enum value, for configs and `mcswarm list`.
template <class Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

inline constexpr std::array<EnumName<FrontierDistance>, 2> kFrontierDistanceNames{{
    {FrontierDistance::kChebyshev, "chebyshev"},
    {FrontierDistance::kPath, "path"},
}};
inline constexpr std::array<EnumName<CentroidSource>, 2> kCentroidSourceNames{{
    {CentroidSource::kTargets, "targets"},
    {CentroidSource::kPositions, "positions"},
}};
inline constexpr std::array<EnumName<EmptyCentroid>, 2> kEmptyCentroidNames{{
    {EmptyCentroid::kNanPicksFirst, "nan"},
    {EmptyCentroid::kSkipCohesion, "skip"},
}};

FrontierDistance parse_frontier_distance(std::string_view name);
CentroidSource parse_centroid_source(std::string_view name);
EmptyCentroid parse_empty_centroid(std::string_view name);
std::string_view to_string(FrontierDistance value);
std::string_view to_string(CentroidSource value);
std::string_view to_string(EmptyCentroid value);

struct ExplorerSettings {
  // --- target score (section 4.5), in score points
  SeparationPenalties separation = kReferenceSeparation;  ///< per other robot, by Chebyshev distance 0..6
  double diagonal_penalty = 1.0;      ///< for each of the four diagonal candidates
  double previous_cell_penalty = 1.0; ///< for the cell the robot came from
  double unexplored_bonus = 10.0;     ///< for an Unknown or Frontier candidate
  double occupied_penalty = 1000.0;   ///< for an Occupied candidate
  /// Staying in the goal cell costs goal_stuck / this (goal_stuck = consecutive stay decisions),
  /// i.e. 0.1 per stay. A divisor rather than a factor because the reference divides, and the two
  /// round differently, which can decide exact ties.
  double dwell_divisor = 10.0;
  FrontierDistance frontier_distance = FrontierDistance::kChebyshev;
  CentroidSource centroid = CentroidSource::kTargets;
  EmptyCentroid empty_centroid = EmptyCentroid::kNanPicksFirst;

  // --- sensing and the stuck logic (section 4.4)
  double obstacle_range = 0.09;  ///< m; a rangefinder reading below this marks its hit cell Occupied
  double arrival_radius = 0.01;  ///< m; the goal is reached within this distance of its centre
  Ticks stuck_after{250};        ///< without an arrival: mark the goal Occupied and back off
  Ticks very_stuck_after{500};   ///< without an arrival: blacklist the goal and re-plan

  // --- steering (section 4.6)
  double steering_horizon = 0.01;  ///< s; the turn term would remove the heading error in this time

  // --- messages (section 4.7)
  Ticks position_expiry{100000};  ///< a position message is stale this long after it was queued
};

/// Every section 8.1 switch set to the paper's wording, everything else as the reference.
ExplorerSettings paper_wording();

/// Checks values that would make the controller meaningless; fails naming the setting.
void validate(const ExplorerSettings& settings);

}  // namespace mcswarm
