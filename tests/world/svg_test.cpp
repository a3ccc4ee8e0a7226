// Tests of world/svg.hpp: the world-to-pixel transform, the elements and attributes written, and
// file output.
#include "mcswarm/world/svg.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "mcswarm/core/error.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::count_of;

const WorldRect kArenaView{{-3.0, -3.0}, {3.0, 3.0}};

TEST(SvgCanvas, MapsTheTopLeftCornerOfTheViewToTheOrigin) {
  const SvgCanvas canvas(kArenaView, 100.0);
  EXPECT_EQ(canvas.to_pixels({-3.0, 3.0}), (Vec2{0.0, 0.0}));
  EXPECT_EQ(canvas.to_pixels({3.0, -3.0}), (Vec2{600.0, 600.0}));  // bottom-right
  EXPECT_EQ(canvas.to_pixels({0.0, 0.0}), (Vec2{300.0, 300.0}));
  // y up in the world is y down on screen: 1 m north is 100 px higher.
  EXPECT_EQ(canvas.to_pixels({0.0, 1.0}), (Vec2{300.0, 200.0}));
  EXPECT_EQ(canvas.width(), 600.0);
  EXPECT_EQ(canvas.height(), 600.0);
}

TEST(SvgCanvas, MarginShiftsEverythingAndGrowsThePicture) {
  // A 2 m x 1 m view at 50 px/m with 10 px margins: 100 + 20 by 50 + 20 px.
  const SvgCanvas canvas({{0.0, 0.0}, {2.0, 1.0}}, 50.0, 10.0);
  EXPECT_EQ(canvas.to_pixels({0.0, 1.0}), (Vec2{10.0, 10.0}));
  EXPECT_EQ(canvas.to_pixels({2.0, 0.0}), (Vec2{110.0, 60.0}));
  EXPECT_EQ(canvas.width(), 120.0);
  EXPECT_EQ(canvas.height(), 70.0);
  EXPECT_THAT(canvas.str(), StartsWith(R"(<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="120" height="70")"));
}

TEST(SvgCanvas, RejectsEmptyViewsAndBadScales) {
  EXPECT_THROW(SvgCanvas({{0.0, 0.0}, {0.0, 1.0}}, 10.0), Error);
  EXPECT_THROW(SvgCanvas({{0.0, 1.0}, {1.0, 0.0}}, 10.0), Error);
  EXPECT_THROW(SvgCanvas(kArenaView, 0.0), Error);
  EXPECT_THROW(SvgCanvas(kArenaView, 10.0, -1.0), Error);
}

TEST(SvgCanvas, WritesOneElementPerCall) {
  SvgCanvas canvas(kArenaView, 100.0);
  const SvgStyle style;
  canvas.rect({0.0, 0.0}, {1.0, 1.0}, 0.0, style);
  canvas.rect({1.0, 1.0}, {0.2, 0.4}, 0.5, style);
  canvas.circle({0.0, 0.0}, 0.1, style);
  canvas.line({0.0, 0.0}, {1.0, 0.0}, style);
  canvas.line({0.0, 0.0}, {0.0, 1.0}, style);
  const std::vector<Vec2> points{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  canvas.polyline(points, style);
  canvas.polygon(points, style);
  canvas.text({0.0, 0.0}, "hello", {});
  const std::string svg = canvas.str();
  EXPECT_EQ(count_of(svg, "<rect "), 2U);
  EXPECT_EQ(count_of(svg, "<circle "), 1U);
  EXPECT_EQ(count_of(svg, "<line "), 2U);
  EXPECT_EQ(count_of(svg, "<polyline "), 1U);
  EXPECT_EQ(count_of(svg, "<polygon "), 1U);
  EXPECT_EQ(count_of(svg, "<text "), 1U);
  EXPECT_THAT(svg, StartsWith("<svg "));
  EXPECT_THAT(svg, EndsWith("</svg>\n"));
}

TEST(SvgCanvas, ElementsInPixels) {
  SvgCanvas canvas(kArenaView, 100.0);
  const SvgStyle style{.fill = "red", .stroke = "none", .stroke_width = 1.0, .opacity = 1.0, .dash_array = {}};
  // A 0.4 x 0.2 m rectangle centred at (1, 1) m: centre (400, 200) px, corner (380, 190) px.
  canvas.rect({1.0, 1.0}, {0.4, 0.2}, 0.0, style);
  // A circle of 0.0362 m at the origin: r = 3.62 px.
  canvas.circle({0.0, 0.0}, 0.0362, style);
  // (0,0)-(1,0) m -> (300,300)-(400,300) px; the polyline (-3,3) (0,0) -> 0,0 300,300.
  canvas.line({0.0, 0.0}, {1.0, 0.0}, style);
  const std::vector<Vec2> points{{-3.0, 3.0}, {0.0, 0.0}};
  canvas.polyline(points, style);
  const std::string svg = canvas.str();
  EXPECT_THAT(svg, HasSubstr(R"(<rect x="380" y="190" width="40" height="20" fill="red" stroke="none"/>)"));
  EXPECT_THAT(svg, HasSubstr(R"(<circle cx="300" cy="300" r="3.62" fill="red" stroke="none"/>)"));
  EXPECT_THAT(svg, HasSubstr(R"(<line x1="300" y1="300" x2="400" y2="300")"));
  EXPECT_THAT(svg, HasSubstr(R"(<polyline points="0,0 300,300")"));
}

TEST(SvgCanvas, YawedRectangleTurnsAboutItsCentre) {
  SvgCanvas canvas(kArenaView, 100.0);
  // 30 degrees counter-clockwise in the world is rotate(-30) on screen, about the centre (400, 200).
  canvas.rect({1.0, 1.0}, {0.4, 0.4}, std::numbers::pi / 6.0, {});
  canvas.rect({0.0, 0.0}, {0.4, 0.4}, 0.0, {});
  const std::string svg = canvas.str();
  EXPECT_THAT(svg, HasSubstr(R"svg(transform="rotate(-30 400 200)")svg"));
  EXPECT_EQ(count_of(svg, "transform="), 1U);  // an unturned rectangle has none
}

TEST(SvgCanvas, StyleAttributes) {
  SvgCanvas canvas(kArenaView, 100.0);
  canvas.line({0.0, 0.0}, {1.0, 0.0},
              {.fill = "none", .stroke = "#123456", .stroke_width = 2.5, .opacity = 0.5, .dash_array = "4 2"});
  EXPECT_THAT(canvas.str(),
              HasSubstr(R"(fill="none" stroke="#123456" stroke-width="2.5" opacity="0.5" stroke-dasharray="4 2"/>)"));
}

TEST(SvgCanvas, TextIsEscaped) {
  SvgCanvas canvas(kArenaView, 100.0);
  canvas.text({0.0, 0.0}, "a<b & \"c\"", {.font_size = 10.0, .fill = "blue", .anchor = TextAnchor::kMiddle,
                                           .font_family = "serif"});
  EXPECT_THAT(canvas.str(), HasSubstr(R"(<text x="300" y="300" font-size="10" font-family="serif" fill="blue" )"
                                      R"(text-anchor="middle">a&lt;b &amp; &quot;c&quot;</text>)"));
}

TEST(SvgCanvas, GroupsCarryTitleAndClass) {
  SvgCanvas canvas(kArenaView, 100.0);
  canvas.begin_group("robot <0>", "robots");
  canvas.circle({0.0, 0.0}, 0.1, {});
  canvas.end_group();
  canvas.begin_group();
  canvas.end_group();
  const std::string svg = canvas.str();
  EXPECT_THAT(svg, HasSubstr("<g class=\"robots\">\n    <title>robot &lt;0&gt;</title>\n    <circle "));
  EXPECT_EQ(count_of(svg, "<g"), 2U);
  EXPECT_EQ(count_of(svg, "</g>"), 2U);
  EXPECT_EQ(count_of(svg, "<title>"), 1U);
}

TEST(SvgCanvas, NoNegativeZero) {
  SvgCanvas canvas({{-1.0, -1.0}, {0.0, 0.0}}, 100.0);
  canvas.line({-1.0, -0.0}, {-1.0, 0.0}, {});
  EXPECT_THAT(canvas.str(), Not(HasSubstr("\"-0\"")));
}

TEST(SvgCanvas, SameCallsSameBytes) {
  const auto draw = [] {
    SvgCanvas canvas(kArenaView, 123.4, 5.0);
    canvas.rect({0.1, 0.2}, {0.3, 0.4}, 1.234, {});
    canvas.circle({-1.1, 2.2}, 0.05, {});
    return canvas.str();
  };
  EXPECT_EQ(draw(), draw());
}

TEST(SvgCanvas, WritesTheDocumentToAFile) {
  SvgCanvas canvas(kArenaView, 10.0);
  canvas.circle({0.0, 0.0}, 1.0, {});
  const auto path = std::filesystem::temp_directory_path() / "mcswarm_svg_test.svg";
  canvas.write(path);
  std::ifstream in(path, std::ios::binary);
  std::stringstream contents;
  contents << in.rdbuf();
  EXPECT_EQ(contents.str(), canvas.str());
  std::filesystem::remove(path);
}

TEST(SvgCanvas, UnwritablePathIsAnErrorNamingIt) {
  const SvgCanvas canvas(kArenaView, 10.0);
  try {
    canvas.write("/nonexistent-mcswarm-dir/picture.svg");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-mcswarm-dir/picture.svg"));
  }
}

TEST(WriteSvgFile, WritesTheGivenBytesOrFailsNamingThePath) {
  const auto path = std::filesystem::temp_directory_path() / "mcswarm_write_svg_file_test.svg";
  write_svg_file(path, "<svg/>\n");
  std::ifstream in(path, std::ios::binary);
  std::stringstream contents;
  contents << in.rdbuf();
  EXPECT_EQ(contents.str(), "<svg/>\n");
  std::filesystem::remove(path);
  // A directory is not a writable file.
  EXPECT_THROW(write_svg_file(std::filesystem::temp_directory_path(), "<svg/>"), Error);
}

}  // namespace
}  // namespace mcswarm
