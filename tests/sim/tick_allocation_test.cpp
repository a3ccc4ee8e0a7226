// A warm tick allocates only to grow: simulation.hpp says that nothing allocates per tick once the
// state is built, except when something reaches a new high-water mark (MAC queues, the scratch of
// the physics and the rangefinders, a controller's known robots or map tiles). The MAC's own loop
// is checked by tests/radio/mac_protocol_test.cpp; this checks `step`, the whole tick (MAC,
// physics, medium, metrics, rangefinders, controllers, their maps and cohesion policies), over a
// minute of the paper's run (10 robots, k = 1/4, seed 1) after five minutes of warm-up.
//
// What does allocate there (found with a breakpoint on operator new inside the counted window):
//   - the byte rings (RingQueue<std::uint8_t>) of the MAC's PayloadQueues, 2 buffers x 10 robots,
//     which double when full and never shrink. They grow for as long as a queue does: under `none`
//     the robots drift out of range and the coverage buffer's messages (no TTL) wait for acks that
//     do not come (120 to 290 of them per robot at 360 s); by then its rings have doubled two or
//     three times (one doubling falls in the counted minute), and they reach 32 KiB by 1200 s.
//   - PhysicsScratch's vectors, the first times that robots come within reach of a wall or of each
//     other (five allocations the first time, in the minute after 300 s under `mixed`).
// So the test asserts what the design promises instead of zero: with the physics' and the
// rangefinders' scratch already grown to the window's high-water mark, nothing but the MAC rings
// allocates; and every ring allocation is a doubling, each capacity reached at most once per queue.
//
// Replacing the global operator new is the one portable way to see allocations, and it replaces it
// for every test of this program: it only counts while a flag is set (one relaxed load otherwise).
// The aligned forms are replaced too: RingQueue's slots are the one aligned allocation of src/,
// which is how ring growth is told from the rest. The replacements are never inlined (see
// tests/radio/mac_protocol_test.cpp: g++ would otherwise warn of memory from the built-in operator
// new handed to std::free).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "mcswarm/radio/mixed_criticality_mac.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::size_t> g_plain{0};                 ///< operator new(size)
std::array<std::atomic<std::size_t>, 64> g_aligned{};  ///< operator new(size, alignment), by bit width of the size
std::atomic<std::size_t> g_aligned_not_power_of_two{0};
std::array<std::atomic<std::size_t>, 8> g_first_plain_sizes{};

void count_plain(std::size_t size) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  const std::size_t index = g_plain.fetch_add(1, std::memory_order_relaxed);
  if (index < g_first_plain_sizes.size()) g_first_plain_sizes[index].store(size, std::memory_order_relaxed);
}
void count_aligned(std::size_t size) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  if (!std::has_single_bit(size)) g_aligned_not_power_of_two.fetch_add(1, std::memory_order_relaxed);
  g_aligned[static_cast<std::size_t>(std::bit_width(size))].fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  count_plain(size);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t alignment) {
  count_aligned(size);
  const auto align = static_cast<std::size_t>(alignment);
  const std::size_t rounded = size == 0 ? align : (size + align - 1) / align * align;  // aligned_alloc's rule
  if (void* p = std::aligned_alloc(align, rounded)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace mcswarm {
namespace {

void reset_counts() {
  g_plain.store(0);
  for (auto& n : g_first_plain_sizes) n.store(0);
  for (auto& n : g_aligned) n.store(0);
  g_aligned_not_power_of_two.store(0);
}

std::size_t aligned_total() {
  std::size_t total = 0;
  for (const auto& n : g_aligned) total += n.load();
  return total;
}

TEST(TickAllocationCounter, CountsPlainAndAlignedAllocationsOnlyInsideTheWindow) {
  // Calls of operator new itself: a new-expression whose memory is unused may be elided (clang does).
  reset_counts();
  void* outside = ::operator new(sizeof(int));
  EXPECT_EQ(g_plain.load(), 0u);
  g_counting.store(true);
  void* inside = ::operator new(sizeof(int));
  void* aligned = ::operator new(512, std::align_val_t{1});
  g_counting.store(false);
  EXPECT_EQ(g_plain.load(), 1u);
  EXPECT_EQ(g_first_plain_sizes[0].load(), sizeof(int));
  EXPECT_EQ(g_aligned[10].load(), 1u);  // 512 is 10 bits wide
  EXPECT_EQ(aligned_total(), 1u);
  ::operator delete(outside);
  ::operator delete(inside);
  ::operator delete(aligned, std::align_val_t{1});
}

constexpr int kWarmUpSeconds = 300;
constexpr int kCountedSeconds = 60;
/// PayloadQueue's first ring (its default `initial_bytes`), which each growth doubles.
constexpr std::size_t kInitialRingBytes = 256;

struct PolicyCase {
  const char* name;
  CohesionPolicy policy;
  friend void PrintTo(const PolicyCase& c, std::ostream* os) { *os << c.name; }
};

class TickAllocation : public ::testing::TestWithParam<PolicyCase> {};

TEST_P(TickAllocation, AWarmTickAllocatesOnlyToGrowTheMacQueues) {
  // The paper's run (the defaults of SimulationSettings), as long as the warm-up and the window,
  // so that the per-second series (reserved for the duration) never grows. Stepped with `step`,
  // which is all Simulation::step does without observers; the state is at hand to give it warm
  // scratch.
  SimulationSettings settings;
  settings.cohesion = GetParam().policy;
  settings.seed = 1;
  settings.duration = seconds_to_ticks(kWarmUpSeconds + kCountedSeconds);
  const SimulationSpec spec(settings);
  ASSERT_EQ(spec.robot_count(), 10u);
  SimulationState state(spec);
  const std::size_t queues = spec.robot_count() * std::get<MixedCriticalitySettings>(settings.mac).buffers.size();

  reset_counts();
  g_counting.store(true);  // the rings from the first tick on (a copy's rings, below, are not counted)
  const Tick warm(seconds_to_ticks(kWarmUpSeconds).count());
  while (state.now < warm) step(spec, state);
  g_counting.store(false);

  // A copy runs the window first, so that its physics and rangefinder scratch reach the window's
  // high-water marks; the run takes them over. Their contents carry no state (swarm_body.hpp,
  // rangefinders.hpp), which the comparison of the two runs' ends below confirms.
  SimulationState ahead(state);
  const Tick end(seconds_to_ticks(kWarmUpSeconds + kCountedSeconds).count());
  while (ahead.now < end) step(spec, ahead);
  std::swap(state.physics_scratch, ahead.physics_scratch);
  std::swap(state.rangefinder_scratch, ahead.rangefinder_scratch);

  g_plain.store(0);
  for (auto& n : g_first_plain_sizes) n.store(0);
  const std::size_t rings_before_window = aligned_total();
  g_counting.store(true);
  while (state.now < end) step(spec, state);
  g_counting.store(false);
  const std::size_t rings_in_window = aligned_total() - rings_before_window;

  std::string plain_sizes;
  for (std::size_t i = 0; i < std::min(g_plain.load(), g_first_plain_sizes.size()); ++i)
    plain_sizes += fmt::format("{}{}", i == 0 ? "" : ", ", g_first_plain_sizes[i].load());
  EXPECT_EQ(g_plain.load(), 0u) << fmt::format(
      "policy {}: {} heap allocations other than MAC ring growth in {} s of ticks after {} s; sizes of the first: {}",
      GetParam().name, g_plain.load(), kCountedSeconds, kWarmUpSeconds, plain_sizes);

  // Every ring allocation after construction is a growth: a power of two times the first ring, at
  // least twice it, and each queue reaches each capacity once (they never shrink), so no size
  // comes up more often than there are queues; over the whole run they number at most
  // `queues` x log2(largest / first).
  EXPECT_EQ(g_aligned_not_power_of_two.load(), 0u) << GetParam().name << ": ring allocations of other sizes";
  std::string ring_sizes;
  for (std::size_t bits = 1; bits < g_aligned.size(); ++bits) {
    const std::size_t n = g_aligned[bits].load();
    if (n == 0) continue;
    const std::size_t size = std::size_t{1} << (bits - 1);  // (checked above to be a power of two)
    ring_sizes += fmt::format(" {} x {} B;", n, size);
    EXPECT_TRUE(bits - 1 > static_cast<std::size_t>(std::countr_zero(kInitialRingBytes)))
        << GetParam().name << ": a ring allocation of " << size << " B is no growth of a " << kInitialRingBytes << " B ring";
    EXPECT_LE(n, queues) << GetParam().name << ": more ring allocations of one size than there are MAC queues";
  }
  RecordProperty("ring_growths", ring_sizes);
  RecordProperty("ring_growths_in_window", static_cast<int>(rings_in_window));

  // The run with the copy's scratch ends where the copy did, and it is still exploring.
  ASSERT_EQ(state.bodies.size(), ahead.bodies.size());
  for (std::size_t i = 0; i < state.bodies.size(); ++i) {
    EXPECT_EQ(state.bodies[i].pose.position, ahead.bodies[i].pose.position) << i;
    EXPECT_EQ(state.bodies[i].pose.yaw, ahead.bodies[i].pose.yaw) << i;
  }
  ASSERT_EQ(state.series.size(), static_cast<std::size_t>(kWarmUpSeconds + kCountedSeconds));
  EXPECT_EQ(metric_csv_fields(state.series.back()), metric_csv_fields(ahead.series.back()));
  EXPECT_GT(state.series.back().coverage, state.series[kWarmUpSeconds - 1].coverage) << "no exploration in the window";
}

INSTANTIATE_TEST_SUITE_P(EveryPolicy, TickAllocation,
                         ::testing::Values(PolicyCase{"none", NoCohesion{}}, PolicyCase{"constant", ConstantCohesion{}},
                                           PolicyCase{"half", HalfCohesion{}},
                                           PolicyCase{"mixed", MixedCriticalityCohesion{}},
                                           PolicyCase{"predictive", PredictiveCohesion{}}),
                         [](const ::testing::TestParamInfo<PolicyCase>& param_info) {
                           return std::string(param_info.param.name);
                         });

}  // namespace
}  // namespace mcswarm
