// Tests of studies (experiment/study.hpp) on short real runs: run identities from effective
// configs, shards, growing a study, and the effective config text they rest on.
#include "mcswarm/experiment/study.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "store_test_support.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using testing::failure_of;
using testing::TempDir;
using ::testing::HasSubstr;

// A config of 3 s runs with the given sweep tables.
ConfigSource study_text(const std::string& sweep) {
  return {"[experiment]\nduration_s = 3\n" + sweep, "study.toml", {}};
}

// 2 policies x 2 k x 3 seeds.
const std::string kSweep =
    "[[sweep.axes]]\nkey = \"explorer.cohesion\"\nvalues = [\"none\", \"mixed\"]\n"
    "[[sweep.axes]]\nkey = \"radio.link.k\"\nvalues = [0.25, 1.0]\n"
    "[[sweep.axes]]\nkey = \"experiment.seed\"\nrange = [1, 3]\n";

TEST(EffectiveConfigText, AppliesTheAssignmentsDropsTheSweepAndIgnoresLayout) {
  const ConfigSource a = study_text(kSweep);
  const ConfigSource b{"# the same, written otherwise\n[[sweep.axes]]\nkey = \"experiment.seed\"\nvalues = [1]\n[experiment]\n"
                       "duration_s   = 3\n",
                       "other.toml", {}};
  EXPECT_EQ(effective_config_text(a, {}), effective_config_text(b, {}));
  EXPECT_THAT(effective_config_text(a, {}), ::testing::Not(HasSubstr("sweep")));
  const std::vector<Assignment> run{{"radio.link.k", 0.5}};
  EXPECT_THAT(effective_config_text(a, run), HasSubstr("k = 0.5"));
  EXPECT_NE(effective_config_text(a, run), effective_config_text(a, {}));
}

TEST(Shard, ParsesIOfN) {
  EXPECT_EQ(Shard::parse("2/8").index, 2U);
  EXPECT_EQ(Shard::parse("2/8").count, 8U);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/3/4", "-1/3", "1 /3"})
    EXPECT_THAT(failure_of([&] { (void)Shard::parse(bad); }),
                HasSubstr(std::string("--shard ") + bad + ": expected I/N with 1 <= I <= N"));
}

TEST(PlanStudy, IdsDependOnWhatARunIsNotWhereItIsInTheSweep) {
  const StudyPlan plan = plan_study(study_text(kSweep), {});
  ASSERT_EQ(plan.runs.size(), 12U);
  std::set<std::string> ids;
  for (const RunSpec& spec : plan.runs) ids.insert(spec.run_id);
  EXPECT_EQ(ids.size(), 12U);
  // The same run in a sweep with its axes in another order and other values around it.
  const std::string reordered =
      "[[sweep.axes]]\nkey = \"experiment.seed\"\nvalues = [3, 7]\n"
      "[[sweep.axes]]\nkey = \"radio.link.k\"\nvalues = [1.0, 0.125]\n"
      "[[sweep.axes]]\nkey = \"explorer.cohesion\"\nvalues = [\"mixed\"]\n";
  const StudyPlan other = plan_study(study_text(reordered), {});
  std::size_t shared = 0;
  for (const RunSpec& spec : other.runs) shared += ids.contains(spec.run_id) ? 1 : 0;
  EXPECT_EQ(shared, 1U);  // mixed, k = 1, seed 3
  EXPECT_EQ(plan.base_config_text, other.base_config_text);
}

TEST(PlanStudy, ShardsAreDisjointCompleteAndBalancedPerPolicyAndK) {
  const StudyPlan whole = plan_study(study_text(kSweep), {.arenas = 10});  // 40 runs
  std::multiset<std::string> seen;
  for (std::size_t index = 1; index <= 3; ++index) {
    const StudyPlan part = plan_study(study_text(kSweep), {.arenas = 10, .shard = Shard{index, 3}});
    EXPECT_GE(part.runs.size(), 13U);
    EXPECT_LE(part.runs.size(), 14U);
    std::map<std::string, std::size_t> per_group;  // (policy, k) -> runs
    for (const RunSpec& spec : part.runs) {
      seen.insert(spec.run_id);
      ++per_group[display_text(*spec.find("explorer.cohesion")) + "/" + display_text(*spec.find("radio.link.k"))];
    }
    ASSERT_EQ(per_group.size(), 4U);
    for (const auto& [group, count] : per_group) {
      EXPECT_GE(count, 3U) << group;  // 10 seeds over 3 shards: 3 or 4 each
      EXPECT_LE(count, 4U) << group;
    }
  }
  EXPECT_EQ(seen.size(), whole.runs.size());
  for (const RunSpec& spec : whole.runs) EXPECT_EQ(seen.count(spec.run_id), 1U);
}

TEST(RunStudy, GrowingAStudyRunsOnlyTheNewRunsAndEqualsAFreshOne) {
  const TempDir dir;
  const ConfigSource source = study_text(kSweep);
  StudyOutcome outcome = run_study(source, {.database = dir / "grown.sqlite", .jobs = 2, .arenas = 1});
  EXPECT_EQ(outcome.finished, 4U);
  outcome = run_study(source, {.database = dir / "grown.sqlite", .jobs = 2, .arenas = 2});
  EXPECT_EQ(outcome.total, 8U);
  EXPECT_EQ(outcome.already_done, 4U);
  EXPECT_EQ(outcome.finished, 4U);
  // Another k: only its runs.
  const ConfigSource more_k = study_text(
      "[[sweep.axes]]\nkey = \"explorer.cohesion\"\nvalues = [\"none\", \"mixed\"]\n"
      "[[sweep.axes]]\nkey = \"radio.link.k\"\nvalues = [0.25, 0.5, 1.0]\n");
  outcome = run_study(more_k, {.database = dir / "grown.sqlite", .jobs = 2, .arenas = 2});
  EXPECT_EQ(outcome.total, 12U);
  EXPECT_EQ(outcome.already_done, 8U);
  EXPECT_EQ(outcome.finished, 4U);

  EXPECT_EQ(run_study(more_k, {.database = dir / "fresh.sqlite", .jobs = 1, .arenas = 2}).finished, 12U);
  ResultStore::open_existing(dir / "grown.sqlite").export_csv(dir / "grown");
  ResultStore::open_existing(dir / "fresh.sqlite").export_csv(dir / "fresh");
  EXPECT_EQ(testing::read_file(dir / "grown" / "runs.csv"), testing::read_file(dir / "fresh" / "runs.csv"));
  EXPECT_EQ(testing::read_file(dir / "grown" / "series.csv"), testing::read_file(dir / "fresh" / "series.csv"));
  // The store's -wal file was checkpointed away when the last sweep ended.
  EXPECT_FALSE(std::filesystem::exists(dir / "grown.sqlite-wal"));
}

TEST(RunStudy, AStoreOfAnotherBaseConfigIsRefused) {
  const TempDir dir;
  (void)run_study(study_text(kSweep), {.database = dir / "s.sqlite", .arenas = 1});
  ConfigSource longer = study_text(kSweep);
  longer.overrides.push_back({"experiment.duration_s", std::int64_t{4}});
  EXPECT_THAT(failure_of([&] { (void)run_study(longer, {.database = dir / "s.sqlite", .arenas = 1}); }),
              HasSubstr("belongs to a study with another base config"));
}

}  // namespace
}  // namespace mcswarm
