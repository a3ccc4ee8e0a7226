#include "mcswarm/sim/simulation.hpp"

#include <fmt/format.h>

#include "mcswarm/app/explorer_swarm.hpp"
#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/robot/rangefinders.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {

double link_k(const LinkModel& link) {
  if (const auto* paper = std::get_if<PaperLinkModel>(&link.alternative())) return 1.0 / paper->dropoff_factor;
  if (const auto* bursty = std::get_if<GilbertElliottLink>(&link.alternative())) return 1.0 / bursty->good.dropoff_factor;
  return 0.0;
}

namespace {

void validate_settings(const SimulationSettings& settings, std::size_t robot_count) {
  if (robot_count == 0) fail("the arena has no robots");
  if (robot_count > static_cast<std::size_t>(kMaxRobots)) fail("arena.robot_count = {} is too large: at most {}", robot_count, kMaxRobots);
  if (settings.duration.count() < 1) fail("experiment.duration_s must be at least 1");
  settings.link.validate("radio.link");
  validate(settings.mac, robot_count, "radio.mac");
  validate(settings.explorer);
}

std::unique_ptr<SwarmController> make_controller(const SimulationSpec& spec, const MacProtocol& mac) {
  const ControllerContext context{.robots = spec.arena.robots, .robot = spec.settings.robot, .mac = mac,
                                  .seed = spec.settings.seed, .map_grid = spec.truth.grid()};
  if (spec.settings.controller == nullptr) {
    return std::make_unique<ExplorerSwarm>(
        context, spec.settings.explorer,
        bind_to_radio(spec.settings.cohesion, spec.settings.link, spec.settings.mac, spec.arena.robots.size()));
  }
  std::unique_ptr<SwarmController> controller = spec.settings.controller->make(context);
  if (controller == nullptr) fail("controller '{}' made no controller", spec.settings.controller->name());
  return controller;
}

}  // namespace

SimulationSpec::SimulationSpec(SimulationSettings settings_in)
    : SimulationSpec(settings_in, generate_arena(settings_in.seed, settings_in.arena)) {}

SimulationSpec::SimulationSpec(SimulationSettings settings_in, Arena arena_in)
    : settings(std::move(settings_in)), arena(std::move(arena_in)), scene(arena), truth(arena) {
  validate_settings(settings, arena.robots.size());
}

SimulationState::SimulationState(const SimulationSpec& spec)
    : medium(spec.settings.link, LinkEnvironment{.seed = spec.settings.seed, .node_count = spec.robot_count(),
                                                 .scene = &spec.scene}),
      metrics(spec.truth) {
  const std::size_t n = spec.robot_count();
  bodies.reserve(n);
  macs.reserve(n);
  for (const RobotStart& start : spec.arena.robots) {
    bodies.push_back(BodyState{.pose = start.pose(), .velocity = {}, .angular_velocity = 0.0});
    macs.emplace_back(start.id, n, spec.settings.mac);
  }
  controller = make_controller(spec, macs.front());
  wheels.assign(n, WheelCommand{});
  outgoing.assign(n, std::nullopt);
  received.assign(n, Reception{});
  messages.assign(n, std::nullopt);
  outputs.assign(n, ControlOutput{});
  positions.assign(n, Vec2{});
  ranges.assign(n, RangeReadings{});
  perceptions.assign(n, Perception{});
  series.reserve(static_cast<std::size_t>(spec.settings.duration.count() / kTicksPerSecond));
}

SimulationState::SimulationState(const SimulationState& other)
    : now(other.now),
      bodies(other.bodies),
      wheels(other.wheels),
      macs(other.macs),
      controller(other.controller->clone()),
      medium(other.medium),
      outgoing(other.outgoing),
      received(other.received),
      messages(other.messages),
      outputs(other.outputs),
      positions(other.positions),
      ranges(other.ranges),
      perceptions(other.perceptions),
      physics_scratch(other.physics_scratch),
      rangefinder_scratch(other.rangefinder_scratch),
      metrics(other.metrics),
      series(other.series) {
  series.reserve(other.series.capacity());
  refer_receptions_to(received, outgoing);  // the copied receptions referred to the other state's frames
}

namespace {

// Phase 2: every MAC updates its pending-ack bit; the slot owner settles and picks its frame.
void mac_act(SimulationState& state) {
  for (std::size_t i = 0; i < state.macs.size(); ++i) state.outgoing[i] = state.macs[i].act(state.now);
}

// Phase 4: the medium resolves this tick's frames at the positions after motion.
void deliver_frames(SimulationState& state) {
  for (std::size_t i = 0; i < state.bodies.size(); ++i) state.positions[i] = state.bodies[i].pose.position;
  state.medium.deliver(state.now, state.outgoing, state.positions, state.received);
}

// Phase 5: metrics at whole seconds, before control (the reference logs in PreStep).
void observe(SimulationState& state) {
  if (state.now.count() % kTicksPerSecond != 0) return;
  state.series.push_back(state.metrics.sample(state.now, *state.controller, state.macs));
}

// Phase 6a: radio reception, rangefinders (no control step moves a body, so all robots read at
// once) and pose become each robot's perception.
void sense(const SimulationSpec& spec, SimulationState& state) {
  read_all_rangefinders(spec.settings.robot, spec.scene, state.bodies, state.ranges, state.rangefinder_scratch);
  for (std::size_t i = 0; i < state.macs.size(); ++i) {
    MacProtocol& mac = state.macs[i];
    state.messages[i] = mac.receive(state.now, state.received[i]);
    state.perceptions[i] = Perception{
        .now = state.now,
        .pose = state.bodies[i].pose,
        .ranges = state.ranges[i],
        .received = state.messages[i] ? &*state.messages[i] : nullptr,
        .criticality = mac.criticality(),
        .mac_counters = &mac.counters(),
    };
  }
}

// Phase 6b: the swarm's control step, then every output checked and applied: wheels for the next
// tick, messages into the MACs.
void control(const SimulationSpec& spec, SimulationState& state) {
  for (ControlOutput& output : state.outputs) {
    output.wheels = {};
    output.messages.clear();
  }
  state.controller->step(state.perceptions, state.outputs);
  for (std::size_t i = 0; i < state.macs.size(); ++i) {
    ControlOutput& output = state.outputs[i];
    MacProtocol& mac = state.macs[i];
    check_control_output(output, mac.id(), state.now, spec.settings.robot, mac);
    // Field by field: the step has just stored the two halves separately, and one 16-byte load of
    // them would wait for both stores to drain instead of forwarding them.
    state.wheels[i].left = output.wheels.left;
    state.wheels[i].right = output.wheels.right;
    for (OutgoingMessage& message : output.messages.items()) {
      message.accepted = mac.queue(message.buffer, message.payload, state.now);
    }
  }
}

// Phase 7: the maps' changes of this tick go into the run-wide metrics (each controller empties its
// maps' logs at the start of its step, so after the step they hold this tick's changes, for observers).
void absorb_map_changes(SimulationState& state) {
  for (std::size_t i = 0; i < state.macs.size(); ++i) {
    if (const ExplorationMap* map = state.controller->map(state.macs[i].id())) state.metrics.absorb(map->changes());
  }
}

}  // namespace

void step(const SimulationSpec& spec, SimulationState& state) {
  ++state.now;                                                                   // 1. clock
  mac_act(state);                                                                // 2. MAC act
  advance_bodies(spec.settings.robot, spec.scene, state.bodies, state.wheels, state.physics_scratch);  // 3. motion, contacts
  deliver_frames(state);                                                         // 4. medium
  observe(state);                                                                // 5. observe (pre-control)
  sense(spec, state);                                                            // 6. sense and control
  control(spec, state);
  absorb_map_changes(state);                                                     // 7. observe (post-control)
}

Simulation::Simulation(const SimulationSettings& settings)
    : Simulation(settings, generate_arena(settings.seed, settings.arena)) {}

Simulation::Simulation(const SimulationSettings& settings, Arena arena)
    : spec_(std::make_shared<const SimulationSpec>(settings, std::move(arena))), state_(*spec_) {}

Simulation::Simulation(std::shared_ptr<const SimulationSpec> spec, SimulationState state)
    : spec_(std::move(spec)), state_(std::move(state)) {}

Simulation Simulation::copy() const { return Simulation(spec_, SimulationState(state_)); }

void Simulation::add_observer(Ticks every, Observer observer) {
  if (every.count() < 1) fail("an observer's interval must be at least 1 tick, not {}", every.count());
  observers_.push_back({every, std::move(observer)});
}

void Simulation::step() {
  mcswarm::step(*spec_, state_);
  for (const ScheduledObserver& scheduled : observers_) {
    if (state_.now.count() % scheduled.every.count() == 0) scheduled.observer(*spec_, state_);
  }
}

void Simulation::run_until(Tick end) {
  while (state_.now < end) step();
}

}  // namespace mcswarm
