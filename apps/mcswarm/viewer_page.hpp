// The self-contained viewer page that `mcswarm view` writes: the page template, stylesheet and
// JavaScript modules of viewer/ (compiled in by cmake/viewer_assets.cmake) with the traces
// embedded as base64, so the file needs no server, no other file and no network.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mcswarm::cli {

/// One viewer module: its name (viewer/js/NAME.js) and source.
struct ViewerModule {
  std::string_view name;
  std::string_view source;
};

// Generated (viewer_assets.cpp): viewer/index.html, viewer/style.css, viewer/js/*.js in dependency order.
std::string_view viewer_page_template();
std::string_view viewer_stylesheet();
std::span<const ViewerModule> viewer_modules();

/// The modules as one script: each module's `import { ... } from './other.js';` lines (which must
/// name an earlier module) are dropped and its top-level `export` keywords removed, in order. The
/// modules share one scope, so their top-level names must differ (viewer/test checks it).
std::string linked_viewer_script(std::span<const ViewerModule> modules);

/// A trace to embed: a name for the page and the file's bytes.
struct EmbeddedTrace {
  std::string name;
  std::string bytes;
};

/// The whole page with `traces` embedded (one pane per trace, side by side).
std::string viewer_page(const std::vector<EmbeddedTrace>& traces);

/// RFC 4648 base64 of `bytes`.
std::string base64(std::string_view bytes);

}  // namespace mcswarm::cli
