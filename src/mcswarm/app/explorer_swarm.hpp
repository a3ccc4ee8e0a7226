// ExplorerSwarm: the paper's application as the swarm's controller, one ExplorerController per robot.
//
// This is the controller a run uses unless code supplies its own (app/controller.hpp). It resolves
// the MAC buffers the explorer queues into ("position" and "coverage") once, by name, and steps the
// robots' controllers in id order.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/app/controller.hpp"
#include "mcswarm/app/explorer_controller.hpp"
#include "mcswarm/app/explorer_settings.hpp"

namespace mcswarm {

class ExplorerSwarm final : public SwarmController {
 public:
  /// One explorer per robot of `context`; fails (Error) if the MAC lacks a "position" or "coverage"
  /// buffer or a robot starts off the map.
  ExplorerSwarm(const ControllerContext& context, const ExplorerSettings& settings, const CohesionPolicy& cohesion);

  void step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) override;
  [[nodiscard]] const ExplorationMap* map(NodeId robot) const override { return &explorers_.at(robot.index()).map(); }
  [[nodiscard]] std::optional<CellIndex> target(NodeId robot) const override { return explorers_.at(robot.index()).goal(); }
  void view(std::span<const NodeId> robots, std::span<RobotView> out) const override;
  [[nodiscard]] std::unique_ptr<SwarmController> clone() const override { return std::make_unique<ExplorerSwarm>(*this); }

  [[nodiscard]] std::span<const ExplorerController> explorers() const { return explorers_; }

 private:
  std::vector<ExplorerController> explorers_;
};

}  // namespace mcswarm
