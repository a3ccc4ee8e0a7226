// The trace recorder: an observer of a running simulation that fills a Trace.
//
// Call `observe` once with the initial state (t = 0) and then after every `step(spec, state)`:
// after a step the state holds that tick's data (poses, frames offered and received, the MACs,
// each map's change log with exactly that tick's changes; see sim/simulation.hpp). The recorder
// keeps, per tick, every transmission and who received it, every criticality change, map change
// and target change, and every new per-second sample; poses only every `pose_interval` ticks and at
// the run's last tick, which keeps a 1200 s trace of 10 robots near 3 MB (docs/trace-format.md).
//
// Everything it reads of a robot's controller (the explorer's goal cell and map) and of the MAC's
// protocol-specific counters goes through two small functions at the top of trace_recorder.cpp,
// so a different controller or MAC changes only those.
#pragma once

#include <cstdint>
#include <vector>

#include "mcswarm/sim/simulation.hpp"
#include "mcswarm/trace/trace.hpp"

namespace mcswarm {

struct TraceSettings {
  Ticks pose_interval{10};  ///< poses every this many ticks (10: ten per simulated second)

  /// Throws Error naming the setting if it is out of range.
  void validate() const;
};

class TraceRecorder {
 public:
  /// A recorder for runs of `spec`; `header` gives what the simulation does not know (program
  /// version, config text, labels); its end tick is kept up to date by `observe`.
  TraceRecorder(const SimulationSpec& spec, TraceHeader header, const TraceSettings& settings = {});

  /// Records the state at tick state.now: the initial state first, then after every step, in order.
  void observe(const SimulationSpec& spec, const SimulationState& state);

  /// The trace recorded so far.
  [[nodiscard]] const Trace& trace() const { return trace_; }

 private:
  void record_poses(const SimulationState& state);
  void record_transmissions(const SimulationState& state);
  void record_robot(const SimulationState& state, std::size_t robot);
  void record_metrics(const SimulationState& state);

  TraceSettings settings_;
  Ticks duration_;
  Trace trace_;
  std::vector<std::uint32_t> busy_before_;    ///< per robot: the MAC's busy count after the previous tick
  std::vector<std::uint32_t> failed_before_;  ///< per robot: its failed count after the previous tick
  std::vector<std::uint64_t> switches_to_hi_before_;  ///< per robot: its LO -> HI switches so far
  std::size_t samples_recorded_ = 0;
  bool started_ = false;
};

}  // namespace mcswarm
