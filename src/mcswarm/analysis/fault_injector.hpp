// The worst case of a fault model (fault_model.hpp), as a rule that decides every reception.
//
// From a node's critical instant on, the injector fails the transmissions of that node (the
// victim) in own slots 1..A of every block of c consecutive own slots (A = floor(F / (N - K)),
// c = own slots per window), which reaches the bound's f(n) for every n at once. A transmission
// is failed by dropping the victim's frame at the same N - K peers every time (the highest ids
// other than the victim's), so its acks can never complete; every other reception succeeds.
// Only the victim's frames in its own slots are touched, so any window of W slots holds at most
// A (N - K) <= F failed receptions: the pattern is admissible under the fault model.
//
// It is a plain value with one question, delivered(t, sender, receiver), so it can stand in for
// a link model (PDR 0 or 1 per tick and pair) once the medium asks link models per tick; until
// then fault_scenario.hpp drives the MAC with it directly.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mcswarm/analysis/fault_model.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"

namespace mcswarm::analysis {

class WorstCaseFaultInjector {
 public:
  struct Settings {
    std::size_t nodes = 10;         ///< N
    std::size_t table_length = 10;  ///< L
    NodeId victim{};                ///< the node whose busy period is attacked
    Tick first_own_slot{1};         ///< s_1: the victim's first own slot after its critical instant
    FaultModel model{};             ///< at most F failed receptions in any W slots
    std::uint32_t target_acks = 9;  ///< K of the victim's messages (the largest, if they differ)
  };

  /// Throws Error if the settings do not fit together (window, acks, node ids).
  explicit WorstCaseFaultInjector(const Settings& settings);

  /// Whether the frame `sender` sends in tick `t` reaches `receiver`.
  [[nodiscard]] bool delivered(Tick t, NodeId sender, NodeId receiver) const;

  /// Transmissions failed in each block of c own slots (A), and c.
  [[nodiscard]] std::int64_t failures_per_block() const { return per_block_; }
  [[nodiscard]] std::int64_t block_slots() const { return block_; }

 private:
  Settings settings_;
  std::int64_t block_ = 1;
  std::int64_t per_block_ = 0;
  std::size_t first_blocked_ = 0;  // receivers with ids >= this (other than the victim) are blocked
};

}  // namespace mcswarm::analysis
