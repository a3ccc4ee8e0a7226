#include "mcswarm/experiment/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>

namespace mcswarm {
namespace {

std::size_t step_of(std::size_t done, std::size_t total, std::size_t steps) {
  return total == 0 ? steps : done * steps / total;
}

}  // namespace

bool stderr_is_terminal() { return isatty(fileno(stderr)) == 1; }

std::string format_duration(double seconds) {
  const auto whole = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  if (whole < 60) return fmt::format("{}s", whole);
  if (whole < 3600) return fmt::format("{}m{:02}s", whole / 60, whole % 60);
  const long long minutes = (whole + 30) / 60;
  return fmt::format("{}h{:02}m", minutes / 60, minutes % 60);
}

ProgressReporter::ProgressReporter(std::size_t total, std::size_t already_done, std::ostream& out,
                                   ProgressOptions options)
    : total_(total), done_(already_done), out_(out), options_(std::move(options)) {
  if (!options_.clock) {
    options_.clock = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  }
  start_ = now();
  last_output_ = start_;
  last_step_ = step_of(done_, total_, options_.line_steps);
}

double ProgressReporter::now() const { return options_.clock(); }

std::string ProgressReporter::status(double t) const {
  std::string text = fmt::format("{}/{} runs", done_, total_);
  const double elapsed = t - start_;
  if (session_done_ == 0 || elapsed <= 0.0) return text + "  -- runs/s  ETA --";
  const double rate = static_cast<double>(session_done_) / elapsed;
  const double remaining = static_cast<double>(total_ > done_ ? total_ - done_ : 0);
  return text + fmt::format("  {:.1f} runs/s  ETA {}", rate, format_duration(remaining / rate));
}

void ProgressReporter::draw_bar(double t, const std::string& tail) {
  const double fraction = total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
  const auto filled = static_cast<std::size_t>(fraction * static_cast<double>(options_.bar_width));
  // "\r" returns to the start of the line and "\x1b[K" clears what a longer previous text left.
  out_ << '\r' << '[' << std::string(filled, '#') << std::string(options_.bar_width - filled, '.') << "] " << tail
       << "\x1b[K" << std::flush;
  last_output_ = t;
}

void ProgressReporter::run_finished() {
  ++done_;
  ++session_done_;
  const double t = now();
  if (options_.terminal) {
    if (t - last_output_ >= options_.redraw_interval_s || done_ == total_ || session_done_ == 1) draw_bar(t, status(t));
    return;
  }
  const std::size_t step = step_of(done_, total_, options_.line_steps);
  if (step > last_step_ || t - last_output_ >= options_.line_interval_s) {
    out_ << status(t) << '\n' << std::flush;
    last_output_ = t;
    last_step_ = step;
  }
}

void ProgressReporter::finish() {
  const double t = now();
  const double elapsed = t - start_;
  std::string tail = fmt::format("{}/{} runs", done_, total_);
  if (session_done_ > 0 && elapsed > 0.0)
    tail += fmt::format("  {:.1f} runs/s", static_cast<double>(session_done_) / elapsed);
  tail += fmt::format("  {} {}", done_ >= total_ ? "done in" : "stopped after", format_duration(elapsed));
  if (options_.terminal) {
    draw_bar(t, tail);
    out_ << '\n' << std::flush;
  } else {
    out_ << tail << '\n' << std::flush;
  }
}

}  // namespace mcswarm
