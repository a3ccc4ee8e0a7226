#include "mcswarm/app/target_selection.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {
namespace {

constexpr bool is_diagonal(std::size_t k) { return k % 2 == 0 && k != kGoalCandidate; }

// One pass over the other robots (in a large swarm they are many, and a decision's cost is this
// pass): the sum for their centroid, if cohesion is on, and the robots near enough to matter for
// separation. Only robots whose target is within reach of the separation table from some candidate
// matter; the candidates are at most one cell from the goal. Skipping the rest keeps the summation
// order. Their indices are kept for up to kMaxNear of them; should more be near (hundreds of robots
// heading for the same 15 x 15 cells), every robot is visited instead, which adds the same terms in
// the same order (the others are too far to add any).
void pass_over_known_robots(const TargetInputs& in, bool with_sum, KnownRobotsPass& pass) {
  const MapGrid grid = in.map.grid();
  const std::span<const KnownRobot> others = in.others.entries();
  const bool centroid_of_targets = in.settings.centroid == CentroidSource::kTargets;
  const int separation_reach = static_cast<int>(in.settings.separation.size());
  pass.valid = true;
  pass.version = in.others.version();
  pass.goal = in.goal;
  pass.with_sum = with_sum;
  pass.all_near_kept = true;
  pass.near_count = 0;
  Vec2 sum;
  for (std::size_t r = 0; r < others.size(); ++r) {
    const KnownRobot& robot = others[r];
    if (with_sum) sum += grid.cell_centre(centroid_of_targets ? robot.target : robot.current);
    if (!pass.all_near_kept || chebyshev_distance(in.goal, robot.target) > separation_reach) continue;
    if (pass.near_count == KnownRobotsPass::kMaxNear) {
      pass.all_near_kept = false;
      continue;
    }
    pass.near[pass.near_count++] = static_cast<std::uint16_t>(r);
  }
  pass.sum = sum;
}

}  // namespace

namespace {
constexpr bool cell_order(CellIndex a, CellIndex b) { return a.cx != b.cx ? a.cx < b.cx : a.cy < b.cy; }
}  // namespace

void CellSet::insert(CellIndex cell) {
  const auto at = std::lower_bound(cells_.begin(), cells_.end(), cell, cell_order);
  if (at == cells_.end() || *at != cell) cells_.insert(at, cell);
}

bool CellSet::contains(CellIndex cell) const {
  if (cells_.empty()) return false;  // the usual case: nothing given up on
  return std::binary_search(cells_.begin(), cells_.end(), cell, cell_order);
}

std::size_t KnownRobots::position_of(NodeId id) const {
  // The ids are distinct and sorted, so `id` is at index id or below: a robot that has heard of
  // every robot below `id` (as in a long run, which in a large swarm saves a search over hundreds
  // of entries) has it exactly there; otherwise a plain binary search below that bound
  // (std::lower_bound's iterator arithmetic cost more than the search here).
  const std::size_t bound = std::min(entries_.size(), static_cast<std::size_t>(id.value()) + 1);
  if (bound > 0 && entries_[bound - 1].id == id) return bound - 1;
  std::size_t lo = 0;
  std::size_t hi = bound;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (entries_[mid].id < id) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

void KnownRobots::update(const KnownRobot& robot) {
  const std::size_t at = position_of(robot.id);
  if (at < entries_.size() && entries_[at].id == robot.id) {
    if (entries_[at] == robot) return;
    entries_[at] = robot;
  } else {
    entries_.insert(entries_.begin() + static_cast<std::ptrdiff_t>(at), robot);
  }
  ++version_;
}

const KnownRobot* KnownRobots::find(NodeId id) const {
  const std::size_t at = position_of(id);
  return at < entries_.size() && entries_[at].id == id ? &entries_[at] : nullptr;
}

TargetChoice choose_target(const TargetInputs& in) {
  const ExplorerSettings& s = in.settings;
  const MapGrid grid = in.map.grid();
  MCSWARM_ASSERT(grid.contains(in.goal), "the neighbourhood centre must be on the grid");
  const std::span<const KnownRobot> others = in.others.entries();

  // The centroid: with nobody known it is 0/0 = NaN, which the reference lets poison every score
  // (see the header); the paper-like option leaves the term out instead.
  const bool cohesion_on =
      in.cohesion.has_value() && !(others.empty() && s.empty_centroid == EmptyCentroid::kSkipCohesion);
  KnownRobotsPass own_pass;
  KnownRobotsPass& pass = in.last_pass != nullptr ? *in.last_pass : own_pass;
  if (!pass.valid || pass.version != in.others.version() || pass.goal != in.goal || (cohesion_on && !pass.with_sum))
    pass_over_known_robots(in, cohesion_on, pass);
  Vec2 centroid;
  if (cohesion_on) {
    const auto count = static_cast<double>(others.size());
    centroid = {pass.sum.x / count, pass.sum.y / count};
  }
  const Vec2 heading = unit_vector(in.pose.yaw);

  std::array<double, kCandidateCount> chebyshev_frontier{};
  if (s.frontier_distance == FrontierDistance::kChebyshev) chebyshev_frontier = in.map.frontier_distances_around(in.goal);

  TargetChoice choice;
  for (std::size_t k = 0; k < kCandidateCount; ++k) {
    const CellIndex cell = candidate_cell(in.goal, k);
    if (!grid.contains(cell) || in.bad_cells.contains(cell)) {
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
    const auto separate_from = [&](const KnownRobot& other) {
      const auto d = static_cast<std::size_t>(chebyshev_distance(cell, other.target));
      if (d < s.separation.size()) score -= s.separation[d];
    };
    if (pass.all_near_kept) {
      for (std::size_t r = 0; r < pass.near_count; ++r) separate_from(others[pass.near[r]]);
    } else {
      for (const KnownRobot& other : others) separate_from(other);
    }
    const Vec2 centre = grid.cell_centre(cell);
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
