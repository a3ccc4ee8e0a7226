// One simulated run: the fixed description, the changing state, and the tick.
//
// `SimulationSpec` is what does not change during a run (settings, the generated arena, its static
// collision scene, the ground truth of the grid); `SimulationState` is everything that does (the
// clock, bodies, wheel commands, MACs, controllers, the medium's scratch space, metrics). `step`
// advances the state by one 10 ms tick in the reference's order (docs/architecture.md), and is
// written as exactly that list of phases. Nothing allocates per tick once the state is built.
//
// `Simulation` bundles a spec and a state for the common case: build from settings, step or run to
// the end, read the per-second series.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "mcswarm/app/explorer_controller.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/radio/slot_medium.hpp"
#include "mcswarm/robot/motion.hpp"
#include "mcswarm/sim/ground_truth.hpp"
#include "mcswarm/sim/metrics.hpp"
#include "mcswarm/sim/simulation_settings.hpp"
#include "mcswarm/sim/swarm_metrics.hpp"
#include "mcswarm/world/arena.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {

struct SimulationSpec {
  SimulationSettings settings;
  Arena arena;        ///< generated from settings.seed
  StaticScene scene;  ///< the arena's walls and obstacles for ray casts and contacts
  GroundTruth truth;  ///< which grid cells overlap walls or obstacles

  /// Validates the settings and generates the arena (throws Error on bad settings).
  explicit SimulationSpec(SimulationSettings settings);
  /// With a given arena instead of a generated one (tests, hand-made layouts).
  SimulationSpec(SimulationSettings settings, Arena arena);

  [[nodiscard]] std::size_t robot_count() const { return arena.robots.size(); }
};

struct SimulationState {
  Tick now;                                      ///< the tick of the last step (0 before the first)
  std::vector<BodyState> bodies;                 ///< per robot
  std::vector<WheelCommand> wheels;              ///< set by control in tick t, applied in tick t + 1
  std::vector<MacProtocol> macs;                 ///< per robot
  std::vector<ExplorerController> controllers;   ///< per robot
  SlotMedium medium;
  std::vector<std::optional<Frame>> outgoing;    ///< scratch: frames offered this tick
  std::vector<Reception> received;               ///< scratch: what each robot received this tick
  std::vector<Vec2> positions;                   ///< scratch: positions after motion
  std::vector<RangeReadings> ranges;             ///< scratch: rangefinder readings after motion
  ControlOutput control;                         ///< scratch: the output of the control step running
  std::array<BufferId, 2> explorer_buffers;      ///< MAC buffer of ExplorerBuffer::kPosition, kCoverage
  SwarmMetrics metrics;
  std::vector<SecondSample> series;              ///< one sample per whole simulated second so far

  /// The state at t = 0: robots at their start poses, at rest, every map empty.
  explicit SimulationState(const SimulationSpec& spec);
};

/// Advances `state` by one tick.
void step(const SimulationSpec& spec, SimulationState& state);

class Simulation {
 public:
  explicit Simulation(const SimulationSettings& settings);
  Simulation(const SimulationSettings& settings, Arena arena);

  /// One tick.
  void step() { mcswarm::step(*spec_, state_); }
  /// Steps until the clock reads `end` (no-op if it already does).
  void run_until(Tick end);
  /// Steps to the end of the configured duration.
  void run() { run_until(Tick(spec_->settings.duration.count())); }

  [[nodiscard]] const SimulationSpec& spec() const { return *spec_; }
  [[nodiscard]] const SimulationState& state() const { return state_; }
  [[nodiscard]] Tick now() const { return state_.now; }
  [[nodiscard]] const std::vector<SecondSample>& series() const { return state_.series; }

 private:
  // The state points into the spec (ground truth, link model), so the spec lives on the heap and
  // does not move when the Simulation does.
  std::unique_ptr<const SimulationSpec> spec_;
  SimulationState state_;
};

}  // namespace mcswarm
