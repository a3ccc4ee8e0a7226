// Tests of radio/trace_link: interpolation at and between the measured points and beyond the
// ends, CSV parsing (comments, header, blank lines), errors that name the file and line, and
// validation of tables built in code.
#include "mcswarm/radio/trace_link.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/link_model.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;

const MeasuredTraceLink kTable{.source = "", .points = {{0.5, 0.98}, {2.0, 0.90}, {4.0, 0.40}, {6.0, 0.0}}};

TEST(MeasuredTraceLink, AtThePointsThePdrIsTheMeasuredOne) {
  for (const TracePoint& p : kTable.points) EXPECT_EQ(kTable.delivery_probability(p.distance_m), p.pdr) << p.distance_m;
}

TEST(MeasuredTraceLink, BetweenPointsThePdrIsInterpolatedLinearly) {
  // 1.25 m is halfway from 0.5 to 2: (0.98 + 0.90) / 2 = 0.94.
  EXPECT_NEAR(kTable.delivery_probability(1.25), 0.94, 1e-15);
  // 3 m is halfway from 2 to 4: (0.90 + 0.40) / 2 = 0.65; 3.5 m three quarters: 0.90 - 0.75 * 0.5 = 0.525.
  EXPECT_NEAR(kTable.delivery_probability(3.0), 0.65, 1e-15);
  EXPECT_NEAR(kTable.delivery_probability(3.5), 0.525, 1e-15);
  // 5.2 m: 0.40 - (1.2 / 2) * 0.40 = 0.16.
  EXPECT_NEAR(kTable.delivery_probability(5.2), 0.16, 1e-15);
}

TEST(MeasuredTraceLink, OutsideTheTableThePdrIsHeldAtTheEnds) {
  EXPECT_EQ(kTable.delivery_probability(0.0), 0.98);
  EXPECT_EQ(kTable.delivery_probability(0.1), 0.98);
  EXPECT_EQ(kTable.delivery_probability(6.5), 0.0);
  EXPECT_EQ(kTable.delivery_probability(1e6), 0.0);
  const MeasuredTraceLink single{.source = "", .points = {{1.0, 0.7}}};
  EXPECT_EQ(single.delivery_probability(0.0), 0.7);
  EXPECT_EQ(single.delivery_probability(9.0), 0.7);
}

TEST(MeasuredTraceLink, ItsChannelInterpolatesTheDistanceBetweenNodes) {
  // (0, 0) to (1.8, 2.4) is 3 m: 0.65 as above.
  const auto channel = LinkModel(kTable).make_channel({.seed = 1, .node_count = 2, .scene = nullptr});
  const std::array<Vec2, 2> positions{Vec2{0.0, 0.0}, Vec2{1.8, 2.4}};
  EXPECT_NEAR(channel->delivery_probability(Tick(1), NodeId(1), NodeId(0), positions), 0.65, 1e-15);
  EXPECT_EQ(LinkModel(kTable).name(), "trace");
}

TEST(MeasuredTraceLink, ParsesCommentsAHeaderAndBlankLines) {
  const MeasuredTraceLink trace = MeasuredTraceLink::parse_csv(
      "# measured in the lab, 2024\ndistance_m,pdr\n\n0.5, 0.98\r\n2,0.9\n  4 ,0.4\n# end\n6,0\n", "lab.csv");
  EXPECT_EQ(trace.source, "lab.csv");
  EXPECT_EQ(trace.points, kTable.points);
  EXPECT_NO_THROW(trace.validate("radio.link"));
}

std::string parse_error(std::string_view text) {
  try {
    (void)MeasuredTraceLink::parse_csv(text, "pdr.csv");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(MeasuredTraceLink, ParseErrorsNameTheFileAndLine) {
  EXPECT_THAT(parse_error("0,1\n1,0.5,7\n"), HasSubstr("pdr.csv:2: expected 'distance_m,pdr' (two numbers), got '1,0.5,7'"));
  EXPECT_THAT(parse_error("0,1\n\n1;0.5\n"), HasSubstr("pdr.csv:3: expected 'distance_m,pdr'"));
  EXPECT_THAT(parse_error("0,1\nx,0.5\n"), HasSubstr("pdr.csv:2:"));
  EXPECT_THAT(parse_error("0,1.2\n"), HasSubstr("pdr.csv:1: PDR 1.2 is not in [0, 1]"));
  EXPECT_THAT(parse_error("-1,0.5\n"), HasSubstr("pdr.csv:1: distance -1 m is negative"));
  EXPECT_THAT(parse_error("# c\n2,1\n1.5,0.5\n"),
              HasSubstr("pdr.csv:3: distance 1.5 m is not greater than the 2 m of line 2 (distances must increase)"));
  EXPECT_THAT(parse_error("1,1\n1,0.5\n"), HasSubstr("pdr.csv:2: distance 1 m is not greater"));
  EXPECT_THAT(parse_error("0,inf\n"), HasSubstr("pdr.csv:1:"));
  EXPECT_THAT(parse_error("# nothing\n\ndistance_m,pdr\n"), HasSubstr("pdr.csv: no 'distance_m,pdr' points"));
  EXPECT_THAT(parse_error("distance_m,pdr\ndistance_m,pdr\n"), HasSubstr("pdr.csv:2:"));  // a header only once, first
}

TEST(MeasuredTraceLink, ReadsAFileAndNamesAMissingOne) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "mcswarm_trace_link_test.csv";
  {
    std::ofstream out(file);
    out << "distance_m,pdr\n0.5,0.98\n2,0.9\n4,0.4\n6,0\n";
  }
  const MeasuredTraceLink trace = MeasuredTraceLink::from_csv(file);
  EXPECT_EQ(trace.points, kTable.points);
  EXPECT_EQ(trace.source, file.string());
  {
    std::ofstream out(file);
    out << "0.5,0.98\n0.4,0.9\n";
  }
  try {
    (void)MeasuredTraceLink::from_csv(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ":2: distance 0.4 m is not greater"));
  }
  std::filesystem::remove(file);
  EXPECT_THROW((void)MeasuredTraceLink::from_csv(file), Error);
}

TEST(MeasuredTraceLink, ValidateChecksTablesBuiltInCode) {
  const auto error = [](const MeasuredTraceLink& trace) {
    try {
      LinkModel(trace).validate("radio.link");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(kTable), "no error");
  EXPECT_THAT(error(MeasuredTraceLink{}), HasSubstr("radio.link: the PDR trace has no points"));
  EXPECT_THAT(error(MeasuredTraceLink{.source = "t.csv", .points = {{1, 0.5}, {1, 0.4}}}),
              HasSubstr("radio.link (t.csv): point 1 at 1 m does not come after point 0 at 1 m"));
  EXPECT_THAT(error(MeasuredTraceLink{.source = "", .points = {{1, -0.5}}}), HasSubstr("point 0 has PDR -0.5"));
  EXPECT_THAT(error(MeasuredTraceLink{.source = "", .points = {{-2, 0.5}}}), HasSubstr("point 0 has distance -2 m"));
}

}  // namespace
}  // namespace mcswarm
