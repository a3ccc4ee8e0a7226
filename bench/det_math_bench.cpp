// The project's deterministic sincos, atan2 and hypot (core/det_math.hpp) against the C library's.
//
// Inputs are what the simulation feeds them: headings uniform in [-pi, pi] and vectors in the
// 6 m arena. Two figures per function:
//   *Throughput  1024 independent calls per iteration (as in a loop over robots);
//   *Latency     1024 calls where each argument depends on the previous result (as in a chain of
//                steering arithmetic), so nothing overlaps.
// Items are calls: compare items_per_second of the dmath and the libm rows.
//
// Measured at commit 1a81a84 (2-core AMD EPYC VM, Debian 12, g++ 12, glibc 2.36, medians of 10
// interleaved repetitions, CPU time), dmath against glibc:
//   sincos  1.50x the throughput, 1.17x faster in latency
//   atan2   1.46x, 1.07x
//   hypot   1.39x, 2.04x
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>

#include "mcswarm/core/det_math.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm {
namespace {

constexpr std::size_t kCalls = 1024;

std::array<double, kCalls> uniform_values(std::uint64_t index, double lo, double hi) {
  RandomStream random(7, StreamKind::kController, index);
  std::array<double, kCalls> values{};
  for (double& v : values) v = random.uniform(lo, hi);
  return values;
}

const std::array<double, kCalls> kAngles = uniform_values(0, -std::numbers::pi, std::numbers::pi);
const std::array<double, kCalls> kXs = uniform_values(1, -3.0, 3.0);
const std::array<double, kCalls> kYs = uniform_values(2, -3.0, 3.0);

struct LibmSinCos {
  static dmath::SinCos eval(double x) { return {std::sin(x), std::cos(x)}; }  // g++ fuses the two into sincos
};
struct DetSinCos {
  static dmath::SinCos eval(double x) { return dmath::sincos(x); }
};
struct LibmAtan2 {
  static double eval(double y, double x) { return std::atan2(y, x); }
};
struct DetAtan2 {
  static double eval(double y, double x) { return dmath::atan2(y, x); }
};
struct LibmHypot {
  static double eval(double x, double y) { return std::hypot(x, y); }
};
struct DetHypot {
  static double eval(double x, double y) { return dmath::hypot(x, y); }
};

template <class F>
void BM_SinCosThroughput(benchmark::State& state) {
  for (auto _ : state)
    for (const double x : kAngles) {
      const dmath::SinCos r = F::eval(x);
      benchmark::DoNotOptimize(r.sin);
      benchmark::DoNotOptimize(r.cos);
    }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCalls));
}

template <class F>
void BM_SinCosLatency(benchmark::State& state) {
  double carry = 0.0;
  for (auto _ : state) {
    for (const double x : kAngles) {
      const dmath::SinCos r = F::eval(x + carry);
      carry = (r.sin + r.cos) * 0x1p-60;  // a dependency that keeps the argument in range
    }
    benchmark::DoNotOptimize(carry);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCalls));
}

template <class F>
void BM_BinaryThroughput(benchmark::State& state) {
  for (auto _ : state)
    for (std::size_t i = 0; i < kCalls; ++i) benchmark::DoNotOptimize(F::eval(kYs[i], kXs[i]));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCalls));
}

template <class F>
void BM_BinaryLatency(benchmark::State& state) {
  double carry = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < kCalls; ++i) carry = F::eval(kYs[i] + carry, kXs[i]) * 0x1p-60;
    benchmark::DoNotOptimize(carry);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(kCalls));
}

BENCHMARK_TEMPLATE(BM_SinCosThroughput, LibmSinCos);
BENCHMARK_TEMPLATE(BM_SinCosThroughput, DetSinCos);
BENCHMARK_TEMPLATE(BM_SinCosLatency, LibmSinCos);
BENCHMARK_TEMPLATE(BM_SinCosLatency, DetSinCos);
BENCHMARK_TEMPLATE(BM_BinaryThroughput, LibmAtan2);
BENCHMARK_TEMPLATE(BM_BinaryThroughput, DetAtan2);
BENCHMARK_TEMPLATE(BM_BinaryLatency, LibmAtan2);
BENCHMARK_TEMPLATE(BM_BinaryLatency, DetAtan2);
BENCHMARK_TEMPLATE(BM_BinaryThroughput, LibmHypot);
BENCHMARK_TEMPLATE(BM_BinaryThroughput, DetHypot);
BENCHMARK_TEMPLATE(BM_BinaryLatency, LibmHypot);
BENCHMARK_TEMPLATE(BM_BinaryLatency, DetHypot);

}  // namespace
}  // namespace mcswarm
