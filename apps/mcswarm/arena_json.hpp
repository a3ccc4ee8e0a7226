// An arena as JSON in the schema of one entry of tests/testdata/reference-arenas.json (`seed`,
// `robots` with id/x/y/yaw_deg, `obstacles` with id/shape/sizes/x/y[/yaw_deg]), full precision.
// Used by `mcswarm arena --json` and by `mcswarm reproduce` for the map figure.
#pragma once

#include <nlohmann/json.hpp>

#include "mcswarm/world/arena.hpp"

namespace mcswarm::cli {

nlohmann::ordered_json arena_to_json(const Arena& arena);

}  // namespace mcswarm::cli
