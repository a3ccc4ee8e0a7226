// Tests of radio/slot_medium: independent keyed draws, collisions, half duplex, clear-channel
// assessment, and the delivery rate in distribution.
#include "mcswarm/radio/slot_medium.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

constexpr std::uint64_t kSeed = 11;

Frame frame_from(std::uint16_t sender, bool cca = false) {
  Payload payload;
  payload.size = 1;
  payload.bytes[0] = static_cast<std::uint8_t>(sender);
  return Frame{.sender = NodeId(sender), .payload = payload, .clear_channel_assessment = cca};
}

std::vector<Vec2> line(std::size_t n, double spacing) {
  std::vector<Vec2> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = {spacing * static_cast<double>(i), 0.0};
  return p;
}

TEST(SlotMedium, PerfectLinkReachesEveryoneButTheSender) {
  SlotMedium medium(PerfectLink{}, kSeed, 4);
  std::array<std::optional<Frame>, 4> out{};
  out[2] = frame_from(2);
  std::array<Reception, 4> in{};
  medium.deliver(Tick(1), out, line(4, 100.0), in);
  for (std::size_t r = 0; r < 4; ++r) {
    if (r == 2) {
      EXPECT_FALSE(in[r].frame.has_value());
      EXPECT_TRUE(in[r].transmitted);
    } else {
      ASSERT_TRUE(in[r].frame.has_value()) << r;
      EXPECT_EQ(*in[r].frame, *out[2]);
      EXPECT_FALSE(in[r].transmitted);
    }
  }
  EXPECT_EQ(medium.collisions(), 0u);
}

TEST(SlotMedium, SilentTickClearsEveryReception) {
  SlotMedium medium(PerfectLink{}, kSeed, 3);
  std::array<std::optional<Frame>, 3> out{};
  std::array<Reception, 3> in{};
  in[1].frame = frame_from(0);  // left over from an earlier tick
  in[1].transmitted = true;
  medium.deliver(Tick(5), out, line(3, 0.1), in);
  for (const Reception& r : in) {
    EXPECT_FALSE(r.frame.has_value());
    EXPECT_FALSE(r.transmitted);
  }
}

TEST(SlotMedium, EachReceiverIsDrawnAgainstItsKeyedUniform) {
  // Node 0 sends; node r hears it iff counter_uniform(stream_key(seed, kLinkDelivery, t, 0, r)) <
  // PDR(d_r). With k = 1 and 0.5 m spacing, d_r = 0.5 r, e.g. d_3 = 1.5 m: PDR 0.95 / 2 = 0.475.
  const PaperLinkModel link = PaperLinkModel::with_k(1.0);
  constexpr std::size_t kNodes = 8;
  SlotMedium medium(link, kSeed, kNodes);
  const std::vector<Vec2> positions = line(kNodes, 0.5);
  std::array<std::optional<Frame>, kNodes> out{};
  out[0] = frame_from(0);
  std::array<Reception, kNodes> in{};
  for (std::int64_t t = 1; t <= 500; ++t) {
    medium.deliver(Tick(t), out, positions, in);
    for (std::size_t r = 1; r < kNodes; ++r) {
      const double u = counter_uniform(stream_key(kSeed, StreamKind::kLinkDelivery, static_cast<std::uint64_t>(t), 0, r));
      EXPECT_EQ(in[r].frame.has_value(), u < link.delivery_probability(0.5 * static_cast<double>(r))) << t << " " << r;
    }
  }
}

TEST(SlotMedium, ADeliveryDoesNotDependOnWhereTheOtherNodesAre) {
  // Receiver 1's draws are keyed by (t, 0, 1) only, so moving nodes 2..4 changes nothing for it.
  const LinkModel link(PaperLinkModel::with_k(0.5));
  SlotMedium a(link, kSeed, 5);
  SlotMedium b(link, kSeed, 5);
  std::vector<Vec2> near = line(5, 0.8);
  std::vector<Vec2> far = near;
  for (std::size_t i = 2; i < 5; ++i) far[i] = {50.0 + static_cast<double>(i), -3.0};
  std::array<std::optional<Frame>, 5> out{};
  out[0] = frame_from(0);
  std::array<Reception, 5> in_a{}, in_b{};
  for (std::int64_t t = 1; t <= 300; ++t) {
    a.deliver(Tick(t), out, near, in_a);
    b.deliver(Tick(t), out, far, in_b);
    EXPECT_EQ(in_a[1].frame.has_value(), in_b[1].frame.has_value()) << t;
  }
}

TEST(SlotMedium, TwoFramesInOneTickCollideAtEveryReceiver) {
  // Slot with two owners: nodes 0 and 1 send; node 2 hears both and gets neither; each sender is
  // half duplex and hears nothing. Collisions: receivers 0, 1 (own frame + the other) and 2.
  SlotMedium medium(PerfectLink{}, kSeed, 3);
  std::array<std::optional<Frame>, 3> out{frame_from(0), frame_from(1), std::nullopt};
  std::array<Reception, 3> in{};
  medium.deliver(Tick(1), out, line(3, 0.2), in);
  for (const Reception& r : in) EXPECT_FALSE(r.frame.has_value());
  EXPECT_TRUE(in[0].transmitted);
  EXPECT_TRUE(in[1].transmitted);
  EXPECT_EQ(medium.collisions(), 3u);
}

TEST(SlotMedium, OnlyAReceiverInRangeOfBothSendersSuffersTheCollision) {
  // Unit disc of 1 m, nodes at 0, 1, 2, 3 m: nodes 0 and 3 send. Node 1 hears only 0, node 2 only 3.
  SlotMedium medium(UnitDiscLink{.range = 1.0}, kSeed, 4);
  std::array<std::optional<Frame>, 4> out{frame_from(0), std::nullopt, std::nullopt, frame_from(3)};
  std::array<Reception, 4> in{};
  medium.deliver(Tick(1), out, line(4, 1.0), in);
  ASSERT_TRUE(in[1].frame.has_value());
  EXPECT_EQ(in[1].frame->sender, NodeId(0));
  ASSERT_TRUE(in[2].frame.has_value());
  EXPECT_EQ(in[2].frame->sender, NodeId(3));
  // Now bring node 3 to 1.9 m: node 2 (at 2 m) hears only 3, node 1 (at 1 m) hears 0 and 3 (0.9 m).
  std::vector<Vec2> moved = line(4, 1.0);
  moved[3] = {1.9, 0.0};
  medium.deliver(Tick(2), out, moved, in);
  EXPECT_FALSE(in[1].frame.has_value());
  ASSERT_TRUE(in[2].frame.has_value());
  EXPECT_EQ(in[2].frame->sender, NodeId(3));
}

TEST(SlotMedium, ClearChannelAssessmentHoldsBackASenderThatHeardALowerId) {
  // Perfect links: nodes 0, 1, 2 all offer CCA frames. Node 0 goes first (lowest id) and is heard
  // by 1 and 2, so both stay silent and node 1 and 2 receive node 0's frame.
  SlotMedium medium(PerfectLink{}, kSeed, 3);
  std::array<std::optional<Frame>, 3> out{frame_from(0, true), frame_from(1, true), frame_from(2, true)};
  std::array<Reception, 3> in{};
  medium.deliver(Tick(1), out, line(3, 0.2), in);
  EXPECT_TRUE(in[0].transmitted);
  EXPECT_FALSE(in[1].transmitted);
  EXPECT_FALSE(in[2].transmitted);
  ASSERT_TRUE(in[1].frame && in[2].frame);
  EXPECT_EQ(in[1].frame->sender, NodeId(0));
  EXPECT_EQ(in[2].frame->sender, NodeId(0));
  EXPECT_EQ(medium.collisions(), 0u);
}

TEST(SlotMedium, ClearChannelAssessmentDoesNotHearHiddenSendersOrHigherIds) {
  // Unit disc of 1 m at 0, 1, 2 m: node 2 cannot hear node 0 (hidden terminal), so both send and
  // node 1 loses both frames. Without CCA node 1 would also send; with CCA it heard 0 and waits.
  SlotMedium medium(UnitDiscLink{.range = 1.0}, kSeed, 3);
  std::array<std::optional<Frame>, 3> out{frame_from(0, true), frame_from(1, true), frame_from(2, true)};
  std::array<Reception, 3> in{};
  medium.deliver(Tick(1), out, line(3, 1.0), in);
  EXPECT_TRUE(in[0].transmitted);
  EXPECT_FALSE(in[1].transmitted);
  EXPECT_TRUE(in[2].transmitted);
  EXPECT_FALSE(in[1].frame.has_value());
  EXPECT_FALSE(in[0].frame.has_value());  // sender: half duplex
}

TEST(SlotMedium, DeliveredFractionMatchesThePdr) {
  // Node 0 to node 1 at 2 m with k = 1/2: PDR = 0.95 / (1 + 0.75^2) = 0.608. Over n = 40000 ticks
  // the fraction has standard error sqrt(p (1 - p) / n) = 0.0024; allow 4 of them.
  const PaperLinkModel link = PaperLinkModel::with_k(0.5);
  SlotMedium medium(link, kSeed, 2);
  const std::vector<Vec2> positions = line(2, 2.0);
  const double p = link.delivery_probability(2.0);
  EXPECT_NEAR(p, 0.608, 5e-4);
  std::array<std::optional<Frame>, 2> out{frame_from(0), std::nullopt};
  std::array<Reception, 2> in{};
  constexpr int kTicks = 40000;
  int delivered = 0;
  for (int t = 1; t <= kTicks; ++t) {
    medium.deliver(Tick(t), out, positions, in);
    delivered += in[1].frame.has_value() ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(delivered) / kTicks, p, 4 * std::sqrt(p * (1 - p) / kTicks));
}

TEST(SlotMedium, SameSeedSameDeliveriesOtherSeedOthers) {
  const LinkModel link(PaperLinkModel::with_k(1.0));
  const std::vector<Vec2> positions = line(6, 0.7);
  const auto pattern = [&](std::uint64_t seed) {
    SlotMedium medium(link, seed, 6);
    std::array<std::optional<Frame>, 6> out{};
    std::array<Reception, 6> in{};
    std::vector<bool> got;
    for (int t = 1; t <= 200; ++t) {
      out.fill(std::nullopt);
      out[static_cast<std::size_t>(t % 6)] = frame_from(static_cast<std::uint16_t>(t % 6));
      medium.deliver(Tick(t), out, positions, in);
      for (const Reception& r : in) got.push_back(r.frame.has_value());
    }
    return got;
  };
  EXPECT_EQ(pattern(3), pattern(3));
  EXPECT_NE(pattern(3), pattern(4));
}

}  // namespace
}  // namespace mcswarm
