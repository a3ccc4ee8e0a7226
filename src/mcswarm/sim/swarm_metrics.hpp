// The run-wide metrics of the swarm, kept incrementally and sampled once per simulated second.
//
// Coverage as the reference defines it is the mean over robots of the known fraction of each
// robot's own map (ExplorationMap keeps its known count). The union coverage and the false
// Occupied count need to know, per cell, how many robots have it Free or falsely Occupied; those
// counts are updated from the maps' change logs after every control step, so sampling is O(robots)
// and no map is ever scanned whole.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mcswarm/app/controller.hpp"
#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/sim/metrics.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/sim/ground_truth.hpp"

namespace mcswarm {

class SwarmMetrics {
 public:
  explicit SwarmMetrics(const GroundTruth& truth) : truth_(&truth), free_marks_(truth.grid().cell_count(), 0) {}

  /// Takes in one robot's map changes since its log was last cleared (cells on the truth's grid).
  void absorb(std::span<const CellChange> changes);

  /// The sample at tick `now` (to be called before the control steps of that tick). Coverage is
  /// the known fraction over the cells of the robots whose controller keeps a map (the mean of the
  /// maps' known fractions, as they all have the arena's grid; 0 if none keeps a map).
  [[nodiscard]] SecondSample sample(Tick now, const SwarmController& controller, std::span<const MacProtocol> macs) const;

  /// Truly free cells that at least one robot has marked Free.
  [[nodiscard]] std::size_t union_free_cells() const { return union_free_; }
  /// Occupied marks, summed over the robots' maps, on cells that contain no wall or obstacle.
  [[nodiscard]] std::uint64_t false_occupied() const { return false_occupied_; }

 private:
  const GroundTruth* truth_;
  std::vector<std::uint16_t> free_marks_;  // robots whose map says Free, per cell (at grid().linear)
  std::size_t union_free_ = 0;
  std::uint64_t false_occupied_ = 0;
};

}  // namespace mcswarm
