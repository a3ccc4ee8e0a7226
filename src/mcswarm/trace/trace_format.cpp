#include "mcswarm/trace/trace_format.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/core/version.hpp"

namespace mcswarm {

static_assert(std::endian::native == std::endian::little, "the trace writer and reader assume a little-endian host");

namespace {

// ---- Layout constants (docs/trace-format.md) -------------------------------------------------

constexpr std::size_t kPreambleSize = 16;       // magic, u32 version, u32 section count
constexpr std::size_t kSectionHeaderSize = 24;  // tag, u32 flags, u64 stored size, u64 raw size
/// deflate never compresses better than about 1032:1, so a larger declared raw size is corrupt
/// (and refusing it keeps a corrupt length from allocating gigabytes).
constexpr std::uint64_t kMaxInflateRatio = 1032;
constexpr std::uint64_t kMaxSectionRawSize = std::uint64_t{1} << 31;

using Tag = std::array<char, 4>;
constexpr Tag kHeadTag{'H', 'E', 'A', 'D'};
constexpr Tag kArenaTag{'A', 'R', 'N', 'A'};
constexpr Tag kPoseTag{'P', 'O', 'S', 'E'};
constexpr Tag kSlotTag{'S', 'L', 'O', 'T'};
constexpr Tag kCriticalityTag{'C', 'R', 'I', 'T'};
constexpr Tag kMapsTag{'M', 'A', 'P', 'S'};
constexpr Tag kGoalTag{'G', 'O', 'A', 'L'};
constexpr Tag kMetricsTag{'M', 'E', 'T', 'R'};
/// In the order they are written; a reader needs all of them and skips tags it does not know.
constexpr std::array<Tag, 8> kSectionOrder{kHeadTag, kArenaTag, kPoseTag, kSlotTag,
                                           kCriticalityTag, kMapsTag, kGoalTag, kMetricsTag};

constexpr std::uint8_t kBoxObstacle = 0;
constexpr std::uint8_t kCylinderObstacle = 1;
constexpr std::uint8_t kFloat64Column = 0;
constexpr std::uint8_t kUint64Column = 1;
constexpr std::size_t kPoseComponents = 3;  // x, y, yaw

std::string_view tag_text(const Tag& tag) { return {tag.data(), tag.size()}; }

// ---- Writing ----------------------------------------------------------------------------------

/// How a part of a section is deflated: each section is one gzip member, but its parts may be
/// packed differently (zlib switches between them with deflateParams), because some of the data
/// is nearly random (the low bytes of poses, the receiver sets) and costs more time to compress
/// than it saves space.
enum class Packing : std::uint8_t {
  kDeflate,    ///< zlib level 1 (fastest LZ77 + Huffman): structured data
  kRunLength,  ///< zlib level 1 with Z_RLE: long runs of equal bytes (the high bytes of poses)
  kStored,     ///< zlib level 0: stored as is, for data that does not compress
};

/// The compressed bytes of one section, in fixed-size chunks that are reused from section to
/// section. A section's size is only known at its end, and it must be written after a header that
/// states it; collecting it in chunks (allocated once, never copied to grow) keeps writing a trace
/// to about the memory of its largest compressed section, touched once. (Fresh memory is the main
/// cost of recording a trace, more than deflating it: see bench/trace_bench.cpp.)
class CompressedChunks {
 public:
  /// Forgets the bytes, keeps the chunks.
  void clear() {
    for (Chunk& chunk : chunks_) chunk.used = 0;
    current_ = 0;
  }

  /// Free space for zlib to write into (the rest of the current chunk, or a next one).
  std::pair<char*, std::size_t> space(std::size_t minimum) {
    if (current_ < chunks_.size() && kChunkSize - chunks_[current_].used >= minimum) {
      Chunk& chunk = chunks_[current_];
      return {chunk.bytes.get() + chunk.used, kChunkSize - chunk.used};
    }
    if (current_ < chunks_.size()) ++current_;
    if (current_ == chunks_.size()) chunks_.push_back({std::make_unique_for_overwrite<char[]>(kChunkSize), 0});
    return {chunks_[current_].bytes.get(), kChunkSize};
  }
  /// zlib wrote `bytes` at the start of the space last handed out.
  void commit(std::size_t bytes) { chunks_[current_].used += bytes; }

  template <class Sink>
  void write_to(Sink& sink) const {
    for (const Chunk& chunk : chunks_) {
      if (chunk.used > 0) sink(std::string_view(chunk.bytes.get(), chunk.used));
    }
  }

 private:
  static constexpr std::size_t kChunkSize = std::size_t{1} << 18;
  struct Chunk {
    std::unique_ptr<char[]> bytes;
    std::size_t used = 0;
  };
  std::vector<Chunk> chunks_;
  std::size_t current_ = 0;
};

/// Writes one section as one gzip member (RFC 1952: no file name, modification time 0, so the
/// bytes depend only on the data) into `out`. Values go into a small buffer that is deflated
/// whenever it fills up or the packing changes, so a section is never held whole uncompressed.
class SectionWriter {
 public:
  /// With TraceCompression::kSmallest every part is deflated at zlib level 9, whatever it asks for.
  SectionWriter(TraceCompression compression, CompressedChunks& out)
      : smallest_(compression == TraceCompression::kSmallest), out_(out) {
    out_.clear();
    const auto [level, strategy] = zlib_parameters(Packing::kDeflate);
    MCSWARM_ASSERT(deflateInit2(&stream_, level, Z_DEFLATED, 15 + 16, 8, strategy) == Z_OK, "zlib deflateInit2 failed");
    buffer_.reserve(kBufferSize);
  }
  SectionWriter(const SectionWriter&) = delete;
  SectionWriter& operator=(const SectionWriter&) = delete;
  ~SectionWriter() { deflateEnd(&stream_); }

  /// The bytes written from now on are packed as `packing`.
  void pack_as(Packing packing) {
    if (packing == packing_ || smallest_) return;
    flush();
    const std::pair<int, int> parameters = zlib_parameters(packing);  // level, strategy
    int result = Z_BUF_ERROR;
    while (result == Z_BUF_ERROR) {  // deflateParams first finishes the current block
      result = with_room([&] { return deflateParams(&stream_, parameters.first, parameters.second); });
    }
    MCSWARM_ASSERT(result == Z_OK, "zlib deflateParams failed");
    packing_ = packing;
  }

  void u8(std::uint8_t v) {
    buffer_.push_back(static_cast<char>(v));
    if (buffer_.size() >= kBufferSize) flush();
  }
  void u16(std::uint16_t v) { little_endian(v); }
  void u32(std::uint32_t v) { little_endian(v); }
  void u64(std::uint64_t v) { little_endian(v); }
  void i32(std::int32_t v) { little_endian(static_cast<std::uint32_t>(v)); }
  void f64(double v) { little_endian(std::bit_cast<std::uint64_t>(v)); }
  /// Unsigned LEB128: 7 bits per byte, low bits first, high bit set on every byte but the last.
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      u8(static_cast<std::uint8_t>(v | 0x80));
      v >>= 7;
    }
    u8(static_cast<std::uint8_t>(v));
  }
  void string(std::string_view s) {
    u32(count32(s.size()));
    raw(s);
  }
  void raw(std::string_view s) {
    if (buffer_.size() + s.size() <= kBufferSize) {
      buffer_.append(s);
      return;
    }
    flush();
    deflate_bytes(s);
  }

  /// The section's bytes before compression.
  [[nodiscard]] std::uint64_t raw_size() const { return stream_.total_in + buffer_.size(); }

  /// Ends the gzip member; returns its size (its bytes are in the chunks given to the constructor).
  std::uint64_t finish() {
    flush();
    int result = Z_OK;
    while (result != Z_STREAM_END) {
      result = with_room([&] { return deflate(&stream_, Z_FINISH); });
      MCSWARM_ASSERT(result == Z_OK || result == Z_STREAM_END || result == Z_BUF_ERROR, "zlib deflate failed");
    }
    return stream_.total_out;
  }

  static std::uint32_t count32(std::size_t n) {
    MCSWARM_ASSERT(n <= std::numeric_limits<std::uint32_t>::max(), "a trace count does not fit 32 bits");
    return static_cast<std::uint32_t>(n);
  }

 private:
  static constexpr std::size_t kBufferSize = std::size_t{1} << 16;

  std::pair<int, int> zlib_parameters(Packing packing) const {
    if (smallest_) return {9, Z_DEFAULT_STRATEGY};
    switch (packing) {
      case Packing::kDeflate: return {1, Z_DEFAULT_STRATEGY};
      case Packing::kRunLength: return {1, Z_RLE};
      case Packing::kStored: return {0, Z_DEFAULT_STRATEGY};
    }
    return {1, Z_DEFAULT_STRATEGY};
  }

  template <class T>
  void little_endian(T v) {  // the host is little-endian (static_assert above)
    raw({reinterpret_cast<const char*>(&v), sizeof(T)});
  }

  void flush() {
    deflate_bytes(buffer_);
    buffer_.clear();
  }

  void deflate_bytes(std::string_view bytes) {
    stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    stream_.avail_in = static_cast<uInt>(bytes.size());
    while (stream_.avail_in > 0) {
      MCSWARM_ASSERT(with_room([&] { return deflate(&stream_, Z_NO_FLUSH); }) == Z_OK, "zlib deflate failed");
    }
  }

  /// Calls zlib with some free output space (zlib makes progress with any, and says when it needs
  /// more), then counts what it wrote.
  template <class ZlibCall>
  int with_room(ZlibCall&& call) {
    constexpr std::size_t kMinimum = 1024;
    const auto [space, size] = out_.space(kMinimum);
    stream_.next_out = reinterpret_cast<Bytef*>(space);
    stream_.avail_out = static_cast<uInt>(size);
    const int result = call();
    out_.commit(size - stream_.avail_out);
    return result;
  }

  bool smallest_;
  CompressedChunks& out_;
  z_stream stream_{};
  Packing packing_ = Packing::kDeflate;
  std::string buffer_;
};

std::uint32_t count32(std::size_t n) { return SectionWriter::count32(n); }

void write_box(SectionWriter& w, const Box& box) {
  w.string(box.id);
  w.f64(box.centre.x);
  w.f64(box.centre.y);
  w.f64(box.size.x);
  w.f64(box.size.y);
  w.i32(box.yaw_deg);
}

void head_section(const Trace& trace, SectionWriter& w) {
  w.string(trace.header.program_version);
  w.u64(trace.header.seed);
  w.string(trace.header.config_text);
  w.string(trace.header.policy);
  w.f64(trace.header.link_k);
  w.u64(static_cast<std::uint64_t>(trace.header.end_tick.count()));
}

void arena_section(const Trace& trace, SectionWriter& w) {
  const Arena& arena = trace.arena;
  w.f64(arena.half_extent);
  w.f64(trace.robot_radius);
  w.u64(arena.seed);
  w.u32(count32(arena.walls.size()));
  for (const Box& wall : arena.walls) write_box(w, wall);
  w.u32(count32(arena.obstacles.size()));
  for (const Obstacle& obstacle : arena.obstacles) {
    if (const auto* box = std::get_if<Box>(&obstacle)) {
      w.u8(kBoxObstacle);
      write_box(w, *box);
    } else {
      const auto& cylinder = std::get<Cylinder>(obstacle);
      w.u8(kCylinderObstacle);
      w.string(cylinder.id);
      w.f64(cylinder.centre.x);
      w.f64(cylinder.centre.y);
      w.f64(cylinder.radius);
    }
  }
  w.u32(count32(arena.robots.size()));
  for (const RobotStart& robot : arena.robots) {
    w.u16(robot.id.value());
    w.f64(robot.position.x);
    w.f64(robot.position.y);
    w.i32(robot.yaw_deg);
  }
}

/// One pose component as a double.
double component(const Pose& pose, std::size_t c) { return c == 0 ? pose.position.x : c == 1 ? pose.position.y : pose.yaw; }

// Poses: 3N series (robot r, component c: series 3r + c), each the values of every frame XORed
// with the previous frame's bits, then split into 8 planes (plane b: byte b of every value, series
// after series). Neighbouring frames share sign, exponent and leading mantissa bits, so the high
// planes are nearly all zero and compress to almost nothing, while every value stays exact. The
// low planes are close to random: those with at most half zero bytes are stored as they are,
// which costs some space and saves most of the time deflating them would take. (One plane at a
// time, so that the packing changes rarely: each change costs zlib a reset of its tables.)
void pose_section(const Trace& trace, SectionWriter& w) {
  const std::size_t robots = trace.robot_count();
  const std::size_t frames = trace.pose_ticks.size();
  MCSWARM_ASSERT(trace.poses.size() == frames * robots, "trace poses do not match frames x robots");
  w.u32(count32(robots));
  w.u32(count32(frames));
  std::int64_t previous_tick = 0;
  for (const Tick tick : trace.pose_ticks) {
    MCSWARM_ASSERT(tick.count() >= previous_tick, "trace pose ticks must ascend");
    w.varint(static_cast<std::uint64_t>(tick.count() - previous_tick));
    previous_tick = tick.count();
  }
  // Plane by plane, each computed from the poses (the XORs are cheap; a copy of all of them
  // would be fresh memory the size of the section).
  std::string plane(kPoseComponents * robots * frames, '\0');
  for (std::size_t b = 0; b < 8; ++b) {
    std::size_t zeros = 0;
    std::size_t i = 0;
    for (std::size_t r = 0; r < robots; ++r) {
      for (std::size_t c = 0; c < kPoseComponents; ++c) {
        std::uint64_t previous = 0;
        for (std::size_t f = 0; f < frames; ++f, ++i) {
          const auto bits = std::bit_cast<std::uint64_t>(component(trace.poses[f * robots + r], c));
          const auto byte = static_cast<std::uint8_t>((bits ^ previous) >> (8 * b));
          previous = bits;
          plane[i] = static_cast<char>(byte);
          zeros += byte == 0 ? 1 : 0;
        }
      }
    }
    w.pack_as(2 * zeros > plane.size() ? Packing::kRunLength : Packing::kStored);
    w.raw(plane);
  }
  w.pack_as(Packing::kDeflate);
}

// Transmissions, column by column (each column compresses on its own): frames per tick, then
// every sender, every kind, and every receiver set. The receiver sets are close to random and are
// stored as they are.
void slot_section(const Trace& trace, SectionWriter& w) {
  const std::size_t mask_bytes = trace.receiver_mask_bytes();
  MCSWARM_ASSERT(trace.receiver_bits.size() == trace.transmissions.size() * mask_bytes,
                 "trace receiver bits do not match the transmissions");
  w.u32(count32(trace.buffer_names.size()));
  for (const std::string& name : trace.buffer_names) w.string(name);
  const std::int64_t ticks = trace.header.end_tick.count();
  w.u64(static_cast<std::uint64_t>(ticks));
  std::size_t next = 0;
  for (std::int64_t t = 1; t <= ticks; ++t) {
    const std::size_t first = next;
    while (next < trace.transmissions.size() && trace.transmissions[next].tick.count() == t) ++next;
    w.varint(next - first);
  }
  MCSWARM_ASSERT(next == trace.transmissions.size(), "trace transmissions outside ticks 1..end, or not in tick order");
  for (const Transmission& transmission : trace.transmissions) w.varint(transmission.sender.value());
  for (const Transmission& transmission : trace.transmissions) w.u8(transmission.kind);
  w.pack_as(Packing::kStored);
  w.raw({reinterpret_cast<const char*>(trace.receiver_bits.data()), trace.receiver_bits.size()});
  w.pack_as(Packing::kDeflate);
}

/// Writes the tick of each event as the difference from the previous one (the first from 0).
class TickDeltas {
 public:
  void write(SectionWriter& w, Tick tick) {
    MCSWARM_ASSERT(tick.count() >= previous_, "trace events must be in tick order");
    w.varint(static_cast<std::uint64_t>(tick.count() - previous_));
    previous_ = tick.count();
  }

 private:
  std::int64_t previous_ = 0;
};

void criticality_section(const Trace& trace, SectionWriter& w) {
  for (std::size_t r = 0; r < trace.robot_count(); ++r) {
    w.u8(static_cast<std::uint8_t>(trace.initial_criticality[r]));
    const auto& changes = trace.criticality_changes[r];
    w.varint(changes.size());
    TickDeltas ticks;
    for (const CriticalityChange& change : changes) {
      ticks.write(w, change.tick);
      w.u8(static_cast<std::uint8_t>(change.level));
      w.varint(change.busy);
      w.varint(change.failed);
    }
  }
}

std::uint64_t linear_cell(const TraceGrid& grid, CellIndex cell) {
  MCSWARM_ASSERT(cell.cx >= 0 && cell.cx < grid.size && cell.cy >= 0 && cell.cy < grid.size,
                 "a trace cell outside the grid");
  return static_cast<std::uint64_t>(cell.cx) * static_cast<std::uint64_t>(grid.size) + static_cast<std::uint64_t>(cell.cy);
}

void maps_section(const Trace& trace, SectionWriter& w) {
  w.u32(static_cast<std::uint32_t>(trace.grid.size));
  w.f64(trace.grid.cell_size);
  w.i32(trace.grid.offset);
  for (std::size_t r = 0; r < trace.robot_count(); ++r) {
    const auto& changes = trace.map_changes[r];
    w.varint(changes.size());
    TickDeltas ticks;
    for (const MapChange& change : changes) {
      ticks.write(w, change.tick);
      w.varint(linear_cell(trace.grid, change.cell) * 4 + static_cast<std::uint64_t>(change.status));
    }
  }
}

void goal_section(const Trace& trace, SectionWriter& w) {
  for (std::size_t r = 0; r < trace.robot_count(); ++r) {
    const auto& changes = trace.target_changes[r];
    w.varint(changes.size());
    TickDeltas ticks;
    for (const TargetChange& change : changes) {
      ticks.write(w, change.tick);
      w.varint(linear_cell(trace.grid, change.cell));
    }
  }
}

std::size_t column_length(const TraceMetricColumn& column) {
  return std::visit([](const auto& values) { return values.size(); }, column.values);
}

void metrics_section(const Trace& trace, SectionWriter& w) {
  w.u32(count32(trace.metrics.size()));
  for (const TraceMetricColumn& column : trace.metrics) {
    w.string(column.name);
    w.u8(std::holds_alternative<std::vector<double>>(column.values) ? kFloat64Column : kUint64Column);
  }
  const std::size_t rows = trace.metrics.empty() ? 0 : column_length(trace.metrics.front());
  w.u32(count32(rows));
  for (const TraceMetricColumn& column : trace.metrics) {
    MCSWARM_ASSERT(column_length(column) == rows, "trace metric columns of different lengths");
    if (const auto* reals = std::get_if<std::vector<double>>(&column.values)) {
      for (const double v : *reals) w.f64(v);
    } else {
      for (const std::uint64_t v : std::get<std::vector<std::uint64_t>>(column.values)) w.u64(v);
    }
  }
}

void write_section(const Tag& tag, const Trace& trace, SectionWriter& w) {
  if (tag == kHeadTag) head_section(trace, w);
  else if (tag == kArenaTag) arena_section(trace, w);
  else if (tag == kPoseTag) pose_section(trace, w);
  else if (tag == kSlotTag) slot_section(trace, w);
  else if (tag == kCriticalityTag) criticality_section(trace, w);
  else if (tag == kMapsTag) maps_section(trace, w);
  else if (tag == kGoalTag) goal_section(trace, w);
  else metrics_section(trace, w);
}

/// The little-endian bytes of `v`.
template <class T>
std::string_view le_bytes(const T& v) {
  return {reinterpret_cast<const char*>(&v), sizeof(T)};
}

/// Writes the whole file to `sink`, section by section.
template <class Sink>
void write_trace(const Trace& trace, TraceCompression compression, Sink&& sink) {
  MCSWARM_ASSERT(trace.initial_criticality.size() == trace.robot_count() &&
                     trace.criticality_changes.size() == trace.robot_count() &&
                     trace.map_changes.size() == trace.robot_count() && trace.target_changes.size() == trace.robot_count(),
                 "a trace needs one event list per robot");
  sink(kTraceMagic);
  const std::uint32_t version = kTraceFormatVersion;
  const std::uint32_t sections = count32(kSectionOrder.size());
  sink(le_bytes(version));
  sink(le_bytes(sections));
  CompressedChunks stored;
  for (const Tag& tag : kSectionOrder) {
    SectionWriter section(compression, stored);
    write_section(tag, trace, section);
    const std::uint64_t raw_size = section.raw_size();
    const std::uint64_t stored_size = section.finish();
    const std::uint32_t flags = 0;  // none defined in version 1
    sink(tag_text(tag));
    sink(le_bytes(flags));
    sink(le_bytes(stored_size));
    sink(le_bytes(raw_size));
    stored.write_to(sink);
  }
}

// ---- Reading ----------------------------------------------------------------------------------

/// Reads little-endian values from one section's bytes; anything that runs past the end, or a
/// value out of range, is an Error naming the file and the section.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string_view file, std::string_view section)
      : bytes_(bytes), file_(file), section_(section) {}

  template <class... Args>
  [[noreturn]] void corrupt(fmt::format_string<Args...> format, Args&&... args) const {
    fail("trace '{}': section {} is corrupt: {}", file_, section_, fmt::format(format, std::forward<Args>(args)...));
  }

  std::uint8_t u8(std::string_view what) { return static_cast<std::uint8_t>(take(1, what)[0]); }
  std::uint16_t u16(std::string_view what) { return little_endian<std::uint16_t>(what); }
  std::uint32_t u32(std::string_view what) { return little_endian<std::uint32_t>(what); }
  std::uint64_t u64(std::string_view what) { return little_endian<std::uint64_t>(what); }
  std::int32_t i32(std::string_view what) { return static_cast<std::int32_t>(little_endian<std::uint32_t>(what)); }
  double f64(std::string_view what) { return std::bit_cast<double>(little_endian<std::uint64_t>(what)); }
  std::uint64_t varint(std::string_view what) {
    std::uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const std::uint8_t byte = u8(what);
      if (shift == 63 && byte > 1) corrupt("{} at byte {} does not fit 64 bits", what, offset_ - 1);
      value |= static_cast<std::uint64_t>(byte & 0x7F) << shift;
      if ((byte & 0x80) == 0) return value;
    }
    corrupt("{} at byte {} is longer than 10 bytes", what, offset_);
  }
  std::string string(std::string_view what) {
    const std::uint32_t length = u32(what);
    return std::string(take(length, what));
  }
  std::string_view take(std::size_t n, std::string_view what) {
    if (n > bytes_.size() - offset_)
      corrupt("{} at byte {} needs {} bytes, but the section has only {} more", what, offset_, n, bytes_.size() - offset_);
    const std::string_view out = bytes_.substr(offset_, n);
    offset_ += n;
    return out;
  }
  /// A count of records of at least `min_record_bytes` each: at most what the rest could hold, so
  /// that a corrupt count cannot make the reader allocate without bound.
  std::size_t count(std::uint64_t n, std::size_t min_record_bytes, std::string_view what) const {
    if (n > (bytes_.size() - offset_) / std::max<std::size_t>(min_record_bytes, 1))
      corrupt("{} {} at byte {} is more than the rest of the section can hold", what, n, offset_);
    return static_cast<std::size_t>(n);
  }
  void expect_end() const {
    if (offset_ != bytes_.size()) corrupt("{} unexpected bytes after the end of its data", bytes_.size() - offset_);
  }
  [[nodiscard]] std::size_t offset() const { return offset_; }

 private:
  template <class T>
  T little_endian(std::string_view what) {
    const std::string_view bytes = take(sizeof(T), what);
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(static_cast<std::uint8_t>(bytes[i])) << (8 * i));
    return v;
  }

  std::string_view bytes_;
  std::string_view file_;
  std::string_view section_;
  std::size_t offset_ = 0;
};

/// Inflates one gzip member that must decode to exactly `raw_size` bytes and end with the data.
std::string gunzip(std::string_view stored, std::uint64_t raw_size, std::string_view file, std::string_view section) {
  const auto corrupt = [&](std::string_view what) { fail("trace '{}': section {} is corrupt: {}", file, section, what); };
  if (raw_size > kMaxSectionRawSize || raw_size > stored.size() * kMaxInflateRatio + 64)
    corrupt(fmt::format("it declares {} bytes of data in {} compressed bytes, which gzip cannot hold", raw_size, stored.size()));
  std::string out(static_cast<std::size_t>(raw_size) + 1, '\0');  // one spare byte shows overlong data
  z_stream stream{};
  if (inflateInit2(&stream, 15 + 16) != Z_OK) fail_runtime("zlib inflateInit2 failed");
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(stored.data()));
  stream.avail_in = static_cast<uInt>(stored.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = static_cast<uInt>(out.size());
  const int result = inflate(&stream, Z_FINISH);
  const std::string message = stream.msg != nullptr ? stream.msg : "";
  const std::uint64_t produced = stream.total_out;
  const uInt left_in = stream.avail_in;
  inflateEnd(&stream);
  if (result == Z_DATA_ERROR) corrupt(fmt::format("gzip data error ({})", message));
  if (result != Z_STREAM_END) {
    if (produced > raw_size) corrupt(fmt::format("it holds more than the {} bytes it declares", raw_size));
    corrupt("its gzip data ends early (truncated or damaged)");
  }
  if (left_in != 0) corrupt(fmt::format("{} bytes after the end of its gzip data", left_in));
  if (produced != raw_size) corrupt(fmt::format("it holds {} bytes, not the {} it declares", produced, raw_size));
  out.resize(static_cast<std::size_t>(raw_size));
  return out;
}

Box read_box(ByteReader& r) {
  Box box;
  box.id = r.string("box id");
  box.centre.x = r.f64("box centre x");
  box.centre.y = r.f64("box centre y");
  box.size.x = r.f64("box size x");
  box.size.y = r.f64("box size y");
  box.yaw_deg = r.i32("box yaw");
  return box;
}

void read_head(ByteReader& r, Trace& trace) {
  trace.header.program_version = r.string("program version");
  trace.header.seed = r.u64("seed");
  trace.header.config_text = r.string("config text");
  trace.header.policy = r.string("policy");
  trace.header.link_k = r.f64("link k");
  const std::uint64_t end = r.u64("end tick");
  if (end > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max())) r.corrupt("end tick {} is out of range", end);
  trace.header.end_tick = Tick(static_cast<std::int64_t>(end));
}

void read_arena(ByteReader& r, Trace& trace) {
  Arena& arena = trace.arena;
  arena.half_extent = r.f64("half extent");
  trace.robot_radius = r.f64("robot radius");
  arena.seed = r.u64("arena seed");
  const std::size_t walls = r.count(r.u32("wall count"), 44, "wall count");
  for (std::size_t i = 0; i < walls; ++i) arena.walls.push_back(read_box(r));
  const std::size_t obstacles = r.count(r.u32("obstacle count"), 29, "obstacle count");
  for (std::size_t i = 0; i < obstacles; ++i) {
    const std::uint8_t kind = r.u8("obstacle kind");
    if (kind == kBoxObstacle) {
      arena.obstacles.emplace_back(read_box(r));
    } else if (kind == kCylinderObstacle) {
      Cylinder cylinder;
      cylinder.id = r.string("cylinder id");
      cylinder.centre.x = r.f64("cylinder centre x");
      cylinder.centre.y = r.f64("cylinder centre y");
      cylinder.radius = r.f64("cylinder radius");
      arena.obstacles.emplace_back(std::move(cylinder));
    } else {
      r.corrupt("obstacle {} has unknown kind {}", i, kind);
    }
  }
  const std::size_t robots = r.count(r.u32("robot count"), 22, "robot count");
  if (robots == 0) r.corrupt("the arena has no robots");
  for (std::size_t i = 0; i < robots; ++i) {
    RobotStart robot;
    robot.id = NodeId(r.u16("robot id"));
    if (robot.id.index() != i) r.corrupt("robot {} has id {}", i, robot.id.value());
    robot.position.x = r.f64("robot x");
    robot.position.y = r.f64("robot y");
    robot.yaw_deg = r.i32("robot yaw");
    arena.robots.push_back(robot);
  }
}

/// Reads the tick of the next event of a per-robot list, which must not pass the trace's end.
class TickReader {
 public:
  TickReader(ByteReader& r, Tick end) : r_(r), end_(end.count()) {}
  Tick next(std::string_view what) {
    const std::uint64_t delta = r_.varint(what);
    if (delta > static_cast<std::uint64_t>(end_ - tick_)) r_.corrupt("{} goes past the end tick {}", what, end_);
    tick_ += static_cast<std::int64_t>(delta);
    return Tick(tick_);
  }

 private:
  ByteReader& r_;
  std::int64_t end_;
  std::int64_t tick_ = 0;
};

void read_poses(ByteReader& r, Trace& trace) {
  const std::size_t robots = trace.robot_count();
  if (r.u32("robot count") != robots) r.corrupt("its robot count differs from the arena's ({})", robots);
  const std::size_t frames = r.count(r.u32("frame count"), 1 + 8 * kPoseComponents * robots, "frame count");
  TickReader ticks(r, trace.header.end_tick);
  trace.pose_ticks.reserve(frames);
  for (std::size_t f = 0; f < frames; ++f) trace.pose_ticks.push_back(ticks.next("frame tick"));
  const std::size_t values = kPoseComponents * robots * frames;
  const std::string_view planes = r.take(8 * values, "pose planes");
  trace.poses.assign(frames * robots, Pose{});
  std::size_t index = 0;
  for (std::size_t robot = 0; robot < robots; ++robot) {
    for (std::size_t c = 0; c < kPoseComponents; ++c) {
      std::uint64_t bits = 0;
      for (std::size_t f = 0; f < frames; ++f, ++index) {
        std::uint64_t delta = 0;
        for (std::size_t b = 0; b < 8; ++b)
          delta |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(planes[b * values + index])) << (8 * b);
        bits ^= delta;
        Pose& pose = trace.poses[f * robots + robot];
        const double value = std::bit_cast<double>(bits);
        if (c == 0) pose.position.x = value;
        else if (c == 1) pose.position.y = value;
        else pose.yaw = value;
      }
    }
  }
}

void read_slots(ByteReader& r, Trace& trace) {
  const std::size_t buffers = r.count(r.u32("buffer count"), 4, "buffer count");
  for (std::size_t i = 0; i < buffers; ++i) trace.buffer_names.push_back(r.string("buffer name"));
  const std::uint64_t ticks = r.u64("tick count");
  if (ticks != static_cast<std::uint64_t>(trace.header.end_tick.count()))
    r.corrupt("it covers {} ticks, but the trace ends at tick {}", ticks, trace.header.end_tick.count());
  (void)r.count(ticks, 1, "tick count");
  const std::size_t mask_bytes = trace.receiver_mask_bytes();
  const std::size_t robots = trace.robot_count();
  for (std::int64_t t = 1; t <= static_cast<std::int64_t>(ticks); ++t) {
    const std::size_t frames = r.count(r.varint("frames in a tick"), 2 + mask_bytes, "frames in tick");
    if (frames > robots) r.corrupt("tick {} has {} frames, more than the {} robots", t, frames, robots);
    for (std::size_t i = 0; i < frames; ++i) trace.transmissions.push_back({Tick(t), NodeId{}, Transmission::kNoop});
  }
  (void)r.count(trace.transmissions.size(), 2 + mask_bytes, "transmission count");
  for (Transmission& transmission : trace.transmissions) {
    const std::uint64_t sender = r.varint("sender");
    if (sender >= robots)
      r.corrupt("tick {}: sender {} is not a robot (0..{})", transmission.tick.count(), sender, robots - 1);
    transmission.sender = NodeId(static_cast<NodeId::rep_type>(sender));
  }
  for (Transmission& transmission : trace.transmissions) {
    transmission.kind = r.u8("frame kind");
    if (transmission.kind > buffers)
      r.corrupt("tick {}: frame kind {} names no buffer (0..{})", transmission.tick.count(), transmission.kind, buffers);
  }
  const std::string_view masks = r.take(trace.transmissions.size() * mask_bytes, "receivers");
  trace.receiver_bits.assign(masks.begin(), masks.end());
  for (std::size_t i = 0; i < trace.transmissions.size(); ++i) {
    const Transmission& transmission = trace.transmissions[i];
    if (robots % 8 != 0 && (trace.receiver_bits[(i + 1) * mask_bytes - 1] >> (robots % 8)) != 0)
      r.corrupt("tick {}: a receiver bit beyond the last robot is set", transmission.tick.count());
    if (trace.delivered(i, transmission.sender.index()))
      r.corrupt("tick {}: robot {} received its own frame", transmission.tick.count(), transmission.sender.value());
  }
}

Criticality read_level(ByteReader& r, std::string_view what) {
  const std::uint8_t level = r.u8(what);
  if (level > 1) r.corrupt("{} {} is neither LO (0) nor HI (1)", what, level);
  return static_cast<Criticality>(level);
}

std::uint32_t read_u32_varint(ByteReader& r, std::string_view what) {
  const std::uint64_t v = r.varint(what);
  if (v > std::numeric_limits<std::uint32_t>::max()) r.corrupt("{} {} does not fit 32 bits", what, v);
  return static_cast<std::uint32_t>(v);
}

void read_criticality(ByteReader& r, Trace& trace) {
  for (std::size_t robot = 0; robot < trace.robot_count(); ++robot) {
    trace.initial_criticality.push_back(read_level(r, "initial level"));
    auto& changes = trace.criticality_changes.emplace_back();
    const std::size_t count = r.count(r.varint("change count"), 4, "change count");
    TickReader ticks(r, trace.header.end_tick);
    for (std::size_t i = 0; i < count; ++i) {
      CriticalityChange change;
      change.tick = ticks.next("change tick");
      change.level = read_level(r, "level");
      change.busy = read_u32_varint(r, "busy");
      change.failed = read_u32_varint(r, "failed");
      changes.push_back(change);
    }
  }
}

CellIndex read_cell(ByteReader& r, const TraceGrid& grid, std::uint64_t linear) {
  const auto cells = static_cast<std::uint64_t>(grid.size) * static_cast<std::uint64_t>(grid.size);
  if (linear >= cells) r.corrupt("cell {} is outside the {} x {} grid", linear, grid.size, grid.size);
  return {static_cast<int>(linear / static_cast<std::uint64_t>(grid.size)),
          static_cast<int>(linear % static_cast<std::uint64_t>(grid.size))};
}

void read_maps(ByteReader& r, Trace& trace) {
  const std::uint32_t size = r.u32("grid size");
  if (size == 0 || size > 4096) r.corrupt("grid size {} is out of range (1..4096)", size);
  trace.grid.size = static_cast<int>(size);
  trace.grid.cell_size = r.f64("cell size");
  trace.grid.offset = r.i32("grid offset");
  for (std::size_t robot = 0; robot < trace.robot_count(); ++robot) {
    auto& changes = trace.map_changes.emplace_back();
    const std::size_t count = r.count(r.varint("change count"), 2, "change count");
    changes.reserve(count);
    TickReader ticks(r, trace.header.end_tick);
    for (std::size_t i = 0; i < count; ++i) {
      const Tick tick = ticks.next("change tick");
      const std::uint64_t code = r.varint("cell and status");
      changes.push_back({tick, read_cell(r, trace.grid, code / 4), static_cast<CellStatus>(code % 4)});
    }
  }
}

void read_goals(ByteReader& r, Trace& trace) {
  for (std::size_t robot = 0; robot < trace.robot_count(); ++robot) {
    auto& changes = trace.target_changes.emplace_back();
    const std::size_t count = r.count(r.varint("target count"), 2, "target count");
    changes.reserve(count);
    TickReader ticks(r, trace.header.end_tick);
    for (std::size_t i = 0; i < count; ++i) {
      const Tick tick = ticks.next("target tick");
      changes.push_back({tick, read_cell(r, trace.grid, r.varint("target cell"))});
    }
  }
}

void read_metrics(ByteReader& r, Trace& trace) {
  const std::size_t columns = r.count(r.u32("column count"), 5, "column count");
  std::vector<std::uint8_t> types;
  for (std::size_t i = 0; i < columns; ++i) {
    TraceMetricColumn column;
    column.name = r.string("column name");
    const std::uint8_t type = r.u8("column type");
    if (type == kFloat64Column) column.values = std::vector<double>{};
    else if (type == kUint64Column) column.values = std::vector<std::uint64_t>{};
    else r.corrupt("column '{}' has unknown type {}", column.name, type);
    trace.metrics.push_back(std::move(column));
  }
  const std::size_t rows = r.count(r.u32("row count"), 8 * std::max<std::size_t>(columns, 1), "row count");
  for (TraceMetricColumn& column : trace.metrics) {
    std::visit(
        [&](auto& values) {
          values.reserve(rows);
          for (std::size_t i = 0; i < rows; ++i) {
            if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<double>>) values.push_back(r.f64("metric"));
            else values.push_back(r.u64("metric"));
          }
        },
        column.values);
  }
}

void read_section(const Tag& tag, ByteReader& r, Trace& trace) {
  if (tag == kHeadTag) read_head(r, trace);
  else if (tag == kArenaTag) read_arena(r, trace);
  else if (tag == kPoseTag) read_poses(r, trace);
  else if (tag == kSlotTag) read_slots(r, trace);
  else if (tag == kCriticalityTag) read_criticality(r, trace);
  else if (tag == kMapsTag) read_maps(r, trace);
  else if (tag == kGoalTag) read_goals(r, trace);
  else read_metrics(r, trace);
  r.expect_end();
}

std::uint32_t le32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[at + i])) << (8 * i);
  return v;
}

std::uint64_t le64(std::string_view b, std::size_t at) {
  return static_cast<std::uint64_t>(le32(b, at)) | (static_cast<std::uint64_t>(le32(b, at + 4)) << 32);
}

std::string printable_tag(std::string_view tag) {
  std::string out;
  for (const char c : tag) out += (c >= 0x20 && c < 0x7F) ? std::string(1, c) : fmt::format("\\x{:02x}", static_cast<std::uint8_t>(c));
  return out;
}

}  // namespace

std::string encode_trace(const Trace& trace, TraceCompression compression) {
  std::string out;
  write_trace(trace, compression, [&out](std::string_view bytes) { out.append(bytes); });
  return out;
}

Trace decode_trace(std::string_view bytes, std::string_view name) {
  if (bytes.size() < kTraceMagic.size() || bytes.substr(0, kTraceMagic.size()) != kTraceMagic)
    fail("'{}' is not an mcswarm trace (it does not start with the trace magic bytes)", name);
  if (bytes.size() < kPreambleSize) fail("trace '{}' is truncated: it ends inside its 16-byte preamble", name);
  const std::uint32_t version = le32(bytes, 8);
  if (version != kTraceFormatVersion) {
    fail("trace '{}' has format version {}, which this mcswarm ({}) cannot read: it reads version {} only; {}", name,
         version, program_version(), kTraceFormatVersion,
         version < kTraceFormatVersion ? "re-create the trace with this mcswarm (mcswarm run --trace, or mcswarm trace --db)"
                                       : "read it with the newer mcswarm that wrote it");
  }
  const std::uint32_t section_count = le32(bytes, 12);
  Trace trace;
  std::array<bool, kSectionOrder.size()> seen{};
  std::size_t offset = kPreambleSize;
  for (std::uint32_t s = 0; s < section_count; ++s) {
    if (bytes.size() - offset < kSectionHeaderSize)
      fail("trace '{}' is truncated: section {} of {} should start at byte {}, but the file ends at byte {}", name, s + 1,
           section_count, offset, bytes.size());
    const std::string tag = printable_tag(bytes.substr(offset, 4));
    const std::uint32_t flags = le32(bytes, offset + 4);
    const std::uint64_t stored_size = le64(bytes, offset + 8);
    const std::uint64_t raw_size = le64(bytes, offset + 16);
    offset += kSectionHeaderSize;
    if (stored_size > bytes.size() - offset)
      fail("trace '{}' is truncated: section {} ({}) has {} bytes at byte {}, but the file ends at byte {}", name, s + 1,
           tag, stored_size, offset, bytes.size());
    const std::string_view stored = bytes.substr(offset, static_cast<std::size_t>(stored_size));
    offset += static_cast<std::size_t>(stored_size);
    const auto known = std::find_if(kSectionOrder.begin(), kSectionOrder.end(),
                                    [&](const Tag& t) { return tag_text(t) == std::string_view(tag); });
    if (known == kSectionOrder.end()) continue;  // a section of a later addition: readers skip it
    const auto index = static_cast<std::size_t>(known - kSectionOrder.begin());
    if (flags != 0) fail("trace '{}': section {} has flags {:#x}, but version 1 defines none", name, tag, flags);
    if (seen[index]) fail("trace '{}': section {} appears twice", name, tag);
    // Sections depend on the ones before them (the header's end tick, the arena's robot count).
    for (std::size_t earlier = 0; earlier < index; ++earlier) {
      if (!seen[earlier])
        fail("trace '{}': section {} comes before section {}, which it needs", name, tag, tag_text(kSectionOrder[earlier]));
    }
    seen[index] = true;
    const std::string raw = gunzip(stored, raw_size, name, tag);
    ByteReader reader(raw, name, tag);
    read_section(*known, reader, trace);
  }
  if (offset != bytes.size())
    fail("trace '{}' is corrupt: {} bytes after its last section (byte {})", name, bytes.size() - offset, offset);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (!seen[i]) fail("trace '{}' is incomplete: it has no {} section", name, tag_text(kSectionOrder[i]));
  }
  return trace;
}

void write_trace_file(const std::filesystem::path& path, const Trace& trace) {
  OutputFile out(path, "trace file");
  write_trace(trace, TraceCompression::kFastest, [&out](std::string_view bytes) { out.write(bytes); });
  out.commit();
}

Trace read_trace_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read the trace file '{}'", path.string());
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) fail("error while reading the trace file '{}'", path.string());
  return decode_trace(contents.str(), path.string());
}

}  // namespace mcswarm
