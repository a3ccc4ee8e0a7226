// The explorer: the paper's frontier-exploration controller for one robot.
//
// The robot drives from cell centre to cell centre. On reaching its goal it marks the cell Free,
// tells the others, and picks the next goal among the nine cells around it (target_selection.hpp).
// Rangefinder hits mark cells Occupied. A goal it cannot reach (a hit inside it, or 250 ticks
// without arriving) is marked Occupied and the robot backs off to where it came from; after 500
// ticks the goal is blacklisted. This is the reference's `dfrontier` controller (reference
// behaviour, sections 4.3-4.8), step for step.
//
// The controller sees nothing but its Perception (app/controller.hpp): the tick, the true pose, the
// eight rangefinder readings, at most one received message and the MAC's current criticality and
// counters. It returns the wheel command and the messages to queue, tagged with the MAC buffer they
// go to; it never touches the world, the radio or another robot. A step allocates only when the
// robot first hears of another robot, first writes into a 64 x 64 tile of its map or blacklists a
// cell, each a bounded number of times per run. ExplorerSwarm (explorer_swarm.hpp) runs one per robot as the swarm's
// controller.
//
// One control step, in the reference's order (`step`), after clearing the map's change log (so that
// afterwards it holds this step's changes):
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
#include "mcswarm/app/controller.hpp"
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

/// The MAC buffers the explorer queues into (the protocol's buffers called "position" and
/// "coverage"; the defaults are their positions in the paper's buffer list).
struct ExplorerBuffers {
  BufferId position{0};
  BufferId coverage{1};
  friend bool operator==(const ExplorerBuffers&, const ExplorerBuffers&) = default;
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
  /// Starts with an empty map over `grid` (the arena's: MapGrid::for_half_extent) and goal = previous
  /// cell = the cell of `initial_pose`, which must be on the grid.
  ExplorerController(NodeId self, Pose initial_pose, const ExplorerSettings& settings, const CohesionPolicy& cohesion,
                     const PiPuckSpec& spec, ExplorerBuffers buffers = {}, MapGrid grid = kPaperGrid);

  /// One control step (see the header comment for its seven parts), written into `out`, whose
  /// earlier messages are dropped.
  void step(const Perception& perception, ControlOutput& out);
  /// The same into a fresh output.
  ControlOutput step(const Perception& perception) {
    ControlOutput out;
    step(perception, out);
    return out;
  }

  [[nodiscard]] NodeId id() const { return self_; }
  /// The map; its change log holds the changes of the latest step.
  [[nodiscard]] const ExplorationMap& map() const { return map_; }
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
  /// Re-plans around the goal (target_selection.hpp) with the cohesion policy's weight for this
  /// perception, and updates goal and goal_stuck.
  void choose_new_goal(const Perception& perception);
  void receive(const Payload& payload, Tick now);
  [[nodiscard]] WheelCommand steer(const Pose& pose) const;
  void queue_position(ControlOutput& out, Tick now, CellIndex cur) const;
  void queue_coverage(ControlOutput& out, CellIndex cell, CellStatus status) const;

  NodeId self_;
  ExplorerSettings settings_;
  CohesionPolicy cohesion_;
  PiPuckSpec spec_;
  ExplorerBuffers buffers_;

  ExplorationMap map_;
  CellIndex goal_;
  CellIndex prev_;
  CellSet bad_cells_;
  KnownRobots known_;
  KnownRobotsPass known_pass_{};  // the last decision's pass over known_, reused while it holds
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
