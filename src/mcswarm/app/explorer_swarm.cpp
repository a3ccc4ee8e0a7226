#include "mcswarm/app/explorer_swarm.hpp"

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

BufferId explorer_buffer(const MacProtocol& mac, std::string_view name) {
  try {
    return mac.buffer_id(name);
  } catch (const Error& e) {
    fail("radio.mac.buffers: the explorer queues into buffers named 'position' and 'coverage': {}", e.what());
  }
}

}  // namespace

ExplorerSwarm::ExplorerSwarm(const ControllerContext& context, const ExplorerSettings& settings,
                             const CohesionPolicy& cohesion) {
  const ExplorerBuffers buffers{.position = explorer_buffer(context.mac, "position"),
                                .coverage = explorer_buffer(context.mac, "coverage")};
  explorers_.reserve(context.robots.size());
  for (const RobotStart& start : context.robots)
    explorers_.emplace_back(start.id, start.pose(), settings, cohesion, context.robot, buffers, context.map_grid);
}

void ExplorerSwarm::step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) {
  MCSWARM_ASSERT(perceptions.size() == explorers_.size() && outputs.size() == explorers_.size(),
                 "one perception and one output per robot");
  for (std::size_t i = 0; i < explorers_.size(); ++i) explorers_[i].step(perceptions[i], outputs[i]);
}

void ExplorerSwarm::view(std::span<const NodeId> robots, std::span<RobotView> out) const {
  MCSWARM_ASSERT(out.size() == robots.size(), "one view per robot");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const ExplorerController& explorer = explorers_.at(robots[i].index());
    out[i] = {&explorer.map(), explorer.goal()};
  }
}

}  // namespace mcswarm
