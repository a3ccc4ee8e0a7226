// SvgCanvas: a small SVG document builder that draws in world coordinates.
//
// Pictures of arenas, trajectories and exploration maps are drawn in metres with y up (the arena
// frame); the canvas maps a metric viewport onto pixels with y down (the SVG frame), so callers
// never flip coordinates themselves. It writes plain SVG 1.1 elements (rect, circle, line,
// polyline, polygon, text, g with a title for tooltips) and nothing else, so that the output is
// small, diffable and byte-for-byte reproducible: every number is printed with a fixed format.
//
// Sizes given in metres (rectangle sides, radii) are scaled with the viewport; stroke widths and
// font sizes are in pixels, so lines stay thin whatever the zoom.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "mcswarm/core/geometry.hpp"

namespace mcswarm {

/// The part of the world plane a canvas shows, m.
struct WorldRect {
  Vec2 min;  ///< bottom-left corner
  Vec2 max;  ///< top-right corner
};

/// How a shape is painted. Colours are any SVG colour ("#334455", "black", "none").
struct SvgStyle {
  std::string fill = "none";
  std::string stroke = "black";
  double stroke_width = 1.0;  ///< px
  double opacity = 1.0;       ///< 0..1, applied to fill and stroke
  std::string dash_array;     ///< e.g. "4 2" (px); empty = solid
};

enum class TextAnchor { kStart, kMiddle, kEnd };

/// How text is painted.
struct SvgTextStyle {
  double font_size = 12.0;  ///< px
  std::string fill = "black";
  TextAnchor anchor = TextAnchor::kStart;
  std::string font_family = "sans-serif";
};

class SvgCanvas {
 public:
  /// A canvas showing `view` at `pixels_per_metre`, with `margin` px of empty border on each side.
  /// Throws mcswarm::Error if the view is empty or the scale is not positive.
  SvgCanvas(WorldRect view, double pixels_per_metre, double margin = 0.0);

  /// The pixel position of a world point: the view's top-left corner (min.x, max.y) maps to
  /// (margin, margin), and y grows downwards.
  [[nodiscard]] Vec2 to_pixels(Vec2 world) const;
  [[nodiscard]] double width() const { return width_; }    ///< px
  [[nodiscard]] double height() const { return height_; }  ///< px

  /// A rectangle of full side lengths `size` (m) centred at `centre`, turned counter-clockwise by
  /// `yaw` radians about its centre.
  void rect(Vec2 centre, Vec2 size, double yaw, const SvgStyle& style);
  void circle(Vec2 centre, double radius, const SvgStyle& style);  ///< radius in m
  void line(Vec2 from, Vec2 to, const SvgStyle& style);
  void polyline(std::span<const Vec2> points, const SvgStyle& style);  ///< open path
  void polygon(std::span<const Vec2> points, const SvgStyle& style);   ///< closed path
  /// Text whose baseline starts (or is centred, or ends, by the anchor) at `anchor`.
  void text(Vec2 anchor, std::string_view content, const SvgTextStyle& style);

  /// Opens a group <g>; a non-empty title becomes its tooltip, a non-empty css_class its class.
  /// Every begin_group needs a matching end_group before str().
  void begin_group(std::string_view title = {}, std::string_view css_class = {});
  void end_group();

  /// The complete document, starting with "<svg".
  [[nodiscard]] std::string str() const;
  /// Writes str() to `path`; throws mcswarm::Error naming the path if it cannot be written.
  void write(const std::filesystem::path& path) const;

 private:
  [[nodiscard]] double to_pixel_length(double metres) const { return metres * scale_; }
  void points_element(const char* element, std::span<const Vec2> points, const SvgStyle& style);
  void indent();

  WorldRect view_;
  double scale_;   ///< px per m
  double margin_;  ///< px
  double width_;   ///< px
  double height_;  ///< px
  int depth_ = 0;  ///< open groups
  std::string body_;
};

/// Writes an SVG document (from SvgCanvas::str or arena_svg) to `path`, replacing the file as a
/// whole (core/output_file.hpp); throws mcswarm::Error naming the path if it cannot be written.
void write_svg_file(const std::filesystem::path& path, std::string_view document);

}  // namespace mcswarm
