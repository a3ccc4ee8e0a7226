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

/// Ten nodes, their MACs and the medium, advanced one tick at a time in the simulation's order.
struct RadioOnly {
  std::vector<MacProtocol> macs;
  SlotMedium medium{PaperLinkModel::with_k(0.25), 1, kNodes};
  std::vector<Vec2> positions = line_layout(kNodes, 0.5);
  std::array<std::optional<Frame>, kNodes> outgoing{};
  std::array<Reception, kNodes> received{};
  Tick now{0};
  std::uint64_t delivered = 0;

  RadioOnly() {
    for (std::size_t i = 0; i < kNodes; ++i) macs.emplace_back(NodeId(static_cast<std::uint16_t>(i)), kNodes, MixedCriticalitySettings{});
  }

  void tick() {
    ++now;
    for (std::size_t i = 0; i < kNodes; ++i) outgoing[i] = macs[i].act(now);
    medium.deliver(now, outgoing, positions, received);
    for (std::size_t i = 0; i < kNodes; ++i) {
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
