#include "mcswarm/experiment/sweep.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "mcswarm/core/error.hpp"
#include "store_test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::vector<SweepAxis>& axes) {
  try {
    (void)expand_sweep(axes);
  } catch (const Error& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(ExpandSweep, FirstAxisVariesSlowestAndIdsArePositions) {
  const auto runs = expand_sweep({{"explorer.cohesion", {std::string("none"), std::string("mixed")}},
                                  {"radio.link.k", {0.125, 0.25, 1.0}},
                                  SweepAxis::integers("arena.seed", 1, 2)});
  // 2 x 3 x 2 = 12 runs; id = policy * (3 * 2) + k * 2 + seed index.
  ASSERT_EQ(runs.size(), 12U);
  EXPECT_EQ(runs[0].key(), "explorer.cohesion=none;radio.link.k=0.125;arena.seed=1");
  EXPECT_EQ(runs[1].key(), "explorer.cohesion=none;radio.link.k=0.125;arena.seed=2");
  EXPECT_EQ(runs[2].key(), "explorer.cohesion=none;radio.link.k=0.25;arena.seed=1");
  // id 9 = 1 * 6 + 1 * 2 + 1: mixed, 0.25, seed 2.
  EXPECT_EQ(runs[9].key(), "explorer.cohesion=mixed;radio.link.k=0.25;arena.seed=2");
  EXPECT_EQ(runs[11].key(), "explorer.cohesion=mixed;radio.link.k=1;arena.seed=2");
  for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].position, i);
}

TEST(ExpandSweep, LawEveryCombinationExactlyOnceWithDistinctKeys) {
  const auto axes = testing::paper_axes({0.125, 0.25, 0.5, 1.0}, 100);
  const auto runs = expand_sweep(axes);
  ASSERT_EQ(runs.size(), 4U * 4U * 100U);  // the paper's 1600 runs
  std::set<std::string> keys;
  for (const RunSpec& run : runs) {
    ASSERT_EQ(run.assignments.size(), 3U);
    for (std::size_t a = 0; a < axes.size(); ++a) EXPECT_EQ(run.assignments[a].key, axes[a].key);
    keys.insert(run.key());
  }
  EXPECT_EQ(keys.size(), runs.size());
}

TEST(ExpandSweep, IsStableAcrossCalls) {
  const auto axes = testing::paper_axes({0.5, 1.0}, 3);
  EXPECT_EQ(expand_sweep(axes), expand_sweep(axes));
}

TEST(ExpandSweep, NoAxesIsOneRunOfTheConfigAsWritten) {
  const auto runs = expand_sweep({});
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].position, 0U);
  EXPECT_TRUE(runs[0].run_id.empty());
  EXPECT_TRUE(runs[0].assignments.empty());
  EXPECT_EQ(runs[0].key(), "");
}

TEST(ExpandSweep, AnyParameterTypeCanBeSwept) {
  const auto runs = expand_sweep({{"radio.mac.enabled", {true, false}}, {"robots.count", {std::int64_t{5}}}});
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0].key(), "radio.mac.enabled=true;robots.count=5");
  EXPECT_EQ(runs[1].key(), "radio.mac.enabled=false;robots.count=5");
}

TEST(ExpandSweep, RejectsAnAxisWithoutValues) {
  EXPECT_THAT(error_of({{"radio.link.k", {}}}), HasSubstr("sweep axis 'radio.link.k' has no values"));
}

TEST(ExpandSweep, RejectsADuplicateKeyPath) {
  EXPECT_THAT(error_of({{"radio.link.k", {0.5}}, {"arena.seed", {std::int64_t{1}}}, {"radio.link.k", {1.0}}}),
              HasSubstr("sweep axis 'radio.link.k' is listed twice"));
}

TEST(ExpandSweep, RejectsADuplicateValue) {
  EXPECT_THAT(error_of({{"explorer.cohesion", {std::string("half"), std::string("mixed"), std::string("half")}}}),
              HasSubstr("sweep axis 'explorer.cohesion' lists the value \"half\" twice"));
  // -0.0 == 0.0: the same parameter value, so the same run twice.
  EXPECT_THAT(error_of({{"radio.link.k", {0.0, -0.0}}}), HasSubstr("lists the value -0.0 twice"));
}

TEST(ExpandSweep, RejectsMixedTypesWithAHint) {
  // TOML reads `[0.5, 1]` as a float and an integer.
  EXPECT_THAT(error_of({{"radio.link.k", {0.5, std::int64_t{1}}}}),
              HasSubstr("sweep axis 'radio.link.k' mixes float and integer values (0.5 and 1)"));
}

TEST(ExpandSweep, RejectsBadKeyPathsAndNan) {
  EXPECT_THAT(error_of({{"radio..k", {1.0}}}), HasSubstr("sweep axis 'radio..k': not a dotted key path"));
  EXPECT_THAT(error_of({{"", {1.0}}}), HasSubstr("not a dotted key path"));
  EXPECT_THAT(error_of({{"radio.link k", {1.0}}}), HasSubstr("not a dotted key path"));
  EXPECT_THAT(error_of({{"radio.link.", {1.0}}}), HasSubstr("not a dotted key path"));
  EXPECT_THAT(error_of({{"radio.link.k", {std::nan("")}}}), HasSubstr("nan is not a sweep value"));
}

TEST(ExpandSweep, RejectsAnAbsurdlyLargeProduct) {
  // 10^4 x 10^4 = 10^8 runs, above the 10^7 limit.
  EXPECT_THAT(error_of({SweepAxis::integers("a.seed", 1, 10000), SweepAxis::integers("b.seed", 1, 10000)}),
              HasSubstr("more than 10000000 runs (at axis 'b.seed')"));
}

TEST(SweepAxis, IntegersIsTheInclusiveRange) {
  const SweepAxis axis = SweepAxis::integers("arena.seed", 3, 5);
  EXPECT_EQ(axis.values, (std::vector<SweepValue>{std::int64_t{3}, std::int64_t{4}, std::int64_t{5}}));
  EXPECT_EQ(SweepAxis::integers("arena.seed", 7, 7).values.size(), 1U);
  EXPECT_THROW((void)SweepAxis::integers("arena.seed", 5, 4), Error);
  EXPECT_THROW((void)SweepAxis::integers("arena.seed", std::numeric_limits<std::int64_t>::min(), 0), Error);
}

TEST(SweepValueText, DisplayAndTomlLiteral) {
  EXPECT_EQ(display_text(1.0), "1");    // shortest round-trip text
  EXPECT_EQ(toml_literal(1.0), "1.0");  // but TOML needs a '.' to read a float
  EXPECT_EQ(display_text(0.125), "0.125");
  EXPECT_EQ(display_text(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(toml_literal(1e20), "1e+20");
  EXPECT_EQ(toml_literal(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(display_text(std::int64_t{-3}), "-3");
  EXPECT_EQ(toml_literal(std::int64_t{-3}), "-3");
  EXPECT_EQ(display_text(true), "true");
  EXPECT_EQ(toml_literal(false), "false");
  EXPECT_EQ(display_text(std::string("mixed")), "mixed");
  EXPECT_EQ(toml_literal(std::string("mixed")), "\"mixed\"");
  EXPECT_EQ(toml_literal(std::string("a\"b\\c\n\x01")), R"("a\"b\\c\n\u0001")");
}

TEST(SweepValueText, TypeNames) {
  EXPECT_EQ(type_name(true), "bool");
  EXPECT_EQ(type_name(std::int64_t{1}), "integer");
  EXPECT_EQ(type_name(1.0), "float");
  EXPECT_EQ(type_name(std::string("x")), "string");
}

TEST(RunSpec, FindReturnsTheAssignedValue) {
  const auto runs = expand_sweep(testing::paper_axes({0.25}, 2));
  const RunSpec& run = runs[3];  // (policy 1, k 0, seed 1) = constant, 0.25, seed 2
  ASSERT_NE(run.find("explorer.cohesion"), nullptr);
  EXPECT_EQ(std::get<std::string>(*run.find("explorer.cohesion")), "constant");
  EXPECT_EQ(std::get<std::int64_t>(*run.find("arena.seed")), 2);
  EXPECT_EQ(run.find("radio.link"), nullptr);
}

TEST(DescribeSweep, OneLinePerAxisWithTomlLiterals) {
  EXPECT_EQ(describe_sweep({{"explorer.cohesion", {std::string("none"), std::string("mixed")}},
                            {"radio.link.k", {0.5, 1.0}},
                            SweepAxis::integers("arena.seed", 1, 3)}),
            "explorer.cohesion = [\"none\", \"mixed\"]\n"
            "radio.link.k = [0.5, 1.0]\n"
            "arena.seed = [1, 2, 3]\n");
}

}  // namespace
}  // namespace mcswarm
