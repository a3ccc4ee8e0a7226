// Tests of world/arena_svg.hpp: which elements an arena picture has, where the grid lines are, and
// that boxes are turned by their yaw.
#include "mcswarm/world/arena_svg.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/world/arena_generator.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::count_of;

/// The text between `<g class="name">` and its closing tag (groups of draw_arena do not nest
/// except robot/obstacle groups inside their layer, which end before the layer does).
std::string layer(const std::string& svg, const std::string& name) {
  const auto start = svg.find("<g class=\"" + name + "\">");
  if (start == std::string::npos) return {};
  const auto end = svg.find("\n  </g>", start);  // the layer's own closing tag, at depth 0
  return svg.substr(start, end - start);
}

/// The value of the attribute `name` in the element starting at `element` ("" if absent).
std::string attribute(std::string_view element, std::string_view name) {
  // Searched in two steps: a concatenated key string trips g++ 12's -Wrestrict false positive at -O3.
  std::size_t start = element.find(name);
  while (start != std::string_view::npos &&
         !(start > 0 && element[start - 1] == ' ' && element.substr(start + name.size(), 2) == "=\"")) {
    start = element.find(name, start + 1);
  }
  if (start == std::string_view::npos) return {};
  const auto value = start + name.size() + 2;
  return std::string(element.substr(value, element.find('"', value) - value));
}

/// The x1 of every vertical <line> (x1 == x2) in `svg`, in document order.
std::vector<std::string> vertical_line_xs(const std::string& svg) {
  std::vector<std::string> xs;
  for (auto at = svg.find("<line "); at != std::string::npos; at = svg.find("<line ", at + 1)) {
    const std::string_view element = std::string_view(svg).substr(at, svg.find('>', at) - at);
    const std::string x1 = attribute(element, "x1");
    if (!x1.empty() && x1 == attribute(element, "x2")) xs.push_back(x1);
  }
  return xs;
}

/// One box, one cylinder, two robots inside the standard walls.
Arena small_arena() {
  Arena arena;
  arena.seed = 0;
  arena.walls = make_boundary_walls(3.0, 0.01);
  arena.obstacles.emplace_back(Box{"box-l-0", {1.0, 1.0}, {0.4, 0.4}, 30});
  arena.obstacles.emplace_back(Cylinder{"cyl-s-0", {-1.0, 0.5}, 0.1});
  arena.robots.push_back({NodeId{0}, {0.0, 0.0}, 0});
  arena.robots.push_back({NodeId{1}, {0.5, -0.5}, 90});
  return arena;
}

TEST(DrawArena, OneElementPerThing) {
  SvgCanvas canvas({{-3.3, -3.3}, {3.3, 3.3}}, 100.0);
  draw_arena(canvas, small_arena());
  const std::string svg = canvas.str();
  EXPECT_EQ(count_of(svg, "<rect "), 5U);    // 4 walls + 1 box
  EXPECT_EQ(count_of(svg, "<circle "), 3U);  // 1 cylinder + 2 robots
  // Grid: cells centred on -3.0, -2.9, ..., 3.0 (61 per axis) have 62 boundaries per axis, drawn
  // both ways: 124 lines; plus one heading line per robot.
  EXPECT_EQ(count_of(layer(svg, "grid"), "<line "), 124U);
  EXPECT_EQ(count_of(layer(svg, "robots"), "<line "), 2U);
  EXPECT_EQ(count_of(svg, "<line "), 126U);
  EXPECT_EQ(count_of(svg, ">node0</text>"), 1U);
  EXPECT_EQ(count_of(svg, ">node1</text>"), 1U);
}

TEST(DrawArena, GridLinesSitOnOddMultiplesOfFiveCentimetres) {
  // View starting at x = -3.3 m at 100 px/m: world x = px / 100 - 3.3.
  SvgCanvas canvas({{-3.3, -3.3}, {3.3, 3.3}}, 100.0);
  draw_arena(canvas, small_arena());
  const std::string grid = layer(canvas.str(), "grid");
  int lines = 0;
  double smallest = 1e9;
  double largest = -1e9;
  for (const std::string& x1 : vertical_line_xs(grid)) {
    const double x = std::stod(x1) / 100.0 - 3.3;
    const double twentieths = x / 0.05;  // an odd integer for a cell boundary
    EXPECT_NEAR(twentieths, std::round(twentieths), 1e-6) << x;
    EXPECT_EQ(std::abs(static_cast<long>(std::lround(twentieths))) % 2, 1) << x;
    smallest = std::min(smallest, x);
    largest = std::max(largest, x);
    ++lines;
  }
  EXPECT_EQ(lines, 62);
  // The outer boundaries: half a cell beyond the centres of cells 0 and 60 (at -3.0 and +3.0 m).
  EXPECT_NEAR(smallest, -3.05, 1e-9);
  EXPECT_NEAR(largest, 3.05, 1e-9);
}

TEST(DrawArena, BoxesAreTurnedByTheirYaw) {
  SvgCanvas canvas({{-3.3, -3.3}, {3.3, 3.3}}, 100.0);
  draw_arena(canvas, small_arena());
  // box-l-0 at (1, 1) m -> (430, 230) px, yaw 30 deg counter-clockwise -> rotate(-30) on screen.
  EXPECT_THAT(canvas.str(), HasSubstr(R"svg(<rect x="410" y="210" width="40" height="40" transform="rotate(-30 430 230)")svg"));
}

TEST(DrawArena, RobotsAreBodyCirclesWithAHeadingLine) {
  SvgCanvas canvas({{-3.3, -3.3}, {3.3, 3.3}}, 100.0);
  draw_arena(canvas, small_arena());
  const std::string svg = canvas.str();
  // node1 at (0.5, -0.5) m -> (380, 380) px; radius 0.0362 m -> 3.62 px; heading 90 deg (north):
  // the line goes 2 radii = 7.24 px up the screen.
  EXPECT_THAT(svg, HasSubstr(R"(<circle cx="380" cy="380" r="3.62")"));
  EXPECT_THAT(svg, HasSubstr(R"(<line x1="380" y1="380" x2="380" y2="372.76")"));
  EXPECT_THAT(svg, HasSubstr("<title>node1 at (0.500, -0.500) m, heading 90 deg</title>"));
}

TEST(DrawArena, OptionsTurnLayersOff) {
  SvgCanvas canvas({{-3.3, -3.3}, {3.3, 3.3}}, 100.0);
  ArenaDrawOptions options;
  options.grid = false;
  options.robot_ids = false;
  options.obstacle_ids = true;
  draw_arena(canvas, small_arena(), options);
  const std::string svg = canvas.str();
  EXPECT_THAT(svg, Not(HasSubstr("class=\"grid\"")));
  EXPECT_EQ(count_of(svg, "<line "), 2U);
  EXPECT_THAT(svg, Not(HasSubstr(">node0</text>")));
  EXPECT_THAT(svg, HasSubstr(">box-l-0</text>"));
  EXPECT_THAT(svg, HasSubstr(">cyl-s-0</text>"));
}

TEST(ArenaSvg, SeedOnePicture) {
  const Arena arena = generate_arena(1);
  const std::string svg = arena_svg(arena);
  EXPECT_THAT(svg, StartsWith("<svg"));
  EXPECT_THAT(svg, HasSubstr(">arena seed 1</text>"));
  EXPECT_THAT(svg, HasSubstr("class=\"legend\""));
  // Seed 1 has 7 boxes and 2 cylinders; the robots layer holds 10 starts.
  EXPECT_EQ(count_of(layer(svg, "obstacles"), "<rect "), 7U);
  EXPECT_EQ(count_of(layer(svg, "obstacles"), "<circle "), 2U);
  EXPECT_EQ(count_of(layer(svg, "robots"), "<circle "), 10U);
  EXPECT_EQ(count_of(layer(svg, "walls"), "<rect "), 4U);
  // box-l-0 has yaw 256 deg.
  EXPECT_THAT(layer(svg, "obstacles"), HasSubstr("transform=\"rotate(-256 "));
  EXPECT_EQ(svg, arena_svg(generate_arena(1)));
}

}  // namespace
}  // namespace mcswarm
