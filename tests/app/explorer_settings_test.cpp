// Tests of app/explorer_settings: defaults are the reference, the paper switches, validation and
// option names.
#include "mcswarm/app/explorer_settings.hpp"

#include <gtest/gtest.h>

#include <string>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

TEST(ExplorerSettings, DefaultsAreTheReferenceCode) {
  const ExplorerSettings s;
  EXPECT_EQ(s.separation, kReferenceSeparation);
  EXPECT_EQ(s.separation[0], 40000.0);
  EXPECT_EQ(s.frontier_distance, FrontierDistance::kChebyshev);
  EXPECT_EQ(s.centroid, CentroidSource::kTargets);
  EXPECT_EQ(s.empty_centroid, EmptyCentroid::kNanPicksFirst);
  EXPECT_EQ(s.stuck_after, Ticks{250});
  EXPECT_EQ(s.very_stuck_after, Ticks{500});
  EXPECT_EQ(s.position_expiry, Ticks{100000});
  EXPECT_NO_THROW(validate(s));
}

TEST(ExplorerSettings, PaperWordingSwitchesEveryDiscrepancy) {
  const ExplorerSettings s = paper_wording();
  EXPECT_EQ(s.separation, kPaperSeparation);
  EXPECT_EQ(s.separation[2], 100000.0);
  EXPECT_EQ(s.frontier_distance, FrontierDistance::kPath);
  EXPECT_EQ(s.centroid, CentroidSource::kPositions);
  EXPECT_EQ(s.empty_centroid, EmptyCentroid::kSkipCohesion);
  EXPECT_EQ(s.occupied_penalty, ExplorerSettings{}.occupied_penalty);  // everything else as the reference
  EXPECT_NO_THROW(validate(s));
}

void expect_invalid(ExplorerSettings s, const std::string& fragment) {
  try {
    validate(s);
    FAIL() << "expected an Error mentioning " << fragment;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ExplorerSettings, ValidationNamesTheBadSetting) {
  ExplorerSettings s;
  s.separation[3] = -1.0;
  expect_invalid(s, "separation[3]");
  s = {};
  s.dwell_divisor = 0.0;
  expect_invalid(s, "dwell_divisor");
  s = {};
  s.arrival_radius = -0.01;
  expect_invalid(s, "arrival_radius");
  s = {};
  s.very_stuck_after = Ticks{251};  // step 3 sets the counter to 251 and could never fire again
  expect_invalid(s, "very_stuck_after");
  s = {};
  s.obstacle_range = 0.0;
  expect_invalid(s, "obstacle_range");
}

TEST(ExplorerSettings, OptionNamesRoundTripAndUnknownNamesFail) {
  for (const auto& entry : kFrontierDistanceNames) EXPECT_EQ(parse_frontier_distance(to_string(entry.value)), entry.value);
  for (const auto& entry : kCentroidSourceNames) EXPECT_EQ(parse_centroid_source(to_string(entry.value)), entry.value);
  for (const auto& entry : kEmptyCentroidNames) EXPECT_EQ(parse_empty_centroid(to_string(entry.value)), entry.value);
  try {
    parse_frontier_distance("bfs");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("chebyshev, path"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_centroid_source(""), Error);
  EXPECT_THROW(parse_empty_centroid("NaN"), Error);
}

}  // namespace
}  // namespace mcswarm
