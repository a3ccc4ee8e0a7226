// `mcswarm view`: watch recorded runs in a browser.
//
//   mcswarm view run.trace [-o run.html]      one self-contained HTML page (open it in any browser)
//   mcswarm view a.trace b.trace              two runs side by side on one clock
//   mcswarm view run.trace --serve            the page served on http://127.0.0.1:PORT/ until Ctrl-C
//   mcswarm view run.trace --png 600 --out frame.png [--robot 3] [--map union|robot|none]
//                                             the view at t = 600 s as a PNG, rendered by headless
//                                             Chromium through node and playwright-core (the same
//                                             browser the viewer's tests use)
//
// Every trace is read and checked first (trace/trace_format.hpp), so a bad file is a clear error
// here rather than in the browser.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "command.hpp"
#include "interrupt.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/trace/trace_format.hpp"
#include "viewer_page.hpp"

extern char** environ;

namespace mcswarm::cli {
namespace {

struct ViewOptions {
  std::vector<std::string> traces;
  std::string out;
  bool serve = false;
  int port = 0;
  std::optional<double> png_time;
  std::optional<std::size_t> robot;
  std::string map;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read the trace file '{}'", path);
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

void write_file(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail_runtime("cannot write '{}'", path.string());
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) fail_runtime("error while writing '{}'", path.string());
}

// ---- --serve: a minimal HTTP/1.0 server on the loopback interface -------------------------------

/// Sends all of `data` (false if the peer went away).
bool send_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t sent = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL);
    if (sent < 0 && errno == EINTR) continue;
    if (sent <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(sent));
  }
  return true;
}

/// Answers one connection: GET / (or /index.html) is the page, anything else 404.
void answer(int fd, const std::string& page) {
  std::string request;
  char buffer[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 16384) {
    pollfd readable{fd, POLLIN, 0};
    if (::poll(&readable, 1, 2000) <= 0) return;  // a silent client: give up on it
    const ssize_t got = ::recv(fd, buffer, sizeof buffer, 0);
    if (got <= 0) return;
    request.append(buffer, static_cast<std::size_t>(got));
  }
  const auto line_end = request.find("\r\n");
  std::istringstream line(request.substr(0, line_end));
  std::string method;
  std::string target;
  line >> method >> target;
  const auto query = target.find_first_of("?#");
  if (query != std::string::npos) target.resize(query);
  if (method != "GET" && method != "HEAD") {
    send_all(fd, "HTTP/1.0 405 Method Not Allowed\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
  } else if (target == "/" || target == "/index.html") {
    const std::string head = fmt::format(
        "HTTP/1.0 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: {}\r\nCache-Control: no-store\r\n"
        "Connection: close\r\n\r\n",
        page.size());
    if (send_all(fd, head) && method == "GET") send_all(fd, page);
  } else {
    const std::string body = "not found: the viewer is at /\n";
    send_all(fd, fmt::format("HTTP/1.0 404 Not Found\r\nContent-Type: text/plain\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{}",
                             body.size(), body));
  }
}

struct FileDescriptor {
  int fd;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

void serve(const std::string& page, int port) {
  const std::atomic<bool>& interrupted = interrupt_flag();
  FileDescriptor listener{::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)};
  if (listener.fd < 0) fail_runtime("cannot open a socket: {}", std::strerror(errno));
  const int yes = 1;
  ::setsockopt(listener.fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listener.fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0)
    fail_runtime("cannot listen on 127.0.0.1:{}: {}", port, std::strerror(errno));
  if (::listen(listener.fd, 16) != 0) fail_runtime("cannot listen on 127.0.0.1: {}", std::strerror(errno));
  socklen_t length = sizeof address;
  ::getsockname(listener.fd, reinterpret_cast<sockaddr*>(&address), &length);
  fmt::print("mcswarm view: serving the viewer at http://127.0.0.1:{}/ (Ctrl-C to stop)\n", ntohs(address.sin_port));
  std::fflush(stdout);
  while (!interrupted.load()) {
    pollfd ready{listener.fd, POLLIN, 0};
    const int events = ::poll(&ready, 1, 200);
    if (events <= 0) continue;  // a timeout, or EINTR from Ctrl-C: look at the flag again
    FileDescriptor client{::accept4(listener.fd, nullptr, nullptr, SOCK_CLOEXEC)};
    if (client.fd >= 0) answer(client.fd, page);
  }
  fmt::print("mcswarm view: stopped\n");
}

// ---- --png: one frame through headless Chromium --------------------------------------------------

/// `name` on PATH, or "".
std::string find_on_path(std::string_view name) {
  const char* path = std::getenv("PATH");
  std::string_view rest = path != nullptr ? path : "";
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const std::filesystem::path candidate = std::filesystem::path(std::string(rest.substr(0, colon))) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    rest = colon == std::string_view::npos ? std::string_view{} : rest.substr(colon + 1);
  }
  return {};
}

void render_png(const std::string& page, const ViewOptions& options) {
  const std::string node = find_on_path("node");
  const std::filesystem::path viewer_dir = MCSWARM_SOURCE_VIEWER_DIR;
  const std::filesystem::path script = viewer_dir / "tools" / "render_png.mjs";
  const char* chromium_env = std::getenv("MCSWARM_CHROMIUM");
  const std::string chromium = chromium_env != nullptr ? chromium_env : "/usr/bin/chromium";
  const std::string hint = "; scripts/ensure-deps.sh installs node and Chromium, scripts/ensure-viewer-deps.sh playwright-core";
  if (node.empty()) fail_runtime("--png needs node (Debian package nodejs), which is not on PATH{}", hint);
  if (::access(chromium.c_str(), X_OK) != 0) fail_runtime("--png needs Chromium at {} (Debian package chromium){}", chromium, hint);
  if (!std::filesystem::exists(viewer_dir / "node_modules" / "playwright-core" / "package.json"))
    fail_runtime("--png needs the npm package playwright-core in {}{}", (viewer_dir / "node_modules").string(), hint);

  const std::filesystem::path html = std::filesystem::temp_directory_path() / fmt::format("mcswarm-view-{}.html", ::getpid());
  write_file(html, page);
  std::string fragment = fmt::format("#t={}", *options.png_time);
  if (options.robot) fragment += fmt::format("&robot={}", *options.robot);
  if (!options.map.empty()) fragment += "&map=" + options.map;
  std::vector<std::string> arguments{node, script.string(), "--page", html.string(), "--fragment", fragment,
                                     "--out", options.out, "--chromium", chromium};
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  const int spawned = ::posix_spawn(&child, node.c_str(), nullptr, nullptr, argv.data(), environ);
  int status = 0;
  if (spawned == 0) {
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
  }
  std::filesystem::remove(html);
  if (spawned != 0) fail_runtime("cannot start node: {}", std::strerror(spawned));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail_runtime("rendering the frame failed (see the messages above from {})", script.string());
}

// ---- the command ---------------------------------------------------------------------------------

void view_command(const ViewOptions& options) {
  if (options.traces.size() > 2) fail("mcswarm view shows one trace or two side by side, not {}", options.traces.size());
  std::vector<EmbeddedTrace> embedded;
  Tick end;
  for (const std::string& path : options.traces) {
    const Trace trace = decode_trace(read_file(path), path);
    end = std::max(end, trace.header.end_tick);
    if (options.robot && *options.robot >= trace.robot_count())
      fail("--robot {} does not exist: '{}' has robots 0..{}", *options.robot, path, trace.robot_count() - 1);
    // Recompressed as small as zlib goes: the page is smaller and opens faster.
    embedded.push_back({std::filesystem::path(path).filename().string(), encode_trace(trace, TraceCompression::kSmallest)});
  }
  const std::string page = viewer_page(embedded);
  if (options.png_time) {
    if (options.out.empty()) fail("--png T needs --out FILE.png");
    if (*options.png_time < 0 || *options.png_time > end.seconds())
      fail("--png {} is outside the trace (0 .. {} s)", *options.png_time, end.seconds());
    render_png(page, options);
    fmt::print("mcswarm view: wrote {} (t = {} s)\n", options.out, *options.png_time);
    return;
  }
  if (options.serve) {
    if (!options.out.empty()) write_file(options.out, page);
    serve(page, options.port);
    return;
  }
  std::filesystem::path out = options.out;
  if (out.empty()) out = std::filesystem::path(options.traces.front()).replace_extension(".html");
  write_file(out, page);
  fmt::print("mcswarm view: wrote {} ({:.1f} MB); open it in a browser: file://{}\n", out.string(),
             static_cast<double>(page.size()) / 1e6, std::filesystem::absolute(out).string());
}

void add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* command = app.add_subcommand(
      "view", "Watch recorded runs (mcswarm run --trace) in a browser: a self-contained HTML page, served, or a PNG frame");
  command->add_option("traces", options->traces, "One trace, or two to show side by side on one clock")->required()->check(CLI::ExistingFile);
  command->add_option("-o,--out", options->out,
                      "The HTML page to write (default: the first trace's name with .html), or with --png the PNG file");
  command->add_flag("--serve", options->serve, "Serve the page on http://127.0.0.1:PORT/ (printed) until Ctrl-C");
  command->add_option("--port", options->port, "With --serve: the port (default 0: any free port)")->check(CLI::Range(0, 65535));
  command->add_option("--png", options->png_time, "Render the view at T seconds into --out FILE.png (headless Chromium)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--robot", options->robot, "With --png: select this robot (and show its map)");
  command->add_option("--map", options->map, "With --png: the map overlay, union, robot or none")
      ->check(CLI::IsMember({"union", "robot", "none"}));
  command->callback([options] { view_command(*options); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(27, mcswarm::cli::add_view_command)
