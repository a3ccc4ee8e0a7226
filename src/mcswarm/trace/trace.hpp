// A trace: what a viewer needs to replay one run, in memory.
//
// A run is deterministic, so a trace is not needed to reproduce it; it is what lets a person watch
// it (the browser viewer in viewer/) or a script analyse it without re-simulating. The recorder
// (trace_recorder.hpp) writes a trace file while the run goes on, one block of ticks at a time (a
// Trace holding just that block's data); trace_format.hpp reads a file back into one Trace of the
// whole run, and writes a whole Trace, in the documented format of docs/trace-format.md. Every value is the
// simulation's own, bit for bit, at the instants it is recorded:
//
//  * the header: program version, seed, the resolved config text, the policy and k for labels;
//  * the arena (walls, obstacles, start poses) and the robots' body radius;
//  * robot poses at `pose_ticks` (every 10th tick by default, i.e. 10 per simulated second);
//  * every radio transmission: tick, sender, what it carried, and which robots received it;
//  * each robot's MAC criticality at the start and every change, with the counters behind it;
//  * each robot's map as change events (tick, cell, new status), and its target cell on change;
//  * the per-second metrics (one column per metric, by name).
//
// Per-robot events are kept robot by robot (outer index the robot id), each list in tick order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/sim/metrics.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

/// How many ticks a block of a trace file holds unless asked otherwise (docs/trace-format.md): 60
/// simulated seconds, about 250 kB of a 10-robot trace, few enough sections for a viewer to load
/// a 1200 s trace quickly.
inline constexpr Ticks kDefaultTraceBlockLength{6000};

struct TraceHeader {
  std::string program_version;  ///< mcswarm version that recorded the run
  std::uint64_t seed = 0;       ///< the run's seed (arena and every random stream)
  std::string config_text;      ///< the resolved TOML config of the run
  std::string policy;           ///< cohesion policy name, a label for viewers (the config is authoritative)
  double link_k = 0.0;          ///< the link model's k, a label for viewers
  Tick end_tick;                ///< the last tick the trace covers
  Ticks block_length = kDefaultTraceBlockLength;  ///< the file holds the trace in blocks of this many ticks
  friend bool operator==(const TraceHeader&, const TraceHeader&) = default;
};

/// One frame on the air: what robot `sender` transmitted in tick `tick`.
struct Transmission {
  /// `kind` of a no-op frame (it carries only acknowledgement bits); payload frames are 1 + buffer.
  static constexpr std::uint8_t kNoop = 0;

  Tick tick;
  NodeId sender;
  std::uint8_t kind = kNoop;
  friend bool operator==(const Transmission&, const Transmission&) = default;
};

struct CriticalityChange {
  Tick tick;
  Criticality level = Criticality::kLo;  ///< the level after the change
  /// The mixed-criticality MAC's busy-period counters at the moment of the switch (0 for MACs that
  /// have none): for LO -> HI the payload sends and failed evaluations that made
  /// failed > a + b * busy; for HI -> LO those of the busy period the idle slot ended.
  std::uint32_t busy = 0;
  std::uint32_t failed = 0;
  friend bool operator==(const CriticalityChange&, const CriticalityChange&) = default;
};

struct MapChange {
  Tick tick;
  CellIndex cell;
  CellStatus status = CellStatus::kUnknown;  ///< the cell's new status
  friend bool operator==(const MapChange&, const MapChange&) = default;
};

struct TargetChange {
  Tick tick;
  CellIndex cell;  ///< the robot's new target (goal) cell
  friend bool operator==(const TargetChange&, const TargetChange&) = default;
};

/// The grid the robots' maps live on: cell (cx, cy) has its centre at
/// ((cx - offset) * cell_size, (cy - offset) * cell_size) and linear index cx * size + cy.
struct TraceGrid {
  int size = 0;
  double cell_size = 0.0;
  int offset = 0;
  friend bool operator==(const TraceGrid&, const TraceGrid&) = default;
};

/// One per-second metric: its name (kMetricColumns) and one value per sample.
struct TraceMetricColumn {
  std::string name;
  std::variant<std::vector<double>, std::vector<std::uint64_t>> values;
  friend bool operator==(const TraceMetricColumn&, const TraceMetricColumn&) = default;
};

struct Trace {
  TraceHeader header;
  Arena arena;
  double robot_radius = 0.0;  ///< m

  std::vector<Tick> pose_ticks;  ///< ascending
  std::vector<Pose> poses;       ///< frame-major: poses[frame * robot_count() + robot]

  std::vector<std::string> buffer_names;     ///< the MAC's buffers, for Transmission::kind
  std::vector<Transmission> transmissions;   ///< ascending tick, then sender
  std::vector<std::uint8_t> receiver_bits;   ///< receiver_mask_bytes() per transmission: bit r%8 of byte r/8

  std::vector<Criticality> initial_criticality;                   ///< per robot, at tick 0 (a block: at its start)
  std::vector<std::vector<CriticalityChange>> criticality_changes;  ///< per robot
  TraceGrid grid;
  std::vector<std::vector<MapChange>> map_changes;        ///< per robot, in the order they happened
  std::vector<std::vector<TargetChange>> target_changes;  ///< per robot; the first one at tick 0

  std::vector<TraceMetricColumn> metrics;

  [[nodiscard]] std::size_t robot_count() const { return arena.robots.size(); }
  [[nodiscard]] std::size_t receiver_mask_bytes() const { return (robot_count() + 7) / 8; }
  [[nodiscard]] const Pose& pose(std::size_t frame, std::size_t robot) const {
    return poses[frame * robot_count() + robot];
  }
  /// Whether robot `receiver` received transmission `index`.
  [[nodiscard]] bool delivered(std::size_t index, std::size_t receiver) const {
    return ((receiver_bits[index * receiver_mask_bytes() + receiver / 8] >> (receiver % 8)) & 1U) != 0;
  }
  /// Marks robot `receiver` as having received transmission `index`.
  void set_delivered(std::size_t index, std::size_t receiver) {
    receiver_bits[index * receiver_mask_bytes() + receiver / 8] |= static_cast<std::uint8_t>(1U << (receiver % 8));
  }
};

/// The trace's metrics as samples: every column of kMetricColumns must be present (by name) with one
/// value per sample; an Error names the first one that is not.
std::vector<SecondSample> trace_samples(const Trace& trace);

/// Where the two series first differ, e.g. "t = 37 s, coverage: 0.25 against 0.2501", or "" when
/// they are equal bit for bit (a different length is a difference too).
std::string first_series_difference(const std::vector<SecondSample>& expected, const std::vector<SecondSample>& actual);

}  // namespace mcswarm
