// Choosing the next target cell: the explorer's decision, as a pure function.
//
// The robot scores the nine cells of the 3 x 3 neighbourhood centred on its current *goal* cell
// (not on the cell it stands in: after a stuck event the two differ) and picks the best (reference
// behaviour, section 4.5). Candidate k = 0..8 is (goal.cx + k / 3 - 1, goal.cy + k % 3 - 1): the x
// offset changes slowest, 4 is the goal itself, 0, 2, 6 and 8 are the diagonals (candidate_cell,
// exploration_map.hpp).
//
// The score is maximised; each term, in the reference's order of summation (the order can decide
// exact ties, so it is kept):
//   1. -diagonal_penalty for a diagonal, 0 otherwise;
//   2. -DBL_MAX and nothing else for a cell off the grid or blacklisted;
//   3. the goal cell itself: -goal_stuck / dwell_divisor (goal_stuck before this decision);
//   4. the previous cell: -previous_cell_penalty;
//   5. Unknown or Frontier: +unexplored_bonus; Free: 0; Occupied: -occupied_penalty;
//   6. separation: for each known robot, -separation[D] where D = Chebyshev distance from the
//      candidate to that robot's target, if D <= 6; the penalties add up over robots;
//   7. cohesion, when the policy is on: -coefficient * d^3, d = metres from the candidate's centre
//      to the centroid of the known robots (their targets, or their current cells as an option);
//   8. alignment: +dot(centre - position, heading unit vector), so cells ahead are preferred;
//   9. frontier attraction: -(distance in cells to the nearest frontier), DBL_MAX without frontiers.
// The first candidate with the largest score wins (ties to the lowest index), compared exactly like
// std::max_element. Two degenerate cases of the reference fall out of that and are kept:
//  * NaN centroid (cohesion on, nobody known yet): every valid score is NaN, no comparison succeeds,
//    and candidate 0 wins even if it is Occupied, blacklisted or off the grid;
//  * no frontier: every valid score is -DBL_MAX, all nine tie, and candidate 0 wins.
// The caller decides what to do with an off-grid winner (the controller stays where it is).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/app/explorer_settings.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"

namespace mcswarm {

/// Cells a robot has given up on. Never shared, never cleared, and few (a robot blacklists a cell
/// after 5 s of not reaching it), so a sorted list rather than a bit per cell of a large map.
class CellSet {
 public:
  void insert(CellIndex cell);
  [[nodiscard]] bool contains(CellIndex cell) const;
  [[nodiscard]] std::size_t size() const { return cells_.size(); }
  [[nodiscard]] bool empty() const { return cells_.empty(); }

 private:
  std::vector<CellIndex> cells_;  ///< sorted by (cx, cy)
};

/// What a robot last heard from another robot's position message.
struct KnownRobot {
  NodeId id;
  CellIndex current;
  CellIndex target;
  friend bool operator==(const KnownRobot&, const KnownRobot&) = default;
};

/// The other robots a robot has heard of, sorted by id, one entry each, never aged out (the
/// reference's nodeData). It grows by one entry the first time a robot is heard of (so its memory
/// follows what the robot has heard, not the swarm's size); updates of known robots never allocate.
class KnownRobots {
 public:
  /// Records (or overwrites) what `id` last said.
  void update(const KnownRobot& robot);
  /// Changes whenever an update changes the entries (a message that repeats what its sender last
  /// said changes nothing), so that work derived from them can be reused until then.
  [[nodiscard]] std::uint64_t version() const { return version_; }
  [[nodiscard]] std::span<const KnownRobot> entries() const { return entries_; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] bool empty() const { return entries_.empty(); }
  /// The entry for `id`, if any.
  [[nodiscard]] const KnownRobot* find(NodeId id) const;

 private:
  /// Where `id` is or would go in entries_.
  [[nodiscard]] std::size_t position_of(NodeId id) const;

  std::vector<KnownRobot> entries_;
  std::uint64_t version_ = 0;
};

/// The part of a decision that reads every known robot: the sum for their centroid and the robots
/// whose target is near enough to the goal to matter for separation. In a swarm of 1000 it is most
/// of a decision's cost, and it depends only on the known robots, the goal, whether cohesion is on
/// and the robot's grid and settings, so a robot that decides again before it has heard anything
/// new (a dwelling robot decides every tick) reuses its last one: TargetInputs::last_pass, which
/// only one robot may use (it is checked against the table's version and the goal, not against the
/// grid and settings, which are the robot's own).
struct KnownRobotsPass {
  static constexpr std::size_t kMaxNear = 256;  ///< beyond this many near robots, every robot is visited

  bool valid = false;        ///< false until a decision has made it
  std::uint64_t version = 0; ///< the KnownRobots::version() it was made from
  CellIndex goal;            ///< the goal it was made for
  bool with_sum = false;     ///< `sum` was taken (cohesion was on)
  Vec2 sum;                  ///< of the centroid's cell centres, in the order of the entries
  bool all_near_kept = true; ///< false: more than kMaxNear near robots, `near` is not used
  std::size_t near_count = 0;
  std::array<std::uint16_t, kMaxNear> near;  ///< indices into the entries; the first near_count are set
};

/// Everything a decision depends on.
struct TargetInputs {
  const ExplorationMap& map;
  CellIndex goal;            ///< centre of the neighbourhood (must be on the map's grid)
  CellIndex prev;            ///< the previous cell
  const CellSet& bad_cells;  ///< blacklisted cells
  const KnownRobots& others;
  Pose pose;                 ///< the robot's pose now
  int goal_stuck = 0;        ///< consecutive decisions to stay, before this one
  std::optional<double> cohesion;  ///< coefficient in points per m^3, or nothing when cohesion is off
  const ExplorerSettings& settings;
  /// This robot's pass from its last decision, reused if still valid and replaced otherwise; null:
  /// a pass of the decision's own (the same choice either way).
  KnownRobotsPass* last_pass = nullptr;
};

struct TargetChoice {
  std::size_t index = 0;  ///< the winning candidate, 0..8
  CellIndex cell;         ///< candidate_cell(goal, index); may be off the grid in the degenerate cases
  std::array<double, kCandidateCount> scores{};
};

TargetChoice choose_target(const TargetInputs& inputs);

}  // namespace mcswarm
