// Tests of radio/naive_broadcast_mac: copies, clear-channel assessment through the medium, no
// acks and no criticality, and validation.
#include "mcswarm/radio/naive_broadcast_mac.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/slot_medium.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

Payload message(std::uint8_t id) {
  Payload p;
  p.size = 1;
  p.bytes[0] = id;
  return p;
}

TEST(NaiveBroadcastMac, ScenarioEachMessageGoesOutRepeatsPlusOneTimesInConsecutiveTicks) {
  // Two nodes, perfect links, 2 repeats: node 0 queues M at t = 0 and sends it at t = 1, 2, 3;
  // node 1 receives every copy (duplicates are the application's business).
  const NaiveBroadcastSettings settings{.repeats = 2};
  std::array<NaiveBroadcastMac, 2> macs{NaiveBroadcastMac(NodeId(0), 2, settings), NaiveBroadcastMac(NodeId(1), 2, settings)};
  SlotMedium medium(PerfectLink{}, 1, 2);
  const std::array<Vec2, 2> positions{Vec2{0, 0}, Vec2{1, 0}};
  EXPECT_TRUE(macs[0].queue(macs[0].buffer_id("coverage"), message(4), Tick(0)));
  EXPECT_EQ(macs[0].queued_messages(), 3u);
  std::array<std::optional<Frame>, 2> out{};
  std::array<Reception, 2> in{};
  std::vector<std::int64_t> heard;
  for (std::int64_t tc = 1; tc <= 6; ++tc) {
    const Tick t(tc);
    for (std::size_t i = 0; i < 2; ++i) out[i] = macs[i].act(t);
    if (tc <= 3) {
      ASSERT_TRUE(out[0].has_value());
      EXPECT_TRUE(out[0]->clear_channel_assessment);
      EXPECT_EQ(out[0]->buffer, BufferId(1));
      EXPECT_EQ(out[0]->acks.count(), 0u);
    } else {
      EXPECT_FALSE(out[0].has_value());
    }
    medium.deliver(t, out, positions, in);
    (void)macs[0].receive(t, in[0]);
    const auto got = macs[1].receive(t, in[1]);
    if (got) {
      EXPECT_EQ(got->payload, message(4));
      EXPECT_EQ(got->sender, NodeId(0));
      heard.push_back(tc);
    }
  }
  EXPECT_EQ(heard, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(macs[0].counters().payload_frames_sent, 3u);
  EXPECT_EQ(macs[0].counters().retransmissions, 2u);
  EXPECT_EQ(macs[0].buffer_counters(BufferId(1)).queued, 1u);
  EXPECT_EQ(macs[0].counters().messages_confirmed, 0u);
}

TEST(NaiveBroadcastMac, ScenarioAHeldBackHeadStaysUntilItIsActuallySent) {
  // Perfect links: nodes 0 and 1 both have one message (no repeats). At t = 1 node 0 sends and
  // node 1, having heard it, holds back; node 1 sends at t = 2.
  const NaiveBroadcastSettings settings{.repeats = 0};
  std::array<NaiveBroadcastMac, 2> macs{NaiveBroadcastMac(NodeId(0), 2, settings), NaiveBroadcastMac(NodeId(1), 2, settings)};
  SlotMedium medium(PerfectLink{}, 1, 2);
  const std::array<Vec2, 2> positions{Vec2{0, 0}, Vec2{1, 0}};
  macs[0].queue(BufferId(0), message(1), Tick(0));
  macs[1].queue(BufferId(0), message(2), Tick(0));
  std::array<std::optional<Frame>, 2> out{};
  std::array<Reception, 2> in{};

  for (std::size_t i = 0; i < 2; ++i) out[i] = macs[i].act(Tick(1));
  medium.deliver(Tick(1), out, positions, in);
  EXPECT_TRUE(in[0].transmitted);
  EXPECT_FALSE(in[1].transmitted);
  EXPECT_FALSE(macs[0].receive(Tick(1), in[0]).has_value());
  EXPECT_TRUE(macs[1].receive(Tick(1), in[1]).has_value());
  EXPECT_EQ(macs[0].queued_messages(), 0u);
  EXPECT_EQ(macs[1].queued_messages(), 1u);  // not sent: still queued
  EXPECT_EQ(macs[1].counters().payload_frames_sent, 0u);

  for (std::size_t i = 0; i < 2; ++i) out[i] = macs[i].act(Tick(2));
  EXPECT_FALSE(out[0].has_value());
  medium.deliver(Tick(2), out, positions, in);
  EXPECT_TRUE(in[1].transmitted);
  const auto got = macs[0].receive(Tick(2), in[0]);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->payload, message(2));
  (void)macs[1].receive(Tick(2), in[1]);
  EXPECT_EQ(macs[1].queued_messages(), 0u);
}

TEST(NaiveBroadcastMac, StaysLoAndNeverSettles) {
  NaiveBroadcastMac mac(NodeId(0), 3, {});
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(mac.queue(BufferId(0), message(1), Tick(i)));
  for (std::int64_t t = 1; t <= 500; ++t) {
    (void)mac.act(Tick(t));
    EXPECT_EQ(mac.criticality(), Criticality::kLo);
    EXPECT_FALSE(mac.last_settlement().has_value());
    (void)mac.receive(Tick(t), Reception{.frame = std::nullopt, .transmitted = mac.queued_messages() > 0});
  }
  EXPECT_FALSE(mac.last_hi_tick().has_value());
  EXPECT_EQ(mac.counters().payload_frames_sent, 400u);  // 100 messages x (3 repeats + 1)
  EXPECT_EQ(mac.counters().retransmissions, 300u);
  EXPECT_EQ(mac.queued_messages(), 0u);
}

TEST(NaiveBroadcastSettings, ValidateNamesTheKey) {
  NaiveBroadcastSettings s;
  s.buffers = {"a", "a"};
  try {
    s.validate(2);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("radio.mac.buffers[1] \"a\" is used twice"));
  }
  s.buffers = {};
  EXPECT_THROW(s.validate(2), Error);
  const NaiveBroadcastMac mac(NodeId(0), 2, {});
  EXPECT_EQ(mac.buffer_name(mac.buffer_id("position")), "position");
  EXPECT_THROW((void)mac.buffer_id("nope"), Error);
}

}  // namespace
}  // namespace mcswarm
