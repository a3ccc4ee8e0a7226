// Tests of trace/trace_recorder.cpp: a recorded trace agrees with the run's own values, checked
// against what the test itself observes of the simulation (poses, receptions, MAC counters, final
// maps and goals, the per-second series), and survives the file format unchanged.
#include "mcswarm/trace/trace_recorder.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <map>

#include "mcswarm/core/error.hpp"
#include "mcswarm/trace/trace_format.hpp"
#include "mcswarm/world/arena_generator.hpp"
#include "recorded_trace.hpp"

namespace mcswarm {
namespace {

SimulationSettings short_run(CohesionPolicy policy, double k, std::uint64_t seed, int seconds) {
  SimulationSettings settings;
  settings.cohesion = policy;
  settings.link = LinkModel{PaperLinkModel::with_k(k)};
  settings.seed = seed;
  settings.duration = seconds_to_ticks(seconds);
  return settings;
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_pose(const Pose& a, const Pose& b) {
  return same_bits(a.position.x, b.position.x) && same_bits(a.position.y, b.position.y) && same_bits(a.yaw, b.yaw);
}

/// What the test sees of a run, tick by tick, without the recorder's code.
struct Observed {
  std::map<std::int64_t, std::vector<Pose>> poses;     ///< at every 10th tick and the last
  std::vector<std::uint64_t> receptions;               ///< per robot: ticks it received a frame
  std::vector<std::vector<CellStatus>> maps_at_half;   ///< every map at half time
  std::vector<CellIndex> goals_at_half;
  Tick half;
};

/// Runs `settings` with a recorder, and observes the same run independently; the trace is the
/// one read back from the recorder's bytes.
std::pair<Trace, Observed> record(const SimulationSettings& settings, const TraceSettings& trace_settings = {}) {
  Simulation simulation(settings);
  Observed observed;
  const std::size_t robots = simulation.spec().robot_count();
  observed.receptions.assign(robots, 0);
  observed.half = Tick(settings.duration.count() / 2);
  const auto observe = [&] {
    const SimulationState& state = simulation.state();
    if (state.now.count() % 10 == 0 || state.now.count() == settings.duration.count()) {
      std::vector<Pose> poses;
      for (const BodyState& body : state.bodies) poses.push_back(body.pose);
      observed.poses[state.now.count()] = poses;
    }
    if (state.now > Tick(0)) {
      for (std::size_t r = 0; r < robots; ++r) observed.receptions[r] += state.received[r].frame ? 1 : 0;
    }
    if (state.now == observed.half) {
      for (const RobotStart& robot : simulation.spec().arena.robots) {
        const ExplorationMap& map = *state.controller->map(robot.id);
        std::vector<CellStatus> cells;
        for (int cx = 0; cx < kGridSize; ++cx)
          for (int cy = 0; cy < kGridSize; ++cy) cells.push_back(map.status(CellIndex{cx, cy}));
        observed.maps_at_half.push_back(cells);
        observed.goals_at_half.push_back(*state.controller->target(robot.id));
      }
    }
  };
  const std::string bytes = testing::record_trace_bytes(
      simulation,
      TraceHeader{.program_version = "test", .seed = 0, .config_text = "# test", .policy = "mixed", .link_k = 0.25, .end_tick = {}},
      trace_settings, observe);
  Trace trace = decode_trace(bytes, "recorded");
  // Final state checks need the simulation: keep them here.
  const SimulationState& state = simulation.state();
  for (std::size_t r = 0; r < robots; ++r) {
    // The map replayed from its change events is the robot's map, cell for cell.
    std::vector<CellStatus> replayed(kCellCount, CellStatus::kUnknown);
    for (const MapChange& change : trace.map_changes[r]) replayed[change.cell.linear()] = change.status;
    for (int cx = 0; cx < kGridSize; ++cx) {
      for (int cy = 0; cy < kGridSize; ++cy) {
        const CellIndex cell{cx, cy};
        EXPECT_EQ(replayed[cell.linear()], state.controller->map(NodeId(static_cast<std::uint16_t>(r)))->status(cell))
            << "robot " << r << " cell " << cx << "," << cy;
      }
    }
    EXPECT_EQ(trace.target_changes[r].back().cell, *state.controller->target(NodeId(static_cast<std::uint16_t>(r))))
        << "robot " << r;
    // Criticality events agree with the MAC's own counters and level.
    const MacCounters& counters = state.macs[r].counters();
    std::uint64_t to_hi = 0;
    std::uint64_t to_lo = 0;
    std::uint64_t ticks_in_hi = 0;
    bool in_hi = false;
    std::int64_t hi_since = 0;
    for (const CriticalityChange& change : trace.criticality_changes[r]) {
      EXPECT_NE(change.level == Criticality::kHi, in_hi) << "robot " << r << ": a change to the level it has";
      in_hi = change.level == Criticality::kHi;
      if (in_hi) {
        ++to_hi;
        hi_since = change.tick.count();
      } else {
        ++to_lo;
        ticks_in_hi += static_cast<std::uint64_t>(change.tick.count() - hi_since);
      }
    }
    if (in_hi) ticks_in_hi += static_cast<std::uint64_t>(state.now.count() - hi_since) + 1;
    EXPECT_EQ(to_hi, counters.switches_to_hi) << "robot " << r;
    EXPECT_EQ(to_lo, counters.switches_to_lo) << "robot " << r;
    EXPECT_EQ(ticks_in_hi, counters.ticks_in_hi) << "robot " << r;
    // Frames sent: every payload and no-op frame the MAC counted is a transmission of the trace.
    std::uint64_t payloads = 0;
    std::uint64_t noops = 0;
    for (const Transmission& transmission : trace.transmissions) {
      if (transmission.sender.index() != r) continue;
      (transmission.kind == Transmission::kNoop ? noops : payloads) += 1;
    }
    EXPECT_EQ(payloads, counters.payload_frames_sent) << "robot " << r;
    EXPECT_EQ(noops, counters.noop_frames_sent) << "robot " << r;
  }
  EXPECT_EQ(first_series_difference(simulation.series(), trace_samples(trace)), "");
  return {std::move(trace), std::move(observed)};
}

TEST(TraceRecorder, RecordsTheRunsOwnValues) {
  const SimulationSettings settings = short_run(MixedCriticalityCohesion{}, 0.25, 3, 120);
  const auto [trace, observed] = record(settings);
  const std::size_t robots = trace.robot_count();
  ASSERT_EQ(robots, 10u);

  // Poses: exactly at every 10th tick, bit for bit.
  ASSERT_EQ(trace.pose_ticks.size(), observed.poses.size());
  ASSERT_EQ(trace.pose_ticks.size(), 1201u);
  std::size_t frame = 0;
  for (const auto& [tick, poses] : observed.poses) {
    ASSERT_EQ(trace.pose_ticks[frame], Tick(tick));
    for (std::size_t r = 0; r < robots; ++r) EXPECT_TRUE(same_pose(trace.pose(frame, r), poses[r])) << tick << " " << r;
    ++frame;
  }

  // Deliveries: each robot received, in the trace, in as many ticks as it received a frame.
  for (std::size_t r = 0; r < robots; ++r) {
    std::uint64_t delivered = 0;
    for (std::size_t i = 0; i < trace.transmissions.size(); ++i) delivered += trace.delivered(i, r) ? 1 : 0;
    EXPECT_EQ(delivered, observed.receptions[r]) << "robot " << r;
  }
  // One owner per slot: one transmission per tick, from robot (t - 1) mod 10.
  ASSERT_EQ(trace.transmissions.size(), 12000u);
  for (const Transmission& transmission : trace.transmissions)
    EXPECT_EQ(transmission.sender.index(), static_cast<std::size_t>((transmission.tick.count() - 1) % 10));

  // Maps and targets replayed to half time equal the robots' maps and goals at half time.
  for (std::size_t r = 0; r < robots; ++r) {
    std::vector<CellStatus> replayed(kCellCount, CellStatus::kUnknown);
    for (const MapChange& change : trace.map_changes[r]) {
      if (change.tick <= observed.half) replayed[change.cell.linear()] = change.status;
    }
    EXPECT_EQ(replayed, observed.maps_at_half[r]) << "robot " << r;
    CellIndex goal = trace.target_changes[r].front().cell;
    for (const TargetChange& change : trace.target_changes[r]) {
      if (change.tick <= observed.half) goal = change.cell;
    }
    EXPECT_EQ(goal, observed.goals_at_half[r]) << "robot " << r;
  }

  // The run switched to HI at least once, and each switch to HI was caused as the MAC's rule says:
  // failed > a + b * busy with the paper's a = 5, b = 0.5.
  std::size_t switches = 0;
  for (const auto& changes : trace.criticality_changes) {
    for (const CriticalityChange& change : changes) {
      if (change.level != Criticality::kHi) continue;
      ++switches;
      EXPECT_GT(static_cast<double>(change.failed), 5.0 + 0.5 * static_cast<double>(change.busy));
      EXPECT_LE(static_cast<double>(change.failed - 1), 5.0 + 0.5 * static_cast<double>(change.busy));
    }
  }
  EXPECT_GT(switches, 0u);
  EXPECT_EQ(trace.header.end_tick, Tick(12000));
  EXPECT_EQ(trace.buffer_names, (std::vector<std::string>{"position", "coverage"}));
}

TEST(TraceRecorder, SameRunSameBytes) {
  const SimulationSettings settings = short_run(ConstantCohesion{}, 0.5, 2, 20);
  const auto bytes = [&] {
    Simulation simulation(settings);
    return testing::record_trace_bytes(simulation, {});
  };
  EXPECT_EQ(bytes(), bytes());
}

// Blocks change how the file is cut, never what it holds: the same run recorded in blocks of one
// tick, of an odd length and of more than the run reads back the same.
TEST(TraceRecorder, TheBlockLengthDoesNotChangeTheTrace) {
  const SimulationSettings settings = short_run(MixedCriticalityCohesion{}, 1.0, 4, 30);
  Trace reference = record(settings).first;
  for (const Ticks block_length : {Ticks(1), Ticks(777), Ticks(100000)}) {
    Trace trace = record(settings, TraceSettings{.block_length = block_length}).first;
    EXPECT_EQ(trace.header.block_length, block_length);
    trace.header.block_length = reference.header.block_length;
    EXPECT_TRUE(encode_trace(trace) == encode_trace(reference)) << "block length " << block_length.count();
  }
}

TEST(TraceRecorder, RecordsTheLastTickWhenTheIntervalDoesNotDivideTheRun) {
  const SimulationSettings settings = short_run(NoCohesion{}, 0.25, 1, 2);
  EXPECT_EQ(record(settings, TraceSettings{.pose_interval = Ticks(30)}).first.pose_ticks,
            (std::vector<Tick>{Tick(0), Tick(30), Tick(60), Tick(90), Tick(120), Tick(150), Tick(180), Tick(200)}));
  Simulation simulation(settings);
  const auto sink = [](std::string_view) {};
  EXPECT_THROW(TraceRecorder(simulation.spec(), {}, sink, TraceSettings{.pose_interval = Ticks(0)}), Error);
  EXPECT_THROW(TraceRecorder(simulation.spec(), {}, sink, TraceSettings{.block_length = Ticks(0)}), Error);
}

// A swarm in an arena grown for it (arena_generator.hpp) has a larger map grid, and more than 64
// robots need more than 8 bytes per receiver set: the trace records both as they are.
TEST(TraceRecorder, ALargerSwarmInALargerArena) {
  SimulationSettings settings = short_run(MixedCriticalityCohesion{}, 0.25, 5, 4);
  settings.arena = scaled_for_swarm(ArenaGeneratorSettings{}, 70);
  Simulation simulation(settings);
  const Trace trace = decode_trace(testing::record_trace_bytes(simulation, {}), "large");
  const MapGrid grid = simulation.spec().truth.grid();
  EXPECT_GT(grid.size(), kGridSize);
  EXPECT_EQ(trace.grid, (TraceGrid{grid.size(), 1.0 / kCellsPerMetre, grid.offset()}));
  ASSERT_EQ(trace.robot_count(), 70u);
  EXPECT_EQ(trace.receiver_mask_bytes(), 9u);
  EXPECT_EQ(trace.transmissions.size(), 400u);  // one slot owner per tick
  std::size_t changes = 0;
  for (const auto& robot_changes : trace.map_changes) {
    for (const MapChange& change : robot_changes) {
      EXPECT_TRUE(grid.contains(change.cell));
      ++changes;
    }
  }
  EXPECT_GT(changes, 0u);
  EXPECT_EQ(first_series_difference(simulation.series(), trace_samples(trace)), "");
}

TEST(TraceRecorder, NaiveBroadcastHasNoCriticalityChanges) {
  SimulationSettings settings = short_run(NoCohesion{}, 0.25, 1, 10);
  settings.mac = NaiveBroadcastSettings{};
  const Trace trace = record(settings).first;
  for (const auto& changes : trace.criticality_changes) EXPECT_TRUE(changes.empty());
  EXPECT_FALSE(trace.transmissions.empty());
}

}  // namespace
}  // namespace mcswarm
