// Tests of radio/airtight_mac: the binomial fault model against hand-worked and independently
// computed quantiles, the response-time analysis (fixed points worked by hand), scripted scenarios
// slot by slot (unicast copies per peer, acks checked the tick after sending, release jitter
// control, the switch to HI, drops in HI, the idle slot), the MAC on the real medium, and
// validation messages.
//
// The scripted scenarios use a ScriptedUnicastNetwork: N nodes with one slot per node (node i
// sends in ticks t = i + 1, i + 1 + N, ...), in which the test decides which frames reach which
// node and which MAC acks get back.
#include "mcswarm/radio/airtight_mac.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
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

NodeId node(std::size_t i) { return NodeId(static_cast<std::uint16_t>(i)); }

// --- the fault model ---------------------------------------------------------------------------

// The reference's LO and HI assumptions: p = 0.99 / (1 + (0.5 / 3)^2) = 0.963243 (confidence
// 0.999) and p = 0.792 (0.99999). FaultModel(n) for n = 0..29, computed in Python by summing
// comb(n, k) f^k (1 - f)^(n - k) until it reaches the confidence (f = 1 - p^2).
constexpr std::array<std::uint32_t, 30> kLo{0, 1, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 5, 5, 6, 6, 6, 6, 6, 6, 7, 7, 7, 7, 7, 7};
constexpr std::array<std::uint32_t, 30> kHiOnly{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 11, 12, 13, 13, 14, 15, 15, 16, 17, 17, 18, 19, 19, 20, 20, 21, 22, 22};

TEST(BinomialFaultModel, SmallCasesByHand) {
  // f = 1 - 0.963243^2 = 0.072163. n = 1: P[B <= 0] = 1 - f = 0.9278 < 0.999, so 1.
  // n = 2: P[B <= 1] = 1 - f^2 = 0.99479 < 0.999, so 2. n = 3: P[B <= 2] = 1 - f^3 = 0.999624, so 2.
  const double p = 0.99 / (1.0 + (0.5 / 3.0) * (0.5 / 3.0));
  EXPECT_NEAR(p, 0.963243, 1e-6);
  BinomialFaultModel lo(p, 0.999);
  EXPECT_EQ(lo.max_failures(0), 0u);
  EXPECT_EQ(lo.max_failures(1), 1u);
  EXPECT_EQ(lo.max_failures(2), 2u);
  EXPECT_EQ(lo.max_failures(3), 2u);
  // A perfect link never fails: 0 whatever n.
  BinomialFaultModel perfect(1.0, 0.999);
  EXPECT_EQ(perfect.max_failures(1000), 0u);
}

TEST(BinomialFaultModel, AgreesWithTheReferenceQuantilesStepByStepAndAfterJumps) {
  const AirTightSettings s;
  BinomialFaultModel lo(s.lo_assumed_pdr, s.lo_confidence);
  BinomialFaultModel hi(s.hi_assumed_pdr, s.hi_confidence);
  for (std::uint32_t n = 0; n < kLo.size(); ++n) {
    EXPECT_EQ(lo.max_failures(n), kLo[n]) << n;
    EXPECT_EQ(hi.max_failures(n), kHiOnly[n]) << n;
  }
  // Asked for a smaller n it starts again; jumps give the same values as steps.
  for (std::uint32_t n : {5u, 29u, 2u, 17u, 0u, 12u}) {
    EXPECT_EQ(lo.max_failures(n), kLo[n]) << n;
    EXPECT_EQ(hi.max_failures(n), kHiOnly[n]) << n;
  }
}

TEST(BinomialFaultModel, LawLargeBusyPeriodsStayNearTheNormalQuantile) {
  // For large n, B(n, f) is close to normal: the 0.999 quantile is about n f + 3.09 sqrt(n f (1 - f)).
  const AirTightSettings s;
  BinomialFaultModel lo(s.lo_assumed_pdr, s.lo_confidence);
  const double f = 1.0 - s.lo_assumed_pdr * s.lo_assumed_pdr;
  for (std::uint32_t n : {1000u, 10000u, 100000u}) {
    const double normal = n * f + 3.09 * std::sqrt(n * f * (1 - f));
    EXPECT_NEAR(lo.max_failures(n), normal, 0.02 * normal + 3) << n;
  }
}

// --- the analysis --------------------------------------------------------------------------------

TEST(AirTightAnalysis, TheExplorersBuffersForTenNodesWorkedByHand) {
  // One slot per node, L = 10: S(x) = 1 + 10 x. Position (HI, T = 300, 9 copies):
  //   LO: x = 9 + F_LO(9) = 13; 9 + F_LO(13) = 14; 9 + F_LO(14) = 14: R_LO = S(14) = 141.
  //   HI: x = 9 + F_HI(9) = 18 -> 9 + 15 = 24 -> 9 + 19 = 28 -> 9 + 22 = 31 -> 9 + F_HI(31) = 33 -> 33
  //   (F_HI(33) = 24, computed as above): R_HI = S(33) = 331.
  // Coverage (HI, T = 100, 9 copies) with position above it: LO: x = 9 + F_LO(x) + 9 ceil(S(x) / 300)
  //   converges at x = 25 (9 + 7 + 9 * ceil(251 / 300)): R_LO = 251; HI at x = 89: R_HI = 891.
  const std::vector<AirTightResponseTimes> times = airtight_response_times(AirTightSettings{}, node(0), 10);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(times[0], (AirTightResponseTimes{.lo = Ticks(141), .hi = Ticks(331)}));
  EXPECT_EQ(times[1], (AirTightResponseTimes{.lo = Ticks(251), .hi = Ticks(891)}));
}

AirTightSettings one_flow_to(std::size_t recipient, Criticality criticality = Criticality::kHi, Ticks period = Ticks(200)) {
  AirTightSettings s;
  s.buffers = {{.name = "flow", .criticality = criticality, .period = period, .recipient = node(recipient)}};
  return s;
}

TEST(AirTightAnalysis, AReferenceFlowOfOneCopyByHand) {
  // Four nodes, one flow to node 3: c = 1, S(x) = 1 + 4 x.
  //   LO: x = 1 + F_LO(1) = 2 -> 1 + F_LO(2) = 3 -> 1 + F_LO(3) = 3: R_LO = S(3) = 13.
  //   HI: F_HI(x) = x up to x = 11, so x = 1 + F_HI(x) climbs to 12 = 1 + F_HI(12): R_HI = S(12) = 49.
  const std::vector<AirTightResponseTimes> times = airtight_response_times(one_flow_to(3), node(0), 4);
  EXPECT_EQ(times[0], (AirTightResponseTimes{.lo = Ticks(13), .hi = Ticks(49)}));
  // The recipient itself sends nothing into the flow: no response time.
  EXPECT_EQ(airtight_response_times(one_flow_to(3), node(3), 4)[0], AirTightResponseTimes{});
  // A LO flow has no R_HI.
  EXPECT_EQ(airtight_response_times(one_flow_to(3, Criticality::kLo), node(0), 4)[0], (AirTightResponseTimes{.lo = Ticks(13)}));
}

std::string validation_error(const AirTightSettings& s, std::size_t nodes = 10) {
  try {
    s.validate(nodes, "radio.mac");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(AirTightAnalysis, AnUnschedulableBufferIsAnErrorNamingIt) {
  // Position's 9 copies need 13 slots at least: a period of 12 ticks cannot hold them.
  AirTightSettings s;
  s.buffers[0].period = Ticks(12);
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[0] \"position\" is unschedulable at node 0"));
  // Every message to each of 1023 peers cannot fit 300 ticks either.
  EXPECT_THAT(validation_error(AirTightSettings{}, 1024), HasSubstr("1023 unicast copies"));
  EXPECT_EQ(validation_error(AirTightSettings{}), "no error");
}

// --- scripted scenarios ------------------------------------------------------------------------

/// Whether a frame from s reaches r in tick t; whether r's MAC ack reaches s.
using LinkScript = std::function<bool(std::int64_t, std::size_t, std::size_t)>;
const LinkScript kAlways = [](std::int64_t, std::size_t, std::size_t) { return true; };
const LinkScript kNever = [](std::int64_t, std::size_t, std::size_t) { return false; };

class ScriptedUnicastNetwork {
 public:
  ScriptedUnicastNetwork(const AirTightSettings& settings, std::size_t nodes) : sent_(nodes), got_(nodes) {
    for (std::size_t i = 0; i < nodes; ++i) macs_.emplace_back(node(i), nodes, settings);
  }
  AirTightMac& operator[](std::size_t i) { return macs_[i]; }
  [[nodiscard]] const std::optional<Frame>& sent(std::size_t i) const { return sent_[i]; }
  [[nodiscard]] const std::optional<ReceivedMessage>& got(std::size_t i) const { return got_[i]; }
  [[nodiscard]] std::int64_t now() const { return t_; }

  void step(const LinkScript& frame_reaches, const LinkScript& ack_returns = kAlways) {
    ++t_;
    const Tick t(t_);
    std::optional<std::size_t> sender;
    for (std::size_t i = 0; i < macs_.size(); ++i) {
      sent_[i] = macs_[i].act(t);
      if (sent_[i]) sender = i;
    }
    std::vector<Reception> in(macs_.size());
    if (sender) {
      const Frame& frame = *sent_[*sender];
      in[*sender].transmitted = true;
      for (std::size_t r = 0; r < macs_.size(); ++r) {
        if (r != *sender && frame_reaches(t_, *sender, r)) in[r].frame = FrameRef(frame);
      }
      const std::size_t to = frame.receiver.index();
      in[*sender].acked = in[to].frame.has_value() && ack_returns(t_, *sender, to);
    }
    for (std::size_t i = 0; i < macs_.size(); ++i) got_[i] = macs_[i].receive(t, in[i]);
  }
  void run_until(std::int64_t last, const LinkScript& frame_reaches, const LinkScript& ack_returns = kAlways) {
    while (t_ < last) step(frame_reaches, ack_returns);
  }

 private:
  std::vector<AirTightMac> macs_;
  std::int64_t t_ = 0;
  std::vector<std::optional<Frame>> sent_;
  std::vector<std::optional<ReceivedMessage>> got_;
};

AirTightSettings one_buffer_to_all(Criticality criticality = Criticality::kHi, Ticks period = Ticks(200)) {
  AirTightSettings s;
  s.buffers = {{.name = "data", .criticality = criticality, .period = period, .recipient = std::nullopt}};
  return s;
}

const BufferId kFirst(0);

TEST(AirTightMac, ScenarioAMessageToEveryPeerGoesAsOneUnicastCopyPerPeerInIdOrder) {
  // Four nodes; node 2 queues M before tick 1. Its own slots are t = 3, 7, 11: one copy each, to
  // nodes 0, 1, 3 in turn. Each arrives only at its recipient's MAC (the others overhear it).
  ScriptedUnicastNetwork net(one_buffer_to_all(), 4);
  EXPECT_TRUE(net[2].queue(kFirst, message(5), Tick(0)));
  EXPECT_EQ(net[2].queue_length(kFirst), 3u);
  EXPECT_EQ(net[2].buffer_counters(kFirst).queued, 3u);  // counters count copies
  std::vector<std::size_t> recipients;
  for (std::int64_t t = 1; t <= 12; ++t) {
    net.step(kAlways);
    for (std::size_t i = 0; i < 4; ++i) {
      if (net.sent(i)) {
        EXPECT_EQ(i, 2u) << t;
        EXPECT_EQ(t % 4, 3) << "node 2 sends in its own slots only";
        EXPECT_EQ(net.sent(i)->addressing, Addressing::kUnicast);
        recipients.push_back(net.sent(i)->receiver.index());
        for (std::size_t r = 0; r < 4; ++r) {
          if (r == i) continue;
          EXPECT_EQ(net.got(r).has_value(), r == net.sent(i)->receiver.index()) << t << " " << r;
        }
      }
    }
  }
  EXPECT_EQ(recipients, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_EQ(net[2].buffer_counters(kFirst).confirmed, 3u);
  EXPECT_EQ(net[2].queue_length(kFirst), 0u);
}

TEST(AirTightMac, ScenarioTheAckIsCheckedInTheTickAfterSending) {
  // Node 0 sends its copy to node 1 at t = 1; at t = 2 (not an own slot) the ack settles it.
  ScriptedUnicastNetwork net(one_buffer_to_all(), 4);
  net[0].queue(kFirst, message(1), Tick(0));
  net.step(kAlways);  // t = 1
  EXPECT_FALSE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].busy(), 1u);
  net.step(kAlways);  // t = 2
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kConfirmed);
  EXPECT_EQ(net[0].last_settlement()->settle_tick, Tick(2));
  EXPECT_EQ(net[0].last_settlement()->transmissions, 1u);
  EXPECT_EQ(net[0].failed(), 0u);
  // A lost ack: the copy to node 2 goes out at t = 5, its ack is lost, t = 6 counts a failure and
  // t = 9 sends the same copy again, which node 2 receives a second time.
  const LinkScript ack_lost_at_5 = [](std::int64_t t, std::size_t, std::size_t) { return t != 5; };
  net.run_until(5, kAlways, ack_lost_at_5);
  ASSERT_TRUE(net.sent(0).has_value());
  EXPECT_EQ(net.sent(0)->receiver, node(2));
  EXPECT_TRUE(net.got(2).has_value());
  net.step(kAlways, ack_lost_at_5);  // t = 6
  EXPECT_FALSE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].failed(), 1u);
  net.run_until(9, kAlways, ack_lost_at_5);
  ASSERT_TRUE(net.sent(0).has_value());
  EXPECT_EQ(net.sent(0)->receiver, node(2));
  EXPECT_TRUE(net.got(2).has_value());  // the duplicate
  EXPECT_EQ(net[0].counters().retransmissions, 1u);
  net.step(kAlways);  // t = 10: acked this time
  EXPECT_EQ(net[0].last_settlement()->transmissions, 2u);
}

TEST(AirTightMac, ScenarioReleaseJitterControlSpacesMessagesByThePeriod) {
  // Period 20 ticks, one flow to node 1 of 4. Three messages queued at t = 0 get queue times 0, 20
  // and 40; node 0's own slots are 1, 5, 9, ...: the second goes out at 21, the third at 41, and
  // the own slots in between are idle (the busy period ends each time).
  ScriptedUnicastNetwork net(one_flow_to(1, Criticality::kHi, Ticks(20)), 4);
  for (std::uint8_t m = 1; m <= 3; ++m) net[0].queue(kFirst, message(m), Tick(0));
  std::vector<std::pair<std::int64_t, std::uint8_t>> sends;
  for (std::int64_t t = 1; t <= 48; ++t) {
    net.step(kAlways);
    if (net.sent(0)) {
      sends.emplace_back(t, net.sent(0)->payload.bytes[0]);
      EXPECT_EQ(net.sent(0)->queue_tick, Tick(20 * (net.sent(0)->payload.bytes[0] - 1)));
    }
    if (t == 17) {
      EXPECT_EQ(net[0].busy(), 0u);  // t = 17 was an idle own slot
    }
  }
  EXPECT_EQ(sends, (std::vector<std::pair<std::int64_t, std::uint8_t>>{{1, 1}, {21, 2}, {41, 3}}));
}

TEST(AirTightMac, ScenarioTheSwitchToHiComesWhenFailuresExceedTheLoFaultModel) {
  // No ack ever returns. Node 0 (of 4) sends at t = 1, 5, 9, ...; evaluation k (at t = 4k - 2)
  // has busy = failed = k: k > F_LO(k) first at k = 3 (F_LO(1..3) = 1, 2, 2), so t = 10 switches
  // to HI, emptying the LO buffer and refusing LO traffic from then on.
  AirTightSettings s = one_buffer_to_all();
  s.buffers.push_back({.name = "chatter", .criticality = Criticality::kLo, .period = Ticks(1000), .recipient = std::nullopt});
  ScriptedUnicastNetwork net(s, 4);
  const BufferId chatter = net[0].buffer_id("chatter");
  net[0].queue(kFirst, message(1), Tick(0));
  net[0].queue(chatter, message(2), Tick(0));
  net.run_until(9, kAlways, kNever);
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  EXPECT_EQ(net[0].failed(), 2u);
  net.step(kAlways, kNever);  // t = 10
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);
  EXPECT_EQ(net[0].failed(), 3u);
  EXPECT_EQ(net[0].busy(), 3u);
  EXPECT_EQ(net[0].counters().switches_to_hi, 1u);
  EXPECT_EQ(net[0].queue_length(chatter), 0u);
  EXPECT_EQ(net[0].buffer_counters(chatter).flushed, 3u);  // its three copies
  EXPECT_FALSE(net[0].queue(chatter, message(3), Tick(10)));
  EXPECT_EQ(net[0].buffer_counters(chatter).refused, 3u);
  EXPECT_EQ(net[0].last_hi_tick(), Tick(10));
}

TEST(AirTightMac, ScenarioInHiAHeadIsDroppedOnceFailuresExceedTheHiModelAndItIsRHiOld) {
  // One HI flow to node 3 of 4 (R_HI = 49, see the analysis test), no ack ever. Evaluation k at
  // t = 4k - 2: failed = busy = k exceeds F_HI(k) first at k = 12 (F_HI(12) = 11), at t = 46, but
  // the head is 46 < 49 ticks old; at k = 13, t = 50, failed 13 > F_HI(13) = 12 and it is 50 old:
  // dropped. The next message goes out at the next own slot, t = 53.
  ScriptedUnicastNetwork net(one_flow_to(3), 4);
  ASSERT_EQ(net[0].response_times(kFirst).hi, Ticks(49));
  net[0].queue(kFirst, message(1), Tick(0));
  net[0].queue(kFirst, message(2), Tick(0));  // released at 200 (the period)
  net.run_until(46, kAlways, kNever);
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);
  EXPECT_FALSE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].failed(), 12u);
  net.run_until(50, kAlways, kNever);
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kExpired);
  EXPECT_EQ(net[0].last_settlement()->transmissions, 13u);
  EXPECT_EQ(net[0].queue_length(kFirst), 1u);
}

TEST(AirTightMac, ScenarioAnIdleOwnSlotEndsTheBusyPeriodAndHi) {
  // As in the switch scenario, HI from t = 10; from t = 11 on every ack returns, so the HI head is
  // confirmed at t = 14 (sent at 13) and the slot at t = 17 finds nothing: LO again, counters 0.
  ScriptedUnicastNetwork net(one_flow_to(1), 4);
  net[0].queue(kFirst, message(1), Tick(0));
  net.run_until(10, kAlways, kNever);
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);
  net.run_until(14, kAlways, kAlways);
  ASSERT_TRUE(net[0].last_settlement().has_value());
  EXPECT_EQ(net[0].last_settlement()->outcome, Settlement::Outcome::kConfirmed);
  EXPECT_EQ(net[0].criticality(), Criticality::kHi);  // a success resets nothing
  net.run_until(17, kAlways);
  EXPECT_FALSE(net.sent(0).has_value());
  EXPECT_EQ(net[0].criticality(), Criticality::kLo);
  EXPECT_EQ(net[0].busy(), 0u);
  EXPECT_EQ(net[0].failed(), 0u);
  EXPECT_EQ(net[0].counters().switches_to_lo, 1u);
}

TEST(AirTightMac, ScenarioTheRecipientOfAFlowSendsNothingIntoIt) {
  ScriptedUnicastNetwork net(one_flow_to(2), 4);
  EXPECT_TRUE(net[2].queue(kFirst, message(1), Tick(0)));
  EXPECT_EQ(net[2].queued_messages(), 0u);
  EXPECT_EQ(net[2].buffer_counters(kFirst).queued, 0u);
}

// --- on the real medium ------------------------------------------------------------------------

TEST(AirTightMac, OnTheMediumEveryCopyIsSettledAndCountersAddUp) {
  // Ten nodes 0.5 m apart, k = 1/4, the explorer's buffers, one message per node every 300 ticks
  // into position and every 100 into coverage (their periods): every accepted copy is confirmed,
  // expired, flushed or still queued at the end.
  constexpr std::size_t kNodes = 10;
  const AirTightSettings settings;
  std::vector<MacProtocol> macs;
  for (std::size_t i = 0; i < kNodes; ++i) macs.emplace_back(node(i), kNodes, settings);
  SlotMedium medium(PaperLinkModel::with_k(0.25), 4, kNodes);
  std::vector<Vec2> positions;
  for (std::size_t i = 0; i < kNodes; ++i) positions.push_back({0.5 * static_cast<double>(i), 0.0});
  std::vector<std::optional<Frame>> out(kNodes);
  std::vector<Reception> in(kNodes);
  std::uint64_t delivered = 0;
  for (std::int64_t tc = 1; tc <= 30000; ++tc) {
    const Tick t(tc);
    for (std::size_t i = 0; i < kNodes; ++i) out[i] = macs[i].act(t);
    medium.deliver(t, out, positions, in);
    for (std::size_t i = 0; i < kNodes; ++i) {
      if (const auto got = macs[i].receive(t, in[i])) {
        ++delivered;
        EXPECT_NE(got->sender, node(i));
      }
      if ((tc + static_cast<std::int64_t>(i)) % 300 == 0) (void)macs[i].queue(BufferId(0), message(1), t);
      if ((tc + static_cast<std::int64_t>(i)) % 100 == 0) (void)macs[i].queue(BufferId(1), message(2), t);
    }
  }
  std::uint64_t confirmed = 0;
  for (const MacProtocol& mac : macs) {
    std::uint64_t settled = 0, queued = 0;
    for (std::size_t b = 0; b < 2; ++b) {
      const BufferCounters& c = mac.buffer_counters(BufferId(static_cast<std::uint8_t>(b)));
      settled += c.confirmed + c.expired + c.flushed;
      queued += c.queued;
    }
    EXPECT_EQ(queued, settled + mac.queued_messages());
    confirmed += mac.counters().messages_confirmed;
  }
  EXPECT_GT(confirmed, 1000u);
  EXPECT_GE(delivered, confirmed);  // every confirmed copy was received at least once
}

// --- validation --------------------------------------------------------------------------------

TEST(AirTightSettings, DefaultsAreTheReferencesFaultModelAndTheExplorersBuffers) {
  const AirTightSettings s;
  EXPECT_NEAR(s.lo_assumed_pdr, 0.963243, 1e-6);
  EXPECT_EQ(s.hi_assumed_pdr, 0.792);
  ASSERT_EQ(s.buffers.size(), 2u);
  EXPECT_EQ(s.buffers[0].name, "position");
  EXPECT_EQ(s.buffers[1].name, "coverage");
  EXPECT_FALSE(s.buffers[0].recipient.has_value());
  EXPECT_EQ(mac_name(MacSettings{s}), "airtight");
  EXPECT_EQ(MacProtocol(node(3), 10, s).buffer_id("coverage"), BufferId(1));
}

TEST(AirTightSettings, ValidateNamesTheKey) {
  AirTightSettings s;
  s.buffers[1].name = "position";
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[1].name \"position\" is used twice"));
  s = {};
  s.buffers[0].period = Ticks(0);
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[0].period_ticks must be >= 1"));
  s = {};
  s.buffers[1].recipient = node(10);
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.buffers[1].recipient must be a node 0..9"));
  s = {};
  s.lo_confidence = 1.0;
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.lo_confidence must be in (0, 1)"));
  s = {};
  s.hi_assumed_pdr = 0.0;
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.hi_assumed_pdr must be in (0, 1]"));
  s = {};
  s.slot_table = SlotTable::one_slot_per_node(10);
  s.slot_table.own_slots[4].clear();
  EXPECT_THAT(validation_error(s), HasSubstr("radio.mac.slot_table[4] owns no slot"));
  EXPECT_THAT(validation_error(AirTightSettings{}, 1), HasSubstr("2..1024 nodes"));
}

}  // namespace
}  // namespace mcswarm
