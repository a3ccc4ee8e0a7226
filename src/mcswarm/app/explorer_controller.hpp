// The explorer: the paper's frontier-exploration controller for one robot.
//
// The robot drives from cell centre to cell centre. On reaching its goal it marks the cell Free,
// tells the others, and picks the next goal among the nine cells around it (target_selection.hpp).
// Rangefinder hits mark cells Occupied. A goal it cannot reach (a hit inside it, or 250 ticks
// without arriving) is marked Occupied and the robot backs off to where it came from; after 500
// ticks the goal is blacklisted. This is the reference's `dfrontier` controller (reference
// behaviour, sections 4.3-4.8), step for step.
//
// The controller sees nothing but its Perception: the tick, the true pose, the eight rangefinder
// readings, at most one received payload and the MAC's current criticality. It returns the wheel
// command and the messages to queue, tagged with the MAC buffer they go to; it never touches the
// world, the radio or another robot. Everything it holds is fixed-size, so a step never allocates
// (the map's change log excepted, if its owner never drains it).
//
// One control step, in the reference's order (`step`):
//   1. remember the tick if the MAC is in HI (for the mixed-criticality cohesion policy);
//   2. each reading below 0.09 m: estimate the hit point (without the sensor's offset from the body
//      centre, as the reference does), mark its cell Occupied (and broadcast it) unless it already
//      is; a hit in the robot's own cell spoils "clear"; a hit in the goal makes the robot stuck;
//   3. very stuck (500): blacklist the goal, re-plan around it, announce the new goal;
//   4. stuck (250): mark the goal Occupied (broadcast), back off to the previous cell (or re-plan
//      if that is the goal or blacklisted), announce the new goal;
//   5. arrived (within 1 cm of the goal centre): mark the cell Free if clear (broadcast, on every
//      arrival), re-plan, and announce the new goal if it differs from the cell; otherwise count a
//      tick without arrival;
//   6. apply the received message: a position updates what is known of its sender (unless it has
//      expired); a coverage cell is merged into the map (never over a local Free or Occupied);
//   7. steer towards the goal centre.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/app/explorer_settings.hpp"
#include "mcswarm/app/messages.hpp"
#include "mcswarm/app/target_selection.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/payload.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"

namespace mcswarm {

/// Rangefinder readings with nothing in range (the Pi-Puck's 0.1 m); the Perception default.
inline constexpr RangeReadings kNothingInRange{0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};

/// What the controller is given each tick.
struct Perception {
  Tick now;
  Pose pose;
  RangeReadings ranges = kNothingInRange;
  const Payload* received = nullptr;  ///< the payload delivered this tick, nullptr if none
  Criticality criticality = Criticality::kLo;
};

/// The MAC buffers the explorer uses, in priority order (the index is the buffer's position in the
/// protocol's buffer list: position first, both HI, see radio settings).
enum class ExplorerBuffer : std::uint8_t { kPosition = 0, kCoverage = 1 };

struct OutgoingMessage {
  ExplorerBuffer buffer = ExplorerBuffer::kCoverage;
  Payload payload;
};

/// The messages of one step, in the order they were queued. Fixed capacity: a step queues at most
/// 8 rangefinder cells + 2 for a stuck event + 2 for an arrival.
class OutgoingMessages {
 public:
  static constexpr std::size_t kCapacity = kRangefinderCount + 4;

  void push(ExplorerBuffer buffer, const Payload& payload);
  /// Drops every message (the slots are kept, not cleared).
  void clear() { count_ = 0; }
  [[nodiscard]] std::span<const OutgoingMessage> items() const { return {items_.data(), count_}; }
  [[nodiscard]] std::size_t size() const { return count_; }
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] const OutgoingMessage* begin() const { return items_.data(); }
  [[nodiscard]] const OutgoingMessage* end() const { return items_.data() + count_; }

 private:
  std::array<OutgoingMessage, kCapacity> items_{};
  std::size_t count_ = 0;
};

struct ControlOutput {
  WheelCommand wheels;
  OutgoingMessages messages;
};

/// Event counts for diagnostics (the reference logs these as text lines).
struct ExplorerCounters {
  std::uint64_t decisions = 0;          ///< target choices made
  std::uint64_t stuck_events = 0;       ///< "OH NO IM STUCK": goal marked Occupied, backed off
  std::uint64_t very_stuck_events = 0;  ///< "BAD BAD VERY STUCK": goal blacklisted
  std::uint64_t late_messages = 0;      ///< "Discarding late message": expired position messages
};

class ExplorerController {
 public:
  /// Starts with goal = previous cell = the cell of `initial_pose`, which must be on the grid.
  ExplorerController(NodeId self, Pose initial_pose, const ExplorerSettings& settings, const CohesionPolicy& cohesion,
                     const PiPuckSpec& spec);

  /// One control step (see the header comment for its seven parts), written into `out`, whose
  /// earlier messages are dropped. The simulation reuses one output for all steps, which spares
  /// clearing its 12 message slots (240 bytes) per robot per tick.
  void step(const Perception& perception, ControlOutput& out);
  /// The same into a fresh output.
  ControlOutput step(const Perception& perception) {
    ControlOutput out;
    step(perception, out);
    return out;
  }

  [[nodiscard]] NodeId id() const { return self_; }
  [[nodiscard]] const ExplorationMap& map() const { return map_; }
  /// Empties the map's change log (the simulation drains it every tick).
  void clear_map_changes() { map_.clear_changes(); }
  [[nodiscard]] CellIndex goal() const { return goal_; }
  [[nodiscard]] CellIndex prev() const { return prev_; }
  /// Ticks since the last arrival, with the jumps of the stuck logic (250 on a hit in the goal,
  /// 251 after a blacklisting).
  [[nodiscard]] int stuck() const { return stuck_; }
  /// Consecutive decisions to stay in the goal cell.
  [[nodiscard]] int goal_stuck() const { return goal_stuck_; }
  [[nodiscard]] const CellSet& bad_cells() const { return bad_cells_; }
  [[nodiscard]] const KnownRobots& known_robots() const { return known_; }
  /// The last tick at which the MAC was seen in HI, if ever.
  [[nodiscard]] std::optional<Tick> last_hi() const { return last_hi_; }
  [[nodiscard]] WheelCommand wheels() const { return wheels_; }
  /// The most recent decision with all nine scores (for inspection and replays), if any yet.
  [[nodiscard]] const std::optional<TargetChoice>& last_choice() const { return last_choice_; }
  [[nodiscard]] const ExplorerCounters& counters() const { return counters_; }

 private:
  void mark_occupied_from_ranges(const Perception& perception, CellIndex cur, bool& clear, ControlOutput& out);
  /// Re-plans around the goal (target_selection.hpp) with the cohesion policy's weight at `now`,
  /// and updates goal and goal_stuck.
  void choose_new_goal(const Pose& pose, Tick now);
  void receive(const Payload& payload, Tick now);
  [[nodiscard]] WheelCommand steer(const Pose& pose) const;
  void queue_position(ControlOutput& out, Tick now, CellIndex cur) const;
  static void queue_coverage(ControlOutput& out, CellIndex cell, CellStatus status);

  NodeId self_;
  ExplorerSettings settings_;
  CohesionPolicy cohesion_;
  PiPuckSpec spec_;

  ExplorationMap map_;
  CellIndex goal_;
  CellIndex prev_;
  CellSet bad_cells_;
  KnownRobots known_;
  int stuck_ = 0;
  int goal_stuck_ = 0;
  std::optional<Tick> last_hi_;
  WheelCommand wheels_;
  std::optional<TargetChoice> last_choice_;
  ExplorerCounters counters_;
  /// squared_distance_limit(arrival_radius), for the arrival test.
  double arrival_squared_limit_ = 0.0;
};

}  // namespace mcswarm
