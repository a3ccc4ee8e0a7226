// Golden fingerprints: a hash of every bit of the per-second series and of the final body states
// of a few short fixed runs, one for each cohesion policy at k = 1/4 and k = 1, and one with the
// perfect link. Any change of the simulation's behaviour changes some of them; that is the signal
// for bumping kBehaviourVersion (core/version.hpp), which keeps result stores from mixing runs of
// two behaviours. The same fingerprints must come out of every build: g++ and clang (`make test`
// and `make test-clang`), any optimisation level, x86-64 and ARM64 (docs/determinism.md).
//
// The hash is FNV-1a 64 (core/hash.hpp) over, for each sample in time order and each column of
// kMetricColumns in order, the 64-bit pattern of the value (a double's IEEE bits, a counter's
// value), least significant byte first, then every body's final pose and velocities: independent
// of the platform's byte order, sensitive to the last bit of every metric. The final body states
// matter: one differently rounded operation moves a pose within seconds, while the per-second
// metrics of a short run may not change for minutes. The runs take about 0.3 s together in a
// release build.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "mcswarm/core/hash.hpp"
#include "mcswarm/core/version.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

void add_series(Fnv1a64& hash, const std::vector<SecondSample>& series) {
  for (const SecondSample& sample : series)
    for (const MetricColumn& column : kMetricColumns)
      std::visit(
          [&](auto member) {
            if constexpr (std::is_same_v<decltype(member), double SecondSample::*>)
              hash.add(std::bit_cast<std::uint64_t>(sample.*member));
            else
              hash.add(static_cast<std::uint64_t>(sample.*member));
          },
          column.member);
}

std::uint64_t fingerprint(const std::vector<SecondSample>& series) {
  Fnv1a64 hash;
  add_series(hash, series);
  return hash.value();
}

std::uint64_t fingerprint(const Simulation& simulation) {
  Fnv1a64 hash;
  add_series(hash, simulation.series());
  for (const BodyState& body : simulation.state().bodies)
    for (const double value : {body.pose.position.x, body.pose.position.y, body.pose.yaw, body.velocity.x,
                               body.velocity.y, body.angular_velocity})
      hash.add(std::bit_cast<std::uint64_t>(value));
  return hash.value();
}

struct GoldenRun {
  std::string name;
  CohesionPolicy policy;
  LinkModel link;
  std::uint64_t seed;
  std::uint64_t expected;  ///< the fingerprint of behaviour version kGoldenBehaviourVersion
};

// The behaviour version these fingerprints belong to: when they change on purpose, bump
// kBehaviourVersion and set this to it along with the new fingerprints. Version 1 was the behaviour
// of commit 0abdc5c; version 2 is the simulation with the deterministic maths (core/det_math),
// whose study docs/results.md compares with version 1's.
constexpr int kGoldenBehaviourVersion = 2;

// `predictive` is given with its defaults, as a config gives it; the Simulation binds it to the
// run's radio (bind_to_radio), as for `mcswarm run --policy predictive`, whose series are those of
// these runs. Its defaults predict with k = 1/4, so the k = 1 run also checks that the binding
// happens: unbound, that run's coverage at 120 s is 0.076 instead of 0.162.
std::vector<GoldenRun> golden_runs() {
  const LinkModel quarter{PaperLinkModel::with_k(0.25)};
  const LinkModel one{PaperLinkModel::with_k(1.0)};
  return {
      {"none, k = 1/4, seed 1", NoCohesion{}, quarter, 1, 0xd9851a8b5ccd3a5fULL},
      {"constant, k = 1/4, seed 1", ConstantCohesion{}, quarter, 1, 0xf6f9e160cb6fdb9fULL},
      {"half, k = 1/4, seed 1", HalfCohesion{}, quarter, 1, 0x72de750c6cd5bb41ULL},
      {"mixed, k = 1/4, seed 1", MixedCriticalityCohesion{}, quarter, 1, 0xe283f55e8892a8c7ULL},
      {"predictive, k = 1/4, seed 1", PredictiveCohesion{}, quarter, 1, 0x3e0fe00319bf23c9ULL},
      {"none, k = 1, seed 2", NoCohesion{}, one, 2, 0x8cd3d38eec06deceULL},
      {"constant, k = 1, seed 2", ConstantCohesion{}, one, 2, 0x22feae10ba7bf44eULL},
      {"half, k = 1, seed 2", HalfCohesion{}, one, 2, 0x7aaefb2cd3900312ULL},
      {"mixed, k = 1, seed 2", MixedCriticalityCohesion{}, one, 2, 0xf7359244d3e76a9dULL},
      {"predictive, k = 1, seed 2", PredictiveCohesion{}, one, 2, 0x297661602450dca0ULL},
      {"mixed, perfect link, seed 3", MixedCriticalityCohesion{}, LinkModel{PerfectLink{}}, 3, 0xab0e3944e6bcb23cULL},
  };
}

TEST(GoldenFingerprints, EveryPolicyStillBehavesAsBehaviourVersionSays) {
  ASSERT_EQ(kBehaviourVersion, kGoldenBehaviourVersion)
      << "kBehaviourVersion was bumped: set kGoldenBehaviourVersion and the fingerprints below to the new behaviour's";
  for (const GoldenRun& run : golden_runs()) {
    SimulationSettings settings;
    settings.cohesion = run.policy;
    settings.link = run.link;
    settings.seed = run.seed;
    settings.duration = seconds_to_ticks(120);
    Simulation simulation(settings);
    simulation.run();
    ASSERT_EQ(simulation.series().size(), 120U) << run.name;
    const std::uint64_t actual = fingerprint(simulation);
    EXPECT_EQ(actual, run.expected) << fmt::format(
        "golden fingerprint of the 120 s run '{}' changed: expected 0x{:016x}, now 0x{:016x}.\n"
        "If this change of behaviour is intended, bump kBehaviourVersion (src/mcswarm/core/version.hpp) and update "
        "these fingerprints (tests/sim/golden_fingerprint_test.cpp) in the same commit; otherwise it is a bug.",
        run.name, run.expected, actual);
  }
}

TEST(GoldenFingerprints, TheFingerprintSeesTheLastBitOfEveryColumn) {
  std::vector<SecondSample> series(3);
  const std::uint64_t reference = fingerprint(series);
  for (const MetricColumn& column : kMetricColumns) {
    std::vector<SecondSample> changed = series;
    std::visit(
        [&](auto member) {
          if constexpr (std::is_same_v<decltype(member), double SecondSample::*>)
            changed[2].*member = std::bit_cast<double>(std::uint64_t{1});  // the smallest subnormal
          else
            changed[2].*member = 1;
        },
        column.member);
    EXPECT_NE(fingerprint(changed), reference) << column.name;
  }
}

}  // namespace
}  // namespace mcswarm
