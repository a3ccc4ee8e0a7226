// Series digests: the results of a few short fixed runs, bit for bit, as committed 64-bit digests.
//
// Every policy at k = 1/4 (seed 1) and at k = 1 (seed 2), 120 s each: the digest folds the bit
// patterns of every per-second sample (all metric columns) and of the final body states (pose and
// velocities, which a single differently rounded operation changes within a few seconds). The
// same digests must come out of every build: g++ and clang (`make test` and `make test-clang`),
// any optimisation level, x86-64 and ARM64. A different digest is a change of behaviour: on
// purpose only with the behaviour version bumped and the digests updated in the same commit;
// otherwise a platform or compiler dependence to find (docs/determinism.md).
//
// These complement the store stream's golden fingerprints (tests/sim/golden_fingerprint_test.cpp,
// which hash the per-second series as stored): same idea, kept under their own name.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "mcswarm/core/random.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {
namespace {

/// Folds 64-bit words into a digest with SplitMix64's mixer (order-sensitive).
class Digest {
 public:
  void add(std::uint64_t word) { value_ = mix64((value_ ^ word) + 0x9e3779b97f4a7c15ULL); }
  void add(double x) { add(std::bit_cast<std::uint64_t>(x)); }
  [[nodiscard]] std::uint64_t value() const { return value_; }

 private:
  std::uint64_t value_ = 0;
};

std::uint64_t run_digest(const CohesionPolicy& policy, double k, std::uint64_t seed) {
  SimulationSettings settings;
  settings.cohesion = policy;
  settings.link = LinkModel{PaperLinkModel::with_k(k)};
  settings.seed = seed;
  settings.duration = seconds_to_ticks(120);
  Simulation simulation(settings);
  simulation.run();
  Digest digest;
  for (const SecondSample& sample : simulation.series())
    for (const MetricColumn& column : kMetricColumns)
      std::visit([&](auto member) { digest.add(sample.*member); }, column.member);
  for (const BodyState& body : simulation.state().bodies) {
    digest.add(body.pose.position.x);
    digest.add(body.pose.position.y);
    digest.add(body.pose.yaw);
    digest.add(body.velocity.x);
    digest.add(body.velocity.y);
    digest.add(body.angular_velocity);
  }
  return digest.value();
}

struct DigestCase {
  const char* name;
  CohesionPolicy policy;
  double k;
  std::uint64_t seed;
  std::uint64_t digest;
};

void PrintTo(const DigestCase& c, std::ostream* os) { *os << c.name; }

class SeriesDigest : public ::testing::TestWithParam<DigestCase> {};

TEST_P(SeriesDigest, IsTheCommittedOne) {
  const DigestCase& c = GetParam();
  EXPECT_EQ(run_digest(c.policy, c.k, c.seed), c.digest) << std::hex << "0x" << run_digest(c.policy, c.k, c.seed);
}

INSTANTIATE_TEST_SUITE_P(
    FixedRuns, SeriesDigest,
    ::testing::Values(DigestCase{"none_k_1_4", NoCohesion{}, 0.25, 1, 0x438539b3100e8904},
                      DigestCase{"constant_k_1_4", ConstantCohesion{}, 0.25, 1, 0xbf8eff223bd80536},
                      DigestCase{"half_k_1_4", HalfCohesion{}, 0.25, 1, 0xdc29259ac3eeeee7},
                      DigestCase{"mixed_k_1_4", MixedCriticalityCohesion{}, 0.25, 1, 0xfa1c49485e0a7f62},
                      DigestCase{"none_k_1", NoCohesion{}, 1.0, 2, 0x9124ced16c4f7835},
                      DigestCase{"constant_k_1", ConstantCohesion{}, 1.0, 2, 0x7919218ebba4c885},
                      DigestCase{"half_k_1", HalfCohesion{}, 1.0, 2, 0xc4cda09536bf074a},
                      DigestCase{"mixed_k_1", MixedCriticalityCohesion{}, 1.0, 2, 0x0c35d2952b4877d1}),
    [](const ::testing::TestParamInfo<DigestCase>& param_info) { return std::string(param_info.param.name); });

TEST(SeriesDigestSanity, EveryRunHasItsOwnDigest) {
  // The digest sees the policy, k and seed (it is not, say, a constant of an empty series).
  EXPECT_NE(run_digest(NoCohesion{}, 0.25, 1), run_digest(NoCohesion{}, 0.25, 2));
  EXPECT_NE(run_digest(NoCohesion{}, 0.25, 1), run_digest(NoCohesion{}, 0.5, 1));
  EXPECT_NE(run_digest(NoCohesion{}, 0.25, 1), run_digest(MixedCriticalityCohesion{}, 0.25, 1));
}

}  // namespace
}  // namespace mcswarm
