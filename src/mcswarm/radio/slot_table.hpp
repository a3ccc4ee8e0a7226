// The TDMA slot table: which node may send in which slot of a repeating frame of L slots.
//
// Time on the radio is cut into 10 ms slots, one per tick; the table repeats every L ticks, and the
// slot used in tick t is (t - 1) mod L (the clock starts at t = 1, section 1.1 of the reference
// behaviour). Each node holds the set of slots it owns. The paper's (and dfrontier's) table gives
// N nodes a table of length N in which node i owns slot i alone, so node i sends in ticks
// t = i + 1, i + 1 + N, ...; `one_slot_per_node` builds it.
//
// Any table is allowed (section 2.4): a node may own several slots, a slot may have several owners
// (their frames then collide at every receiver) or none. Slot sets are BitFields (bit_field.hpp) of
// the table's length, up to `kMaxSlots` = 1024 slots; that keeps frames, which carry one delayed-ack
// bit per slot, plain values at any swarm size up to 1024.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/bit_field.hpp"

namespace mcswarm {

inline constexpr std::size_t kMaxSlots = BitField::kCapacity;

/// One bit per slot of a table (bit j = slot j), sized to the table's length. Used for own slots
/// and for delayed-ack bits.
using SlotBits = BitField;

/// The slot of a table of `length` slots that tick `t` (t >= 1) falls in: (t - 1) mod length.
inline std::size_t slot_of(Tick t, std::size_t length) {
  MCSWARM_ASSERT(t.count() >= 1, "the first tick is t = 1");
  return static_cast<std::size_t>((t.count() - 1) % static_cast<std::int64_t>(length));
}

/// `slot_of` for a clock that mostly advances one tick at a time: it remembers the last tick and
/// slot, so the next tick's slot costs an increment rather than a division. (The MAC asks for the
/// slot in act and receive, for every node, in every tick.)
class SlotClock {
 public:
  explicit SlotClock(std::size_t length) : length_(length), slot_(length - 1) {
    MCSWARM_ASSERT(length >= 1, "a slot table has at least one slot");
  }

  [[nodiscard]] std::size_t slot(Tick t) {
    MCSWARM_ASSERT(t.count() >= 1, "the first tick is t = 1");
    if (t != tick_) {
      slot_ = t == tick_ + Ticks(1) ? (slot_ + 1 == length_ ? 0 : slot_ + 1) : slot_of(t, length_);
      tick_ = t;
    }
    return slot_;
  }
  [[nodiscard]] std::size_t length() const { return length_; }

 private:
  std::size_t length_;
  Tick tick_{0};      // before the first tick, whose slot (t - 1 = 0) is 0 = (length - 1) + 1 mod length
  std::size_t slot_;
};

struct SlotTable {
  std::size_t length = 0;           ///< slots per table round, 1..kMaxSlots (0 only in an unset table)
  std::vector<SlotBits> own_slots;  ///< per node (index = NodeId), the slots it may send in; each of size `length`

  /// The dfrontier table: `nodes` slots, node i owns slot i alone.
  static SlotTable one_slot_per_node(std::size_t nodes);

  /// A table from the reference's per-node strings of '0'/'1' (one per node, commas and spaces
  /// ignored, e.g. "1000000000"). Every row must have the same length. Errors name `key_path`
  /// with the row index, e.g. "radio.mac.slot_table[3]: unexpected character 'x'".
  static SlotTable parse(std::span<const std::string> rows, std::string_view key_path);

  [[nodiscard]] bool empty() const { return own_slots.empty(); }
  [[nodiscard]] std::size_t node_count() const { return own_slots.size(); }
  [[nodiscard]] const SlotBits& slots_of(NodeId node) const { return own_slots[node.index()]; }

  /// Throws Error naming `key_path` unless the table has 1..kMaxSlots slots, one row per node
  /// (`node_count` rows) and every row as long as the table. A node without slots is allowed
  /// (it never sends), as in the reference.
  void validate(std::size_t node_count, std::string_view key_path) const;
};

}  // namespace mcswarm
