// Tests of radio/flooding_mac on the real medium, slot by slot: one flood per round from the
// round's owner, relayed hop by hop within the tick, buffer priority, repeats, idle rounds, no
// acks and no criticality, and validation messages.
#include "mcswarm/radio/flooding_mac.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

/// Flooding MACs on a chain 1 m apart with a unit disc of 1 m (PDR `pdr`): node k hears only its
/// neighbours k - 1 and k + 1, so a flood needs one relay step per hop.
class FloodChain {
 public:
  FloodChain(const FloodingSettings& settings, std::size_t nodes, double pdr = 1.0)
      : medium_(UnitDiscLink{.range = 1.0, .pdr = pdr}, 17, nodes), out_(nodes), in_(nodes), got_(nodes) {
    for (std::size_t i = 0; i < nodes; ++i) {
      macs_.emplace_back(node(i), nodes, settings);
      positions_.push_back({static_cast<double>(i), 0.0});
    }
  }
  FloodingMac& operator[](std::size_t i) { return macs_[i]; }
  [[nodiscard]] const std::optional<Frame>& sent(std::size_t i) const { return out_[i]; }
  [[nodiscard]] const std::optional<ReceivedMessage>& got(std::size_t i) const { return got_[i]; }
  [[nodiscard]] const Reception& reception(std::size_t i) const { return in_[i]; }

  void step() {
    const Tick t(++t_);
    for (std::size_t i = 0; i < macs_.size(); ++i) out_[i] = macs_[i].act(t);
    medium_.deliver(t, out_, positions_, in_);
    for (std::size_t i = 0; i < macs_.size(); ++i) got_[i] = macs_[i].receive(t, in_[i]);
  }

 private:
  std::vector<FloodingMac> macs_;
  SlotMedium medium_;
  std::vector<Vec2> positions_;
  std::vector<std::optional<Frame>> out_;
  std::vector<Reception> in_;
  std::vector<std::optional<ReceivedMessage>> got_;
  std::int64_t t_ = 0;
};

TEST(FloodingMac, ScenarioOneFloodPerRoundReachesTheWholeChainWithinTheTick) {
  // Six nodes, node 2 queues M before tick 1 and initiates in its round, t = 3: in that same tick
  // nodes 1 and 3 decode it in step 1, 0 and 4 in step 2, 5 in step 3; every one hands M over.
  FloodChain chain(FloodingSettings{}, 6);
  chain[2].queue(BufferId(0), message(9), Tick(0));
  chain.step();  // t = 1: node 0's round, nothing queued there: no flood
  chain.step();  // t = 2
  for (std::size_t i = 0; i < 6; ++i) EXPECT_FALSE(chain.sent(i).has_value()) << i;
  chain.step();  // t = 3
  ASSERT_TRUE(chain.sent(2).has_value());
  EXPECT_EQ(chain.sent(2)->addressing, Addressing::kFlood);
  EXPECT_EQ(chain.sent(2)->flood, FloodingSettings{}.shape());
  const std::array<std::uint8_t, 6> step{2, 1, 0, 1, 2, 3};
  for (std::size_t i = 0; i < 6; ++i) {
    if (i == 2) {
      EXPECT_FALSE(chain.got(i).has_value());
      EXPECT_TRUE(chain.reception(i).transmitted);
      continue;
    }
    ASSERT_TRUE(chain.got(i).has_value()) << i;
    EXPECT_EQ(chain.got(i)->sender, node(2));
    EXPECT_EQ(chain.got(i)->payload, message(9));
    EXPECT_EQ(chain.reception(i).flood_step, step[i]) << i;
  }
  EXPECT_EQ(chain[2].queued_messages(), 0u);  // a flood always goes out
  EXPECT_EQ(chain[2].counters().payload_frames_sent, 1u);
}

TEST(FloodingMac, ScenarioRelayStepsBoundTheFloodsReach) {
  // With 2 relay steps a flood from node 0 reaches nodes 1 and 2 only.
  FloodChain chain(FloodingSettings{.relay_steps = 2}, 5);
  chain[0].queue(BufferId(1), message(4), Tick(0));
  chain.step();  // t = 1
  EXPECT_TRUE(chain.got(1).has_value());
  EXPECT_TRUE(chain.got(2).has_value());
  EXPECT_FALSE(chain.got(3).has_value());
  EXPECT_FALSE(chain.got(4).has_value());
}

TEST(FloodingMac, ScenarioBuffersInPriorityOrderAndRepeatsInLaterRounds) {
  // Three nodes; node 1 (rounds t = 2, 5, 8, ...) queues C into coverage, then P into position,
  // with one repeat each: it floods P, P, C, C in t = 2, 5, 8, 11 and is idle at t = 14.
  FloodingSettings settings;
  settings.repeats = 1;
  FloodChain chain(settings, 3);
  chain[1].queue(chain[1].buffer_id("coverage"), message(2), Tick(0));
  chain[1].queue(chain[1].buffer_id("position"), message(1), Tick(0));
  EXPECT_EQ(chain[1].queued_messages(), 4u);
  std::vector<std::uint8_t> flooded;
  for (std::int64_t t = 1; t <= 15; ++t) {
    chain.step();
    if (chain.sent(1)) {
      EXPECT_EQ(t % 3, 2) << t;
      flooded.push_back(chain.sent(1)->payload.bytes[0]);
      EXPECT_TRUE(chain.got(0).has_value());
      EXPECT_TRUE(chain.got(2).has_value());
    }
  }
  EXPECT_EQ(flooded, (std::vector<std::uint8_t>{1, 1, 2, 2}));
  EXPECT_EQ(chain[1].counters().payload_frames_sent, 4u);
  EXPECT_EQ(chain[1].counters().retransmissions, 2u);
  EXPECT_EQ(chain[1].buffer_counters(BufferId(0)).queued, 1u);
}

TEST(FloodingMac, NeitherAcksNorCriticalityNorSettlements) {
  FloodChain chain(FloodingSettings{}, 4, 0.5);
  for (std::int64_t t = 1; t <= 400; ++t) {
    if (t % 4 == 0) chain[0].queue(BufferId(0), message(1), Tick(t));
    chain.step();
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(chain[i].criticality(), Criticality::kLo);
      EXPECT_FALSE(chain[i].last_settlement().has_value());
      EXPECT_FALSE(chain.reception(i).acked);
    }
  }
  EXPECT_EQ(chain[0].counters().messages_confirmed, 0u);
  EXPECT_FALSE(chain[0].last_hi_tick().has_value());
}

TEST(FloodingMac, LossyLinksAreHelpedByRelays) {
  // PDR 0.5 per hop on the chain: node 1 hears the initiator in step 1 with 1/2, else in step 3
  // (its second transmission) with 1/2, else from node 2 if node 2 got it... so it gets the flood
  // more often than one transmission would give it. Over 400 floods: clearly above 0.5.
  FloodChain chain(FloodingSettings{}, 3, 0.5);
  int got = 0;
  for (std::int64_t t = 1; t <= 1200; ++t) {
    if (t % 3 == 1) chain[0].queue(BufferId(0), message(1), Tick(t - 1));
    chain.step();
    if (t % 3 == 1 && chain.got(1)) ++got;
  }
  EXPECT_GT(got, 300);  // 1 - 0.5^3 = 0.875 from the initiator's three transmissions alone
}

TEST(FloodingSettings, ValidateNamesTheKey) {
  const auto error = [](const FloodingSettings& s) {
    try {
      s.validate(10, "radio.mac");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(FloodingSettings{}), "no error");
  EXPECT_THAT(error(FloodingSettings{.relay_steps = 0}), HasSubstr("radio.mac.relay_steps must be 1..200"));
  EXPECT_THAT(error(FloodingSettings{.transmissions = 101}), HasSubstr("radio.mac.transmissions must be 1..100"));
  EXPECT_THAT(error(FloodingSettings{.alignment = 1.5}), HasSubstr("radio.mac.alignment must be in [0, 1]"));
  EXPECT_THAT(error(FloodingSettings{.buffers = {"a", "a"}}), HasSubstr("radio.mac.buffers[1] \"a\" is used twice"));
  EXPECT_THAT(error(FloodingSettings{.repeats = 1001}), HasSubstr("radio.mac.repeats must be 0..1000"));
  EXPECT_EQ(mac_name(MacSettings{FloodingSettings{}}), "flooding");
}

}  // namespace
}  // namespace mcswarm
