#include "mcswarm/trace/trace_recorder.hpp"

#include <optional>
#include <span>
#include <variant>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {

namespace {

// ---- What the recorder reads of a robot's controller and MAC, and nothing else ---------------

/// The controller data a trace records of a robot (SwarmController::view): its target cell and its
/// map's changes of the tick just stepped, for controllers that have them (the explorer does;
/// others record neither).
std::span<const CellChange> map_changes(const RobotView& view) {
  return view.map != nullptr ? view.map->changes() : std::span<const CellChange>{};
}

/// The grid of the robots' maps (exploration_map.hpp): the one the arena's size gives.
TraceGrid map_grid_of(const SimulationSpec& spec) {
  const MapGrid grid = spec.truth.grid();
  return {grid.size(), 1.0 / kCellsPerMetre, grid.offset()};
}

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
  if (block_length.count() < 1) fail("trace block length must be at least 1 tick, not {}", block_length.count());
}

TraceRecorder::TraceRecorder(const SimulationSpec& spec, TraceHeader header, TraceWriter::Sink sink,
                             const TraceSettings& settings)
    : settings_(settings), duration_(spec.settings.duration), writer_(std::move(sink)) {
  settings_.validate();
  const std::size_t robots = spec.robot_count();
  block_.header = std::move(header);
  block_.header.seed = spec.settings.seed;
  block_.header.end_tick = Tick(duration_.count());
  block_.header.block_length = settings_.block_length;
  block_.arena = spec.arena;
  block_.robot_radius = spec.settings.robot.body_radius;
  block_.grid = map_grid_of(spec);
  block_.initial_criticality.assign(robots, Criticality::kLo);
  block_.criticality_changes.resize(robots);
  block_.map_changes.resize(robots);
  block_.target_changes.resize(robots);
  for (const MetricColumn& column : kMetricColumns) block_.metrics.push_back(empty_column(column));
  robots_.resize(robots);
  ids_.resize(robots);
  views_.resize(robots);
  // The first block's size, reused by every later one.
  const auto frames = static_cast<std::size_t>(settings_.block_length.count() / settings_.pose_interval.count() + 2);
  block_.pose_ticks.reserve(frames);
  block_.poses.reserve(frames * robots);
  block_.transmissions.reserve(static_cast<std::size_t>(settings_.block_length.count()));
  block_.receiver_bits.reserve(static_cast<std::size_t>(settings_.block_length.count()) * block_.receiver_mask_bytes());
  writer_.begin(block_);
  block_end_ = writer_.next_block().last;
}

void TraceRecorder::observe(const SimulationSpec& spec, const SimulationState& state) {
  MCSWARM_ASSERT(state.bodies.size() == block_.robot_count(), "a trace recorder observes one simulation");
  MCSWARM_ASSERT(!writer_.complete(), "a trace recorder observes up to the run's duration and no further");
  (void)spec;
  if (!started_) {
    MCSWARM_ASSERT(state.now == Tick(0), "a trace recorder must first see the initial state");
    started_ = true;
    for (std::size_t r = 0; r < block_.robot_count(); ++r) ids_[r] = state.macs[r].id();
    state.controller->view(ids_, views_);
    for (std::size_t r = 0; r < block_.robot_count(); ++r) {
      const MacProtocol& mac = state.macs[r];
      robots_[r].level = block_.initial_criticality[r] = mac.criticality();
      block_.buffer_names.resize(mac.buffer_count());
      for (std::size_t b = 0; b < mac.buffer_count(); ++b)
        block_.buffer_names[b] = std::string(mac.buffer_name(BufferId(static_cast<BufferId::rep_type>(b))));
      if (const auto target = views_[r].target) {
        block_.target_changes[r].push_back({Tick(0), *target});
        robots_[r].target = target;
      }
    }
    record_poses(state);
  } else {
    MCSWARM_ASSERT(state.now == observed_ + Ticks(1), "a trace recorder must see every tick in order");
    record_transmissions(state);
    state.controller->view(ids_, views_);
    for (std::size_t r = 0; r < block_.robot_count(); ++r) record_robot(state, r);
    record_metrics(state);
    if (state.now.count() % settings_.pose_interval.count() == 0 || state.now.count() == duration_.count())
      record_poses(state);
  }
  observed_ = state.now;
  if (state.now == block_end_) finish_block();
}

void TraceRecorder::finish_block() {
  writer_.write_block(block_);
  if (writer_.complete()) return;
  block_end_ = writer_.next_block().last;
  block_.pose_ticks.clear();
  block_.poses.clear();
  block_.transmissions.clear();
  block_.receiver_bits.clear();
  for (std::size_t r = 0; r < block_.robot_count(); ++r) {
    block_.initial_criticality[r] = robots_[r].level;
    block_.criticality_changes[r].clear();
    block_.map_changes[r].clear();
    block_.target_changes[r].clear();
  }
  for (TraceMetricColumn& column : block_.metrics) std::visit([](auto& values) { values.clear(); }, column.values);
}

void TraceRecorder::record_poses(const SimulationState& state) {
  block_.pose_ticks.push_back(state.now);
  for (const BodyState& body : state.bodies) block_.poses.push_back(body.pose);
}

void TraceRecorder::record_transmissions(const SimulationState& state) {
  const std::size_t robots = block_.robot_count();
  for (std::size_t sender = 0; sender < robots; ++sender) {
    const std::optional<Frame>& frame = state.outgoing[sender];
    if (!frame || !state.received[sender].transmitted) continue;
    const auto kind = frame->is_noop() ? Transmission::kNoop : static_cast<std::uint8_t>(1 + frame->buffer.value());
    block_.transmissions.push_back({state.now, NodeId(static_cast<NodeId::rep_type>(sender)), kind});
    std::uint8_t bits = 0;  // the byte of receivers 8k .. 8k + 7 being filled
    for (std::size_t receiver = 0; receiver < robots; ++receiver) {
      const FrameRef& heard = state.received[receiver].frame;
      if (heard && heard->sender.index() == sender && receiver != sender)
        bits |= static_cast<std::uint8_t>(1U << (receiver % 8));
      if (receiver % 8 == 7 || receiver + 1 == robots) {
        block_.receiver_bits.push_back(bits);
        bits = 0;
      }
    }
  }
}

void TraceRecorder::record_robot(const SimulationState& state, std::size_t robot) {
  const Tick now = state.now;
  const MacProtocol& mac = state.macs[robot];
  RobotMemory& memory = robots_[robot];
  const Criticality level = mac.criticality();
  auto& changes = block_.criticality_changes[robot];
  // A switch to HI and back to LO in the same tick (an idle slot right after the failure that
  // switched) leaves the level unchanged; the MAC's switch counters still show both.
  // The level can only change when the MAC acts in an own slot (it then offers a frame).
  const bool acted = state.outgoing[robot].has_value();
  bool switched_to_hi = false;
  if (acted || level != memory.level) {
    const std::uint64_t switches = mac.counters().switches_to_hi;
    switched_to_hi = switches > memory.switches_to_hi_before;
    memory.switches_to_hi_before = switches;
  }
  if (switched_to_hi) {
    // The switch is decided at a failed evaluation, which adds one to `failed`; `busy` has not yet
    // counted this tick's send.
    changes.push_back({now, Criticality::kHi, memory.busy_before, memory.failed_before + 1});
    memory.level = Criticality::kHi;
  }
  if (memory.level == Criticality::kHi && level == Criticality::kLo) {
    changes.push_back({now, Criticality::kLo, memory.busy_before, memory.failed_before});
    memory.level = Criticality::kLo;
  }
  MCSWARM_ASSERT(memory.level == level, "the recorded criticality changes must end at the MAC's level");
  if (acted) {  // so do its busy-period counters
    const BusyPeriod period = busy_period(mac);
    memory.busy_before = period.busy;
    memory.failed_before = period.failed;
  }

  const RobotView& controller = views_[robot];
  auto& map = block_.map_changes[robot];
  for (const CellChange& change : map_changes(controller)) map.push_back({now, change.cell, change.after});
  if (controller.target && controller.target != memory.target) {
    block_.target_changes[robot].push_back({now, *controller.target});
    memory.target = controller.target;
  }
}

void TraceRecorder::record_metrics(const SimulationState& state) {
  for (; samples_recorded_ < state.series.size(); ++samples_recorded_) {
    const SecondSample& sample = state.series[samples_recorded_];
    for (std::size_t c = 0; c < kMetricColumns.size(); ++c) {
      std::visit(
          [&](auto member) {
            using Value = std::decay_t<decltype(sample.*member)>;
            std::get<std::vector<Value>>(block_.metrics[c].values).push_back(sample.*member);
          },
          kMetricColumns[c].member);
    }
  }
}

}  // namespace mcswarm
