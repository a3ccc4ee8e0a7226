#include "mcswarm/app/explorer_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/det_math.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {

ExplorerController::ExplorerController(NodeId self, Pose initial_pose, const ExplorerSettings& settings,
                                       const CohesionPolicy& cohesion, const PiPuckSpec& spec, ExplorerBuffers buffers,
                                       MapGrid grid)
    : self_(self),
      settings_(settings),
      cohesion_(cohesion),
      spec_(spec),
      buffers_(buffers),
      map_(grid),
      goal_(grid.cell_of(initial_pose.position)),
      prev_(goal_) {
  validate(settings_);
  arrival_squared_limit_ = squared_distance_limit(settings_.arrival_radius);
  if (!grid.contains(goal_))
    fail("explorer node{}: start position ({}, {}) m is outside the {} x {} map (+-{} m)", self.value(),
         initial_pose.position.x, initial_pose.position.y, grid.size(), grid.size(),
         (grid.offset() + 0.5) / kCellsPerMetre);
}

void ExplorerController::step(const Perception& in, ControlOutput& out) {
  out.messages.clear();
  map_.clear_changes();
  const Tick now = in.now;
  const auto stuck_limit = static_cast<int>(settings_.stuck_after.count());
  const auto very_stuck_limit = static_cast<int>(settings_.very_stuck_after.count());

  // 1. The mixed-criticality policy looks back at the last tick the MAC was in HI.
  if (in.criticality == Criticality::kHi) last_hi_ = now;

  const MapGrid grid = map_.grid();
  const CellIndex cur = grid.cell_of(in.pose.position);
  // The map covers the arena's walls, so only a perception from elsewhere (a test, another
  // controller's arena) can put a robot off it: bad input, not a broken invariant.
  if (!grid.contains(cur)) {
    fail("explorer node{} at tick {}: the robot is at ({}, {}) m, outside its {} x {} map (+-{} m)", self_.value(),
         now.count(), in.pose.position.x, in.pose.position.y, grid.size(), grid.size(),
         (grid.offset() + 0.5) / kCellsPerMetre);
  }

  // 2. Obstacles seen by the rangefinders (most steps see none, and skip the call).
  bool clear = true;
  // Every reading is compared (no early exit), which the compiler does several at a time: most
  // steps see nothing, and then all eight must be looked at anyway.
  bool any_hit = false;
  for (const double range : in.ranges) any_hit |= range < settings_.obstacle_range;
  if (any_hit) mark_occupied_from_ranges(in, cur, clear, out);

  // 3. Very stuck: give the goal up for good. The re-plan is centred on the blacklisted goal (its
  //    own score is now -DBL_MAX), so the new goal is one of its neighbours; it is not marked Occupied.
  if (stuck_ == very_stuck_limit) {
    ++counters_.very_stuck_events;
    bad_cells_.insert(goal_);
    choose_new_goal(in);
    queue_position(out, now, cur);
    stuck_ = stuck_limit + 1;  // step 4 stays quiet; step 3 fires again after another wait
  }

  // 4. Stuck: the goal is taken to be an obstacle; go back where we came from.
  if (stuck_ == stuck_limit) {
    ++counters_.stuck_events;
    if (map_.status(goal_) != CellStatus::kOccupied) {
      map_.set(goal_, CellStatus::kOccupied);
      queue_coverage(out, goal_, CellStatus::kOccupied);
    }
    if (goal_ != prev_ && !bad_cells_.contains(prev_))
      goal_ = prev_;
    else
      choose_new_goal(in);
    queue_position(out, now, cur);
  }

  // 5. Arrival. A dwelling robot (its new goal is its own cell) arrives again next tick, so it
  //    re-plans and sends a Free message every tick, as the reference does.
  // The reference's euclidean_distance(goal centre, position) < arrival_radius, without the wait
  // for a square root on every step.
  if (squared_norm(grid.cell_centre(goal_) - in.pose.position) < arrival_squared_limit_) {
    stuck_ = 0;
    if (clear) {
      map_.set(cur, CellStatus::kFree);
      queue_coverage(out, cur, CellStatus::kFree);
    }
    choose_new_goal(in);
    prev_ = cur;
    if (goal_ != cur) queue_position(out, now, cur);
  } else {
    ++stuck_;
  }

  // 6. What the others said.
  if (in.received != nullptr) receive(in.received->payload, now);

  // 7. Drive.
  // Both copies from the local: reading wheels_ back right after its two halves were stored would
  // stall on store forwarding.
  const WheelCommand wheels = steer(in.pose);
  wheels_ = wheels;
  out.wheels = wheels;
}

void ExplorerController::mark_occupied_from_ranges(const Perception& in, CellIndex cur, bool& clear,
                                                   ControlOutput& out) {
  const auto stuck_limit = static_cast<int>(settings_.stuck_after.count());
  std::optional<Vec2> cos_sin_yaw;  // worked out at the first hit: most steps see nothing
  for (std::size_t i = 0; i < kRangefinderCount; ++i) {
    const double range = in.ranges[i];
    if (!(range < settings_.obstacle_range)) continue;
    if (!cos_sin_yaw) cos_sin_yaw = unit_vector(in.pose.yaw);
    // The reference measures from the body centre along the (not quite unit) mount direction,
    // leaving out the ~3.5 cm from the centre to the sensor, so the estimate falls short of the
    // surface; copied as is.
    const Vec2 hit = in.pose.position + range * rotated(spec_.rangefinders[i].direction, cos_sin_yaw->x, cos_sin_yaw->y);
    const CellIndex hit_cell = map_.grid().cell_of(hit);
    // Off the grid the reference would throw; the grid reaches half a cell beyond the walls and the
    // estimate falls short of the surface hit, so only an arena larger than the map could produce one.
    if (!map_.grid().contains(hit_cell)) continue;
    if (map_.status(hit_cell) != CellStatus::kOccupied) {
      map_.set(hit_cell, CellStatus::kOccupied);
      queue_coverage(out, hit_cell, CellStatus::kOccupied);
    }
    if (hit_cell == cur) clear = false;
    if (hit_cell == goal_) stuck_ = std::max(stuck_, stuck_limit);
  }
}

void ExplorerController::choose_new_goal(const Perception& in) {
  const std::optional<double> cohesion = cohesion_weight(cohesion_, {.robot = self_,
                                                                     .now = in.now,
                                                                     .criticality = in.criticality,
                                                                     .last_hi = last_hi_,
                                                                     .mac_counters = in.mac_counters,
                                                                     .pose = in.pose,
                                                                     .known = &known_,
                                                                     .grid = map_.grid()});
  const TargetChoice& choice = last_choice_.emplace(
      choose_target({map_, goal_, prev_, bad_cells_, known_, in.pose, goal_stuck_, cohesion, settings_, &known_pass_}));
  ++counters_.decisions;
  goal_stuck_ = choice.index == kGoalCandidate ? goal_stuck_ + 1 : 0;
  // In the degenerate cases (target_selection.hpp) the winner can be off the grid, where the
  // reference would throw; the robot keeps its goal instead, i.e. stays where it is.
  if (map_.grid().contains(choice.cell)) goal_ = choice.cell;
}

void ExplorerController::receive(const Payload& payload, Tick now) {
  const DecodedMessage message = decode(payload, map_.grid());
  if (const auto* error = std::get_if<DecodeError>(&message))
    fail("explorer node{}: received a payload it cannot decode at tick {}: {}", self_.value(), now.count(),
         to_string(*error));
  if (const auto* position = std::get_if<PositionMessage>(&message)) {
    MCSWARM_ASSERT(position->sender != self_, "a robot received its own position message");
    if (position->expiry >= now)
      known_.update({position->sender, position->current, position->target});
    else
      ++counters_.late_messages;
    return;
  }
  const auto& coverage = std::get<CoverageMessage>(message);
  map_.merge(coverage.cell, coverage.status);
}

WheelCommand ExplorerController::steer(const Pose& pose) const {
  const Vec2 goal_centre = map_.grid().cell_centre(goal_);
  const Vec2 to_goal = goal_centre - pose.position;
  double error = wrap_angle(pose.yaw - angle_of(to_goal));
  if (std::isnan(error)) error = 0.0;
  const double horizon = settings_.steering_horizon;
  const double cap = spec_.max_wheel_speed;
  // Turn term: the wheel speed difference that would remove the heading error in one horizon.
  const double turn = error * 0.5 * spec_.wheel_base / horizon;
  WheelCommand wheels;
  if (std::fabs(turn) < cap) {
    // Forward request: what would close the distance in one horizon, scaled down with the heading
    // error and zero when the goal is behind. It only ever limits the speed while dwelling. (Only
    // worked out here: a robot spinning on the spot does not need its cosine.)
    const double forward = std::fabs(error) < std::numbers::pi / 2
                               ? dmath::sincos(error).cos * euclidean_distance(goal_centre, pose.position) / horizon
                               : 0.0;
    const double linear = std::min(forward, cap - std::fabs(turn));
    wheels = {linear + turn, linear - turn};
  } else {
    wheels.left = turn > 0.0 ? cap : -cap;  // spin on the spot
    wheels.right = -wheels.left;
  }
  MCSWARM_ASSERT(std::fabs(wheels.left) <= cap && std::fabs(wheels.right) <= cap, "wheel command over the cap or NaN");
  return wheels;
}

void ExplorerController::queue_position(ControlOutput& out, Tick now, CellIndex cur) const {
  out.messages.push(buffers_.position, encode(PositionMessage{self_, now + settings_.position_expiry, cur, goal_}));
}

void ExplorerController::queue_coverage(ControlOutput& out, CellIndex cell, CellStatus status) const {
  out.messages.push(buffers_.coverage, encode(CoverageMessage{cell, status}));
}

}  // namespace mcswarm
