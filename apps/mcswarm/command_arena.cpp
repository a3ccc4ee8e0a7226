// `mcswarm arena`: generate the arena for a seed and show it as text, JSON or an SVG picture.
//
// The JSON has exactly the schema of one entry of tests/testdata/reference-arenas.json (the
// reference generator's own output), so an arena can be compared with the reference by parsing
// both; doubles are written with enough digits to read back bit for bit.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <variant>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "arena_json.hpp"
#include "command.hpp"
#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/world/arena_generator.hpp"
#include "mcswarm/world/arena_svg.hpp"

namespace mcswarm::cli {
namespace {

struct ArenaOptions {
  std::uint64_t seed = 0;
  bool json = false;
  std::string svg_path;
};

/// The explorer's map cell of a start position in the arena, "(cx, cy)".
std::string start_cell(const Arena& arena, Vec2 position) {
  const CellIndex cell = MapGrid::for_half_extent(arena.half_extent).cell_of(position);
  return fmt::format("({}, {})", cell.cx, cell.cy);
}

void print_text(const Arena& arena) {
  fmt::print("arena seed {}: {:g} x {:g} m inside the walls\n\n", arena.seed, 2.0 * arena.half_extent,
             2.0 * arena.half_extent);
  fmt::print("walls ({}):\n", arena.walls.size());
  for (const auto& wall : arena.walls)
    fmt::print("  {:<11} centre ({:g}, {:g}) m, size {:g} x {:g} m\n", wall.id, wall.centre.x, wall.centre.y,
               wall.size.x, wall.size.y);

  fmt::print("\nrobots ({}):\n", arena.robots.size());
  fmt::print("  {:<7} {:>10} {:>10} {:>10}  {}\n", "id", "x [m]", "y [m]", "yaw [deg]", "start cell");
  for (const auto& robot : arena.robots)
    fmt::print("  {:<7} {:>10.6f} {:>10.6f} {:>10}  {}\n", fmt::format("node{}", robot.id.value()), robot.position.x,
               robot.position.y, robot.yaw_deg, start_cell(arena, robot.position));

  fmt::print("\nobstacles ({}):\n", arena.obstacles.size());
  fmt::print("  {:<8} {:<9} {:<11} {:>10} {:>10} {:>10}\n", "id", "shape", "size [m]", "x [m]", "y [m]", "yaw [deg]");
  for (const auto& obstacle : arena.obstacles) {
    if (const auto* box = std::get_if<Box>(&obstacle)) {
      fmt::print("  {:<8} {:<9} {:<11} {:>10.6f} {:>10.6f} {:>10}\n", box->id, "box",
                 fmt::format("{:g} x {:g}", box->size.x, box->size.y), box->centre.x, box->centre.y, box->yaw_deg);
    } else {
      const auto& cylinder = std::get<Cylinder>(obstacle);
      fmt::print("  {:<8} {:<9} {:<11} {:>10.6f} {:>10.6f} {:>10}\n", cylinder.id, "cylinder",
                 fmt::format("r {:g}", cylinder.radius), cylinder.centre.x, cylinder.centre.y, "-");
    }
  }
}

void run_arena(const ArenaOptions& options) {
  const Arena arena = generate_arena(options.seed);
  if (options.json) {
    fmt::print("{}\n", arena_to_json(arena).dump(2));
  } else {
    print_text(arena);
  }
  if (!options.svg_path.empty()) {
    write_svg_file(options.svg_path, arena_svg(arena));
    // With --json, stdout carries nothing but the JSON, so the note goes to stderr.
    if (options.json) {
      fmt::print(stderr, "wrote the arena picture to {}\n", options.svg_path);
    } else {
      fmt::print("\nwrote the arena picture to {}\n", options.svg_path);
    }
  }
}

void add_arena_command(CLI::App& app) {
  auto options = std::make_shared<ArenaOptions>();
  CLI::App* command = app.add_subcommand(
      "arena",
      "Generate the arena for a seed (walls, obstacles, robot starts) exactly as the reference generator does, "
      "and print it as a table, as JSON, or draw it as SVG.");
  // Checked on the text, before conversion, so that "-3" is reported as a negative seed rather than
  // as a failed conversion to an unsigned number.
  const CLI::Validator non_negative(
      [](std::string& value) -> std::string {
        if (!value.empty() && value.front() == '-') return "the seed must be >= 0 (got " + value + ")";
        std::uint64_t parsed = 0;
        const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), parsed);
        if (error == std::errc::result_out_of_range)
          return fmt::format("the seed must be at most {} (got {})", std::numeric_limits<std::uint64_t>::max(), value);
        if (error != std::errc{} || end != value.data() + value.size())
          return "the seed must be a whole number >= 0 (got \"" + value + "\")";
        return {};
      },
      "", "seed");
  command->add_option("--seed", options->seed,
                      "Arena seed (an integer >= 0). Seed N gives the arena the reference used for seed N; "
                      "arenas depend on the seed only, not on the cohesion mode or radio settings.")
      ->required()
      ->check(non_negative)
      ->type_name("N");
  command->add_flag("--json", options->json,
                    "Print the arena as JSON instead of tables: {seed, robots: [{id, x, y, yaw_deg}], obstacles: "
                    "[{id, shape, size_x, size_y | radius, x, y, yaw_deg (boxes)}]}, the schema of "
                    "tests/testdata/reference-arenas.json; positions in m, yaws in degrees, full precision.");
  command->add_option("--svg", options->svg_path,
                      "Also draw the arena (10 cm map grid, walls, obstacles, robot starts with heading and id) "
                      "into this SVG file, overwriting it.")
      ->type_name("FILE");
  command->callback([options] { run_arena(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(10, mcswarm::cli::add_arena_command)
