#include "viewer_page.hpp"

#include <algorithm>
#include <cctype>

#include "mcswarm/core/assert.hpp"

namespace mcswarm::cli {
namespace {

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

/// The module named in `import { a, b } from './name.js';`, or "" if the line is not of that form.
std::string_view imported_module(std::string_view line) {
  const std::string_view from = " from './";
  const auto brace = line.find('}');
  const auto at = line.find(from);
  if (!starts_with(line, "import { ") || brace == std::string_view::npos || at != brace + 1) return {};
  std::string_view rest = line.substr(at + from.size());
  const std::string_view tail = ".js';";
  if (rest.size() <= tail.size() || rest.substr(rest.size() - tail.size()) != tail) return {};
  return rest.substr(0, rest.size() - tail.size());
}

void replace_marker(std::string& page, std::string_view marker, std::string_view content) {
  const auto at = page.find(marker);
  MCSWARM_ASSERT(at != std::string::npos, "the viewer page template lacks a marker");
  page.replace(at, marker.size(), content);
}

std::string html_attribute(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      default: out += c;
    }
  }
  return out;
}

bool contains_script_end(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find("</script") != std::string::npos;
}

}  // namespace

std::string linked_viewer_script(std::span<const ViewerModule> modules) {
  std::string script;
  for (std::size_t m = 0; m < modules.size(); ++m) {
    MCSWARM_ASSERT(!contains_script_end(modules[m].source), "a viewer module contains </script");
    script += "// ---- viewer/js/";
    script += modules[m].name;
    script += ".js\n";
    std::string_view rest = modules[m].source;
    while (!rest.empty()) {
      const auto end = rest.find('\n');
      const std::string_view line = rest.substr(0, end);
      rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 1);
      if (starts_with(line, "import ")) {
        const std::string_view name = imported_module(line);
        const bool earlier = std::any_of(modules.begin(), modules.begin() + static_cast<std::ptrdiff_t>(m),
                                         [&](const ViewerModule& other) { return other.name == name; });
        MCSWARM_ASSERT(earlier, "a viewer module imports something other than an earlier module by name");
        continue;
      }
      if (starts_with(line, "export ")) {
        const std::string_view declaration = line.substr(7);
        MCSWARM_ASSERT(starts_with(declaration, "function ") || starts_with(declaration, "async function ") ||
                           starts_with(declaration, "const ") || starts_with(declaration, "class "),
                       "a viewer module exports something other than a function, const or class declaration");
        script += declaration;
      } else {
        script += line;
      }
      script += '\n';
    }
  }
  return script;
}

std::string viewer_page(const std::vector<EmbeddedTrace>& traces) {
  std::string page(viewer_page_template());
  std::string embedded;
  for (const EmbeddedTrace& trace : traces) {
    embedded += "<script type=\"application/octet-stream\" data-trace=\"" + html_attribute(trace.name) + "\">\n";
    embedded += base64(trace.bytes);
    embedded += "\n</script>\n";
  }
  replace_marker(page, "/*MCSWARM_STYLE*/", viewer_stylesheet());
  replace_marker(page, "<!--MCSWARM_TRACES-->", embedded);
  replace_marker(page, "/*MCSWARM_SCRIPT*/", linked_viewer_script(viewer_modules()));
  return page;
}

std::string base64(std::string_view bytes) {
  static constexpr std::string_view kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const auto v = (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16) |
                   (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
                   static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 2]));
    for (int shift = 18; shift >= 0; shift -= 6) out += kAlphabet[(v >> shift) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace mcswarm::cli
