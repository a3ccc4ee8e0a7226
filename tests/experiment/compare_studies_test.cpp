// Tests of tools/compare_studies.py, run the way a user runs it: on two small result stores
// written by the ResultStore, with Debian's /usr/bin/python3 (python3-numpy, python3-scipy). CI
// runs only ctest, so the script's test lives here. Without numpy or scipy the tests FAIL (never
// skip): the comparison guards every change of behaviour.
//
// The stores hold the paper's 4 policies x 4 k x 12 seeds with coverage samples at 95, 300, 600
// and 1200 s only. Each cell's values are spread evenly around the median the real study measured
// (docs/results.md), so the paper's findings hold unless a test breaks one on purpose.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <functional>

#include "mcswarm/experiment/result_store.hpp"
#include "store_test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kPython = "/usr/bin/python3";
const std::string kScript = std::string(MCSWARM_SOURCE_DIR) + "/tools/compare_studies.py";

constexpr std::array<const char*, 4> kPolicies = {"none", "constant", "half", "mixed"};
constexpr std::array<double, 4> kKs = {0.125, 0.25, 0.5, 1.0};
constexpr std::array<double, 4> kTimes = {95, 300, 600, 1200};
constexpr std::int64_t kSeeds = 12;

// Median coverage of the full study per policy, k and time (docs/results.md).
constexpr double kMedians[4][4][4] = {
    {{0.280, 0.751, 0.986, 0.987}, {0.136, 0.383, 0.693, 0.985}, {0.063, 0.148, 0.261, 0.462}, {0.042, 0.111, 0.203, 0.370}},
    {{0.153, 0.412, 0.756, 0.968}, {0.153, 0.414, 0.752, 0.976}, {0.153, 0.410, 0.745, 0.972}, {0.135, 0.366, 0.673, 0.956}},
    {{0.193, 0.540, 0.896, 0.985}, {0.192, 0.537, 0.876, 0.985}, {0.168, 0.420, 0.664, 0.982}, {0.092, 0.217, 0.335, 0.513}},
    {{0.249, 0.667, 0.976, 0.987}, {0.217, 0.506, 0.834, 0.986}, {0.170, 0.445, 0.843, 0.986}, {0.133, 0.369, 0.679, 0.968}},
};

/// Coverage of (policy, k, time) index triple for seed 1..kSeeds.
using CoverageOf = std::function<double(std::size_t policy, std::size_t k, std::size_t time, std::int64_t seed)>;

/// The cell's median plus an even spread: 0.01 wide, 0.1 for half cohesion at k = 1/2 (the
/// paper's "wide spread"). Symmetric, so the sample median is the median itself.
double paper_like(std::size_t policy, std::size_t k, std::size_t time, std::int64_t seed, double width_scale = 1.0,
                  double shift = 0.0) {
  const double width = (policy == 2 && k == 2 ? 0.1 : 0.01) * width_scale;
  const double offset = (static_cast<double>(seed) - 0.5 * (kSeeds + 1)) / static_cast<double>(kSeeds - 1);
  return kMedians[policy][k][time] + shift + width * offset;
}

int run_command(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class CompareStudies : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(run_command(kPython + " -c 'import numpy, scipy.stats' 2>/dev/null"), 0)
        << kPython << " cannot import numpy and scipy: install Debian's python3-numpy and python3-scipy "
        << "(scripts/ensure-deps.sh)";
  }

  /// A store `name` with the given coverage, for `policies` of the paper's (all by default).
  std::filesystem::path store(const std::string& name, const CoverageOf& coverage, std::size_t policies = 4) {
    std::vector<SweepAxis> axes = testing::paper_axes({kKs.begin(), kKs.end()}, kSeeds);
    axes[0].values.resize(policies);
    const auto path = dir_ / name;
    ResultStore store = ResultStore::open(path, {"[radio.link]\nk = 1.0\n", "test", describe_sweep(axes)});
    for (const RunSpec& spec : expand_sweep(axes)) {
      const std::string policy = std::get<std::string>(*spec.find("explorer.cohesion"));
      const double k = std::get<double>(*spec.find("radio.link.k"));
      RunRecord record;
      record.spec = spec;
      record.policy = policy;
      record.k = k;
      record.seed = static_cast<std::uint64_t>(std::get<std::int64_t>(*spec.find("arena.seed")));
      const auto p = static_cast<std::size_t>(std::find(kPolicies.begin(), kPolicies.end(), policy) - kPolicies.begin());
      const auto kk = static_cast<std::size_t>(std::find(kKs.begin(), kKs.end(), k) - kKs.begin());
      for (std::size_t t = 0; t < kTimes.size(); ++t) {
        SecondSample sample;
        sample.time_s = kTimes[t];
        sample.coverage = coverage(p, kk, t, static_cast<std::int64_t>(record.seed));
        record.series.push_back(sample);
      }
      store.write_run(record);
    }
    return path;
  }

  std::filesystem::path reference() {
    return store("a.sqlite", [](std::size_t p, std::size_t k, std::size_t t, std::int64_t s) { return paper_like(p, k, t, s); });
  }

  // Runs the script; stdout and stderr go to files in the temporary directory.
  int compare(const std::filesystem::path& a, const std::filesystem::path& b, const std::string& extra = "") {
    return run_command(kPython + " " + kScript + " " + a.string() + " " + b.string() + " " + extra + " > " +
                       (dir_ / "stdout.txt").string() + " 2> " + (dir_ / "stderr.txt").string());
  }
  std::string out() const { return testing::read_file(dir_ / "stdout.txt"); }
  std::string err() const { return testing::read_file(dir_ / "stderr.txt"); }

  testing::TempDir dir_;
};

TEST_F(CompareStudies, PassesWhenTheStudiesAgreeWithinNoise) {
  // B: 10 % wider and 0.3 points higher everywhere.
  const auto b = store("b.sqlite", [](std::size_t p, std::size_t k, std::size_t t, std::int64_t s) {
    return paper_like(p, k, t, s, 1.1, 0.003);
  });
  ASSERT_EQ(compare(reference(), b, "--markdown " + (dir_ / "table.md").string()), 0) << out() << err();
  EXPECT_THAT(out(), HasSubstr("64 cells: all within noise; findings: all hold in both studies"));
  EXPECT_THAT(out(), HasSubstr("| Mixed criticality | 1/2 | 600 | 12 / 12 | 0.843 | 0.846 | +0.30 |"));
  EXPECT_THAT(out(), HasSubstr("largest median change: +0.30 points"));
  EXPECT_THAT(out(), HasSubstr("KS alpha per cell: 0.01 / 64 = 0.000156"));
  EXPECT_THAT(out(), Not(HasSubstr("FAIL")));
  const std::string table = testing::read_file(dir_ / "table.md");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 2 + 64 + 2);
}

TEST_F(CompareStudies, FailsACellWhoseDistributionMoved) {
  // B: mixed criticality at k = 1/2, t = 600 s, 5 points higher (the findings still hold).
  const auto b = store("b.sqlite", [](std::size_t p, std::size_t k, std::size_t t, std::int64_t s) {
    return paper_like(p, k, t, s, 1.0, p == 3 && k == 2 && t == 2 ? 0.05 : 0.0);
  });
  EXPECT_EQ(compare(reference(), b), 1) << out() << err();
  EXPECT_THAT(out(), HasSubstr("FAIL Mixed criticality, k = 1/2, t = 600 s: KS test rejects (p = 7.4e-07 < 0.000156)"));
  EXPECT_THAT(out(), HasSubstr("FAIL Mixed criticality, k = 1/2, t = 600 s: median moved +5.00 points (limit 2)"));
  EXPECT_THAT(out(), HasSubstr("largest median change: +5.00 points (Mixed criticality, k = 1/2, t = 600 s)"));
  EXPECT_THAT(out(), HasSubstr("findings: all hold in both studies"));
  // Only that cell fails, on both counts.
  const std::string text = out();
  std::size_t failures = 0;
  for (std::size_t at = text.find("\nFAIL "); at != std::string::npos; at = text.find("\nFAIL ", at + 1)) ++failures;
  EXPECT_EQ(failures, 2U) << text;
}

TEST_F(CompareStudies, FailsAMedianShiftTheKsTestCannotSee) {
  // B: no cohesion at k = 1, t = 1200 s, 3 points higher but with a spread so wide that twelve
  // runs cannot tell the distributions apart: the median limit catches it.
  const auto b = store("b.sqlite", [](std::size_t p, std::size_t k, std::size_t t, std::int64_t s) {
    return p == 0 && k == 3 && t == 3 ? paper_like(p, k, t, s, 12.0, 0.03) : paper_like(p, k, t, s);
  });
  EXPECT_EQ(compare(reference(), b), 1) << out() << err();
  EXPECT_THAT(out(), HasSubstr("FAIL No cohesion, k = 1, t = 1200 s: median moved +3.00 points (limit 2)"));
  EXPECT_THAT(out(), Not(HasSubstr("KS test rejects")));
}

TEST_F(CompareStudies, FailsAFindingThatNoLongerHolds) {
  // Both studies alike (every cell within noise), but in both mixed criticality at k = 1/2 falls
  // below constant cohesion at 300 s: the finding "mixed criticality is the best" fails.
  const CoverageOf broken = [](std::size_t p, std::size_t k, std::size_t t, std::int64_t s) {
    return paper_like(p, k, t, s, 1.0, p == 3 && k == 2 && t == 1 ? -0.05 : 0.0);
  };
  EXPECT_EQ(compare(store("a.sqlite", broken), store("b.sqlite", broken)), 1) << out() << err();
  EXPECT_THAT(out(), HasSubstr("64 cells: all within noise; findings: some FAIL"));
  EXPECT_THAT(out(), HasSubstr("finding at k = 1/2 (no cohesion breaks down; half cohesion decreases with a wide "
                               "spread; mixed criticality is the best): FAILS"));
  EXPECT_THAT(out(), HasSubstr("FAIL not mixed > constant at 300 s (0.395 vs 0.410)"));
  EXPECT_THAT(out(), HasSubstr("finding at k = 1/4 (mixed criticality and half cohesion perform similarly; no cohesion "
                               "starts to suffer; constant cohesion is still reduced): holds"));
}

TEST_F(CompareStudies, BadInputIsAnErrorNamingIt) {
  const auto a = reference();
  EXPECT_EQ(compare(a, dir_ / "missing.sqlite"), 2);
  EXPECT_THAT(err(), HasSubstr("missing.sqlite: no such result store"));

  const auto three_policies = store("three.sqlite", [](std::size_t p, std::size_t k, std::size_t t, std::int64_t s) {
    return paper_like(p, k, t, s);
  }, 3);
  EXPECT_EQ(compare(a, three_policies), 2);
  EXPECT_THAT(err(), HasSubstr("the second store has no runs for 16 cell(s) of the first, e.g. policy mixed"));
  EXPECT_EQ(compare(three_policies, three_policies), 2);
  EXPECT_THAT(err(), HasSubstr("has no runs of policy mixed at k = 1/8 reaching t = 300 s, which the paper's findings need"));

  std::ofstream(dir_ / "not-a-store.sqlite").close();  // an empty file: SQLite sees a database without tables
  EXPECT_EQ(compare(a, dir_ / "not-a-store.sqlite"), 2);
  EXPECT_THAT(err(), HasSubstr("not-a-store.sqlite is not an mcswarm result store (tables: none)"));
}

}  // namespace
}  // namespace mcswarm
