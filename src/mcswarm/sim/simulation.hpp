// One simulated run: the fixed description, the changing state, and the tick.
//
// `SimulationSpec` is what does not change during a run (settings, the generated arena, its static
// collision scene, the ground truth of the grid); `SimulationState` is everything that does (the
// clock, bodies, wheel commands, MACs, the swarm's controller, the medium and its link channel,
// metrics). `step` advances the state by one 10 ms tick in the reference's order
// (docs/architecture.md), and is written as exactly that list of phases. Nothing allocates per tick
// once the state is built, except when something reaches a new high-water mark: MAC queues, the
// scratch buffers of the physics and the rangefinders, a controller's list of known robots or map
// tiles (each bounded by the number of robots or cells).
//
// After `step` returns, the state holds that tick's data for anyone who looks (observers, traces,
// the radio experiment): the frames offered (`outgoing`), what each radio received (`received`),
// the message each MAC handed its application (`messages`), the control outputs with the MAC's
// verdict on every message (`outputs`), and each controller map's change log holds that tick's
// changes.
//
// `Simulation` bundles a spec and a state for the common case: build from settings, step or run to
// the end (calling observers every N ticks), read the per-second series, copy to branch a run.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "mcswarm/app/controller.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/radio/slot_medium.hpp"
#include "mcswarm/robot/motion.hpp"
#include "mcswarm/robot/rangefinders.hpp"
#include "mcswarm/robot/swarm_body.hpp"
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
  /// With a given arena instead of a generated one (tests, hand-made layouts, static radio nodes).
  SimulationSpec(SimulationSettings settings, Arena arena);

  [[nodiscard]] std::size_t robot_count() const { return arena.robots.size(); }
};

struct SimulationState {
  Tick now;                                      ///< the tick of the last step (0 before the first)
  std::vector<BodyState> bodies;                 ///< per robot
  std::vector<WheelCommand> wheels;              ///< set by control in tick t, applied in tick t + 1
  std::vector<MacProtocol> macs;                 ///< per robot
  std::unique_ptr<SwarmController> controller;   ///< the application of every robot
  SlotMedium medium;                             ///< with the run's link channel
  std::vector<std::optional<Frame>> outgoing;    ///< this tick: the frame each robot offered
  std::vector<Reception> received;               ///< this tick: what each robot's radio received
  std::vector<std::optional<ReceivedMessage>> messages;  ///< this tick: the message each MAC handed its application
  std::vector<ControlOutput> outputs;            ///< this tick: each controller output, with every message's verdict
  std::vector<Vec2> positions;                   ///< scratch: positions after motion
  std::vector<RangeReadings> ranges;             ///< scratch: rangefinder readings after motion
  std::vector<Perception> perceptions;           ///< scratch: what each controller is given (points into this state)
  PhysicsScratch physics_scratch;                ///< scratch: the physics broadphase's working memory
  RangefinderScratch rangefinder_scratch;        ///< scratch: the rangefinders' working memory
  SwarmMetrics metrics;
  std::vector<SecondSample> series;              ///< one sample per whole simulated second so far

  /// The state at t = 0: robots at their start poses, at rest, every map empty.
  explicit SimulationState(const SimulationSpec& spec);
  /// A deep copy (the controller and the link channel are cloned), for branching a run.
  SimulationState(const SimulationState& other);
  SimulationState& operator=(const SimulationState&) = delete;
  SimulationState(SimulationState&&) noexcept = default;
  SimulationState& operator=(SimulationState&&) noexcept = default;
  ~SimulationState() = default;
};

/// Advances `state` by one tick.
void step(const SimulationSpec& spec, SimulationState& state);

class Simulation {
 public:
  /// Sees the spec and the state after a step, read-only.
  using Observer = std::function<void(const SimulationSpec&, const SimulationState&)>;

  explicit Simulation(const SimulationSettings& settings);
  Simulation(const SimulationSettings& settings, Arena arena);

  /// A copy that shares the spec and owns a copy of the state (observers are not copied): stepping
  /// one does not affect the other, and both have the same future.
  [[nodiscard]] Simulation copy() const;

  Simulation(Simulation&&) noexcept = default;
  Simulation& operator=(Simulation&&) noexcept = default;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation() = default;

  /// Calls `observer` after the step of every tick that is a multiple of `every` (>= 1 tick).
  void add_observer(Ticks every, Observer observer);

  /// One tick, then the observers due.
  void step();
  /// Steps until the clock reads `end` (no-op if it already does).
  void run_until(Tick end);
  /// Steps to the end of the configured duration.
  void run() { run_until(Tick(spec_->settings.duration.count())); }

  [[nodiscard]] const SimulationSpec& spec() const { return *spec_; }
  [[nodiscard]] const std::shared_ptr<const SimulationSpec>& shared_spec() const { return spec_; }
  [[nodiscard]] const SimulationState& state() const { return state_; }
  [[nodiscard]] Tick now() const { return state_.now; }
  [[nodiscard]] const std::vector<SecondSample>& series() const { return state_.series; }

 private:
  struct ScheduledObserver {
    Ticks every;
    Observer observer;
  };
  Simulation(std::shared_ptr<const SimulationSpec> spec, SimulationState state);

  // The state points into the spec (ground truth, scene), so the spec lives on the heap, does not
  // move when the Simulation does, and is shared with copies.
  std::shared_ptr<const SimulationSpec> spec_;
  SimulationState state_;
  std::vector<ScheduledObserver> observers_;
};

}  // namespace mcswarm
