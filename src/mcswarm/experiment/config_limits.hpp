// The limits on what a config can ask for, each one named constant used by the key table
// (config_keys.cpp), the reader (toml_reader.hpp) and the docs.
//
// They keep every request of a config bounded before anything is allocated: the memory a run
// reserves from its config is bounded by the scene's distance grid at kMaxArenaHalfExtent (about
// 32 MB: (2 x 50 m / 5 cm)^2 cells of 8 bytes) and the per-second series at kMaxDurationSeconds
// (64 MB); the loops of the arena generator by the counts and retries; a config is at most
// kMaxConfigBytes and kMaxConfigNesting deep, and a sweep has at most kMaxSweepRuns runs. (What
// grows during a run, the MAC queues, grows with what the robots send.) The docs and the errors
// print the limits; raising one is changing it here and checking what it bounds.
#pragma once

#include <cstddef>
#include <cstdint>

#include "mcswarm/sim/simulation_settings.hpp"

namespace mcswarm {

/// The largest config text read: far above any real config (the paper's whole config is 5 kB).
inline constexpr std::size_t kMaxConfigBytes = 1 << 20;
/// The deepest nesting of tables and arrays in a config or a --set value (real configs use 4).
inline constexpr std::size_t kMaxConfigNesting = 32;
// Robots per run (arena.robot_count): kMaxRobots (1024) of sim/simulation_settings.hpp, the
// simulation's own limit.
/// Simulated seconds per run: the per-second series is reserved up front (64 bytes per second).
inline constexpr std::int64_t kMaxDurationSeconds = 1'000'000;
/// Any key counted in ticks (10 ms), so that tick arithmetic stays far from overflow.
inline constexpr double kMaxTickCount = 1e12;
/// Half the arena's side, m: the static scene's 5 cm distance grid covers the arena (32 MB at
/// 50 m, 0.1 MB for the paper's 3 m). The explorers' maps are sized from it (MapGrid, up to
/// 100 m), but hold only the 64 x 64-cell tiles a robot has written into.
inline constexpr double kMaxArenaHalfExtent = 50.0;
/// The largest obstacle side or radius, m.
inline constexpr double kMaxObstacleSize = 10.0;
/// The thickest wall, m.
inline constexpr double kMaxWallThickness = 1.0;
/// Obstacles per arena (the total of the groups' max_count): the generator checks each draw against
/// every placed obstacle, so its cost grows with the square of this. 10 000 is twice the paper's
/// density (17 obstacles at most on 36 m^2) over the largest arena (100 m x 100 m); any number of
/// them fits the static scene, as long as at most StaticScene::kMaxShapesPerBin come near one bin.
inline constexpr int kMaxObstacles = 10'000;
/// Placement retries of a robot and redraws of an obstacle; each retry checks every placed one.
inline constexpr int kMaxPlacementRetries = 10'000;
/// MAC buffers (buffer ids are 8 bits).
inline constexpr std::size_t kMaxBuffers = 255;
/// Extra copies per message of the naive broadcast MAC.
inline constexpr std::int64_t kMaxRepeats = 1000;
/// Axes of one sweep.
inline constexpr std::size_t kMaxSweepAxes = 16;
/// Runs of one sweep (the product of the axes' sizes); the paper's study has 1600.
inline constexpr std::size_t kMaxSweepRuns = 1'000'000;

}  // namespace mcswarm
