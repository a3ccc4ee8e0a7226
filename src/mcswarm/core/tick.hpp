// Simulated time.
//
// mcswarm advances in ticks of 10 ms; one tick is one TDMA radio slot and one control step. As in
// the reference simulator (ARGoS), the clock is incremented before anything else happens in a step,
// so the first step runs at t = 1 and a 1200 s run ends with the step at t = 120000.
//
// `Tick` is a point in simulated time, `Ticks` a span of it (a std::chrono duration of 1/100 s), so
// "a TTL of 80 ticks" and "0.8 s" are the same value and cannot be confused with a bare integer.
#pragma once

#include <chrono>
#include <compare>
#include <cstdint>

namespace mcswarm {

/// A span of simulated time in ticks (1 tick = 10 ms).
using Ticks = std::chrono::duration<std::int64_t, std::centi>;

inline constexpr std::int64_t kTicksPerSecond = 100;

/// A point in simulated time: the number of the step (1 for the first step, 0 before any step).
class Tick {
 public:
  constexpr Tick() = default;
  constexpr explicit Tick(std::int64_t count) : count_(count) {}

  [[nodiscard]] constexpr std::int64_t count() const { return count_; }
  /// Seconds since the start of the run (t / 100).
  [[nodiscard]] constexpr double seconds() const { return static_cast<double>(count_) / kTicksPerSecond; }

  constexpr Tick& operator++() {
    ++count_;
    return *this;
  }
  constexpr Tick& operator+=(Ticks d) {
    count_ += d.count();
    return *this;
  }
  friend constexpr Tick operator+(Tick t, Ticks d) { return Tick(t.count_ + d.count()); }
  friend constexpr Tick operator-(Tick t, Ticks d) { return Tick(t.count_ - d.count()); }
  friend constexpr Ticks operator-(Tick a, Tick b) { return Ticks(a.count_ - b.count_); }
  friend constexpr auto operator<=>(Tick, Tick) = default;

 private:
  std::int64_t count_ = 0;
};

/// Whole seconds to ticks, e.g. `seconds_to_ticks(1200) == Ticks(120000)`.
constexpr Ticks seconds_to_ticks(std::int64_t seconds) { return Ticks(seconds * kTicksPerSecond); }

}  // namespace mcswarm
