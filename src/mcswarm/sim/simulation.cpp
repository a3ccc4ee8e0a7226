#include "mcswarm/sim/simulation.hpp"

#include <fmt/format.h>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/robot/rangefinders.hpp"
#include "mcswarm/robot/swarm_body.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {

double link_k(const LinkModel& link) {
  if (const auto* paper = std::get_if<PaperLinkModel>(&link.alternative())) return 1.0 / paper->dropoff_factor;
  return 0.0;
}

namespace {

void validate_settings(const SimulationSettings& settings, std::size_t robot_count) {
  if (robot_count == 0) fail("the arena has no robots");
  if (robot_count > kMaxBodies) fail("arena.robot_count = {} is too large: at most {}", robot_count, kMaxBodies);
  if (settings.duration.count() < 1) fail("experiment.duration_s must be at least 1");
  settings.link.validate("radio.link");
  validate(settings.mac, robot_count, "radio.mac");
  validate(settings.explorer);
}

BufferId explorer_buffer(const MacProtocol& mac, std::string_view name) {
  try {
    return mac.buffer_id(name);
  } catch (const Error& e) {
    fail("radio.mac.buffers: the explorer queues into buffers named 'position' and 'coverage': {}", e.what());
  }
}

}  // namespace

SimulationSpec::SimulationSpec(SimulationSettings settings_in)
    : SimulationSpec(settings_in, generate_arena(settings_in.seed, settings_in.arena)) {}

SimulationSpec::SimulationSpec(SimulationSettings settings_in, Arena arena_in)
    : settings(std::move(settings_in)), arena(std::move(arena_in)), scene(arena), truth(arena) {
  validate_settings(settings, arena.robots.size());
}

SimulationState::SimulationState(const SimulationSpec& spec)
    : medium(spec.settings.link, spec.settings.seed, spec.robot_count()), metrics(spec.truth) {
  const std::size_t n = spec.robot_count();
  bodies.reserve(n);
  macs.reserve(n);
  controllers.reserve(n);
  for (const RobotStart& start : spec.arena.robots) {
    bodies.push_back(BodyState{.pose = start.pose(), .velocity = {}, .angular_velocity = 0.0});
    macs.emplace_back(start.id, n, spec.settings.mac);
    controllers.emplace_back(start.id, start.pose(), spec.settings.explorer, spec.settings.cohesion,
                             spec.settings.robot);
  }
  wheels.assign(n, WheelCommand{});
  outgoing.assign(n, std::nullopt);
  received.assign(n, Reception{});
  positions.assign(n, Vec2{});
  ranges.assign(n, RangeReadings{});
  explorer_buffers = {explorer_buffer(macs.front(), "position"), explorer_buffer(macs.front(), "coverage")};
  series.reserve(static_cast<std::size_t>(spec.settings.duration.count() / kTicksPerSecond));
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
  state.series.push_back(state.metrics.sample(state.now, state.controllers, state.macs));
}

// Phase 6 for one robot: radio reception, rangefinders (read for all robots at once before, since
// no control step moves a body) and pose, then its control step.
void sense_and_control(SimulationState& state, std::size_t i) {
  MacProtocol& mac = state.macs[i];
  const std::optional<ReceivedMessage> message = mac.receive(state.now, state.received[i]);
  const Perception perception{
      .now = state.now,
      .pose = state.bodies[i].pose,
      .ranges = state.ranges[i],
      .received = message ? &message->payload : nullptr,
      .criticality = mac.criticality(),
  };
  ControlOutput& output = state.control;
  state.controllers[i].step(perception, output);
  // Field by field: the step has just stored the two halves separately, and one 16-byte load of
  // them would wait for both stores to drain instead of forwarding them.
  state.wheels[i].left = output.wheels.left;
  state.wheels[i].right = output.wheels.right;
  for (const OutgoingMessage& outgoing : output.messages) {
    mac.queue(state.explorer_buffers[static_cast<std::size_t>(outgoing.buffer)], outgoing.payload, state.now);
  }
}

// Start of phase 6: every map's change log forgets the previous tick, so that after the step it
// holds exactly this tick's changes (for phase 7 and for observers such as the trace recorder).
void clear_map_changes(SimulationState& state) {
  for (auto& controller : state.controllers) controller.clear_map_changes();
}

// Phase 7: the maps' changes of this tick go into the run-wide metrics (the logs are kept until the
// next tick's control phase, for observers).
void absorb_map_changes(SimulationState& state) {
  for (const auto& controller : state.controllers) state.metrics.absorb(controller.map().changes());
}

}  // namespace

void step(const SimulationSpec& spec, SimulationState& state) {
  ++state.now;                                                              // 1. clock
  mac_act(state);                                                           // 2. MAC act
  advance_bodies(spec.settings.robot, spec.scene, state.bodies, state.wheels);  // 3. motion and contacts
  deliver_frames(state);                                                    // 4. medium
  observe(state);                                                           // 5. observe (pre-control)
  read_all_rangefinders(spec.settings.robot, spec.scene, state.bodies, state.ranges);  // 6. sense and control
  clear_map_changes(state);
  for (std::size_t i = 0; i < state.controllers.size(); ++i) sense_and_control(state, i);
  absorb_map_changes(state);                                                // 7. observe (post-control)
}

Simulation::Simulation(const SimulationSettings& settings)
    : spec_(std::make_unique<const SimulationSpec>(settings)), state_(*spec_) {}

Simulation::Simulation(const SimulationSettings& settings, Arena arena)
    : spec_(std::make_unique<const SimulationSpec>(settings, std::move(arena))), state_(*spec_) {}

void Simulation::run_until(Tick end) {
  while (state_.now < end) step();
}

}  // namespace mcswarm
