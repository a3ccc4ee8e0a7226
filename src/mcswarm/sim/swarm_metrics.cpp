#include "mcswarm/sim/swarm_metrics.hpp"

#include "mcswarm/core/assert.hpp"

namespace mcswarm {

void SwarmMetrics::absorb(std::span<const CellChange> changes) {
  const MapGrid grid = truth_->grid();
  for (const CellChange& change : changes) {
    MCSWARM_ASSERT(grid.contains(change.cell), "a map change outside the arena's grid");
    const std::size_t cell = grid.linear(change.cell);
    const bool truly_free = !truth_->blocked(change.cell);
    if (change.before == CellStatus::kFree) {
      MCSWARM_ASSERT(free_marks_[cell] > 0, "a Free mark was removed that was never counted");
      if (--free_marks_[cell] == 0 && truly_free) --union_free_;
    }
    if (change.after == CellStatus::kFree) {
      if (free_marks_[cell]++ == 0 && truly_free) ++union_free_;
    }
    if (truly_free && change.before == CellStatus::kOccupied) --false_occupied_;
    if (truly_free && change.after == CellStatus::kOccupied) ++false_occupied_;
  }
}

SecondSample SwarmMetrics::sample(Tick now, const SwarmController& controller, std::span<const MacProtocol> macs) const {
  SecondSample s;
  s.time_s = now.seconds();
  std::uint64_t known = 0;
  std::uint64_t cells = 0;
  for (const MacProtocol& mac : macs) {
    if (const ExplorationMap* map = controller.map(mac.id())) {
      known += static_cast<std::uint64_t>(map->known_count());
      cells += map->grid().cell_count();
    }
  }
  s.coverage = cells == 0 ? 0.0 : static_cast<double>(known) / static_cast<double>(cells);
  s.coverage_union = static_cast<double>(union_free_) / static_cast<double>(truth_->free_cell_count());
  std::size_t in_hi = 0;
  for (const auto& mac : macs) {
    if (mac.criticality() == Criticality::kHi) ++in_hi;
    const MacCounters& counters = mac.counters();
    s.messages_sent += counters.payload_frames_sent;
    s.messages_confirmed += counters.messages_confirmed;
    s.messages_expired += counters.messages_expired;
  }
  s.hi_fraction = static_cast<double>(in_hi) / static_cast<double>(macs.size());
  s.false_occupied = false_occupied_;
  return s;
}

}  // namespace mcswarm
