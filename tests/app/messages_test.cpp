// Tests of app/messages: byte layout vectors, round trips, and rejection of malformed payloads.
#include "mcswarm/app/messages.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

std::vector<std::uint8_t> bytes_of(const Payload& payload) { return {payload.data().begin(), payload.data().end()}; }

Payload payload_of(std::vector<std::uint8_t> bytes) {
  Payload payload;
  for (std::uint8_t b : bytes) payload.bytes[payload.size++] = b;
  return payload;
}

TEST(Messages, PositionLayout) {
  const PositionMessage message{NodeId(3), Tick(100123), {20, 40}, {21, 41}};
  // 100123 = 0x01871B, little-endian in 5 bytes 1B 87 01 00 00; cells as 16-bit little-endian.
  const std::vector<std::uint8_t> expected{1, 3, 0, 0x1B, 0x87, 0x01, 0, 0, 20, 0, 40, 0, 21, 0, 41, 0};
  EXPECT_EQ(bytes_of(encode(message)), expected);
  EXPECT_EQ(std::get<PositionMessage>(decode(encode(message), kPaperGrid)), message);
}

TEST(Messages, CoverageLayout) {
  const CoverageMessage message{{5, 60}, CellStatus::kOccupied};
  EXPECT_EQ(bytes_of(encode(message)), (std::vector<std::uint8_t>{2, 5, 0, 60, 0, 3}));
  EXPECT_EQ(std::get<CoverageMessage>(decode(encode(message), kPaperGrid)), message);
  const CoverageMessage free{{0, 0}, CellStatus::kFree};
  EXPECT_EQ(std::get<CoverageMessage>(decode(encode(free), kPaperGrid)), free);
}

TEST(Messages, LargeSenderAndExpiryRoundTrip) {
  const PositionMessage message{NodeId(65535), Tick(kNeverExpiresOnTheWire - 1), {0, 60}, {60, 0}};
  EXPECT_EQ(std::get<PositionMessage>(decode(encode(message), kPaperGrid)), message);
}

TEST(Messages, ExpiriesBeyondFortyBitsMeanNever) {
  for (const std::int64_t expiry : {kNeverExpiresOnTheWire, kNeverExpiresOnTheWire + 1, std::int64_t{1} << 50,
                                    std::numeric_limits<std::int64_t>::max()}) {
    const auto decoded = std::get<PositionMessage>(decode(encode(PositionMessage{NodeId(1), Tick(expiry), {1, 2}, {3, 4}}), kPaperGrid));
    EXPECT_EQ(decoded.expiry, Tick(std::numeric_limits<std::int64_t>::max())) << expiry;
  }
}

TEST(Messages, CellsOfLargeMapsRoundTrip) {
  // A 1000-robot arena's map (601 x 601) and the largest (2001 x 2001): every cell index fits, in
  // both messages, and is checked against the receiver's grid.
  for (const MapGrid grid : {MapGrid(300), MapGrid(MapGrid::kMaxOffset)}) {
    const int last = grid.size() - 1;
    for (const CellIndex cell : {CellIndex{0, last}, CellIndex{last, 0}, CellIndex{last, last}, CellIndex{255, 256},
                                 CellIndex{256, 255}, CellIndex{last / 2, last / 3}}) {
      const CoverageMessage coverage{cell, CellStatus::kFree};
      EXPECT_EQ(std::get<CoverageMessage>(decode(encode(coverage), grid)), coverage);
      const PositionMessage position{NodeId(1023), Tick(120000), cell, {last - cell.cx, last - cell.cy}};
      EXPECT_EQ(std::get<PositionMessage>(decode(encode(position), grid)), position);
      if (cell.cx > 60 || cell.cy > 60) {
        EXPECT_EQ(std::get<DecodeError>(decode(encode(coverage), kPaperGrid)), DecodeError::kCellOffGrid);
        EXPECT_EQ(std::get<DecodeError>(decode(encode(position), kPaperGrid)), DecodeError::kCellOffGrid);
      }
    }
  }
}

DecodeError error_of(std::vector<std::uint8_t> bytes) {
  return std::get<DecodeError>(decode(payload_of(bytes), kPaperGrid));
}

TEST(Messages, MalformedPayloadsAreErrors) {
  EXPECT_EQ(error_of({}), DecodeError::kEmpty);
  EXPECT_EQ(error_of({0, 1, 2, 3}), DecodeError::kUnknownKind);
  EXPECT_EQ(error_of({3, 1, 2, 3}), DecodeError::kUnknownKind);
  EXPECT_EQ(error_of({255}), DecodeError::kUnknownKind);
  EXPECT_EQ(error_of({2, 5, 0, 5, 0}), DecodeError::kWrongSize);
  EXPECT_EQ(error_of({2, 5, 0, 5, 0, 2, 0}), DecodeError::kWrongSize);
  EXPECT_EQ(error_of({1, 3, 0, 0, 0, 0, 0, 0, 20, 0, 40, 0, 21, 0, 41}), DecodeError::kWrongSize);
  EXPECT_EQ(error_of({2, 61, 0, 5, 0, 2}), DecodeError::kCellOffGrid);
  EXPECT_EQ(error_of({2, 5, 1, 5, 0, 2}), DecodeError::kCellOffGrid);  // cx = 261
  EXPECT_EQ(error_of({1, 3, 0, 0, 0, 0, 0, 0, 20, 0, 40, 0, 21, 0, 61, 0}), DecodeError::kCellOffGrid);
  EXPECT_EQ(error_of({2, 5, 0, 5, 0, 0}), DecodeError::kInvalidStatus);  // Unknown
  EXPECT_EQ(error_of({2, 5, 0, 5, 0, 1}), DecodeError::kInvalidStatus);  // Frontier
  EXPECT_EQ(error_of({2, 5, 0, 5, 0, 4}), DecodeError::kInvalidStatus);
  EXPECT_FALSE(to_string(DecodeError::kUnknownKind).empty());
}

TEST(MessagesLaws, AnyPayloadDecodesToAnErrorOrToAMessageThatEncodesBackToIt) {
  RandomStream rng(11, StreamKind::kController, 95);
  int messages = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    // Bias towards plausible payloads so that valid messages come up too: a kind first, often the
    // size of that kind, then mostly zeros and small numbers (cell indices are 16-bit, their high
    // bytes zero on the paper's grid).
    Payload payload;
    const auto kind = static_cast<std::uint8_t>(1 + rng.below(2));
    payload.size = static_cast<std::uint8_t>(rng.bernoulli(0.5) ? (kind == 1 ? 16 : 6) : rng.below(Payload::kCapacity + 1));
    for (std::size_t i = 0; i < payload.size; ++i) {
      std::uint8_t byte = kind;
      if (i > 0 && rng.bernoulli(0.9)) {
        byte = static_cast<std::uint8_t>(rng.bernoulli(0.5) ? 0 : rng.below(61));
      } else if (i > 0) {
        byte = static_cast<std::uint8_t>(rng.below(256));
      }
      payload.bytes[i] = byte;
    }
    const DecodedMessage decoded = decode(payload, kPaperGrid);
    if (const auto* p = std::get_if<PositionMessage>(&decoded)) {
      ++messages;
      ASSERT_EQ(encode(*p), payload);
    } else if (const auto* c = std::get_if<CoverageMessage>(&decoded)) {
      ++messages;
      ASSERT_EQ(encode(*c), payload);
    }
  }
  EXPECT_GT(messages, 100);
}

}  // namespace
}  // namespace mcswarm
