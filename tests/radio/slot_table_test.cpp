// Tests of radio/slot_table: the dfrontier table, the slot of a tick, parsing the reference's
// '0'/'1' strings, and validation messages.
#include "mcswarm/radio/slot_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

TEST(SlotTable, OneSlotPerNodeGivesNodeISlotI) {
  const SlotTable table = SlotTable::one_slot_per_node(10);
  EXPECT_EQ(table.length, 10u);
  ASSERT_EQ(table.node_count(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(table.slots_of(NodeId(static_cast<std::uint16_t>(i))).count(), 1u);
    EXPECT_TRUE(table.slots_of(NodeId(static_cast<std::uint16_t>(i))).test(i));
  }
  EXPECT_NO_THROW(table.validate(10, "radio.mac.slot_table"));
}

TEST(SlotOf, FirstTickIsSlotZeroAndTheTableRepeats) {
  // slot = (t - 1) mod L: node0 sends at t = 1, 11, 21; node9 at t = 10, 20.
  EXPECT_EQ(slot_of(Tick(1), 10), 0u);
  EXPECT_EQ(slot_of(Tick(10), 10), 9u);
  EXPECT_EQ(slot_of(Tick(11), 10), 0u);
  EXPECT_EQ(slot_of(Tick(120000), 10), 9u);
  EXPECT_EQ(slot_of(Tick(5), 1), 0u);
}

TEST(SlotClock, AgreesWithSlotOfForStepsAndJumps) {
  SlotClock clock(7);
  for (std::int64_t t = 1; t <= 50; ++t) {
    EXPECT_EQ(clock.slot(Tick(t)), slot_of(Tick(t), 7)) << t;
    EXPECT_EQ(clock.slot(Tick(t)), slot_of(Tick(t), 7)) << t;  // asked twice in one tick
  }
  for (std::int64_t t : {1000, 3, 4, 120000, 119999}) EXPECT_EQ(clock.slot(Tick(t)), slot_of(Tick(t), 7)) << t;
  SlotClock single(1);
  EXPECT_EQ(single.slot(Tick(1)), 0u);
  EXPECT_EQ(single.slot(Tick(2)), 0u);
}

TEST(SlotTable, ParseIgnoresCommasAndSpaces) {
  const std::vector<std::string> rows{"1,0,0 0", "0100", "0011"};
  const SlotTable table = SlotTable::parse(rows, "radio.mac.slot_table");
  EXPECT_EQ(table.length, 4u);
  const auto slots = [&](std::size_t row) {
    std::vector<std::size_t> owned;
    for (std::size_t slot = 0; slot < table.own_slots[row].size(); ++slot) {
      if (table.own_slots[row].test(slot)) owned.push_back(slot);
    }
    return owned;
  };
  for (std::size_t row = 0; row < 3; ++row) EXPECT_EQ(table.own_slots[row].size(), 4u);
  EXPECT_EQ(slots(0), std::vector<std::size_t>{0});
  EXPECT_EQ(slots(1), std::vector<std::size_t>{1});
  EXPECT_EQ(slots(2), (std::vector<std::size_t>{2, 3}));  // several own slots are allowed
  EXPECT_NO_THROW(table.validate(3, "radio.mac.slot_table"));
}

std::string parse_error(const std::vector<std::string>& rows) {
  try {
    (void)SlotTable::parse(rows, "radio.mac.slot_table");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SlotTable, ParseErrorsNameTheRow) {
  EXPECT_THAT(parse_error({"10", "0x"}), HasSubstr("radio.mac.slot_table[1]: unexpected character 'x'"));
  EXPECT_THAT(parse_error({"100", "01"}), HasSubstr("radio.mac.slot_table[1]: has 2 slots but row 0 has 3"));
  EXPECT_THAT(parse_error({std::string(1025, '0')}), HasSubstr("more than 1024 slots"));
}

TEST(SlotTable, ValidateChecksLengthAndRowCount) {
  const auto error = [](const SlotTable& table, std::size_t nodes) {
    try {
      table.validate(nodes, "radio.mac.slot_table");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error(SlotTable{}, 1), HasSubstr("must have 1..1024 slots"));
  EXPECT_THAT(error(SlotTable::one_slot_per_node(3), 4), HasSubstr("has 3 rows but there are 4 nodes"));
  SlotTable longer_row = SlotTable::one_slot_per_node(3);
  longer_row.own_slots[2] = SlotBits(6);
  EXPECT_THAT(error(longer_row, 3), HasSubstr("radio.mac.slot_table[2] has 6 slots but the table has 3"));
}

}  // namespace
}  // namespace mcswarm
