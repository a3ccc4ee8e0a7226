// The [radio_experiment] table of the experiment config: where `mcswarm radio` puts its static
// nodes and how often each node queues a message into each MAC buffer.
//
// The rest of the radio experiment comes from the keys every command shares: the node count is
// arena.robot_count (every node is a robot that stands still), the link model radio.link, the MAC
// and its buffers radio.mac, the length experiment.duration_s and the seed experiment.seed
// (radio_experiment.hpp, `radio_experiment_config`). Runs of the exploration experiment ignore
// this table, so it is not part of a run's effective config (the result store's identity of a run).
// The keys are declared in the key table (config_keys.cpp) like every other key.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcswarm/core/tick.hpp"

namespace mcswarm {

/// How the nodes are placed (radio_experiment.layout).
enum class NodeLayout : std::uint8_t {
  kLine,    ///< node i at (i * spacing, 0)
  kGrid,    ///< rows of ceil(sqrt(N)) nodes, spacing apart
  kCircle,  ///< evenly on a circle of the radius round the origin
  kFile,    ///< one "x,y" line per node in positions_file
};

/// The layouts' names in configs, in declaration order.
inline constexpr std::array<std::pair<NodeLayout, std::string_view>, 4> kNodeLayoutNames{{
    {NodeLayout::kLine, "line"},
    {NodeLayout::kGrid, "grid"},
    {NodeLayout::kCircle, "circle"},
    {NodeLayout::kFile, "file"},
}};

[[nodiscard]] constexpr std::string_view node_layout_name(NodeLayout layout) {
  for (const auto& [value, name] : kNodeLayoutNames) {
    if (value == layout) return name;
  }
  return "?";
}

struct RadioExperimentSettings {
  NodeLayout layout = NodeLayout::kLine;
  double spacing = 0.5;         ///< m, line and grid: distance between neighbours
  double radius = 1.0;          ///< m, circle
  std::string positions_file;   ///< file: a CSV of "x,y" lines, one per node (read_positions_csv)
  /// Per MAC buffer, in the order of radio.mac.buffers: every node queues one message into the
  /// buffer every period ticks. One period applies to every buffer (TOML: period_ticks = 100 or
  /// period_ticks = [100, 50]).
  std::vector<Ticks> periods{Ticks(100)};
};

}  // namespace mcswarm
