// Tests of trace/trace_format.cpp: a trace survives the file format bit for bit; other format
// versions are refused by name; truncated or corrupted files give an Error, never a crash, a hang
// or a different trace.
#include "mcswarm/trace/trace_format.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mcswarm/core/output_file.hpp"
#include "mcswarm/trace/trace_recorder.hpp"
#include "../test_support.hpp"
#include "recorded_trace.hpp"

namespace mcswarm {
namespace {

using ::testing::HasSubstr;
using testing::failure_of;

/// The bytes the recorder writes for a run of `seconds` (blocks of `block_length` ticks).
std::string recorded_bytes(int seconds, std::uint64_t seed = 3, Ticks block_length = TraceSettings{}.block_length) {
  SimulationSettings settings;
  settings.seed = seed;
  settings.duration = seconds_to_ticks(seconds);
  Simulation simulation(settings);
  return testing::record_trace_bytes(simulation,
                                     TraceHeader{.program_version = "0.1.0-test", .seed = 0,
                                                 .config_text = "[experiment]\nseed = 3\n", .policy = "mixed",
                                                 .link_k = 0.25, .end_tick = {}},
                                     TraceSettings{.block_length = block_length});
}

Trace recorded(int seconds, std::uint64_t seed = 3) { return decode_trace(recorded_bytes(seconds, seed), "recorded"); }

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

// The recorder writes blocks as the run goes; encode_trace cuts a whole trace into blocks. The two
// must agree byte for byte, whatever the block length (one tick, one that does not divide the run,
// one longer than the run).
TEST(TraceFormat, TheRecordersBlocksAreTheWholeTracesBlocks) {
  for (const Ticks block_length : {Ticks(1), Ticks(350), Ticks(1000), Ticks(5000)}) {
    const std::string streamed = recorded_bytes(25, 3, block_length);
    const Trace trace = decode_trace(streamed, "streamed");
    EXPECT_EQ(trace.header.block_length, block_length);
    EXPECT_EQ(trace_block_count(trace.header), static_cast<std::size_t>((2500 + block_length.count() - 1) / block_length.count()));
    EXPECT_TRUE(encode_trace(trace) == streamed) << "block length " << block_length.count();
  }
}

TEST(TraceFormat, BlocksCoverTheRunWithoutGapsOrOverlaps) {
  TraceHeader header;
  header.end_tick = Tick(2500);
  header.block_length = Ticks(1000);
  ASSERT_EQ(trace_block_count(header), 3u);
  EXPECT_EQ(trace_block_range(header, 0), (TraceBlockRange{Tick(0), Tick(1000)}));
  EXPECT_EQ(trace_block_range(header, 1), (TraceBlockRange{Tick(1000), Tick(2000)}));
  EXPECT_EQ(trace_block_range(header, 2), (TraceBlockRange{Tick(2000), Tick(2500)}));
  EXPECT_TRUE(holds(trace_block_range(header, 0), Tick(0)));
  EXPECT_TRUE(holds(trace_block_range(header, 0), Tick(1000)));
  EXPECT_FALSE(holds(trace_block_range(header, 1), Tick(1000)));
  header.end_tick = Tick(0);  // a run of no ticks is one block holding tick 0
  ASSERT_EQ(trace_block_count(header), 1u);
  EXPECT_EQ(trace_block_range(header, 0), (TraceBlockRange{Tick(0), Tick(0)}));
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
  write_file_atomically(path, encode_trace(trace));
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
  const std::string older = failure_of([&] { (void)decode_trace(with_u32(bytes, 8, 1), "old.trace"); });
  EXPECT_THAT(older, HasSubstr("'old.trace' has format version 1"));
  EXPECT_THAT(older, HasSubstr("reads version 2 only"));
  EXPECT_THAT(older, HasSubstr("re-create the trace"));
  const std::string newer = failure_of([&] { (void)decode_trace(with_u32(bytes, 8, 3), "new.trace"); });
  EXPECT_THAT(newer, HasSubstr("format version 3"));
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

/// Where each section of `bytes` starts (its 24-byte header), in order.
std::vector<std::size_t> section_offsets(const std::string& bytes) {
  std::vector<std::size_t> offsets;
  for (std::size_t at = 16; at < bytes.size();) {
    offsets.push_back(at);
    std::uint64_t stored = 0;
    for (std::size_t i = 0; i < 8; ++i) stored |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes[at + 8 + i])) << (8 * i);
    at += 24 + static_cast<std::size_t>(stored);
  }
  return offsets;
}

TEST(TraceFormat, UnknownSectionsAreSkippedAndMissingOnesNamed) {
  const Trace trace = recorded(2);
  const std::string bytes = encode_trace(trace);
  const std::vector<std::size_t> offsets = section_offsets(bytes);
  ASSERT_EQ(offsets.size(), 9u);  // HEAD, ARNA, one block of seven
  // A section of an unknown tag (a later addition) between ARNA and the block is skipped.
  std::string extended = with_u32(bytes, 12, 10);
  extended.insert(offsets[2], std::string("XTRA\0\0\0\0\3\0\0\0\0\0\0\0\3\0\0\0\0\0\0\0abc", 27));
  expect_same_trace(trace, decode_trace(extended, "x.trace"));
  // Rename the first section (HEAD): a reader skips it as unknown, then misses it.
  std::string renamed = bytes;
  renamed.replace(16, 4, "XTRA");
  EXPECT_THAT(failure_of([&] { (void)decode_trace(renamed, "x.trace"); }),
              HasSubstr("section 2 is ARNA, but HEAD (the header) should come here"));
  // Declare one section more than there is.
  EXPECT_THAT(failure_of([&] { (void)decode_trace(with_u32(bytes, 12, 10), "x.trace"); }), HasSubstr("truncated"));
  // Declare one fewer: the last section is missing, its bytes are left over.
  EXPECT_THAT(failure_of([&] { (void)decode_trace(with_u32(bytes, 12, 8), "x.trace"); }),
              HasSubstr("without section METR (block 1 of 1, ticks 0..200)"));
}

TEST(TraceFormat, BlocksMustBeThoseOfTheHeader) {
  const Trace trace = decode_trace(recorded_bytes(25, 3, Ticks(1000)), "recorded");
  const std::string bytes = encode_trace(trace);
  const std::vector<std::size_t> offsets = section_offsets(bytes);
  ASSERT_EQ(offsets.size(), 2u + 3u * 7u);
  // The second block left out (and the count lowered to match): the third comes where it should be.
  std::string missing = with_u32(bytes, 12, 2 + 2 * 7);
  missing.erase(offsets[9], offsets[16] - offsets[9]);
  EXPECT_THAT(failure_of([&] { (void)decode_trace(missing, "x.trace"); }),
              HasSubstr("covers ticks 2000..2500, but by the header this block covers 1000..2000"));
  // Blocks swapped.
  std::string swapped = bytes.substr(0, offsets[9]) + bytes.substr(offsets[16]) + bytes.substr(offsets[9], offsets[16] - offsets[9]);
  EXPECT_THAT(failure_of([&] { (void)decode_trace(swapped, "x.trace"); }), HasSubstr("by the header this block covers"));
  // A section of a block in the wrong place.
  std::string out_of_order = bytes;
  std::swap_ranges(out_of_order.begin() + static_cast<std::ptrdiff_t>(offsets[3]), out_of_order.begin() + static_cast<std::ptrdiff_t>(offsets[3] + 4),
                   out_of_order.begin() + static_cast<std::ptrdiff_t>(offsets[4]));
  EXPECT_THAT(failure_of([&] { (void)decode_trace(out_of_order, "x.trace"); }),
              HasSubstr("section 4 is SLOT, but POSE (block 1 of 3, ticks 0..1000) should come here"));
  // A block after the last one the header announces.
  std::string extra = with_u32(bytes, 12, 2 + 4 * 7) + bytes.substr(offsets[16]);
  EXPECT_THAT(failure_of([&] { (void)decode_trace(extra, "x.trace"); }), HasSubstr("comes after the last block the header announces"));
}

TEST(TraceFormat, ABlocksStartLevelMustContinueTheChanges) {
  const Trace trace = decode_trace(recorded_bytes(25, 3, Ticks(1000)), "recorded");
  const auto written_with_start_level = [&](Criticality robot0_in_block2) {
    std::string bytes;
    TraceWriter writer([&bytes](std::string_view b) { bytes.append(b); });
    writer.begin(trace);
    for (std::size_t b = 0; b < trace_block_count(trace.header); ++b) {
      Trace block = trace_block(trace, trace_block_range(trace.header, b));
      if (b == 1) block.initial_criticality[0] = robot0_in_block2;
      writer.write_block(block);
    }
    EXPECT_TRUE(writer.complete());
    return bytes;
  };
  const Criticality reached = trace_block(trace, trace_block_range(trace.header, 1)).initial_criticality[0];
  expect_same_trace(trace, decode_trace(written_with_start_level(reached), "same.trace"));
  const Criticality other = reached == Criticality::kLo ? Criticality::kHi : Criticality::kLo;
  EXPECT_THAT(failure_of([&] { (void)decode_trace(written_with_start_level(other), "x.trace"); }),
              HasSubstr(fmt::format("robot 0 starts the block at {}, but its changes so far left it at {}", to_string(other),
                                    to_string(reached))));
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
