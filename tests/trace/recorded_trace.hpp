// Test support for the trace tests: a run recorded to its end, as the file's bytes.
#pragma once

#include <functional>
#include <string>

#include "mcswarm/sim/simulation.hpp"
#include "mcswarm/trace/trace_recorder.hpp"

namespace mcswarm::testing {

/// Runs `simulation` to its duration with a TraceRecorder and returns the trace file's bytes.
/// `after_observe` (if set) is called after the recorder's observation of every tick, tick 0 too.
inline std::string record_trace_bytes(Simulation& simulation, TraceHeader header, const TraceSettings& settings = {},
                                      const std::function<void()>& after_observe = {}) {
  std::string bytes;
  TraceRecorder recorder(simulation.spec(), std::move(header), [&bytes](std::string_view b) { bytes.append(b); }, settings);
  const auto observe = [&] {
    recorder.observe(simulation.spec(), simulation.state());
    if (after_observe) after_observe();
  };
  observe();
  while (simulation.now() < Tick(simulation.spec().settings.duration.count())) {
    simulation.step();
    observe();
  }
  MCSWARM_ASSERT(recorder.complete(), "the recorder saw the whole run");
  return bytes;
}

}  // namespace mcswarm::testing
