#include "mcswarm/sim/map_picture.hpp"

#include <fmt/format.h>

#include <iterator>

#include "mcswarm/core/output_file.hpp"
#include "mcswarm/world/arena_svg.hpp"
#include "mcswarm/world/svg.hpp"

namespace mcswarm {

namespace {

constexpr double kPixelsPerMetre = 100.0;
constexpr double kMargin = 40.0;

const char* cell_colour(CellStatus status) {
  switch (status) {
    case CellStatus::kUnknown: return "#3a9d3a";   // green
    case CellStatus::kFrontier: return "#d62728";  // red
    case CellStatus::kFree: return "#dddddd";      // light grey
    case CellStatus::kOccupied: return "#000000";  // black
  }
  return "#ff00ff";
}

}  // namespace

std::string_view to_string(CellStatus status) {
  switch (status) {
    case CellStatus::kUnknown: return "Unknown";
    case CellStatus::kFrontier: return "Frontier";
    case CellStatus::kFree: return "Free";
    case CellStatus::kOccupied: return "Occupied";
  }
  return "?";
}

std::string map_svg(const Arena& arena, const ExplorationMap& map, std::span<const BodyState> bodies,
                    std::size_t highlight, const std::string& title) {
  const double extent = arena.half_extent + 0.1;
  SvgCanvas canvas({{-extent, -extent}, {extent, extent}}, kPixelsPerMetre, kMargin);
  SvgTextStyle heading;
  heading.font_size = 16.0;
  canvas.text({-extent, extent + 0.15}, title, heading);

  canvas.begin_group("map cells", "cells");
  const double cell = 1.0 / kCellsPerMetre;
  const MapGrid grid = map.grid();
  for (int cx = 0; cx < grid.size(); ++cx) {
    for (int cy = 0; cy < grid.size(); ++cy) {
      const CellIndex index{cx, cy};
      SvgStyle style;
      style.fill = cell_colour(map.status(index));
      style.stroke = "none";
      canvas.rect(grid.cell_centre(index), {cell, cell}, 0.0, style);
    }
  }
  canvas.end_group();

  // The true arena on top, with the robots where they are now (headings rounded to degrees).
  Arena now = arena;
  for (std::size_t i = 0; i < now.robots.size() && i < bodies.size(); ++i) {
    now.robots[i].position = bodies[i].pose.position;
    now.robots[i].yaw_deg = static_cast<int>(std::lround(radians_to_degrees(bodies[i].pose.yaw)));
  }
  ArenaDrawOptions options;
  options.grid = false;
  draw_arena(canvas, now, options);
  if (highlight < bodies.size()) {
    SvgStyle ring;
    ring.stroke = "#1f77b4";
    ring.stroke_width = 3.0;
    canvas.circle(bodies[highlight].pose.position, 0.07, ring);
  }
  return canvas.str();
}

void write_map_csv(const std::filesystem::path& path, const ExplorationMap& map) {
  fmt::memory_buffer text;
  fmt::format_to(std::back_inserter(text), "cx,cy,status\n");
  for (int cx = 0; cx < map.grid().size(); ++cx) {
    for (int cy = 0; cy < map.grid().size(); ++cy)
      fmt::format_to(std::back_inserter(text), "{},{},{}\n", cx, cy, to_string(map.status({cx, cy})));
  }
  write_file_atomically(path, {text.data(), text.size()}, "map file");
}

}  // namespace mcswarm
