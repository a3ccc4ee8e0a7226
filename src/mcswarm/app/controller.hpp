// The application interface: what a robot's controller is given each tick, what it gives back, and
// the seam through which any controller (the paper's explorer, protocol traffic, a researcher's own
// in C++ or Python) drives the swarm.
//
// Each tick, after the medium has delivered the frames, the simulation hands every robot's MAC
// the reception, builds one Perception per robot and calls the swarm's controller ONCE for all
// robots (`SwarmController::step`). Then it checks and applies every output: the wheel command
// moves the robot in the next tick; each message is queued into its MAC buffer. One call for the
// whole swarm, not one per robot, so that a controller written in Python costs one call per tick
// (a per-robot form is a thin loop over this one). This order gives the same results as the
// reference's robot-by-robot loop: one robot's control step cannot affect another's reception or
// control in the same tick.
//
// Outputs are checked at this seam, because a controller may be anybody's code: a wheel speed
// beyond the Pi-Puck's limit or not finite, an unknown buffer or an empty payload is an Error naming
// the robot and the value, never an abort.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/mac_counters.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/world/arena.hpp"

namespace mcswarm {

/// Rangefinder readings with nothing in range (the Pi-Puck's 0.1 m); the Perception default.
inline constexpr RangeReadings kNothingInRange{0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};

/// What one robot's controller is given in one tick.
struct Perception {
  Tick now;
  Pose pose;
  RangeReadings ranges = kNothingInRange;
  const ReceivedMessage* received = nullptr;   ///< the message delivered this tick, nullptr if none
  Criticality criticality = Criticality::kLo;  ///< the MAC's level after this tick's act
  const MacCounters* mac_counters = nullptr;   ///< the MAC's counters after this tick's act (null in unit tests)
};

/// A message to queue into a MAC buffer.
struct OutgoingMessage {
  BufferId buffer;
  Payload payload;   ///< non-empty
  bool accepted = true;  ///< set by the simulation after queueing: false if the MAC refused it (LO in HI)
};

/// The messages of one control step, in the order they are to be queued. Fixed capacity, so that a
/// step never allocates: the explorer queues at most 8 rangefinder cells + 2 for a stuck event + 2
/// for an arrival.
class OutgoingMessages {
 public:
  static constexpr std::size_t kCapacity = 16;

  /// Appends a message; more than kCapacity in one step is an Error.
  void push(BufferId buffer, const Payload& payload);
  /// Drops every message (the slots are kept, not cleared).
  void clear() { count_ = 0; }
  [[nodiscard]] std::span<const OutgoingMessage> items() const { return {items_.data(), count_}; }
  [[nodiscard]] std::span<OutgoingMessage> items() { return {items_.data(), count_}; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] const OutgoingMessage* begin() const { return items_.data(); }
  [[nodiscard]] const OutgoingMessage* end() const { return items_.data() + count_; }

 private:
  std::array<OutgoingMessage, kCapacity> items_{};
  std::size_t count_ = 0;
};

/// What one robot's controller gives back in one tick.
struct ControlOutput {
  WheelCommand wheels;        ///< m/s, each within +-PiPuckSpec::max_wheel_speed; applied in the next tick
  OutgoingMessages messages;  ///< queued into the robot's MAC in this tick
};

/// What observers read of one robot's controller: its map and target (SwarmController::map, target).
struct RobotView {
  const ExplorationMap* map = nullptr;
  std::optional<CellIndex> target;
};

/// The controller of a whole swarm: one step per tick for every robot.
class SwarmController {
 public:
  virtual ~SwarmController() = default;

  /// One control step: `perceptions[i]` in, `outputs[i]` out, for every robot i. Outputs arrive
  /// with zero wheel speeds and no messages.
  virtual void step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) = 0;

  /// Robot `robot`'s exploration map, for controllers that keep one (coverage metrics, pictures,
  /// traces); nullptr otherwise. After a step, the map's change log holds that step's changes.
  [[nodiscard]] virtual const ExplorationMap* map(NodeId /*robot*/) const { return nullptr; }
  /// The cell robot `robot` is heading for, for controllers that have one (pictures, traces).
  [[nodiscard]] virtual std::optional<CellIndex> target(NodeId /*robot*/) const { return std::nullopt; }
  /// map() and target() of every robot of `robots` at once, into `out` (as long as `robots`): for
  /// observers that need them every tick (the trace recorder), one call instead of two per robot.
  /// Controllers may override it with a faster loop that gives the same values.
  virtual void view(std::span<const NodeId> robots, std::span<RobotView> out) const {
    for (std::size_t i = 0; i < robots.size(); ++i) out[i] = {map(robots[i]), target(robots[i])};
  }

  /// A copy with the same state, for a copy of the simulation (branching a run).
  [[nodiscard]] virtual std::unique_ptr<SwarmController> clone() const = 0;

 protected:
  SwarmController() = default;
  SwarmController(const SwarmController&) = default;
  SwarmController& operator=(const SwarmController&) = default;
};

/// What a controller is built from at the start of a run.
struct ControllerContext {
  std::span<const RobotStart> robots;  ///< ids and start poses, in id order
  const PiPuckSpec& robot;             ///< the robots' physical description (wheel speed limit, sensors)
  const MacProtocol& mac;              ///< node 0's MAC: the buffers every node has (`buffer_id(name)`)
  std::uint64_t seed;                  ///< the run's seed, for controllers that randomise (StreamKind::kController)
  MapGrid map_grid = kPaperGrid;       ///< the grid of the arena's maps (MapGrid::for_half_extent(arena.half_extent))
};

/// Makes the controller of a run: how code outside the library (C++ or Python) plugs its own in.
class ControllerFactory {
 public:
  virtual ~ControllerFactory() = default;
  /// A short name for records and messages, e.g. "random-walk".
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::unique_ptr<SwarmController> make(const ControllerContext& context) const = 0;
};

/// Throws Error unless `output` is one robot could carry out: finite wheel speeds within
/// +-spec.max_wheel_speed, every message into an existing buffer of `mac` with a non-empty payload.
void check_control_output(const ControlOutput& output, NodeId robot, Tick now, const PiPuckSpec& spec,
                          const MacProtocol& mac);

}  // namespace mcswarm
