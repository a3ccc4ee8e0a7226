// SVG output. Numbers are printed with "{:.6g}" (sub-pixel precision for pictures up to a few
// thousand pixels, no trailing zeros), so the same drawing calls always give the same bytes.
#include "mcswarm/world/svg.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"

namespace mcswarm {
namespace {

/// A number for an attribute; adding 0.0 turns -0 into 0 so that "-0" never appears.
std::string number(double value) { return fmt::format("{:.6g}", value + 0.0); }

/// Text content and attribute values with the five XML special characters escaped.
std::string escape_xml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string style_attributes(const SvgStyle& style) {
  std::string out = fmt::format(R"( fill="{}" stroke="{}")", escape_xml(style.fill), escape_xml(style.stroke));
  if (style.stroke != "none") out += fmt::format(R"( stroke-width="{}")", number(style.stroke_width));
  if (style.opacity != 1.0) out += fmt::format(R"( opacity="{}")", number(style.opacity));
  if (!style.dash_array.empty()) out += fmt::format(R"( stroke-dasharray="{}")", escape_xml(style.dash_array));
  return out;
}

const char* anchor_name(TextAnchor anchor) {
  switch (anchor) {
    case TextAnchor::kStart: return "start";
    case TextAnchor::kMiddle: return "middle";
    case TextAnchor::kEnd: return "end";
  }
  MCSWARM_ASSERT(false, "unknown TextAnchor");
  return "start";
}

}  // namespace

SvgCanvas::SvgCanvas(WorldRect view, double pixels_per_metre, double margin)
    : view_(view), scale_(pixels_per_metre), margin_(margin) {
  if (!(view.max.x > view.min.x) || !(view.max.y > view.min.y))
    fail("SVG view ({}, {})..({}, {}) m is empty", view.min.x, view.min.y, view.max.x, view.max.y);
  if (!std::isfinite(pixels_per_metre) || pixels_per_metre <= 0.0)
    fail("SVG scale must be a positive number of pixels per metre (got {})", pixels_per_metre);
  if (!std::isfinite(margin) || margin < 0.0) fail("SVG margin must be >= 0 px (got {})", margin);
  width_ = (view.max.x - view.min.x) * scale_ + 2.0 * margin_;
  height_ = (view.max.y - view.min.y) * scale_ + 2.0 * margin_;
}

Vec2 SvgCanvas::to_pixels(Vec2 world) const {
  return {margin_ + (world.x - view_.min.x) * scale_, margin_ + (view_.max.y - world.y) * scale_};
}

void SvgCanvas::indent() { body_.append(static_cast<std::size_t>(2 * (depth_ + 1)), ' '); }

void SvgCanvas::rect(Vec2 centre, Vec2 size, double yaw, const SvgStyle& style) {
  const Vec2 c = to_pixels(centre);
  const double w = to_pixel_length(size.x);
  const double h = to_pixel_length(size.y);
  indent();
  body_ += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}")", number(c.x - w / 2.0), number(c.y - h / 2.0),
                       number(w), number(h));
  // SVG angles turn clockwise on screen (y down), so a counter-clockwise world yaw is negated.
  if (yaw != 0.0)
    body_ += fmt::format(R"svg( transform="rotate({} {} {})")svg", number(-radians_to_degrees(yaw)), number(c.x),
                         number(c.y));
  body_ += style_attributes(style) + "/>\n";
}

void SvgCanvas::circle(Vec2 centre, double radius, const SvgStyle& style) {
  const Vec2 c = to_pixels(centre);
  indent();
  body_ += fmt::format(R"(<circle cx="{}" cy="{}" r="{}"{}/>)", number(c.x), number(c.y),
                       number(to_pixel_length(radius)), style_attributes(style));
  body_ += '\n';
}

void SvgCanvas::line(Vec2 from, Vec2 to, const SvgStyle& style) {
  const Vec2 a = to_pixels(from);
  const Vec2 b = to_pixels(to);
  indent();
  body_ += fmt::format(R"(<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>)", number(a.x), number(a.y), number(b.x),
                       number(b.y), style_attributes(style));
  body_ += '\n';
}

void SvgCanvas::points_element(const char* element, std::span<const Vec2> points, const SvgStyle& style) {
  indent();
  body_ += fmt::format(R"(<{} points=")", element);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2 p = to_pixels(points[i]);
    if (i > 0) body_ += ' ';
    body_ += number(p.x) + ',' + number(p.y);
  }
  body_ += '"' + style_attributes(style) + "/>\n";
}

void SvgCanvas::polyline(std::span<const Vec2> points, const SvgStyle& style) {
  points_element("polyline", points, style);
}

void SvgCanvas::polygon(std::span<const Vec2> points, const SvgStyle& style) {
  points_element("polygon", points, style);
}

void SvgCanvas::text(Vec2 anchor, std::string_view content, const SvgTextStyle& style) {
  const Vec2 p = to_pixels(anchor);
  indent();
  body_ += fmt::format(R"(<text x="{}" y="{}" font-size="{}" font-family="{}" fill="{}" text-anchor="{}">{}</text>)",
                       number(p.x), number(p.y), number(style.font_size), escape_xml(style.font_family),
                       escape_xml(style.fill), anchor_name(style.anchor), escape_xml(content));
  body_ += '\n';
}

void SvgCanvas::begin_group(std::string_view title, std::string_view css_class) {
  indent();
  body_ += "<g";
  if (!css_class.empty()) body_ += fmt::format(R"( class="{}")", escape_xml(css_class));
  body_ += ">\n";
  ++depth_;
  if (!title.empty()) {
    indent();
    body_ += fmt::format("<title>{}</title>\n", escape_xml(title));
  }
}

void SvgCanvas::end_group() {
  MCSWARM_ASSERT(depth_ > 0, "SvgCanvas::end_group without begin_group");
  --depth_;
  indent();
  body_ += "</g>\n";
}

std::string SvgCanvas::str() const {
  MCSWARM_ASSERT(depth_ == 0, "SvgCanvas::str with a group still open");
  return fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{0}" height="{1}" viewBox="0 0 {0} {1}">)"
      "\n{2}</svg>\n",
      number(width_), number(height_), body_);
}

void SvgCanvas::write(const std::filesystem::path& path) const { write_svg_file(path, str()); }

void write_svg_file(const std::filesystem::path& path, std::string_view document) {
  write_file_atomically(path, document, "SVG file");
}

}  // namespace mcswarm
