// Determinism of the radio with every link model and every MAC protocol: the same seed gives the
// same bytes whether the runs execute one after another on one thread or side by side on several,
// and a copy of a run made halfway (medium, link channel and MACs) has the same future.
//
// Each run is eight nodes moving on circles through an arena with walls and obstacles (so that
// distances, shadowing, obstacle crossings and bursts all change over time), every node queueing
// traffic into every buffer, for 3000 ticks; its fingerprint hashes every reception (sender,
// payload, flood step, ack) and the final MAC counters.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mcswarm/core/random.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/radio/slot_medium.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {
namespace {

constexpr std::size_t kNodes = 8;

Arena arena_with_obstacles() {
  Arena arena;
  arena.walls = {Box{"wall-east", {3.0, 0.0}, {0.01, 6.0}, 0}, Box{"wall-west", {-3.0, 0.0}, {0.01, 6.0}, 0},
                 Box{"wall-north", {0.0, 3.0}, {6.0, 0.01}, 0}, Box{"wall-south", {0.0, -3.0}, {6.0, 0.01}, 0},
                 Box{"wall-inner", {0.0, 1.0}, {2.0, 0.05}, 20}};
  arena.obstacles = {Cylinder{"c0", {1.2, -1.0}, 0.3}, Box{"b0", {-1.5, -0.5}, {0.4, 0.8}, 45}};
  return arena;
}

std::vector<std::pair<std::string, LinkModel>> every_link_model() {
  return {{"paper", PaperLinkModel::with_k(0.5)},
          {"perfect", PerfectLink{}},
          {"unit-disc", UnitDiscLink{.range = 3.0, .pdr = 0.8}},
          {"log-distance", LogDistanceLink{.tx_power_dbm = -32.0}},
          {"obstacle", ObstacleLink{.propagation = {.tx_power_dbm = -28.0}, .wall_loss_db = 8.0, .obstacle_loss_db = 4.0}},
          {"gilbert-elliott", GilbertElliottLink{.good = PaperLinkModel::with_k(0.5), .bad_pdr_factor = 0.1,
                                                 .mean_good_s = 0.5, .mean_bad_s = 0.1}},
          {"trace", MeasuredTraceLink{.source = "", .points = {{0.0, 0.97}, {2.0, 0.8}, {4.0, 0.3}, {6.0, 0.0}}}}};
}

std::vector<std::pair<std::string, MacSettings>> every_mac() {
  MixedCriticalitySettings mixed;
  for (BufferSettings& b : mixed.buffers) b.target_acks = kNodes - 1;
  AirTightSettings airtight;
  airtight.buffers[0].period = Ticks(400);
  airtight.buffers[1].period = Ticks(150);
  return {{"mixed-criticality", mixed}, {"naive-broadcast", NaiveBroadcastSettings{}}, {"airtight", airtight},
          {"flooding", FloodingSettings{}}};
}

/// One run's changing state: nodes' MACs and the medium with its channel.
struct RadioRun {
  std::vector<MacProtocol> macs;
  SlotMedium medium;
  std::vector<std::optional<Frame>> out = std::vector<std::optional<Frame>>(kNodes);
  std::vector<Reception> in = std::vector<Reception>(kNodes);
  std::vector<Vec2> positions = std::vector<Vec2>(kNodes);
  std::uint64_t fingerprint = 0;
  std::int64_t now = 0;

  RadioRun(const LinkModel& link, const MacSettings& mac, const StaticScene& scene, std::uint64_t seed)
      : medium(link, LinkEnvironment{.seed = seed, .node_count = kNodes, .scene = &scene}) {
    for (std::size_t i = 0; i < kNodes; ++i) macs.emplace_back(NodeId(static_cast<std::uint16_t>(i)), kNodes, mac);
  }
  RadioRun(const RadioRun& other)
      : macs(other.macs), medium(other.medium), out(other.out), in(other.in), positions(other.positions),
        fingerprint(other.fingerprint), now(other.now) {
    refer_receptions_to(in, out);
  }
  RadioRun& operator=(const RadioRun&) = delete;

  void fold(std::uint64_t value) { fingerprint = mix64(fingerprint ^ (value + 0x9e3779b97f4a7c15ULL)); }

  void step() {
    const Tick t(++now);
    for (std::size_t i = 0; i < kNodes; ++i) {
      // Node i circles round its own centre, at its own speed and radius, inside the arena.
      const double angle = 0.002 * static_cast<double>(now) * (1.0 + 0.1 * static_cast<double>(i));
      const Vec2 centre{-2.0 + 0.55 * static_cast<double>(i), 0.3 * std::sin(static_cast<double>(i))};
      positions[i] = centre + Vec2{std::cos(angle), std::sin(angle)} * (0.3 + 0.1 * static_cast<double>(i % 4));
      out[i] = macs[i].act(t);
    }
    medium.deliver(t, out, positions, in);
    for (std::size_t i = 0; i < kNodes; ++i) {
      const Reception& r = in[i];
      fold(r.frame ? 1000 + r.frame->sender.index() * 7 + r.frame->payload.bytes[0] : 0);
      fold(static_cast<std::uint64_t>(r.transmitted) * 2 + static_cast<std::uint64_t>(r.acked) + 4 * r.flood_step);
      if (const auto got = macs[i].receive(t, r)) fold(got->sender.index() + 100 * got->payload.bytes[0]);
      for (std::size_t b = 0; b < macs[i].buffer_count(); ++b) {
        if ((now + static_cast<std::int64_t>(13 * i + 29 * b)) % (60 + 40 * static_cast<std::int64_t>(b)) == 0) {
          Payload p;
          p.size = 2;
          p.bytes[0] = static_cast<std::uint8_t>(now % 251);
          p.bytes[1] = static_cast<std::uint8_t>(i);
          fold(macs[i].queue(BufferId(static_cast<std::uint8_t>(b)), p, t) ? 1 : 2);
        }
      }
    }
  }
  [[nodiscard]] std::uint64_t finish() {
    for (const MacProtocol& mac : macs) {
      const MacCounters& c = mac.counters();
      for (std::uint64_t v : {c.payload_frames_sent, c.retransmissions, c.noop_frames_sent, c.messages_confirmed,
                              c.messages_expired, c.messages_flushed, c.messages_refused, c.ticks_in_hi}) {
        fold(v);
      }
    }
    fold(medium.collisions());
    return fingerprint;
  }
};

struct Case {
  std::string name;
  LinkModel link;
  MacSettings mac;
  std::uint64_t seed;
};

std::vector<Case> every_case() {
  std::vector<Case> cases;
  for (const auto& [link_name, link] : every_link_model()) {
    for (const auto& [mac_name, mac] : every_mac()) {
      for (std::uint64_t seed : {1u, 2u}) cases.push_back({link_name + " + " + mac_name, link, mac, seed});
    }
  }
  return cases;
}

std::uint64_t run_case(const Case& c, const StaticScene& scene) {
  RadioRun run(c.link, c.mac, scene, c.seed);
  for (int i = 0; i < 3000; ++i) run.step();
  return run.finish();
}

/// Fingerprints of every case, computed by `threads` workers taking cases from a shared counter.
std::vector<std::uint64_t> fingerprints(const std::vector<Case>& cases, const StaticScene& scene, unsigned threads) {
  std::vector<std::uint64_t> result(cases.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < cases.size(); i = next++) result[i] = run_case(cases[i], scene);
  };
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < threads; ++w) pool.emplace_back(worker);
  for (std::thread& thread : pool) thread.join();
  return result;
}

TEST(RadioDeterminism, EveryLinkModelAndProtocolGivesTheSameBytesOnOneThreadAndOnFour) {
  const StaticScene scene(arena_with_obstacles());
  const std::vector<Case> cases = every_case();
  const std::vector<std::uint64_t> one = fingerprints(cases, scene, 1);
  const std::vector<std::uint64_t> four = fingerprints(cases, scene, 4);
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(one[i], four[i]) << cases[i].name << " seed " << cases[i].seed;
  // And the fingerprints see something: the two seeds of every combination with random draws differ
  // (the perfect link draws nothing, so its runs do not depend on the seed).
  for (std::size_t i = 0; i + 1 < cases.size(); i += 2) {
    if (cases[i].name.starts_with("perfect")) {
      EXPECT_EQ(one[i], one[i + 1]) << cases[i].name;
    } else {
      EXPECT_NE(one[i], one[i + 1]) << cases[i].name;
    }
  }
}

TEST(RadioDeterminism, ACopyMadeHalfwayHasTheSameFuture) {
  const StaticScene scene(arena_with_obstacles());
  for (const Case& c : every_case()) {
    if (c.seed != 1) continue;
    RadioRun run(c.link, c.mac, scene, c.seed);
    for (int i = 0; i < 1500; ++i) run.step();
    RadioRun copy = run;
    for (int i = 0; i < 1500; ++i) run.step();
    for (int i = 0; i < 1500; ++i) copy.step();
    const std::uint64_t original = run.finish();
    EXPECT_EQ(original, copy.finish()) << c.name;
    EXPECT_EQ(original, run_case(c, scene)) << c.name;  // and a run that was never copied agrees
  }
}

}  // namespace
}  // namespace mcswarm
