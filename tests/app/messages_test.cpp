// Tests of app/messages: byte layout vectors, round trips, and rejection of malformed payloads.
#include "mcswarm/app/messages.hpp"

#include <gtest/gtest.h>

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
  // 100123 = 0x01871B, little-endian 1B 87 01 00 00 00 00 00.
  const std::vector<std::uint8_t> expected{1, 3, 0, 0x1B, 0x87, 0x01, 0, 0, 0, 0, 0, 20, 40, 21, 41};
  EXPECT_EQ(bytes_of(encode(message)), expected);
  EXPECT_EQ(std::get<PositionMessage>(decode(encode(message))), message);
}

TEST(Messages, CoverageLayout) {
  const CoverageMessage message{{5, 60}, CellStatus::kOccupied};
  EXPECT_EQ(bytes_of(encode(message)), (std::vector<std::uint8_t>{2, 5, 60, 3}));
  EXPECT_EQ(std::get<CoverageMessage>(decode(encode(message))), message);
  const CoverageMessage free{{0, 0}, CellStatus::kFree};
  EXPECT_EQ(std::get<CoverageMessage>(decode(encode(free))), free);
}

TEST(Messages, LargeSenderAndExpiryRoundTrip) {
  const PositionMessage message{NodeId(65535), Tick(std::int64_t{1} << 40), {0, 60}, {60, 0}};
  EXPECT_EQ(std::get<PositionMessage>(decode(encode(message))), message);
}

DecodeError error_of(std::vector<std::uint8_t> bytes) { return std::get<DecodeError>(decode(payload_of(bytes))); }

TEST(Messages, MalformedPayloadsAreErrors) {
  EXPECT_EQ(error_of({}), DecodeError::kEmpty);
  EXPECT_EQ(error_of({0, 1, 2, 3}), DecodeError::kUnknownKind);
  EXPECT_EQ(error_of({3, 1, 2, 3}), DecodeError::kUnknownKind);
  EXPECT_EQ(error_of({255}), DecodeError::kUnknownKind);
  EXPECT_EQ(error_of({2, 5, 5}), DecodeError::kWrongSize);
  EXPECT_EQ(error_of({2, 5, 5, 2, 0}), DecodeError::kWrongSize);
  EXPECT_EQ(error_of({1, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 20, 40, 21}), DecodeError::kWrongSize);
  EXPECT_EQ(error_of({2, 61, 5, 2}), DecodeError::kCellOffGrid);
  EXPECT_EQ(error_of({1, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 20, 40, 21, 61}), DecodeError::kCellOffGrid);
  EXPECT_EQ(error_of({2, 5, 5, 0}), DecodeError::kInvalidStatus);  // Unknown
  EXPECT_EQ(error_of({2, 5, 5, 1}), DecodeError::kInvalidStatus);  // Frontier
  EXPECT_EQ(error_of({2, 5, 5, 4}), DecodeError::kInvalidStatus);
  EXPECT_FALSE(to_string(DecodeError::kUnknownKind).empty());
}

TEST(MessagesLaws, AnyPayloadDecodesToAnErrorOrToAMessageThatEncodesBackToIt) {
  RandomStream rng(11, StreamKind::kController, 95);
  int messages = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Payload payload;
    payload.size = static_cast<std::uint8_t>(rng.below(Payload::kCapacity + 1));
    for (std::size_t i = 0; i < payload.size; ++i) {
      // Bias towards plausible bytes so that valid messages come up too.
      payload.bytes[i] = static_cast<std::uint8_t>(i == 0 ? 1 + rng.below(2) : rng.below(rng.bernoulli(0.9) ? 61 : 256));
    }
    const DecodedMessage decoded = decode(payload);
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
