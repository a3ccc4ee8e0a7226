// The trace recorder: an observer of a running simulation that writes its trace as it goes.
//
// Call `observe` once with the initial state (t = 0) and then after every `step(spec, state)`:
// after a step the state holds that tick's data (poses, frames offered and received, the MACs,
// each map's change log with exactly that tick's changes; see sim/simulation.hpp). The recorder
// keeps, per tick, every transmission and who received it, every criticality change, map change
// and target change, and every new per-second sample; poses only every `pose_interval` ticks and at
// the run's last tick, which keeps a 1200 s trace of 10 robots near 3 MB (docs/trace-format.md).
// It holds one block of ticks at a time (TraceSettings::block_length, 60 s) and hands each finished
// block to a TraceWriter, which passes the file's bytes to the sink: the trace is never held whole,
// and the memory of one block is reused for the next (fresh memory is what recording costs most).
// After the observation of the run's last tick (the spec's duration) every byte has been written.
//
// Everything it reads of a robot's controller (its target cell and map) goes through
// SwarmController::view, one call per tick for the whole swarm, and of the MAC's protocol-specific
// counters through one small function at the top of trace_recorder.cpp, so a different controller
// or MAC changes nothing here.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "mcswarm/sim/simulation.hpp"
#include "mcswarm/trace/trace.hpp"
#include "mcswarm/trace/trace_format.hpp"

namespace mcswarm {

struct TraceSettings {
  Ticks pose_interval{10};    ///< poses every this many ticks (10: ten per simulated second)
  Ticks block_length = kDefaultTraceBlockLength;  ///< ticks per block of the file (docs/trace-format.md)

  /// Throws Error naming the setting if it is out of range.
  void validate() const;
};

class TraceRecorder {
 public:
  /// A recorder for runs of `spec` that writes the trace's bytes to `sink` as it goes; `header`
  /// gives what the simulation does not know (program version, config text, labels); its seed, end
  /// tick (the spec's duration) and block length are the recorder's.
  TraceRecorder(const SimulationSpec& spec, TraceHeader header, TraceWriter::Sink sink, const TraceSettings& settings = {});

  /// Records the state at tick state.now: the initial state first, then after every step, in order,
  /// up to the spec's duration.
  void observe(const SimulationSpec& spec, const SimulationState& state);

  /// Whether the run's last tick has been observed, i.e. the whole trace written.
  [[nodiscard]] bool complete() const { return writer_.complete(); }

 private:
  /// What the recorder remembers of a robot from tick to tick.
  struct RobotMemory {
    Criticality level = Criticality::kLo;
    std::uint32_t busy_before = 0;             ///< the MAC's busy count after the previous own slot
    std::uint32_t failed_before = 0;           ///< its failed count then
    std::uint64_t switches_to_hi_before = 0;   ///< its LO -> HI switches so far
    std::optional<CellIndex> target;           ///< the last target recorded
  };

  void record_poses(const SimulationState& state);
  void record_transmissions(const SimulationState& state);
  void record_robot(const SimulationState& state, std::size_t robot);
  void record_metrics(const SimulationState& state);
  /// Hands the block to the writer and starts the next one with the same memory.
  void finish_block();

  TraceSettings settings_;
  Ticks duration_;
  TraceWriter writer_;
  Trace block_;  ///< the data of the block being recorded
  Tick block_end_;  ///< the last tick of the block being recorded (the writer's next block)
  Tick observed_;   ///< the last tick observed
  std::vector<RobotMemory> robots_;
  std::vector<NodeId> ids_;       ///< the robots' ids, in the state's order
  std::vector<RobotView> views_;  ///< what their controllers showed after the tick just observed
  std::size_t samples_recorded_ = 0;
  bool started_ = false;
};

}  // namespace mcswarm
