#include "mcswarm/radio/slot_table.hpp"

#include "mcswarm/core/error.hpp"

namespace mcswarm {

SlotTable SlotTable::one_slot_per_node(std::size_t nodes) {
  MCSWARM_ASSERT(nodes >= 1 && nodes <= kMaxSlots, "one_slot_per_node needs 1..kMaxSlots nodes");
  SlotTable table;
  table.length = nodes;
  table.own_slots.assign(nodes, SlotBits(nodes));
  for (std::size_t i = 0; i < nodes; ++i) table.own_slots[i].set(i);
  return table;
}

SlotTable SlotTable::parse(std::span<const std::string> rows, std::string_view key_path) {
  // Each row's '0'/'1' characters first (the length is known only at the end of row 0), then bits.
  std::vector<std::string> digits(rows.size());
  for (std::size_t row = 0; row < rows.size(); ++row) {
    for (const char c : rows[row]) {
      if (c == ',' || c == ' ') continue;  // the reference ignores these separators
      if (c != '0' && c != '1') fail("{}[{}]: unexpected character '{}' (use '0' and '1')", key_path, row, c);
      if (digits[row].size() == kMaxSlots) fail("{}[{}]: more than {} slots", key_path, row, kMaxSlots);
      digits[row].push_back(c);
    }
    if (digits[row].size() != digits[0].size()) {
      fail("{}[{}]: has {} slots but row 0 has {}", key_path, row, digits[row].size(), digits[0].size());
    }
  }
  SlotTable table;
  table.length = rows.empty() ? 0 : digits[0].size();
  table.own_slots.reserve(rows.size());
  for (const std::string& row : digits) {
    SlotBits bits(table.length);
    for (std::size_t slot = 0; slot < row.size(); ++slot) {
      if (row[slot] == '1') bits.set(slot);
    }
    table.own_slots.push_back(bits);
  }
  return table;
}

void SlotTable::validate(std::size_t node_count, std::string_view key_path) const {
  if (length < 1 || length > kMaxSlots) fail("{} must have 1..{} slots, not {}", key_path, kMaxSlots, length);
  if (own_slots.size() != node_count) {
    fail("{} has {} rows but there are {} nodes (one row per node)", key_path, own_slots.size(), node_count);
  }
  for (std::size_t row = 0; row < own_slots.size(); ++row) {
    if (own_slots[row].size() != length) {
      fail("{}[{}] has {} slots but the table has {}", key_path, row, own_slots[row].size(), length);
    }
  }
}

}  // namespace mcswarm
