// Benchmarks of the radio: one tick of act + deliver + receive for 10 nodes, radio-only runs of
// 120000 ticks (a whole 1200 s experiment's worth of radio work), and the cost of one delivery
// draw with each link model.
//
// The setting is the paper's: 10 nodes (here on a line 0.5 m apart, so that HI, retransmissions
// and expiry all happen), the paper's link model at k = 1/4, the mixed-criticality MAC with the
// paper's buffers, and one message per node per second into each buffer. BM_RadioTick is the
// figure to hold against the whole-run budget (0.1 s per 120000 ticks = 0.83 us per tick for
// everything); BM_MediumDeliverAllSending is the worst case of the medium (every node sends).
//
// BM_DeliveryDraw/<model>: ten nodes at fixed random places in the paper's arena of seed 1 (its
// walls and obstacles are the obstacle model's scene) all send in every tick, the tick advancing,
// so one iteration is 10 senders x 9 receivers = 90 delivery draws: the link channel's PDR for each
// and the keyed draw. Items are draws, so 1 / items_per_second is a model's cost per draw.
#include <benchmark/benchmark.h>

#include <array>
#include <optional>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/radio/slot_medium.hpp"
#include "mcswarm/world/arena_generator.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {
namespace {

constexpr std::size_t kNodes = 10;

Payload message(std::uint8_t id) {
  Payload p;
  p.size = 4;
  p.bytes[0] = id;
  return p;
}

/// Nodes, their MACs and the medium, advanced one tick at a time in the simulation's order.
struct RadioOnly {
  std::size_t nodes;
  std::vector<MacProtocol> macs;
  SlotMedium medium;
  std::vector<Vec2> positions;
  std::vector<std::optional<Frame>> outgoing;
  std::vector<Reception> received;
  Tick now{0};
  std::uint64_t delivered = 0;

  explicit RadioOnly(const MacSettings& mac = MixedCriticalitySettings{}, std::size_t node_count = kNodes,
                     const LinkModel& link = PaperLinkModel::with_k(0.25))
      : nodes(node_count),
        medium(link, 1, node_count),
        positions(line_layout(node_count, 0.5)),
        outgoing(node_count),
        received(node_count) {
    for (std::size_t i = 0; i < nodes; ++i) macs.emplace_back(NodeId(static_cast<std::uint16_t>(i)), nodes, mac);
  }

  void tick() {
    ++now;
    for (std::size_t i = 0; i < nodes; ++i) outgoing[i] = macs[i].act(now);
    medium.deliver(now, outgoing, positions, received);
    for (std::size_t i = 0; i < nodes; ++i) {
      if (macs[i].receive(now, received[i])) ++delivered;
      // One message per second into each buffer, nodes staggered by 10 ticks.
      if ((now.count() + static_cast<std::int64_t>(10 * i)) % 100 == 0) {
        macs[i].queue(BufferId(0), message(1), now);
        macs[i].queue(BufferId(1), message(2), now);
      }
    }
  }
};

void BM_RadioTick(benchmark::State& state) {
  RadioOnly radio;
  for (int i = 0; i < 10000; ++i) radio.tick();  // past the start-up, queues at their working size
  for (auto _ : state) {
    radio.tick();
    benchmark::DoNotOptimize(radio.delivered);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RadioTick);

// The same tick with the other protocols (naive broadcast's and flooding's queues grow at this
// rate, as they do under the explorer; AirTight with its explorer buffers rate-limits them).
void BM_RadioTickWith(benchmark::State& state, const MacSettings& mac) {
  RadioOnly radio(mac);
  for (int i = 0; i < 10000; ++i) radio.tick();
  for (auto _ : state) {
    radio.tick();
    benchmark::DoNotOptimize(radio.delivered);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_RadioTickWith, naive_broadcast, MacSettings{NaiveBroadcastSettings{}});
BENCHMARK_CAPTURE(BM_RadioTickWith, airtight, MacSettings{AirTightSettings{}});
BENCHMARK_CAPTURE(BM_RadioTickWith, flooding, MacSettings{FloodingSettings{}});

// The mixed-criticality tick for 10 to 1000 nodes (acks from every peer, perfect links, 0.5 m
// apart on a line): items are node-ticks, so items_per_second compares the cost per node.
void BM_RadioTickNodes(benchmark::State& state) {
  const auto nodes = static_cast<std::size_t>(state.range(0));
  MixedCriticalitySettings mac;
  for (BufferSettings& b : mac.buffers) b.target_acks = static_cast<std::uint32_t>(nodes - 1);
  RadioOnly radio(mac, nodes, PerfectLink{});
  for (std::size_t i = 0; i < 2 * nodes; ++i) radio.tick();
  for (auto _ : state) {
    radio.tick();
    benchmark::DoNotOptimize(radio.delivered);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RadioTickNodes)->Arg(10)->Arg(100)->Arg(1000);

void BM_RadioOnlyRun120000Ticks(benchmark::State& state) {
  for (auto _ : state) {
    RadioOnly radio;
    for (int i = 0; i < 120000; ++i) radio.tick();
    benchmark::DoNotOptimize(radio.delivered);
  }
}
BENCHMARK(BM_RadioOnlyRun120000Ticks)->Unit(benchmark::kMillisecond);

void BM_RadioExperiment1200s(benchmark::State& state) {
  RadioExperimentConfig config;
  config.positions = line_layout(kNodes, 0.5);
  config.link = PaperLinkModel::with_k(0.25);
  config.duration = seconds_to_ticks(1200);
  for (auto _ : state) benchmark::DoNotOptimize(run_radio_experiment(config));
}
BENCHMARK(BM_RadioExperiment1200s)->Unit(benchmark::kMillisecond);

void BM_MediumDeliverAllSending(benchmark::State& state) {
  SlotMedium medium(PaperLinkModel::with_k(0.25), 1, kNodes);
  const std::vector<Vec2> positions = line_layout(kNodes, 0.5);
  std::array<std::optional<Frame>, kNodes> outgoing{};
  for (std::size_t i = 0; i < kNodes; ++i) outgoing[i] = Frame{.sender = NodeId(static_cast<std::uint16_t>(i)), .payload = message(1)};
  std::array<Reception, kNodes> received{};
  Tick t{0};
  for (auto _ : state) {
    medium.deliver(++t, outgoing, positions, received);
    benchmark::DoNotOptimize(received);
  }
}
BENCHMARK(BM_MediumDeliverAllSending);

void BM_DeliveryDraw(benchmark::State& state, const LinkModel& link) {
  const StaticScene scene(generate_arena(1));
  SlotMedium medium(link, LinkEnvironment{.seed = 1, .node_count = kNodes, .scene = &scene});
  RandomStream random(stream_key(1, StreamKind::kNodePlacement, 99));
  std::vector<Vec2> positions;
  for (std::size_t i = 0; i < kNodes; ++i) positions.push_back({random.uniform(-2.8, 2.8), random.uniform(-2.8, 2.8)});
  std::array<std::optional<Frame>, kNodes> outgoing{};
  for (std::size_t i = 0; i < kNodes; ++i) outgoing[i] = Frame{.sender = NodeId(static_cast<std::uint16_t>(i)), .payload = message(1)};
  std::array<Reception, kNodes> received{};
  Tick t{0};
  for (auto _ : state) {
    medium.deliver(++t, outgoing, positions, received);
    benchmark::DoNotOptimize(received);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kNodes * (kNodes - 1)));
}
BENCHMARK_CAPTURE(BM_DeliveryDraw, paper, LinkModel(PaperLinkModel::with_k(0.25)));
BENCHMARK_CAPTURE(BM_DeliveryDraw, perfect, LinkModel(PerfectLink{}));
BENCHMARK_CAPTURE(BM_DeliveryDraw, unit_disc, LinkModel(UnitDiscLink{.range = 4.0, .pdr = 0.9}));
BENCHMARK_CAPTURE(BM_DeliveryDraw, log_distance, LinkModel(LogDistanceLink{}));
BENCHMARK_CAPTURE(BM_DeliveryDraw, log_distance_no_shadowing, LinkModel(LogDistanceLink{.shadowing_sigma_db = 0.0}));
BENCHMARK_CAPTURE(BM_DeliveryDraw, obstacle, LinkModel(ObstacleLink{}));
BENCHMARK_CAPTURE(BM_DeliveryDraw, gilbert_elliott, LinkModel(GilbertElliottLink{}));
BENCHMARK_CAPTURE(BM_DeliveryDraw, trace,
                  LinkModel(MeasuredTraceLink{.source = "", .points = {{0.5, 0.95}, {2, 0.9}, {4, 0.6}, {6, 0.3}, {8.5, 0.1}}}));

}  // namespace
}  // namespace mcswarm
