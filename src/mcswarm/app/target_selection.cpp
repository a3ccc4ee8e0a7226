#include "mcswarm/app/target_selection.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

constexpr bool is_diagonal(std::size_t k) { return k % 2 == 0 && k != kGoalCandidate; }

}  // namespace

void KnownRobots::update(const KnownRobot& robot) {
  auto* const begin = entries_.begin();
  auto* const end = begin + count_;
  auto* const at = std::lower_bound(begin, end, robot.id, [](const KnownRobot& r, NodeId id) { return r.id < id; });
  if (at != end && at->id == robot.id) {
    *at = robot;
    return;
  }
  if (count_ == kCapacity) fail("an explorer can keep track of at most {} other robots", kCapacity);
  std::move_backward(at, end, end + 1);
  *at = robot;
  ++count_;
}

const KnownRobot* KnownRobots::find(NodeId id) const {
  for (const auto& robot : entries())
    if (robot.id == id) return &robot;
  return nullptr;
}

TargetChoice choose_target(const TargetInputs& in) {
  const ExplorerSettings& s = in.settings;
  MCSWARM_ASSERT(in.goal.valid(), "the neighbourhood centre must be on the grid");
  const std::span<const KnownRobot> others = in.others.entries();

  // The centroid of the other robots. With nobody known it is 0/0 = NaN, which the reference lets
  // poison every score (see the header); the paper-like option leaves the term out instead.
  const bool cohesion_on =
      in.cohesion.has_value() && !(others.empty() && s.empty_centroid == EmptyCentroid::kSkipCohesion);
  Vec2 centroid;
  if (cohesion_on) {
    Vec2 sum;
    for (const auto& robot : others)
      sum += cell_centre(s.centroid == CentroidSource::kTargets ? robot.target : robot.current);
    const auto count = static_cast<double>(others.size());
    centroid = {sum.x / count, sum.y / count};
  }
  const Vec2 heading = unit_vector(in.pose.yaw);

  // Only robots whose target is within reach of the separation table from some candidate matter;
  // the candidates are at most one cell from the goal. Skipping the rest keeps the summation order.
  std::array<std::uint8_t, KnownRobots::kCapacity> near;  // indices into `others`; the first near_count are set
  std::size_t near_count = 0;
  for (std::size_t r = 0; r < others.size(); ++r)
    if (chebyshev_distance(in.goal, others[r].target) <= static_cast<int>(s.separation.size()))
      near[near_count++] = static_cast<std::uint8_t>(r);

  std::array<double, kCandidateCount> chebyshev_frontier{};
  if (s.frontier_distance == FrontierDistance::kChebyshev) chebyshev_frontier = in.map.frontier_distances_around(in.goal);

  TargetChoice choice;
  for (std::size_t k = 0; k < kCandidateCount; ++k) {
    const CellIndex cell = candidate_cell(in.goal, k);
    if (!cell.valid() || in.bad_cells[cell.linear()]) {
      choice.scores[k] = -DBL_MAX;
      continue;
    }
    double score = is_diagonal(k) ? -s.diagonal_penalty : 0.0;
    if (k == kGoalCandidate) score -= in.goal_stuck / s.dwell_divisor;
    if (cell == in.prev) score -= s.previous_cell_penalty;
    switch (in.map.status(cell)) {
      case CellStatus::kUnknown:
      case CellStatus::kFrontier: score += s.unexplored_bonus; break;
      case CellStatus::kFree: break;
      case CellStatus::kOccupied: score -= s.occupied_penalty; break;
    }
    for (std::size_t r = 0; r < near_count; ++r) {
      const auto d = static_cast<std::size_t>(chebyshev_distance(cell, others[near[r]].target));
      if (d < s.separation.size()) score -= s.separation[d];
    }
    const Vec2 centre = cell_centre(cell);
    if (cohesion_on) {
      const double d = euclidean_distance(centre, centroid);
      score -= *in.cohesion * d * d * d;
    }
    score += dot(centre - in.pose.position, heading);
    score -= s.frontier_distance == FrontierDistance::kChebyshev ? chebyshev_frontier[k]
                                                                  : in.map.frontier_path_distance(cell);
    choice.scores[k] = score;
  }

  // std::max_element's rule: move on only when strictly greater. A NaN never is, and nothing is
  // greater than a NaN, which is what makes candidate 0 win in the NaN-centroid case.
  for (std::size_t k = 1; k < kCandidateCount; ++k)
    if (choice.scores[choice.index] < choice.scores[k]) choice.index = k;
  choice.cell = candidate_cell(in.goal, choice.index);
  return choice;
}

}  // namespace mcswarm
