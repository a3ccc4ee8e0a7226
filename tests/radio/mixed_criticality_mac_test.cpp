// Tests of radio/mixed_criticality_mac: scripted scenarios, slot by slot, for every rule of
// sections 3.4-3.6 of the reference behaviour; laws checked over random runs; the one-round
// confirmation probability against its closed form; and validation messages.
//
// The scripted scenarios use a ScriptedNetwork: ten nodes with the dfrontier slot table (node i
// owns slot i, so node i sends in ticks t = i + 1, i + 11, ...), in which the test decides which
// links succeed in each tick. It runs the tick phases of section 1.2 without robots: act for every
// node, the one frame of the tick delivered over the links the script allows, receive.
#include "mcswarm/radio/mixed_criticality_mac.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/slot_medium.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

constexpr std::size_t kNodes = 10;

Payload message(std::uint8_t id) {
  Payload p;
  p.size = 1;
  p.bytes[0] = id;
  return p;
}

NodeId node(std::size_t i) { return NodeId(static_cast<std::uint16_t>(i)); }

/// Which links work in a tick: link(t, sender, receiver).
using LinkScript = std::function<bool(std::int64_t, std::size_t, std::size_t)>;

const LinkScript kAllLinksWork = [](std::int64_t, std::size_t, std::size_t) { return true; };
const LinkScript kAllLinksFail = [](std::int64_t, std::size_t, std::size_t) { return false; };

class ScriptedNetwork {
 public:
  /// `nodes` nodes with one slot per node (node i sends in ticks t = i + 1, i + 1 + nodes, ...).
  explicit ScriptedNetwork(const MixedCriticalitySettings& settings = {}, std::size_t nodes = kNodes)
      : sent_(nodes), got_(nodes) {
    for (std::size_t i = 0; i < nodes; ++i) macs_.emplace_back(node(i), nodes, settings);
  }

  MixedCriticalityMac& operator[](std::size_t i) { return macs_[i]; }
  [[nodiscard]] std::int64_t now() const { return t_; }
  /// The frame node i sent in the last tick, if any.
  [[nodiscard]] const std::optional<Frame>& sent(std::size_t i) const { return sent_[i]; }
  /// The payload node i's MAC handed to the application in the last tick, if any.
  [[nodiscard]] const std::optional<ReceivedMessage>& got(std::size_t i) const { return got_[i]; }

  /// Runs one tick with the links `link` allows.
  void step(const LinkScript& link) {
    ++t_;
    const Tick t(t_);
    std::optional<std::size_t> sender;
    for (std::size_t i = 0; i < macs_.size(); ++i) {
      sent_[i] = macs_[i].act(t);
      if (sent_[i]) {
        ASSERT_FALSE(sender.has_value()) << "one owner per slot: one frame per tick";
        sender = i;
      }
    }
    for (std::size_t r = 0; r < macs_.size(); ++r) {
      Reception reception;
      if (sender && r != *sender && link(t_, *sender, r)) reception.frame = FrameRef(*sent_[*sender]);
      got_[r] = macs_[r].receive(t, reception);
    }
  }
  /// Runs ticks until (and including) tick `last`.
  void run_until(std::int64_t last, const LinkScript& link) {
    while (t_ < last) step(link);
  }

 private:
  std::vector<MixedCriticalityMac> macs_;
  std::int64_t t_ = 0;
  std::vector<std::optional<Frame>> sent_;
  std::vector<std::optional<ReceivedMessage>> got_;
};

const BufferId kPosition(0);
const BufferId kCoverage(1);

// ---------------------------------------------------------------------------------------------
// Acknowledgements

struct RoundResult {
  std::size_t acks_after_round;
  bool confirmed_at_next_own_slot;
};

// Node 0 queues M before tick 1 and sends it at t = 1; peers send in t = 2..10; t = 11 is node 0's
// next own slot. `link` decides which links work in between.
RoundResult one_round(const LinkScript& link) {
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.run_until(10, link);
  const std::size_t acks = net[0].head_acks(kCoverage);
  net.step(link);  // t = 11
  const bool confirmed = net[0].last_settlement().has_value() &&
                         net[0].last_settlement()->outcome == Settlement::Outcome::kConfirmed;
  return {acks, confirmed};
}

TEST(MixedCriticalityMac, ScenarioAConfirmationNeedsTwoSuccessfulLinks) {
  // Both directions work for every peer: 9 acks by t = 10, confirmed at t = 11.
  EXPECT_EQ(one_round(kAllLinksWork).acks_after_round, 9u);
  EXPECT_TRUE(one_round(kAllLinksWork).confirmed_at_next_own_slot);

  // t = 1: node 0 -> node 5 fails (forward link). Node 5's frame at t = 6 then lacks bit 0.
  const LinkScript forward_fails = [](std::int64_t t, std::size_t s, std::size_t r) {
    return !(t == 1 && s == 0 && r == 5);
  };
  EXPECT_EQ(one_round(forward_fails).acks_after_round, 8u);
  EXPECT_FALSE(one_round(forward_fails).confirmed_at_next_own_slot);

  // t = 6: node 5 -> node 0 fails (reverse link). Node 5 heard M, but its ack never arrives.
  const LinkScript reverse_fails = [](std::int64_t t, std::size_t s, std::size_t r) {
    return !(t == 6 && s == 5 && r == 0);
  };
  EXPECT_EQ(one_round(reverse_fails).acks_after_round, 8u);
  EXPECT_FALSE(one_round(reverse_fails).confirmed_at_next_own_slot);
}

TEST(MixedCriticalityMac, ScenarioTheAckBitTravelsInThePeersNextFrame) {
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.step(kAllLinksWork);  // t = 1: node 0 sends M, every peer receives it
  ASSERT_TRUE(net.got(5).has_value());
  EXPECT_EQ(net.got(5)->sender, node(0));
  EXPECT_TRUE(net[5].pending_acks().test(0));
  net.run_until(6, kAllLinksWork);  // t = 6: node 5's own slot
  ASSERT_TRUE(net.sent(5).has_value());
  EXPECT_TRUE(net.sent(5)->is_noop());
  EXPECT_TRUE(net.sent(5)->acks.test(0));
  EXPECT_EQ(net.sent(5)->acks.count(), 1u);  // only node 0 sent a payload since
}

TEST(MixedCriticalityMac, ScenarioAcksAccumulateAcrossRetransmissions) {
  // Round 1 (t = 1..10): the acks of nodes 5..9 are lost; round 2 (t = 11..20): those of 1..4.
  // No round brings all 9 acks, yet M is confirmed at t = 21 after two transmissions.
  const LinkScript script = [](std::int64_t t, std::size_t s, std::size_t r) {
    if (r != 0) return true;
    return t <= 10 ? s < 5 : s >= 5;
  };
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(7), Tick(0));
  net.run_until(10, script);
  EXPECT_EQ(net[0].head_acks(kCoverage), 4u);
  net.step(script);  // t = 11: not confirmed, failed = 1, M goes out again
  EXPECT_FALSE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].failed(), 1u);
  ASSERT_TRUE(net.sent(0).has_value());
  EXPECT_EQ(net.sent(0)->payload, message(7));
  EXPECT_EQ(net[0].counters().retransmissions, 1u);
  EXPECT_EQ(net[0].head_acks(kCoverage), 4u);  // kept across the retransmission
  net.run_until(20, script);
  EXPECT_EQ(net[0].head_acks(kCoverage), 9u);
  net.step(script);  // t = 21
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kConfirmed);
  EXPECT_EQ(net[0].last_settlement()->transmissions, 2u);
  EXPECT_EQ(net[0].last_settlement()->settle_tick, Tick(21));
}

TEST(MixedCriticalityMac, ScenarioConfirmedHeadLeavesAtTheNextOwnSlotAndTheNextHeadGoesOutThen) {
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net[0].queue(kCoverage, message(2), Tick(0));
  net.run_until(10, kAllLinksWork);
  // All 9 acks are in at t = 10, but the head stays until node 0's next own slot (lazy removal).
  EXPECT_EQ(net[0].head_acks(kCoverage), 9u);
  EXPECT_EQ(net[0].queue_length(kCoverage), 2u);
  net.step(kAllLinksWork);  // t = 11
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->payload, message(1));
  EXPECT_EQ(net[0].queue_length(kCoverage), 1u);
  ASSERT_TRUE(net.sent(0).has_value());
  EXPECT_EQ(net.sent(0)->payload, message(2));  // the next head in the same slot
  EXPECT_EQ(net[0].head_acks(kCoverage), 0u);  // acks start afresh for the new head
  // A success ends nothing: busy counts both sends, failed stays 0.
  EXPECT_EQ(net[0].busy(), 2u);
  EXPECT_EQ(net[0].failed(), 0u);
  EXPECT_EQ(net[0].counters().retransmissions, 0u);
}

TEST(MixedCriticalityMac, ScenarioConfirmationLatencyIsOneTableRoundFromTheFirstSend) {
  // Queued in the sense phase of t = 3 by node 4 (own slot t = 5): sent at 5, confirmed at 15.
  ScriptedNetwork net;
  net.run_until(3, kAllLinksWork);
  net[4].queue(kPosition, message(9), Tick(3));
  net.run_until(15, kAllLinksWork);
  ASSERT_TRUE(net[4].last_settlement().has_value());
  EXPECT_EQ(net[4].last_settlement()->settle_tick - net[4].last_settlement()->queue_tick, Ticks(12));
}

TEST(MixedCriticalityMac, ScenarioNoopFramesCarryAcksAndAreNeverAcknowledged) {
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.step(kAllLinksWork);  // t = 1: node 0 sends M
  net.step(kAllLinksWork);  // t = 2: node 1 has nothing: a no-op frame with bit 0 set
  ASSERT_TRUE(net.sent(1).has_value());
  EXPECT_TRUE(net.sent(1)->is_noop());
  EXPECT_TRUE(net.sent(1)->acks.test(0));
  EXPECT_EQ(net[0].head_acks(kCoverage), 1u);  // node 0 took node 1's ack from the no-op frame
  EXPECT_FALSE(net.got(0).has_value());         // but a no-op is nothing for the application
  // Nobody marks slot 1 as received: a no-op frame is never acknowledged.
  for (std::size_t i = 0; i < kNodes; ++i) EXPECT_FALSE(net[i].pending_acks().test(1)) << i;
  net.run_until(11, kAllLinksWork);
  ASSERT_TRUE(net.sent(0).has_value());
  EXPECT_EQ(net.sent(0)->acks.count(), 0u);  // nodes 1..9 sent only no-ops
  EXPECT_EQ(net[1].counters().noop_frames_sent, 1u);
}

TEST(MixedCriticalityMac, ScenarioThePendingAckBitRefersToTheMostRecentTickOfItsSlot) {
  // Node 1 hears node 0's payload at t = 1 but misses its retransmission at t = 11: its frame at
  // t = 2 carries bit 0, its frame at t = 12 does not (bit 0 was cleared at the start of t = 11).
  const LinkScript script = [](std::int64_t t, std::size_t s, std::size_t r) {
    return !(t == 11 && s == 0 && r == 1) && !(r == 0 && s == 9);  // node 9's ack lost: M retried
  };
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.run_until(2, script);
  EXPECT_TRUE(net.sent(1)->acks.test(0));
  net.run_until(11, script);
  EXPECT_EQ(net.sent(0)->payload, message(1));  // retransmitted (node 9's ack was lost)
  EXPECT_FALSE(net[1].pending_acks().test(0));
  net.step(script);  // t = 12
  EXPECT_FALSE(net.sent(1)->acks.test(0));
}

// ---------------------------------------------------------------------------------------------
// Failures, HI mode, expiry

TEST(MixedCriticalityMac, ScenarioFastestSwitchToHiTakes11ConsecutiveFailedOwnSlots) {
  // Every link fails. At the evaluation of the b-th transmission failed = busy = b, and
  // b > 5 + 0.5 b first holds for b = 11: the switch comes at the 12th own slot, t = 111.
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  for (std::int64_t t = 1; t <= 110; ++t) {
    net.step(kAllLinksFail);
    ASSERT_EQ(net[0].criticality(), Criticality::kLo) << "t = " << t;
  }
  EXPECT_EQ(net[0].failed(), 10u);  // 10 > 5 + 0.5 * 11 = 10.5 is false
  EXPECT_EQ(net[0].busy(), 11u);
  EXPECT_FALSE(net[0].last_hi_tick().has_value());
  net.step(kAllLinksFail);  // t = 111
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);
  EXPECT_EQ(net[0].failed(), 11u);  // 11 > 5 + 0.5 * 11 = 10.5
  EXPECT_EQ(net[0].last_hi_tick(), Tick(111));
  EXPECT_EQ(net[0].counters().switches_to_hi, 1u);
  EXPECT_EQ(net[0].counters().ticks_in_hi, 1u);
  EXPECT_EQ(net[0].counters().payload_frames_sent, 12u);
  EXPECT_EQ(net[0].counters().retransmissions, 11u);
  net.run_until(115, kAllLinksFail);
  EXPECT_EQ(net[0].last_hi_tick(), Tick(115));  // updated every tick, own slot or not
  EXPECT_EQ(net[0].counters().ticks_in_hi, 5u);
}

TEST(MixedCriticalityMac, ScenarioSuccessesInsideABusyPeriodDoNotResetTheCounters) {
  // Node 0 has a long backlog. The first message is confirmed (t = 11) and the rest fail: the
  // busy period keeps counting, so the switch needs failed > 5 + 0.5 busy with busy one larger
  // than failed: 12 failures against 13 sends (12 > 11.5), at t = 131 rather than 111.
  const LinkScript script = [](std::int64_t t, std::size_t, std::size_t) { return t <= 10; };
  ScriptedNetwork net;
  for (std::uint8_t i = 0; i < 20; ++i) net[0].queue(kCoverage, message(i), Tick(0));
  net.run_until(121, script);
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  EXPECT_EQ(net[0].failed(), 11u);
  EXPECT_EQ(net[0].busy(), 13u);
  net.run_until(131, script);
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);
  EXPECT_EQ(net[0].counters().messages_confirmed, 1u);
}

MixedCriticalitySettings lo_and_hi_buffers() {
  MixedCriticalitySettings s;
  s.buffers = {{.name = "alarm", .criticality = Criticality::kHi, .ttl = std::nullopt, .target_acks = 9},
               {.name = "chatter", .criticality = Criticality::kLo, .ttl = std::nullopt, .target_acks = 9}};
  return s;
}

TEST(MixedCriticalityMac, ScenarioInHiNoLoFrameIsSentAndLoQueueingIsRefused) {
  ScriptedNetwork net(lo_and_hi_buffers());
  const BufferId alarm = net[0].buffer_id("alarm");
  const BufferId chatter = net[0].buffer_id("chatter");
  // Only LO traffic, and only nodes 0..4 hear each other: the chatter head collects 4 of its 9
  // acks and fails 11 times, and the switch at t = 111 empties the LO buffer (and its ack set)
  // before selection, so that slot is idle: a no-op, and straight back to LO.
  const LinkScript near_ones = [](std::int64_t, std::size_t s, std::size_t r) { return s < 5 && r < 5; };
  for (std::uint8_t i = 0; i < 3; ++i) EXPECT_TRUE(net[0].queue(chatter, message(i), Tick(0)));
  net.run_until(110, near_ones);
  EXPECT_EQ(net[0].head_acks(chatter), 4u);
  net.step(near_ones);
  EXPECT_EQ(net[0].counters().switches_to_hi, 1u);
  EXPECT_EQ(net[0].queue_length(chatter), 0u);
  EXPECT_EQ(net[0].head_acks(chatter), 0u);
  EXPECT_EQ(net[0].buffer_counters(chatter).flushed, 3u);
  EXPECT_EQ(net[0].counters().messages_flushed, 3u);
  EXPECT_TRUE(net.sent(0)->is_noop());
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  // With a HI message to hold it there: a new busy period from t = 121, HI at its 12th own slot
  // (t = 231), where the LO message queued meanwhile (never sent: alarm has priority) is flushed.
  EXPECT_TRUE(net[0].queue(alarm, message(50), Tick(111)));
  EXPECT_TRUE(net[0].queue(chatter, message(51), Tick(111)));  // LO mode: accepted
  net.run_until(230, kAllLinksFail);
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  net.step(kAllLinksFail);
  ASSERT_EQ(net[0].criticality(), Criticality::kHi);
  EXPECT_EQ(net[0].buffer_counters(chatter).flushed, 4u);
  EXPECT_FALSE(net[0].queue(chatter, message(60), Tick(231)));
  EXPECT_EQ(net[0].buffer_counters(chatter).refused, 1u);
  EXPECT_EQ(net[0].counters().messages_refused, 1u);
  EXPECT_EQ(net[0].queue_length(chatter), 0u);
  EXPECT_TRUE(net[0].queue(alarm, message(61), Tick(231)));
  for (std::int64_t t = 232; t <= 1000; ++t) {
    net.step(kAllLinksFail);
    ASSERT_EQ(net[0].criticality(), Criticality::kHi);
    if (net.sent(0)) {
      ASSERT_EQ(net.sent(0)->buffer, alarm) << "t = " << t;
    }
  }
}

TEST(MixedCriticalityMac, ScenarioPositionMessagesExpireAfter80TicksInHi) {
  // All links fail. A coverage message (never expires) drives node 0 into HI at t = 111. A
  // position message queued in the sense phase of t = 111 goes out at t = 121, 131, ..., 181; at
  // the failed evaluation of t = 191 its age is 191 - 111 = 80 >= 80 and it expires; coverage is
  // sent in the same slot.
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.run_until(111, kAllLinksFail);
  ASSERT_EQ(net[0].criticality(), Criticality::kHi);
  net[0].queue(kPosition, message(2), Tick(111));
  net.run_until(181, kAllLinksFail);
  EXPECT_EQ(net.sent(0)->payload, message(2));  // age 70 at t = 181: still sent
  EXPECT_FALSE(net[0].last_settlement().has_value());
  net.run_until(191, kAllLinksFail);
  ASSERT_TRUE(net[0].last_settlement().has_value());
  const Settlement& s = *net[0].last_settlement();
  EXPECT_EQ(s.outcome, Settlement::Outcome::kExpired);
  EXPECT_EQ(s.buffer, kPosition);
  EXPECT_EQ(s.settle_tick - s.queue_tick, Ticks(80));
  EXPECT_EQ(s.transmissions, 7u);  // t = 121, 131, ..., 181
  EXPECT_EQ(net.sent(0)->payload, message(1));
  EXPECT_EQ(net[0].counters().messages_expired, 1u);
  EXPECT_EQ(net[0].queue_length(kCoverage), 1u);  // coverage never expires
}

TEST(MixedCriticalityMac, ScenarioInLoPositionsNeverExpireButExpireAtTheSwitchToHi) {
  // Hi-only expiry (the reference): a position head queued at 0 and failing from t = 1 is older
  // than 80 ticks from t = 81 on, but only the evaluation that switches to HI (t = 111) drops it.
  // The buffers are then empty, so the same slot is idle: a no-op, and back to LO.
  ScriptedNetwork net;
  net[0].queue(kPosition, message(1), Tick(0));
  net.run_until(101, kAllLinksFail);
  EXPECT_EQ(net[0].queue_length(kPosition), 1u);
  EXPECT_EQ(net.sent(0)->payload, message(1));
  net.run_until(111, kAllLinksFail);
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kExpired);
  EXPECT_EQ(net[0].last_settlement()->settle_tick, Tick(111));
  EXPECT_TRUE(net.sent(0)->is_noop());
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  EXPECT_EQ(net[0].counters().switches_to_hi, 1u);
  EXPECT_EQ(net[0].counters().switches_to_lo, 1u);
  EXPECT_EQ(net[0].counters().ticks_in_hi, 0u);  // HI never outlived an act phase
}

TEST(MixedCriticalityMac, ScenarioAlwaysExpiryDropsTheHeadInLoToo) {
  // The paper's wording: the same head expires at the first failed evaluation at age >= 80,
  // t = 81 (queued at 0), while the node is still in LO.
  MixedCriticalitySettings settings;
  settings.expiry = ExpiryPolicy::kAlways;
  ScriptedNetwork net(settings);
  net[0].queue(kPosition, message(1), Tick(0));
  net.run_until(71, kAllLinksFail);
  EXPECT_FALSE(net[0].last_settlement().has_value());
  net.run_until(81, kAllLinksFail);
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kExpired);
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  EXPECT_TRUE(net.sent(0)->is_noop());
}

TEST(MixedCriticalityMac, ScenarioAnOverAgeHeadIsStillSentOnceBeforeItExpires) {
  // In HI, a second position message queued at t = 111 reaches the head only when the first
  // expires at t = 191, when it is already 80 ticks old: it is sent at 191 and expires at 201.
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.run_until(111, kAllLinksFail);
  net[0].queue(kPosition, message(2), Tick(111));
  net[0].queue(kPosition, message(3), Tick(111));
  net.run_until(191, kAllLinksFail);
  EXPECT_EQ(net[0].last_settlement()->payload, message(2));
  EXPECT_EQ(net.sent(0)->payload, message(3));
  net.run_until(201, kAllLinksFail);
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->payload, message(3));
  EXPECT_EQ(net[0].last_settlement()->transmissions, 1u);
}

TEST(MixedCriticalityMac, ScenarioAnIdleOwnSlotSendsANoopResetsBothCountersAndReturnsToLo) {
  // All links fail until t = 111 (switch to HI on a coverage message), then all work: the
  // retransmission at t = 111 collects 9 acks, the head is confirmed at t = 121, the buffers are
  // empty, and the same slot is idle: a no-op frame, busy = failed = 0, LO.
  const LinkScript script = [](std::int64_t t, std::size_t, std::size_t) { return t >= 111; };
  ScriptedNetwork net;
  net[0].queue(kCoverage, message(1), Tick(0));
  net.run_until(120, script);
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);
  EXPECT_EQ(net[0].busy(), 12u);
  EXPECT_EQ(net[0].failed(), 11u);
  net.step(script);  // t = 121
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kConfirmed);
  ASSERT_TRUE(net.sent(0).has_value());
  EXPECT_TRUE(net.sent(0)->is_noop());
  EXPECT_EQ(net[0].busy(), 0u);
  EXPECT_EQ(net[0].failed(), 0u);
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  EXPECT_EQ(net[0].last_hi_tick(), Tick(120));
  EXPECT_EQ(net[0].counters().switches_to_lo, 1u);
  EXPECT_EQ(net[0].counters().ticks_in_hi, 10u);  // t = 111..120
}

TEST(MixedCriticalityMac, ScenarioEveryOwnSlotSendsSomethingAndOtherSlotsNothing) {
  ScriptedNetwork net;
  net[3].queue(kPosition, message(1), Tick(0));
  for (std::int64_t t = 1; t <= 40; ++t) {
    net.step(kAllLinksWork);
    for (std::size_t i = 0; i < kNodes; ++i) {
      EXPECT_EQ(net.sent(i).has_value(), static_cast<std::size_t>((t - 1) % 10) == i) << t << " " << i;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Bit-fields beyond 64 nodes: ack sets of node ids and delayed-ack bits of slots past one word

/// The paper's two buffers for `nodes` nodes: every message needs an ack from every peer.
MixedCriticalitySettings every_peer_acks(std::size_t nodes) {
  MixedCriticalitySettings s;
  for (BufferSettings& b : s.buffers) b.target_acks = static_cast<std::uint32_t>(nodes - 1);
  return s;
}

TEST(MixedCriticalityMac, ScenarioHundredNodesConfirmWithAllNinetyNineAcksInOneRound) {
  // 100 nodes, node i sends in ticks i + 1, i + 101, ... Node 70 queues M before tick 1, sends it at
  // t = 71; nodes 71..99 answer in t = 72..100 and nodes 0..69 in t = 101..170 (the next round);
  // its next own slot t = 171 confirms it with 99 acks.
  constexpr std::size_t kMany = 100;
  ScriptedNetwork net(every_peer_acks(kMany), kMany);
  net[70].queue(kCoverage, message(1), Tick(0));
  net.run_until(71, kAllLinksWork);
  ASSERT_TRUE(net.sent(70).has_value());
  EXPECT_EQ(net.sent(70)->acks.size(), kMany);
  for (std::size_t r : {0u, 63u, 64u, 65u, 99u}) EXPECT_TRUE(net[r].pending_acks().test(70)) << r;
  net.run_until(81, kAllLinksWork);
  ASSERT_TRUE(net.sent(80).has_value());
  EXPECT_TRUE(net.sent(80)->acks.test(70));  // bit 70: beyond the first 64-bit word
  EXPECT_EQ(net.sent(80)->acks.count(), 1u);
  net.run_until(100, kAllLinksWork);
  EXPECT_EQ(net[70].head_acks(kCoverage), 29u);  // nodes 71..99 so far
  net.run_until(170, kAllLinksWork);
  EXPECT_EQ(net[70].head_acks(kCoverage), 99u);
  EXPECT_EQ(net[70].queue_length(kCoverage), 1u);  // removed lazily, at the next own slot
  net.step(kAllLinksWork);  // t = 171
  ASSERT_TRUE(net[70].last_settlement().has_value());
  EXPECT_EQ(net[70].last_settlement()->outcome, Settlement::Outcome::kConfirmed);
  EXPECT_EQ(net[70].last_settlement()->transmissions, 1u);
}

TEST(MixedCriticalityMac, ScenarioHundredNodesOneLostAckBeyondSixtyFourBlocksTheConfirmation) {
  // As above, but node 99's frame at t = 100 does not reach node 70 (the reverse link of peer 99):
  // 98 acks after the round, so t = 171 counts a failure and sends M again.
  constexpr std::size_t kMany = 100;
  const LinkScript lost = [](std::int64_t t, std::size_t s, std::size_t r) { return !(t == 100 && s == 99 && r == 70); };
  ScriptedNetwork net(every_peer_acks(kMany), kMany);
  net[70].queue(kCoverage, message(1), Tick(0));
  net.run_until(170, lost);
  EXPECT_EQ(net[70].head_acks(kCoverage), 98u);
  net.step(lost);  // t = 171
  EXPECT_FALSE(net[70].last_settlement().has_value());
  EXPECT_EQ(net[70].failed(), 1u);
  ASSERT_TRUE(net.sent(70).has_value());
  EXPECT_EQ(net.sent(70)->payload, message(1));
  // Peer 99 answers in t = 200 this time; the head keeps its 98 acks and gets the 99th.
  net.run_until(200, lost);
  EXPECT_EQ(net[70].head_acks(kCoverage), 99u);
}

TEST(MixedCriticalityMac, ScenarioThousandNodesAcksAccumulateAcrossRetransmissions) {
  // 1024 nodes (the limit): node 1000's message M. In the first round only peers below 512 get
  // their ack through, in the second only those from 512 on; after two rounds all 1023 acks are in.
  constexpr std::size_t kMax = kMaxRadioNodes;
  const LinkScript halves = [](std::int64_t t, std::size_t s, std::size_t r) {
    if (r != 1000) return true;
    return t <= 1001 + 1024 ? s < 512 : s >= 512;
  };
  ScriptedNetwork net(every_peer_acks(kMax), kMax);
  net[1000].queue(kPosition, message(3), Tick(0));
  net.run_until(1001 + 1024, halves);  // t = 2025: the second send, after the first failed evaluation
  EXPECT_EQ(net[1000].failed(), 1u);
  EXPECT_EQ(net[1000].head_acks(kPosition), 512u);
  net.run_until(1001 + 2048, halves);  // t = 3049: settled
  ASSERT_TRUE(net[1000].last_settlement().has_value());
  EXPECT_EQ(net[1000].last_settlement()->outcome, Settlement::Outcome::kConfirmed);
  EXPECT_EQ(net[1000].last_settlement()->transmissions, 2u);
}

// ---------------------------------------------------------------------------------------------
// Laws and statistics over the real medium

struct RandomRun {
  std::vector<MixedCriticalityMac> macs;
  SlotMedium medium;
  std::vector<Vec2> positions;
  std::vector<std::optional<Frame>> out;
  std::vector<Reception> in;

  RandomRun(const MixedCriticalitySettings& settings, const LinkModel& link, double spacing, std::uint64_t seed)
      : medium(link, seed, kNodes), positions(kNodes), out(kNodes), in(kNodes) {
    for (std::size_t i = 0; i < kNodes; ++i) {
      macs.emplace_back(node(i), kNodes, settings);
      positions[i] = {spacing * static_cast<double>(i), 0.0};
    }
  }
  void act(Tick t) {
    for (std::size_t i = 0; i < kNodes; ++i) out[i] = macs[i].act(t);
  }
  void deliver_and_receive(Tick t) {
    medium.deliver(t, out, positions, in);
    for (std::size_t i = 0; i < kNodes; ++i) (void)macs[i].receive(t, in[i]);
  }
};

TEST(MixedCriticalityMac, LawHiNeverSendsALoFrameAndRefusesLoTraffic) {
  // A line 0.5 m apart with k = 1/2, a HI buffer whose messages expire (so that HI can end) and a
  // LO buffer: nodes switch back and forth. Checked after every act phase.
  MixedCriticalitySettings settings = lo_and_hi_buffers();
  settings.buffers[0].ttl = Ticks(80);
  RandomRun run(settings, PaperLinkModel::with_k(0.5), 0.5, 5);
  std::uint64_t hi_payload_frames = 0;
  std::uint64_t lo_payload_frames = 0;
  for (std::int64_t tc = 1; tc <= 30000; ++tc) {
    const Tick t(tc);
    run.act(t);
    for (std::size_t i = 0; i < kNodes; ++i) {
      const MixedCriticalityMac& mac = run.macs[i];
      if (!run.out[i] || run.out[i]->is_noop()) continue;
      if (mac.criticality() == Criticality::kHi) {
        ASSERT_EQ(mac.queue_length(BufferId(1)), 0u) << "LO buffer not empty in HI, t = " << tc;
        ASSERT_EQ(mac.buffer_settings(run.out[i]->buffer).criticality, Criticality::kHi) << "t = " << tc;
        ++hi_payload_frames;
      } else if (mac.buffer_settings(run.out[i]->buffer).criticality == Criticality::kLo) {
        ++lo_payload_frames;
      }
    }
    run.deliver_and_receive(t);
    for (std::size_t i = 0; i < kNodes; ++i) {
      const auto phase = tc + static_cast<std::int64_t>(i) * 7;
      const bool hi = run.macs[i].criticality() == Criticality::kHi;
      if (phase % 70 == 0) {
        EXPECT_TRUE(run.macs[i].queue(BufferId(0), message(1), t));
      }
      if (phase % 30 == 0) {
        EXPECT_EQ(run.macs[i].queue(BufferId(1), message(2), t), !hi);
      }
    }
  }
  // The law was exercised in both modes.
  EXPECT_GT(hi_payload_frames, 1000u);
  EXPECT_GT(lo_payload_frames, 1000u);
}

TEST(MixedCriticalityMac, LawCountersAddUp) {
  RandomRun run(MixedCriticalitySettings{}, PaperLinkModel::with_k(0.5), 0.5, 9);
  std::vector<std::uint64_t> settled(kNodes, 0);
  for (std::int64_t tc = 1; tc <= 20000; ++tc) {
    const Tick t(tc);
    run.act(t);
    for (std::size_t i = 0; i < kNodes; ++i) settled[i] += run.macs[i].last_settlement() ? 1 : 0;
    run.deliver_and_receive(t);
    for (std::size_t i = 0; i < kNodes; ++i) {
      if ((tc + static_cast<std::int64_t>(i)) % 40 == 0) (void)run.macs[i].queue(kPosition, message(1), t);
      if ((tc + static_cast<std::int64_t>(i)) % 60 == 0) (void)run.macs[i].queue(kCoverage, message(2), t);
    }
  }
  for (std::size_t i = 0; i < kNodes; ++i) {
    const MacCounters& c = run.macs[i].counters();
    // Every own slot sends exactly one frame: 20000 ticks / 10 slots = 2000 per node.
    EXPECT_EQ(c.payload_frames_sent + c.noop_frames_sent, 2000u) << i;
    EXPECT_EQ(c.messages_confirmed + c.messages_expired, settled[i]);
    std::uint64_t queued = 0;
    for (std::uint8_t b = 0; b < 2; ++b) {
      const BufferCounters& bc = run.macs[i].buffer_counters(BufferId(b));
      queued += bc.queued;
      EXPECT_EQ(bc.queued, bc.confirmed + bc.expired + bc.flushed + run.macs[i].queue_length(BufferId(b)));
    }
    EXPECT_EQ(queued, c.messages_confirmed + c.messages_expired + c.messages_flushed + run.macs[i].queued_messages());
  }
}

// With every link at PDR p, one transmission collects all 9 acks with probability (p^2)^9 (each
// peer needs its forward and its reverse link), and a message needs at most r transmissions with
// probability (1 - (1 - p^2)^r)^9 (section 3.6). Nodes sit within d0 = 0.5 m, where the paper's
// model gives pdr_max everywhere; every node keeps a backlog in the coverage buffer (never expires,
// so every message is eventually confirmed and counted once).
void expect_confirmation_statistics(double p, std::uint64_t seed) {
  RandomRun run(MixedCriticalitySettings{}, PaperLinkModel{.pdr_max = p}, 0.04, seed);
  std::uint64_t messages = 0;
  std::uint64_t one_round = 0;
  std::uint64_t within_two = 0;
  for (std::int64_t tc = 1; tc <= 80000; ++tc) {
    const Tick t(tc);
    run.act(t);
    for (const MixedCriticalityMac& mac : run.macs) {
      if (!mac.last_settlement()) continue;
      ASSERT_EQ(mac.last_settlement()->outcome, Settlement::Outcome::kConfirmed);
      ++messages;
      one_round += mac.last_settlement()->transmissions == 1 ? 1 : 0;
      within_two += mac.last_settlement()->transmissions <= 2 ? 1 : 0;
    }
    run.deliver_and_receive(t);
    for (MixedCriticalityMac& mac : run.macs) {
      if (mac.queue_length(kCoverage) < 2) mac.queue(kCoverage, message(1), t);
    }
  }
  const double n = static_cast<double>(messages);
  const double p1 = std::pow(p * p, 9);
  const double p2 = std::pow(1 - std::pow(1 - p * p, 2), 9);
  EXPECT_NEAR(static_cast<double>(one_round) / n, p1, 3 * std::sqrt(p1 * (1 - p1) / n)) << "p = " << p << ", n = " << n;
  EXPECT_NEAR(static_cast<double>(within_two) / n, p2, 3 * std::sqrt(p2 * (1 - p2) / n)) << "p = " << p;
}

TEST(MixedCriticalityMac, StatisticsOneRoundConfirmationAgreesWithTheClosedForm) {
  // p = 0.95: (0.9025)^9 = 0.397 (section 3.6); about 47000 messages, standard error 0.0023.
  expect_confirmation_statistics(0.95, 21);
  // p = 0.85: (0.7225)^9 = 0.0536; standard error about 0.0015.
  expect_confirmation_statistics(0.85, 22);
}

// ---------------------------------------------------------------------------------------------
// Configuration

std::string validation_error(const MixedCriticalitySettings& s, std::size_t nodes = kNodes) {
  try {
    s.validate(nodes);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MixedCriticalitySettings, DefaultsAreThePapersBuffersAndThreshold) {
  const MixedCriticalitySettings s;
  ASSERT_EQ(s.buffers.size(), 2u);
  EXPECT_EQ(s.buffers[0].name, "position");
  EXPECT_EQ(s.buffers[0].criticality, Criticality::kHi);
  EXPECT_EQ(s.buffers[0].ttl, Ticks(80));
  EXPECT_EQ(s.buffers[0].target_acks, 9u);
  EXPECT_EQ(s.buffers[1].name, "coverage");
  EXPECT_EQ(s.buffers[1].ttl, std::nullopt);
  EXPECT_EQ(s.threshold_a, 5.0);
  EXPECT_EQ(s.threshold_b, 0.5);
  EXPECT_EQ(s.expiry, ExpiryPolicy::kHiOnly);
  EXPECT_TRUE(s.slot_table.empty());
  EXPECT_EQ(validation_error(s), "no error");
}

TEST(MixedCriticalitySettings, ValidateNamesTheTomlKeyPath) {
  MixedCriticalitySettings s;
  s.buffers[1].target_acks = 0;
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[1].target_acks must be >= 1"));
  s.buffers[1].target_acks = 10;
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[1].target_acks must be <= 9"));
  s = {};
  s.buffers[1].name = "position";
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[1].name \"position\" is used twice"));
  s = {};
  s.buffers[0].ttl = Ticks(-1);
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[0].ttl_ticks must be >= 0"));
  s = {};
  s.threshold_b = -0.5;
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.switch_threshold_b must be finite and >= 0"));
  s = {};
  s.buffers.clear();
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers must list at least one buffer"));
  s = {};
  s.slot_table = SlotTable::one_slot_per_node(9);
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.slot_table has 9 rows but there are 10 nodes"));
  EXPECT_THAT(validation_error(MixedCriticalitySettings{}, 1025), HasSubstr("2..1024 nodes"));
}

TEST(MixedCriticalityMac, UnknownBufferNameIsAnErrorListingTheKnownOnes) {
  const MixedCriticalityMac mac(node(0), kNodes, {});
  EXPECT_EQ(mac.buffer_id("coverage"), kCoverage);
  try {
    (void)mac.buffer_id("velocity");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown MAC buffer \"velocity\" (buffers: position, coverage)"));
  }
}

TEST(ExpiryPolicy, ParsesItsTwoNames) {
  EXPECT_EQ(parse_expiry_policy("hi-only", "radio.mac.expiry"), ExpiryPolicy::kHiOnly);
  EXPECT_EQ(parse_expiry_policy("always", "radio.mac.expiry"), ExpiryPolicy::kAlways);
  EXPECT_EQ(to_string(ExpiryPolicy::kAlways), "always");
  EXPECT_THROW((void)parse_expiry_policy("sometimes", "radio.mac.expiry"), Error);
}

}  // namespace
}  // namespace mcswarm
