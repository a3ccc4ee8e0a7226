// Tests of radio/mac_protocol: the variant wrapper forwards to the protocol its settings select,
// and the per-tick calls (act, deliver, receive, queue) do not allocate once queues are warm.
#include "mcswarm/radio/mac_protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <new>
#include <optional>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/slot_medium.hpp"

// Counts every heap allocation of this test program (replacing the global operator new is the
// one portable way to see them). The replacements are never inlined: inlined into a caller, g++
// would see memory from the built-in operator new handed to std::free and warn
// (-Wmismatched-new-delete), not knowing that this operator new is the one that called malloc.
namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace mcswarm {
namespace {

Payload message(std::uint8_t id) {
  Payload p;
  p.size = 1;
  p.bytes[0] = id;
  return p;
}

TEST(MacProtocol, SettingsSelectTheProtocol) {
  EXPECT_EQ(MacProtocol(NodeId(0), 10, MixedCriticalitySettings{}).name(), "mixed-criticality");
  EXPECT_EQ(MacProtocol(NodeId(0), 10, NaiveBroadcastSettings{}).name(), "naive-broadcast");
  EXPECT_EQ(mac_name(MacSettings{NaiveBroadcastSettings{}}), "naive-broadcast");
  EXPECT_EQ(mac_name(MacSettings{MixedCriticalitySettings{}}), "mixed-criticality");
}

TEST(MacProtocol, ForwardsToTheMixedCriticalityMac) {
  // Node 2 of 10 (own slot t = 3): a queued message goes out at t = 3 and not before.
  MacProtocol mac(NodeId(2), 10, MixedCriticalitySettings{});
  EXPECT_EQ(mac.id(), NodeId(2));
  EXPECT_EQ(mac.buffer_count(), 2u);
  EXPECT_EQ(mac.buffer_name(BufferId(1)), "coverage");
  EXPECT_TRUE(mac.queue("position", message(5), Tick(0)));
  EXPECT_EQ(mac.queued_messages(), 1u);
  EXPECT_EQ(mac.buffer_counters(mac.buffer_id("position")).queued, 1u);
  EXPECT_FALSE(mac.act(Tick(1)).has_value());
  EXPECT_FALSE(mac.act(Tick(2)).has_value());
  const auto frame = mac.act(Tick(3));
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->payload, message(5));
  EXPECT_EQ(frame->sender, NodeId(2));
  EXPECT_EQ(mac.counters().payload_frames_sent, 1u);
  EXPECT_EQ(mac.criticality(), Criticality::kLo);
  EXPECT_FALSE(mac.last_hi_tick().has_value());
  EXPECT_FALSE(mac.last_settlement().has_value());
  // A payload from node 7 in tick 8 reaches the application.
  Frame incoming{.sender = NodeId(7), .payload = message(9), .buffer = BufferId(1), .queue_tick = Tick(4)};
  const auto got = mac.receive(Tick(8), Reception{.frame = incoming});
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->sender, NodeId(7));
  EXPECT_EQ(got->payload, message(9));
  EXPECT_EQ(got->buffer, BufferId(1));
  EXPECT_EQ(got->queue_tick, Tick(4));
  EXPECT_TRUE(std::holds_alternative<MixedCriticalityMac>(mac.alternative()));
  EXPECT_TRUE(std::get<MixedCriticalityMac>(mac.alternative()).pending_acks().test(7));
}

TEST(MacProtocol, ForwardsToTheNaiveBroadcastMac) {
  MacProtocol mac(NodeId(1), 3, NaiveBroadcastSettings{.repeats = 1});
  EXPECT_TRUE(mac.queue(mac.buffer_id("position"), message(1), Tick(0)));
  EXPECT_EQ(mac.queued_messages(), 2u);
  const auto frame = mac.act(Tick(1));
  ASSERT_TRUE(frame.has_value());
  EXPECT_TRUE(frame->clear_channel_assessment);
}

TEST(MacProtocol, ConstructionValidatesTheSettings) {
  MixedCriticalitySettings bad;
  bad.buffers[0].target_acks = 0;
  EXPECT_THROW(MacProtocol(NodeId(0), 10, bad), Error);
  EXPECT_THROW(validate(MacSettings{bad}, 10), Error);
  EXPECT_NO_THROW(validate(MacSettings{MixedCriticalitySettings{}}, 10));
  EXPECT_THROW((void)MacProtocol(NodeId(0), 10, MixedCriticalitySettings{}).buffer_id("nope"), Error);
}

TEST(MacProtocol, LawTheTickPathDoesNotAllocateOnceQueuesAreWarm) {
  // Ten nodes 0.5 m apart with k = 1/8 (queues stay short) and the paper's traffic rate: one
  // message per node per second into each buffer. 20000 ticks to warm up, then 20000 counted.
  constexpr std::size_t kNodes = 10;
  std::vector<MacProtocol> macs;
  for (std::size_t i = 0; i < kNodes; ++i) macs.emplace_back(NodeId(static_cast<std::uint16_t>(i)), kNodes, MixedCriticalitySettings{});
  SlotMedium medium(PaperLinkModel::with_k(0.125), 3, kNodes);
  std::vector<Vec2> positions;
  for (std::size_t i = 0; i < kNodes; ++i) positions.push_back({0.5 * static_cast<double>(i), 0.0});
  std::array<std::optional<Frame>, kNodes> outgoing{};
  std::array<Reception, kNodes> received{};
  std::size_t delivered = 0;
  const auto run = [&](std::int64_t from, std::int64_t to) {
    for (std::int64_t tc = from; tc <= to; ++tc) {
      const Tick t(tc);
      for (std::size_t i = 0; i < kNodes; ++i) outgoing[i] = macs[i].act(t);
      medium.deliver(t, outgoing, positions, received);
      for (std::size_t i = 0; i < kNodes; ++i) {
        if (macs[i].receive(t, received[i])) ++delivered;
        if ((tc + static_cast<std::int64_t>(10 * i)) % 100 == 0) {
          macs[i].queue(BufferId(0), message(1), t);
          macs[i].queue(BufferId(1), message(2), t);
        }
      }
    }
  };
  run(1, 20000);
  const std::size_t before = g_allocations.load();
  run(20001, 40000);
  EXPECT_EQ(g_allocations.load() - before, 0u);
  EXPECT_GT(delivered, 10000u);
}

}  // namespace
}  // namespace mcswarm
