// Tests of trace/trace_format.cpp: a trace survives the file format bit for bit; other format
// versions are refused by name; truncated or corrupted files give an Error, never a crash, a hang
// or a different trace.
#include "mcswarm/trace/trace_format.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mcswarm/trace/trace_recorder.hpp"
#include "../test_support.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using testing::failure_of;

Trace recorded(int seconds, std::uint64_t seed = 3) {
  SimulationSettings settings;
  settings.seed = seed;
  settings.duration = seconds_to_ticks(seconds);
  Simulation simulation(settings);
  TraceRecorder recorder(simulation.spec(), TraceHeader{.program_version = "0.1.0-test", .seed = 0,
                                                        .config_text = "[experiment]\nseed = 3\n", .policy = "mixed",
                                                        .link_k = 0.25, .end_tick = {}});
  recorder.observe(simulation.spec(), simulation.state());
  while (simulation.now() < Tick(settings.duration.count())) {
    simulation.step();
    recorder.observe(simulation.spec(), simulation.state());
  }
  return recorder.trace();
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void expect_same_box(const Box& a, const Box& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_TRUE(same_bits(a.centre.x, b.centre.x) && same_bits(a.centre.y, b.centre.y));
  EXPECT_TRUE(same_bits(a.size.x, b.size.x) && same_bits(a.size.y, b.size.y));
  EXPECT_EQ(a.yaw_deg, b.yaw_deg);
}

/// Every field of two traces is equal (doubles bit for bit).
void expect_same_trace(const Trace& a, const Trace& b) {
  EXPECT_EQ(a.header, b.header);
  EXPECT_TRUE(same_bits(a.arena.half_extent, b.arena.half_extent));
  EXPECT_TRUE(same_bits(a.robot_radius, b.robot_radius));
  EXPECT_EQ(a.arena.seed, b.arena.seed);
  ASSERT_EQ(a.arena.walls.size(), b.arena.walls.size());
  for (std::size_t i = 0; i < a.arena.walls.size(); ++i) expect_same_box(a.arena.walls[i], b.arena.walls[i]);
  ASSERT_EQ(a.arena.obstacles.size(), b.arena.obstacles.size());
  for (std::size_t i = 0; i < a.arena.obstacles.size(); ++i) {
    ASSERT_EQ(a.arena.obstacles[i].index(), b.arena.obstacles[i].index());
    if (const auto* box = std::get_if<Box>(&a.arena.obstacles[i])) {
      expect_same_box(*box, std::get<Box>(b.arena.obstacles[i]));
    } else {
      const auto& x = std::get<Cylinder>(a.arena.obstacles[i]);
      const auto& y = std::get<Cylinder>(b.arena.obstacles[i]);
      EXPECT_EQ(x.id, y.id);
      EXPECT_TRUE(same_bits(x.centre.x, y.centre.x) && same_bits(x.centre.y, y.centre.y) && same_bits(x.radius, y.radius));
    }
  }
  ASSERT_EQ(a.arena.robots.size(), b.arena.robots.size());
  for (std::size_t i = 0; i < a.arena.robots.size(); ++i) {
    EXPECT_EQ(a.arena.robots[i].id, b.arena.robots[i].id);
    EXPECT_TRUE(same_bits(a.arena.robots[i].position.x, b.arena.robots[i].position.x));
    EXPECT_TRUE(same_bits(a.arena.robots[i].position.y, b.arena.robots[i].position.y));
    EXPECT_EQ(a.arena.robots[i].yaw_deg, b.arena.robots[i].yaw_deg);
  }
  EXPECT_EQ(a.pose_ticks, b.pose_ticks);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    ASSERT_TRUE(same_bits(a.poses[i].position.x, b.poses[i].position.x) &&
                same_bits(a.poses[i].position.y, b.poses[i].position.y) && same_bits(a.poses[i].yaw, b.poses[i].yaw))
        << "pose " << i;
  }
  EXPECT_EQ(a.buffer_names, b.buffer_names);
  EXPECT_EQ(a.transmissions, b.transmissions);
  EXPECT_EQ(a.receiver_bits, b.receiver_bits);
  EXPECT_EQ(a.initial_criticality, b.initial_criticality);
  EXPECT_EQ(a.criticality_changes, b.criticality_changes);
  EXPECT_EQ(a.grid, b.grid);
  EXPECT_EQ(a.map_changes, b.map_changes);
  EXPECT_EQ(a.target_changes, b.target_changes);
  EXPECT_EQ(a.metrics, b.metrics);
}

TEST(TraceFormat, RoundTripKeepsEveryValue) {
  const Trace trace = recorded(60);
  const std::string bytes = encode_trace(trace);
  EXPECT_EQ(bytes.substr(0, 8), kTraceMagic);
  expect_same_trace(trace, decode_trace(bytes, "memory"));
}

TEST(TraceFormat, TheSmallestCompressionReadsTheSame) {
  const Trace trace = recorded(60);
  const std::string fastest = encode_trace(trace);
  const std::string smallest = encode_trace(trace, TraceCompression::kSmallest);
  EXPECT_LT(smallest.size(), fastest.size());
  expect_same_trace(trace, decode_trace(smallest, "smallest"));
}

TEST(TraceFormat, RoundTripThroughAFile) {
  const Trace trace = recorded(5);
  const auto path = std::filesystem::temp_directory_path() / "mcswarm-trace-format-test.trace";
  write_trace_file(path, trace);
  expect_same_trace(trace, read_trace_file(path));
  std::filesystem::remove(path);
  EXPECT_THAT(failure_of([&] { (void)read_trace_file(path); }), HasSubstr("cannot read the trace file"));
}

/// `bytes` with the u32 at `offset` replaced.
std::string with_u32(std::string bytes, std::size_t offset, std::uint32_t value) {
  for (std::size_t i = 0; i < 4; ++i) bytes[offset + i] = static_cast<char>((value >> (8 * i)) & 0xFF);
  return bytes;
}

TEST(TraceFormat, OtherVersionsAreRefusedByName) {
  const std::string bytes = encode_trace(recorded(2));
  const std::string older = failure_of([&] { (void)decode_trace(with_u32(bytes, 8, 0), "old.trace"); });
  EXPECT_THAT(older, HasSubstr("'old.trace' has format version 0"));
  EXPECT_THAT(older, HasSubstr("reads version 1 only"));
  EXPECT_THAT(older, HasSubstr("re-create the trace"));
  const std::string newer = failure_of([&] { (void)decode_trace(with_u32(bytes, 8, 2), "new.trace"); });
  EXPECT_THAT(newer, HasSubstr("format version 2"));
  EXPECT_THAT(newer, HasSubstr("newer mcswarm"));
}

TEST(TraceFormat, NotATraceIsNamed) {
  EXPECT_THAT(failure_of([] { (void)decode_trace("time_s,coverage\n1,0.2\n", "run.csv"); }),
              HasSubstr("'run.csv' is not an mcswarm trace"));
  EXPECT_THAT(failure_of([] { (void)decode_trace("", "empty.trace"); }), HasSubstr("not an mcswarm trace"));
}

TEST(TraceFormat, EveryTruncationIsAClearError) {
  const std::string bytes = encode_trace(recorded(2));
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    const std::string message = failure_of([&] { (void)decode_trace(bytes.substr(0, length), "cut.trace"); });
    ASSERT_TRUE(message.find("truncated") != std::string::npos || message.find("not an mcswarm trace") != std::string::npos)
        << "length " << length << ": " << message;
  }
}

TEST(TraceFormat, ACorruptedByteIsAnErrorOrChangesNothing) {
  const Trace trace = recorded(2);
  const std::string bytes = encode_trace(trace);
  std::size_t errors = 0;
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x5A);
    try {
      // Bytes gzip does not protect (its header's time stamp, flags for extra fields the writer
      // never sets, the OS byte) may change without changing the data; anything else must fail.
      const Trace read = decode_trace(damaged, "damaged.trace");
      expect_same_trace(trace, read);
      ASSERT_FALSE(::testing::Test::HasFailure()) << "byte " << at << " changed the trace silently";
    } catch (const Error& error) {
      ++errors;
      ASSERT_THAT(error.what(), HasSubstr("trace")) << "byte " << at;
    }
  }
  // Nearly every byte is protected: the section headers, the gzip data and its CRC and length.
  EXPECT_GT(errors, bytes.size() * 9 / 10);
}

TEST(TraceFormat, UnknownSectionsAreSkippedAndMissingOnesNamed) {
  const std::string bytes = encode_trace(recorded(2));
  // Rename the first section (HEAD): a reader skips it as unknown, then misses it.
  std::string renamed = bytes;
  renamed.replace(16, 4, "XTRA");
  EXPECT_THAT(failure_of([&] { (void)decode_trace(renamed, "x.trace"); }), HasSubstr("comes before section HEAD"));
  // Declare one section more than there is.
  EXPECT_THAT(failure_of([&] { (void)decode_trace(with_u32(bytes, 12, 9), "x.trace"); }), HasSubstr("truncated"));
  // Declare one fewer: the last section's bytes are left over.
  EXPECT_THAT(failure_of([&] { (void)decode_trace(with_u32(bytes, 12, 7), "x.trace"); }),
              HasSubstr("bytes after its last section"));
}

TEST(TraceFormat, SamplesNeedEveryMetricColumn) {
  Trace trace = recorded(3);
  EXPECT_EQ(trace_samples(trace).size(), 3u);
  trace.metrics.erase(trace.metrics.begin() + 1);
  EXPECT_THAT(failure_of([&] { (void)trace_samples(trace); }), HasSubstr("no 'coverage' metric column"));
}

TEST(TraceFormat, FirstSeriesDifferenceNamesTimeAndColumn) {
  std::vector<SecondSample> a(3);
  for (std::size_t i = 0; i < a.size(); ++i) a[i].time_s = static_cast<double>(i + 1);
  std::vector<SecondSample> b = a;
  EXPECT_EQ(first_series_difference(a, b), "");
  b[1].messages_sent = 7;
  EXPECT_EQ(first_series_difference(a, b), "t = 2 s, messages_sent: 0 against 7");
  b = a;
  b[2].coverage = -0.0;
  EXPECT_EQ(first_series_difference(a, b), "t = 3 s, coverage: 0 against -0");
  b.pop_back();
  EXPECT_EQ(first_series_difference(a, b), "the series have 3 and 2 samples");
}

}  // namespace
}  // namespace mcswarm
