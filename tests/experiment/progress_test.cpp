#include "mcswarm/experiment/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace mcswarm {
namespace {

// A clock the test moves by hand.
struct FakeClock {
  double t = 0.0;
  std::function<double()> function() {
    return [this] { return t; };
  }
};

ProgressOptions plain(FakeClock& clock) {
  ProgressOptions options;
  options.terminal = false;
  options.clock = clock.function();
  return options;
}

TEST(FormatDuration, RoundsToSecondsThenMinutes) {
  EXPECT_EQ(format_duration(0.0), "0s");
  EXPECT_EQ(format_duration(-3.0), "0s");
  EXPECT_EQ(format_duration(59.4), "59s");
  EXPECT_EQ(format_duration(59.6), "1m00s");
  EXPECT_EQ(format_duration(312.0), "5m12s");  // 5 * 60 + 12
  EXPECT_EQ(format_duration(3599.0), "59m59s");
  EXPECT_EQ(format_duration(7500.0), "2h05m");  // 125 min
  EXPECT_EQ(format_duration(7529.0), "2h05m");  // 125.48 min rounds down
  EXPECT_EQ(format_duration(7531.0), "2h06m");
}

TEST(ProgressReporter, PlainPrintsALineEveryFivePercent) {
  FakeClock clock;
  std::ostringstream out;
  ProgressReporter progress(100, 0, out, plain(clock));
  for (int run = 1; run <= 10; ++run) {
    clock.t = run;  // one run per second
    progress.run_finished();
  }
  // Lines at 5 and 10 runs (5% and 10%). At 5: rate 5 runs / 5 s = 1.0; ETA 95 runs / 1.0 = 95 s.
  EXPECT_EQ(out.str(),
            "5/100 runs  1.0 runs/s  ETA 1m35s\n"
            "10/100 runs  1.0 runs/s  ETA 1m30s\n");
}

TEST(ProgressReporter, PlainPrintsALineAtLeastEveryIntervalWhileRunsFinish) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions options = plain(clock);
  options.line_interval_s = 10.0;
  ProgressReporter progress(1000, 0, out, options);  // 5% = 50 runs, not reached below
  for (int run = 1; run <= 12; ++run) {
    clock.t = 2.0 * run;  // one run per 2 s: the 10 s interval has passed at runs 5 and 10
    progress.run_finished();
  }
  // Run 5 at t = 10: rate 0.5/s, 995 left -> 1990 s = 33m10s.
  EXPECT_EQ(out.str(),
            "5/1000 runs  0.5 runs/s  ETA 33m10s\n"
            "10/1000 runs  0.5 runs/s  ETA 33m00s\n");
}

TEST(ProgressReporter, PlainFinishSaysDoneOrStopped) {
  FakeClock clock;
  std::ostringstream complete;
  {
    ProgressReporter progress(2, 0, complete, plain(clock));
    clock.t = 1.0;
    progress.run_finished();
    clock.t = 4.0;
    progress.run_finished();
    progress.finish();
  }
  // Two lines from the 50% steps, then the summary: 2 runs in 4 s = 0.5 runs/s.
  EXPECT_EQ(complete.str(),
            "1/2 runs  1.0 runs/s  ETA 1s\n"
            "2/2 runs  0.5 runs/s  ETA 0s\n"
            "2/2 runs  0.5 runs/s  done in 4s\n");

  std::ostringstream stopped;
  clock.t = 0.0;
  ProgressReporter progress(10, 0, stopped, plain(clock));
  clock.t = 70.0;
  progress.finish();
  EXPECT_EQ(stopped.str(), "0/10 runs  stopped after 1m10s\n");
}

TEST(ProgressReporter, ResumedCountsIncludeEarlierRunsButTheRateDoesNot) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions options = plain(clock);
  options.line_steps = 1600;  // a line for every run, to see each status
  ProgressReporter progress(1600, 400, out, options);
  clock.t = 2.0;
  progress.run_finished();
  clock.t = 4.0;
  progress.run_finished();
  // 2 runs this session in 4 s = 0.5 runs/s; 1198 left / 0.5 = 2396 s = 39m56s.
  EXPECT_EQ(out.str(),
            "401/1600 runs  0.5 runs/s  ETA 39m58s\n"
            "402/1600 runs  0.5 runs/s  ETA 39m56s\n");
  EXPECT_EQ(progress.done(), 402U);
  EXPECT_EQ(progress.total(), 1600U);
}

TEST(ProgressReporter, TerminalRedrawsOneBarInPlaceAndThrottles) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions options;
  options.terminal = true;
  options.bar_width = 8;
  options.redraw_interval_s = 0.2;
  options.clock = clock.function();
  ProgressReporter progress(4, 0, out, options);

  clock.t = 2.0;
  progress.run_finished();  // first run: always drawn. 1/4 of 8 = 2 '#'; 0.5 runs/s; 3 left -> 6 s
  const std::string first = "\r[##......] 1/4 runs  0.5 runs/s  ETA 6s\x1b[K";
  EXPECT_EQ(out.str(), first);

  clock.t = 2.1;
  progress.run_finished();  // 0.1 s after the last redraw: skipped
  EXPECT_EQ(out.str(), first);

  clock.t = 2.5;
  progress.run_finished();  // 3/4 of 8 = 6 '#'; 3 runs / 2.5 s = 1.2 runs/s; 1 left -> 0.83 s -> 1s
  const std::string third = "\r[######..] 3/4 runs  1.2 runs/s  ETA 1s\x1b[K";
  EXPECT_EQ(out.str(), first + third);

  clock.t = 2.55;
  progress.run_finished();  // the last run is always drawn: 4 / 2.55 = 1.57 runs/s
  const std::string fourth = "\r[########] 4/4 runs  1.6 runs/s  ETA 0s\x1b[K";
  EXPECT_EQ(out.str(), first + third + fourth);

  progress.finish();
  EXPECT_EQ(out.str(), first + third + fourth + "\r[########] 4/4 runs  1.6 runs/s  done in 3s\x1b[K\n");
}

TEST(ProgressReporter, NoRunsAtAll) {
  FakeClock clock;
  std::ostringstream out;
  ProgressReporter progress(0, 0, out, plain(clock));
  progress.finish();
  EXPECT_EQ(out.str(), "0/0 runs  done in 0s\n");
}

}  // namespace
}  // namespace mcswarm
