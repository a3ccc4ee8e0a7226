#include "mcswarm/trace/trace_recorder.hpp"

#include <optional>
#include <span>
#include <variant>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {

namespace {

// ---- What the recorder reads of a robot's controller and MAC, and nothing else ---------------

/// The controller data a trace records: the robot's target cell and its map's changes of the tick
/// just stepped, for controllers that have them (the explorer does; others record neither).
struct ControllerView {
  std::optional<CellIndex> target;
  std::span<const CellChange> map_changes;
};

ControllerView view_controller(const SimulationState& state, std::size_t robot) {
  const NodeId id = state.macs[robot].id();
  const ExplorationMap* map = state.controller->map(id);
  return {state.controller->target(id), map != nullptr ? map->changes() : std::span<const CellChange>{}};
}

/// The grid of the explorer's maps (exploration_map.hpp).
constexpr TraceGrid kExplorerGrid{kGridSize, 1.0 / kCellsPerMetre, kGridOffset};

/// The mixed-criticality MAC's busy period (payload sends, failed evaluations); zeros for MACs
/// without one.
struct BusyPeriod {
  std::uint32_t busy = 0;
  std::uint32_t failed = 0;
};

BusyPeriod busy_period(const MacProtocol& mac) {
  if (const auto* mixed = std::get_if<MixedCriticalityMac>(&mac.alternative())) return {mixed->busy(), mixed->failed()};
  return {};
}

// -----------------------------------------------------------------------------------------------

TraceMetricColumn empty_column(const MetricColumn& column) {
  TraceMetricColumn out{.name = std::string(column.name), .values = {}};
  std::visit(
      [&](auto member) {
        using Value = std::decay_t<decltype(std::declval<SecondSample>().*member)>;
        out.values = std::vector<Value>{};
      },
      column.member);
  return out;
}

}  // namespace

void TraceSettings::validate() const {
  if (pose_interval.count() < 1) fail("trace pose interval must be at least 1 tick, not {}", pose_interval.count());
}

TraceRecorder::TraceRecorder(const SimulationSpec& spec, TraceHeader header, const TraceSettings& settings)
    : settings_(settings), duration_(spec.settings.duration) {
  settings_.validate();
  const std::size_t robots = spec.robot_count();
  trace_.header = std::move(header);
  trace_.header.seed = spec.settings.seed;
  trace_.arena = spec.arena;
  trace_.robot_radius = spec.settings.robot.body_radius;
  trace_.grid = kExplorerGrid;
  trace_.initial_criticality.assign(robots, Criticality::kLo);
  trace_.criticality_changes.resize(robots);
  trace_.map_changes.resize(robots);
  trace_.target_changes.resize(robots);
  for (const MetricColumn& column : kMetricColumns) trace_.metrics.push_back(empty_column(column));
  busy_before_.assign(robots, 0);
  failed_before_.assign(robots, 0);
  switches_to_hi_before_.assign(robots, 0);
  const auto frames = static_cast<std::size_t>(duration_.count() / settings_.pose_interval.count() + 2);
  trace_.pose_ticks.reserve(frames);
  trace_.poses.reserve(frames * robots);
  trace_.transmissions.reserve(static_cast<std::size_t>(duration_.count()));
  trace_.receiver_bits.reserve(static_cast<std::size_t>(duration_.count()) * trace_.receiver_mask_bytes());
}

void TraceRecorder::observe(const SimulationSpec& spec, const SimulationState& state) {
  MCSWARM_ASSERT(state.bodies.size() == trace_.robot_count(), "a trace recorder observes one simulation");
  if (!started_) {
    MCSWARM_ASSERT(state.now == Tick(0), "a trace recorder must first see the initial state");
    started_ = true;
    for (std::size_t r = 0; r < trace_.robot_count(); ++r) {
      const MacProtocol& mac = state.macs[r];
      trace_.initial_criticality[r] = mac.criticality();
      trace_.buffer_names.resize(mac.buffer_count());
      for (std::size_t b = 0; b < mac.buffer_count(); ++b)
        trace_.buffer_names[b] = std::string(mac.buffer_name(BufferId(static_cast<BufferId::rep_type>(b))));
      if (const auto target = view_controller(state, r).target) trace_.target_changes[r].push_back({Tick(0), *target});
    }
    record_poses(state);
    return;
  }
  MCSWARM_ASSERT(state.now.count() == trace_.header.end_tick.count() + 1, "a trace recorder must see every tick in order");
  (void)spec;
  trace_.header.end_tick = state.now;
  record_transmissions(state);
  for (std::size_t r = 0; r < trace_.robot_count(); ++r) record_robot(state, r);
  record_metrics(state);
  if (state.now.count() % settings_.pose_interval.count() == 0 || state.now.count() == duration_.count())
    record_poses(state);
}

void TraceRecorder::record_poses(const SimulationState& state) {
  trace_.pose_ticks.push_back(state.now);
  for (const BodyState& body : state.bodies) trace_.poses.push_back(body.pose);
}

void TraceRecorder::record_transmissions(const SimulationState& state) {
  const std::size_t robots = trace_.robot_count();
  for (std::size_t sender = 0; sender < robots; ++sender) {
    const std::optional<Frame>& frame = state.outgoing[sender];
    if (!frame || !state.received[sender].transmitted) continue;
    const auto kind = frame->is_noop() ? Transmission::kNoop : static_cast<std::uint8_t>(1 + frame->buffer.value());
    trace_.transmissions.push_back({state.now, NodeId(static_cast<NodeId::rep_type>(sender)), kind});
    std::uint8_t bits = 0;  // the byte of receivers 8k .. 8k + 7 being filled
    for (std::size_t receiver = 0; receiver < robots; ++receiver) {
      const std::optional<Frame>& heard = state.received[receiver].frame;
      if (heard && heard->sender.index() == sender && receiver != sender)
        bits |= static_cast<std::uint8_t>(1U << (receiver % 8));
      if (receiver % 8 == 7 || receiver + 1 == robots) {
        trace_.receiver_bits.push_back(bits);
        bits = 0;
      }
    }
  }
}

void TraceRecorder::record_robot(const SimulationState& state, std::size_t robot) {
  const Tick now = state.now;
  const MacProtocol& mac = state.macs[robot];
  const Criticality level = mac.criticality();
  auto& changes = trace_.criticality_changes[robot];
  const Criticality before = changes.empty() ? trace_.initial_criticality[robot] : changes.back().level;
  // A switch to HI and back to LO in the same tick (an idle slot right after the failure that
  // switched) leaves the level unchanged; the MAC's switch counters still show both.
  // The level can only change when the MAC acts in an own slot (it then offers a frame).
  const bool acted = state.outgoing[robot].has_value();
  bool switched_to_hi = false;
  if (acted || level != before) {
    const std::uint64_t switches = mac.counters().switches_to_hi;
    switched_to_hi = switches > switches_to_hi_before_[robot];
    switches_to_hi_before_[robot] = switches;
  }
  if (switched_to_hi) {
    // The switch is decided at a failed evaluation, which adds one to `failed`; `busy` has not yet
    // counted this tick's send.
    changes.push_back({now, Criticality::kHi, busy_before_[robot], failed_before_[robot] + 1});
  }
  if ((switched_to_hi || before == Criticality::kHi) && level == Criticality::kLo)
    changes.push_back({now, Criticality::kLo, busy_before_[robot], failed_before_[robot]});
  MCSWARM_ASSERT((changes.empty() ? trace_.initial_criticality[robot] : changes.back().level) == level,
                 "the recorded criticality changes must end at the MAC's level");
  if (acted) {  // so do its busy-period counters
    const BusyPeriod period = busy_period(mac);
    busy_before_[robot] = period.busy;
    failed_before_[robot] = period.failed;
  }

  const ControllerView controller = view_controller(state, robot);
  auto& map = trace_.map_changes[robot];
  for (const CellChange& change : controller.map_changes) map.push_back({now, change.cell, change.after});
  auto& targets = trace_.target_changes[robot];
  if (controller.target && (targets.empty() || targets.back().cell != *controller.target)) {
    targets.push_back({now, *controller.target});
  }
}

void TraceRecorder::record_metrics(const SimulationState& state) {
  for (; samples_recorded_ < state.series.size(); ++samples_recorded_) {
    const SecondSample& sample = state.series[samples_recorded_];
    for (std::size_t c = 0; c < kMetricColumns.size(); ++c) {
      std::visit(
          [&](auto member) {
            using Value = std::decay_t<decltype(sample.*member)>;
            std::get<std::vector<Value>>(trace_.metrics[c].values).push_back(sample.*member);
          },
          kMetricColumns[c].member);
    }
  }
}

}  // namespace mcswarm
