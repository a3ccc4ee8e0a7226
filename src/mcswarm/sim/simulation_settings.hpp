// Everything one simulated run depends on, as plain settings structs of the modules below.
//
// The experiment module reads these from TOML (experiment/config.hpp adds the sweep axes on top);
// the simulation only consumes them. Defaults are the paper's experiment as the reference code
// runs it, except the link model's k, which the paper sweeps (k = 1/4 here).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/app/controller.hpp"
#include "mcswarm/app/explorer_settings.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/frame.hpp"
#include "mcswarm/radio/mac_protocol.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/world/arena_generator.hpp"

namespace mcswarm {

/// The most robots one run simulates (arena.robot_count): as many as the radio has nodes
/// (kMaxRadioNodes, the room of a BitField), the largest swarm the simulator is built and tested for.
/// Nothing else is sized by it: bodies, maps, messages and known robots grow with the swarm.
inline constexpr int kMaxRobots = 1024;
static_assert(static_cast<std::size_t>(kMaxRobots) <= kMaxRadioNodes);

struct SimulationSettings {
  Ticks duration = seconds_to_ticks(1200);        ///< simulated time per run
  std::uint64_t seed = 1;                         ///< arena seed and seed of every random stream
  ArenaGeneratorSettings arena;                   ///< the reference arena generator
  PiPuckSpec robot;                               ///< the Pi-Puck
  LinkModel link{PaperLinkModel::with_k(0.25)};   ///< radio propagation
  MacSettings mac = MixedCriticalitySettings{};   ///< the MAC protocol and its buffers
  ExplorerSettings explorer;                      ///< the explorer's weights and variants
  CohesionPolicy cohesion = MixedCriticalityCohesion{};  ///< the paper's subject
  /// The swarm's controller; null: the paper's explorer (with `explorer` and `cohesion`). Set by
  /// code (a researcher's controller, the radio experiment's traffic), never by a config file.
  std::shared_ptr<const ControllerFactory> controller;
};

/// The paper's k of the link model (1/dropoff factor; the good state's for Gilbert-Elliott), or 0
/// for models without one. Runs are stored and plotted under this k.
double link_k(const LinkModel& link);

}  // namespace mcswarm
