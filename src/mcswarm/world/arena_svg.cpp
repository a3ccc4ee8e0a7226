// Arena pictures. Colours are chosen to stay readable in greyscale print: dark walls, mid-grey
// boxes, lighter cylinders, robots in one saturated colour.
#include "mcswarm/world/arena_svg.hpp"

#include <cmath>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

namespace mcswarm {
namespace {

constexpr double kPixelsPerMetre = 100.0;
constexpr double kBorder = 0.3;        // m of space around the walls
constexpr double kTitleSpace = 0.25;   // m above the border for the title
constexpr double kLegendSpace = 0.25;  // m below the border for the legend

const SvgStyle kGridStyle{.fill = "none", .stroke = "#d8d8d8", .stroke_width = 0.5, .opacity = 1.0, .dash_array = {}};
const SvgStyle kWallStyle{.fill = "#303030", .stroke = "none", .stroke_width = 0.0, .opacity = 1.0, .dash_array = {}};
const SvgStyle kBoxStyle{.fill = "#808080", .stroke = "#404040", .stroke_width = 1.0, .opacity = 1.0, .dash_array = {}};
const SvgStyle kCylinderStyle{
    .fill = "#b0b0b0", .stroke = "#404040", .stroke_width = 1.0, .opacity = 1.0, .dash_array = {}};
const SvgStyle kRobotStyle{.fill = "#1f77b4", .stroke = "#0b3a5e", .stroke_width = 1.0, .opacity = 1.0, .dash_array = {}};
const SvgStyle kHeadingStyle{.fill = "none", .stroke = "#d62728", .stroke_width = 1.5, .opacity = 1.0, .dash_array = {}};
const SvgTextStyle kLabelStyle{.font_size = 9.0, .fill = "#0b3a5e", .anchor = TextAnchor::kStart, .font_family = "sans-serif"};
const SvgTextStyle kObstacleLabelStyle{
    .font_size = 8.0, .fill = "#202020", .anchor = TextAnchor::kMiddle, .font_family = "sans-serif"};

std::string robot_name(NodeId id) { return fmt::format("node{}", id.value()); }

/// Cell boundaries: with cells centred on multiples of `cell_size` out to the walls, the lines are
/// at (k + 1/2) * cell_size, from half a cell outside one wall to half a cell outside the other.
void draw_grid(SvgCanvas& canvas, double half_extent, double cell_size) {
  const int cells_per_half = static_cast<int>(std::lround(half_extent / cell_size));
  const double outer = (cells_per_half + 0.5) * cell_size;
  canvas.begin_group(fmt::format("map cells {} m", cell_size), "grid");
  for (int k = -cells_per_half - 1; k <= cells_per_half; ++k) {
    const double at = (k + 0.5) * cell_size;
    canvas.line({at, -outer}, {at, outer}, kGridStyle);
    canvas.line({-outer, at}, {outer, at}, kGridStyle);
  }
  canvas.end_group();
}

void draw_robot(SvgCanvas& canvas, const RobotStart& robot, const ArenaDrawOptions& options) {
  const std::string name = robot_name(robot.id);
  canvas.begin_group(fmt::format("{} at ({:.3f}, {:.3f}) m, heading {} deg", name, robot.position.x,
                                 robot.position.y, robot.yaw_deg),
                     "robot");
  canvas.circle(robot.position, options.robot_radius, kRobotStyle);
  const Pose pose = robot.pose();
  canvas.line(pose.position, pose.position + unit_vector(pose.yaw) * (2.0 * options.robot_radius), kHeadingStyle);
  if (options.robot_ids)
    canvas.text(robot.position + Vec2{1.3 * options.robot_radius, 1.3 * options.robot_radius}, name, kLabelStyle);
  canvas.end_group();
}

void draw_obstacle(SvgCanvas& canvas, const Obstacle& obstacle, const ArenaDrawOptions& options) {
  std::visit(
      [&](const auto& body) {
        using Body = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<Body, Box>) {
          canvas.begin_group(fmt::format("{}: box {} x {} m at ({:.3f}, {:.3f}) m, yaw {} deg", body.id, body.size.x,
                                         body.size.y, body.centre.x, body.centre.y, body.yaw_deg),
                             "box");
          canvas.rect(body.centre, body.size, body.yaw(), kBoxStyle);
        } else {
          canvas.begin_group(fmt::format("{}: cylinder r {} m at ({:.3f}, {:.3f}) m", body.id, body.radius,
                                         body.centre.x, body.centre.y),
                             "cylinder");
          canvas.circle(body.centre, body.radius, kCylinderStyle);
        }
        if (options.obstacle_ids) canvas.text(body.centre, body.id, kObstacleLabelStyle);
        canvas.end_group();
      },
      obstacle);
}

/// A row of swatches along the bottom edge naming what each mark is.
void draw_legend(SvgCanvas& canvas, Vec2 start) {
  const SvgTextStyle style{.font_size = 11.0, .fill = "black", .anchor = TextAnchor::kStart, .font_family = "sans-serif"};
  constexpr double kSwatch = 0.12;   // m
  constexpr double kEntry = 1.45;    // m from one entry to the next
  canvas.begin_group("legend", "legend");
  Vec2 at = start;
  const auto label = [&](std::string_view text) {
    canvas.text(at + Vec2{kSwatch, -0.04}, text, style);
    at.x += kEntry;
  };
  canvas.rect(at, {kSwatch, kSwatch / 4.0}, 0.0, kWallStyle);
  label("wall");
  canvas.rect(at, {kSwatch, kSwatch}, 0.0, kBoxStyle);
  label("box (yaw)");
  canvas.circle(at, kSwatch / 2.0, kCylinderStyle);
  label("cylinder");
  canvas.circle(at, kSwatch / 2.0, kRobotStyle);
  canvas.line(at, at + Vec2{kSwatch, 0.0}, kHeadingStyle);
  label("robot start, heading");
  canvas.end_group();
}

}  // namespace

void draw_arena(SvgCanvas& canvas, const Arena& arena, const ArenaDrawOptions& options) {
  if (options.grid) draw_grid(canvas, arena.half_extent, options.cell_size);
  canvas.begin_group("walls", "walls");
  for (const auto& wall : arena.walls) canvas.rect(wall.centre, wall.size, wall.yaw(), kWallStyle);
  canvas.end_group();
  canvas.begin_group("obstacles", "obstacles");
  for (const auto& obstacle : arena.obstacles) draw_obstacle(canvas, obstacle, options);
  canvas.end_group();
  canvas.begin_group("robot starts", "robots");
  for (const auto& robot : arena.robots) draw_robot(canvas, robot, options);
  canvas.end_group();
}

std::string arena_svg(const Arena& arena, const ArenaDrawOptions& options) {
  const double edge = arena.half_extent + kBorder;
  const WorldRect view{{-edge, -edge - kLegendSpace}, {edge, edge + kTitleSpace}};
  SvgCanvas canvas(view, kPixelsPerMetre);
  canvas.text({-edge + 0.05, edge + 0.08}, fmt::format("arena seed {}", arena.seed),
              {.font_size = 16.0, .fill = "black", .anchor = TextAnchor::kStart, .font_family = "sans-serif"});
  draw_arena(canvas, arena, options);
  draw_legend(canvas, {-edge + 0.15, -edge - 0.1});
  return canvas.str();
}

}  // namespace mcswarm
