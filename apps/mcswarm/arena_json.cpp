#include "arena_json.hpp"

#include <fmt/format.h>

namespace mcswarm::cli {

nlohmann::ordered_json arena_to_json(const Arena& arena) {
  nlohmann::ordered_json robots = nlohmann::ordered_json::array();
  for (const auto& robot : arena.robots) {
    robots.push_back({{"id", fmt::format("node{}", robot.id.value())},
                      {"x", robot.position.x},
                      {"y", robot.position.y},
                      {"yaw_deg", robot.yaw_deg}});
  }
  nlohmann::ordered_json obstacles = nlohmann::ordered_json::array();
  for (const auto& obstacle : arena.obstacles) {
    if (const auto* box = std::get_if<Box>(&obstacle)) {
      obstacles.push_back({{"id", box->id},
                           {"shape", "box"},
                           {"size_x", box->size.x},
                           {"size_y", box->size.y},
                           {"x", box->centre.x},
                           {"y", box->centre.y},
                           {"yaw_deg", box->yaw_deg}});
    } else {
      const auto& cylinder = std::get<Cylinder>(obstacle);
      obstacles.push_back({{"id", cylinder.id},
                           {"shape", "cylinder"},
                           {"radius", cylinder.radius},
                           {"x", cylinder.centre.x},
                           {"y", cylinder.centre.y}});
    }
  }
  return {{"seed", arena.seed}, {"robots", std::move(robots)}, {"obstacles", std::move(obstacles)}};
}

}  // namespace mcswarm::cli
