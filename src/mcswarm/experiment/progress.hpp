// Progress of a long batch of runs, for the person waiting on it.
//
// On a terminal a single bar is redrawn in place:
//     [#########.....................] 480/1600 runs  4.5 runs/s  ETA 4m09s
// When the output is a file or a pipe (CI logs, nohup), redrawing would leave a mess, so plain lines
// are printed instead: one whenever another 5% of the runs is done, and at least every 10 s while
// runs keep finishing. Either way `finish` prints a last line with the total time.
//
// Counts include runs that were already done before this session (a resumed sweep starts at, say,
// 400/1600), but the rate and the ETA count only this session's runs. The clock is injectable so
// tests are deterministic; nothing here affects results.
//
// Not thread-safe: the batch runner calls it from its single result sink.
#pragma once

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

namespace mcswarm {

struct ProgressOptions {
  bool terminal = false;           ///< redraw one bar in place (true) or print plain lines (false)
  double redraw_interval_s = 0.2;  ///< terminal: at most one redraw per interval, s
  double line_interval_s = 10.0;   ///< plain: a line at least this often while runs finish, s
  std::size_t line_steps = 20;     ///< plain: a line whenever another 1/line_steps of all runs is done (20: every 5%)
  std::size_t bar_width = 30;      ///< terminal: characters between the brackets
  std::function<double()> clock;   ///< seconds on any monotonic scale; empty: std::chrono::steady_clock
};

/// Whether stderr is a terminal (the usual value of ProgressOptions::terminal).
[[nodiscard]] bool stderr_is_terminal();

/// "45s", "5m12s", "2h05m": a duration rounded to whole seconds (to minutes from one hour on).
[[nodiscard]] std::string format_duration(double seconds);

class ProgressReporter {
 public:
  /// Reports on `total` runs of which `already_done` finished before this session, to `out`.
  /// The session's clock starts now.
  ProgressReporter(std::size_t total, std::size_t already_done, std::ostream& out, ProgressOptions options = {});

  /// One more run finished (stored).
  void run_finished();

  /// The batch is over (complete, cancelled or failed): draws the final state and ends the line.
  void finish();

  [[nodiscard]] std::size_t done() const { return done_; }
  [[nodiscard]] std::size_t total() const { return total_; }

 private:
  [[nodiscard]] double now() const;
  /// "480/1600 runs  4.5 runs/s  ETA 4m09s" at time `t`.
  [[nodiscard]] std::string status(double t) const;
  void draw_bar(double t, const std::string& tail);

  std::size_t total_;
  std::size_t done_;
  std::size_t session_done_ = 0;
  std::ostream& out_;
  ProgressOptions options_;
  double start_;
  double last_output_;     ///< time of the last redraw or line
  std::size_t last_step_;  ///< plain: the 1/line_steps bucket of the last line
};

}  // namespace mcswarm
