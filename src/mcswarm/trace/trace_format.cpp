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
constexpr Tag kBlockTag{'B', 'L', 'C', 'K'};
/// The sections of one block, in the order they are written (after HEAD and ARNA). A reader needs
/// all of them and skips tags it does not know.
constexpr std::array<Tag, 7> kBlockSections{kBlockTag, kPoseTag, kSlotTag, kCriticalityTag, kMapsTag, kGoalTag, kMetricsTag};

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

/// The bytes of one block being written (the sections' headers and gzip members), in one buffer
/// that is reused from block to block: after the first few blocks it has reached the size of the
/// largest and no fresh memory is touched again. (Fresh memory is the main cost of recording a
/// trace, more than deflating it: see bench/trace_bench.cpp.) Unlike a std::string it does not
/// zero the room it hands to zlib.
class OutputBytes {
 public:
  void clear() { size_ = 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::string_view view() const { return {bytes_.get(), size_}; }

  /// Free space of at least `minimum` bytes at the end.
  std::pair<char*, std::size_t> space(std::size_t minimum) {
    if (capacity_ - size_ < minimum) {
      const std::size_t capacity = std::max({capacity_ * 2, size_ + minimum, kInitialCapacity});
      auto grown = std::make_unique_for_overwrite<char[]>(capacity);
      if (size_ > 0) std::memcpy(grown.get(), bytes_.get(), size_);
      bytes_ = std::move(grown);
      capacity_ = capacity;
    }
    return {bytes_.get() + size_, capacity_ - size_};
  }
  /// `bytes` were written at the start of the space last handed out.
  void commit(std::size_t bytes) { size_ += bytes; }
  void append(std::string_view bytes) {
    std::memcpy(space(bytes.size()).first, bytes.data(), bytes.size());
    commit(bytes.size());
  }
  /// Overwrites bytes already written, at `offset`.
  void overwrite(std::size_t offset, std::string_view bytes) {
    MCSWARM_ASSERT(offset + bytes.size() <= size_, "overwriting past the end of the output");
    std::memcpy(bytes_.get() + offset, bytes.data(), bytes.size());
  }

 private:
  static constexpr std::size_t kInitialCapacity = std::size_t{1} << 16;
  std::unique_ptr<char[]> bytes_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

/// Writes sections, each as one gzip member (RFC 1952: no file name, modification time 0, so the
/// bytes depend only on the data), into an OutputBytes. Values go into a small buffer that is
/// deflated whenever it fills up or the packing changes, so a section is never held whole
/// uncompressed. One zlib stream serves every section (reset in between), so its tables are
/// allocated once.
class SectionWriter {
 public:
  /// With TraceCompression::kSmallest every part is deflated at zlib level 9, whatever it asks for.
  explicit SectionWriter(TraceCompression compression) : smallest_(compression == TraceCompression::kSmallest) {
    const auto [level, strategy] = zlib_parameters(Packing::kDeflate);
    MCSWARM_ASSERT(deflateInit2(&stream_, level, Z_DEFLATED, 15 + 16, 8, strategy) == Z_OK, "zlib deflateInit2 failed");
    buffer_ = std::make_unique_for_overwrite<char[]>(kBufferSize);
  }
  SectionWriter(const SectionWriter&) = delete;
  SectionWriter& operator=(const SectionWriter&) = delete;
  ~SectionWriter() { deflateEnd(&stream_); }

  /// Starts a section whose gzip member goes to the end of `out`.
  void start(OutputBytes& out) {
    MCSWARM_ASSERT(deflateReset(&stream_) == Z_OK, "zlib deflateReset failed");
    out_ = &out;
    used_ = 0;
  }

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
    if (used_ == kBufferSize) flush();
    buffer_[used_++] = static_cast<char>(v);
  }
  void u16(std::uint16_t v) { little_endian(v); }
  void u32(std::uint32_t v) { little_endian(v); }
  void u64(std::uint64_t v) { little_endian(v); }
  void i32(std::int32_t v) { little_endian(static_cast<std::uint32_t>(v)); }
  void f64(double v) { little_endian(std::bit_cast<std::uint64_t>(v)); }
  /// Unsigned LEB128: 7 bits per byte, low bits first, high bit set on every byte but the last.
  void varint(std::uint64_t v) {
    if (kBufferSize - used_ < kMaxVarintBytes) flush();
    while (v >= 0x80) {
      buffer_[used_++] = static_cast<char>(v | 0x80);
      v >>= 7;
    }
    buffer_[used_++] = static_cast<char>(v);
  }
  void string(std::string_view s) {
    u32(count32(s.size()));
    raw(s);
  }
  void raw(std::string_view s) {
    if (s.size() <= kBufferSize - used_) {
      std::memcpy(buffer_.get() + used_, s.data(), s.size());
      used_ += s.size();
      return;
    }
    flush();
    deflate_bytes(s);
  }

  /// The section's bytes before compression.
  [[nodiscard]] std::uint64_t raw_size() const { return stream_.total_in + used_; }

  /// Ends the section's gzip member (back to the default packing); returns its size.
  std::uint64_t finish() {
    pack_as(Packing::kDeflate);
    flush();
    int result = Z_OK;
    while (result != Z_STREAM_END) {
      result = with_room([&] { return deflate(&stream_, Z_FINISH); });
      MCSWARM_ASSERT(result == Z_OK || result == Z_STREAM_END || result == Z_BUF_ERROR, "zlib deflate failed");
    }
    out_ = nullptr;
    return stream_.total_out;
  }

  static std::uint32_t count32(std::size_t n) {
    MCSWARM_ASSERT(n <= std::numeric_limits<std::uint32_t>::max(), "a trace count does not fit 32 bits");
    return static_cast<std::uint32_t>(n);
  }

 private:
  static constexpr std::size_t kBufferSize = std::size_t{1} << 16;
  static constexpr std::size_t kMaxVarintBytes = 10;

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
    deflate_bytes({buffer_.get(), used_});
    used_ = 0;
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
    MCSWARM_ASSERT(out_ != nullptr, "a section writer writes between start() and finish()");
    const auto [space, size] = out_->space(kMinimumRoom);
    stream_.next_out = reinterpret_cast<Bytef*>(space);
    stream_.avail_out = static_cast<uInt>(std::min<std::size_t>(size, std::numeric_limits<uInt>::max()));
    const uInt offered = stream_.avail_out;
    const int result = call();
    out_->commit(offered - stream_.avail_out);
    return result;
  }

  static constexpr std::size_t kMinimumRoom = std::size_t{1} << 12;

  bool smallest_;
  OutputBytes* out_ = nullptr;
  z_stream stream_{};
  Packing packing_ = Packing::kDeflate;
  std::unique_ptr<char[]> buffer_;
  std::size_t used_ = 0;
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
  w.u64(static_cast<std::uint64_t>(trace.header.block_length.count()));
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

/// Writes the tick of each event of a list as the difference from the previous one (the first
/// from the block's start), checking that it is in the block.
class TickDeltas {
 public:
  explicit TickDeltas(const TraceBlockRange& range) : range_(range), previous_(range.first.count()) {}
  void write(SectionWriter& w, Tick tick) {
    MCSWARM_ASSERT(tick.count() >= previous_ && holds(range_, tick), "trace events must be in tick order, in their block");
    w.varint(static_cast<std::uint64_t>(tick.count() - previous_));
    previous_ = tick.count();
  }

 private:
  TraceBlockRange range_;
  std::int64_t previous_;
};

/// One pose component as a double.
double component(const Pose& pose, std::size_t c) { return c == 0 ? pose.position.x : c == 1 ? pose.position.y : pose.yaw; }

// Poses: 3N series (robot r, component c: series 3r + c), each the values of every frame of the
// block XORed with the previous frame's bits, then split into 8 planes (plane b: byte b of every
// value, series after series). Neighbouring frames share sign, exponent and leading mantissa
// bits, so the high planes are nearly all zero and compress to almost nothing, while every value
// stays exact. The lower planes are close to random or only partly zero: those with at most 90 %
// zero bytes are stored as they are, which costs some space (about a tenth of the trace) and saves
// most of the time deflating them would take. (One
// plane after the other, so that the packing changes rarely: each change costs zlib a reset of
// its tables.) `planes` is scratch memory for the planes.
void pose_section(const Trace& trace, const TraceBlockRange& range, std::vector<char>& planes, SectionWriter& w) {
  const std::size_t robots = trace.robot_count();
  const std::size_t frames = trace.pose_ticks.size();
  MCSWARM_ASSERT(trace.poses.size() == frames * robots, "trace poses do not match frames x robots");
  w.u32(count32(robots));
  w.u32(count32(frames));
  TickDeltas ticks(range);
  for (const Tick tick : trace.pose_ticks) ticks.write(w, tick);
  // All eight planes in one pass over the poses, into memory reused from block to block.
  const std::size_t values = kPoseComponents * robots * frames;
  planes.resize(8 * values);
  std::array<std::size_t, 8> zeros{};
  std::size_t i = 0;
  for (std::size_t r = 0; r < robots; ++r) {
    for (std::size_t c = 0; c < kPoseComponents; ++c) {
      std::uint64_t previous = 0;
      for (std::size_t f = 0; f < frames; ++f, ++i) {
        const auto bits = std::bit_cast<std::uint64_t>(component(trace.poses[f * robots + r], c));
        const std::uint64_t word = bits ^ previous;
        previous = bits;
        for (std::size_t b = 0; b < 8; ++b) {
          const auto byte = static_cast<std::uint8_t>(word >> (8 * b));
          planes[b * values + i] = static_cast<char>(byte);
          zeros[b] += byte == 0 ? 1 : 0;
        }
      }
    }
  }
  for (std::size_t b = 0; b < 8; ++b) {
    w.pack_as(10 * zeros[b] > 9 * values ? Packing::kRunLength : Packing::kStored);
    w.raw({planes.data() + b * values, values});
  }
}

// Transmissions, column by column (each column compresses on its own): frames per tick, then
// every sender, every kind, and every receiver set. The receiver sets are close to random and are
// stored as they are.
void slot_section(const Trace& trace, const TraceBlockRange& range, SectionWriter& w) {
  const std::size_t mask_bytes = trace.receiver_mask_bytes();
  MCSWARM_ASSERT(trace.receiver_bits.size() == trace.transmissions.size() * mask_bytes,
                 "trace receiver bits do not match the transmissions");
  w.u32(count32(trace.buffer_names.size()));
  for (const std::string& name : trace.buffer_names) w.string(name);
  w.u64(static_cast<std::uint64_t>((range.last - range.first).count()));
  std::size_t next = 0;
  for (Tick t = range.first + Ticks(1); t <= range.last; ++t) {
    const std::size_t first = next;
    while (next < trace.transmissions.size() && trace.transmissions[next].tick == t) ++next;
    w.varint(next - first);
  }
  MCSWARM_ASSERT(next == trace.transmissions.size(), "trace transmissions outside their block, or not in tick order");
  for (const Transmission& transmission : trace.transmissions) w.varint(transmission.sender.value());
  for (const Transmission& transmission : trace.transmissions) w.u8(transmission.kind);
  w.pack_as(Packing::kStored);
  w.raw({reinterpret_cast<const char*>(trace.receiver_bits.data()), trace.receiver_bits.size()});
}

void criticality_section(const Trace& trace, const TraceBlockRange& range, SectionWriter& w) {
  for (std::size_t r = 0; r < trace.robot_count(); ++r) {
    w.u8(static_cast<std::uint8_t>(trace.initial_criticality[r]));
    const auto& changes = trace.criticality_changes[r];
    w.varint(changes.size());
    TickDeltas ticks(range);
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

void maps_section(const Trace& trace, const TraceBlockRange& range, SectionWriter& w) {
  w.u32(static_cast<std::uint32_t>(trace.grid.size));
  w.f64(trace.grid.cell_size);
  w.i32(trace.grid.offset);
  for (std::size_t r = 0; r < trace.robot_count(); ++r) {
    const auto& changes = trace.map_changes[r];
    w.varint(changes.size());
    TickDeltas ticks(range);
    for (const MapChange& change : changes) {
      ticks.write(w, change.tick);
      w.varint(linear_cell(trace.grid, change.cell) * 4 + static_cast<std::uint64_t>(change.status));
    }
  }
}

void goal_section(const Trace& trace, const TraceBlockRange& range, SectionWriter& w) {
  for (std::size_t r = 0; r < trace.robot_count(); ++r) {
    const auto& changes = trace.target_changes[r];
    w.varint(changes.size());
    TickDeltas ticks(range);
    for (const TargetChange& change : changes) {
      ticks.write(w, change.tick);
      w.varint(linear_cell(trace.grid, change.cell));
    }
  }
}

std::size_t column_length(const TraceMetricColumn& column) {
  return std::visit([](const auto& values) { return values.size(); }, column.values);
}

/// How many per-second samples a block holds: those at its whole seconds (ticks 100, 200, ...).
std::size_t samples_in(const TraceBlockRange& range) {
  return static_cast<std::size_t>(range.last.count() / kTicksPerSecond - range.first.count() / kTicksPerSecond);
}

void metrics_section(const Trace& trace, const TraceBlockRange& range, SectionWriter& w) {
  w.u32(count32(trace.metrics.size()));
  for (const TraceMetricColumn& column : trace.metrics) {
    w.string(column.name);
    w.u8(std::holds_alternative<std::vector<double>>(column.values) ? kFloat64Column : kUint64Column);
  }
  const std::size_t rows = trace.metrics.empty() ? 0 : column_length(trace.metrics.front());
  MCSWARM_ASSERT(trace.metrics.empty() || rows == samples_in(range), "a trace block holds the samples of its whole seconds");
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

void block_section(const TraceBlockRange& range, SectionWriter& w) {
  w.u64(static_cast<std::uint64_t>(range.first.count()));
  w.u64(static_cast<std::uint64_t>(range.last.count()));
}

/// The little-endian bytes of `v`.
template <class T>
std::string_view le_bytes(const T& v) {
  return {reinterpret_cast<const char*>(&v), sizeof(T)};
}

}  // namespace

// ---- TraceWriter ------------------------------------------------------------------------------

struct TraceWriter::State {
  State(Sink s, TraceCompression compression) : sink(std::move(s)), section(compression) {}

  /// One section at the end of `out`: its header (sizes filled in at the end) and gzip member.
  template <class Write>
  void write_section(const Tag& tag, Write&& write) {
    const std::size_t header_at = out.size();
    out.append(std::string_view("\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0\0", kSectionHeaderSize));
    section.start(out);
    write(section);
    const std::uint64_t raw_size = section.raw_size();
    const std::uint64_t stored_size = section.finish();
    const std::uint32_t flags = 0;  // none defined in version 2
    out.overwrite(header_at, tag_text(tag));
    out.overwrite(header_at + 4, le_bytes(flags));
    out.overwrite(header_at + 8, le_bytes(stored_size));
    out.overwrite(header_at + 16, le_bytes(raw_size));
  }
  void hand_over() {
    sink(out.view());
    out.clear();
  }

  Sink sink;
  SectionWriter section;
  OutputBytes out;
  std::vector<char> pose_planes;  ///< pose_section's scratch, reused
  TraceHeader header;
  std::size_t blocks = 0;   ///< in the trace
  std::size_t written = 0;  ///< blocks written so far
  bool begun = false;
};

TraceWriter::TraceWriter(Sink sink, TraceCompression compression)
    : state_(std::make_unique<State>(std::move(sink), compression)) {}
TraceWriter::TraceWriter(TraceWriter&&) noexcept = default;
TraceWriter& TraceWriter::operator=(TraceWriter&&) noexcept = default;
TraceWriter::~TraceWriter() = default;

void TraceWriter::begin(const Trace& trace) {
  State& s = *state_;
  MCSWARM_ASSERT(!s.begun, "a trace writer writes one trace");
  MCSWARM_ASSERT(trace.header.block_length.count() >= 1 && trace.header.end_tick >= Tick(0),
                 "a trace needs a block length of at least one tick and an end tick >= 0");
  s.begun = true;
  s.header = trace.header;
  s.blocks = trace_block_count(trace.header);
  const std::uint32_t version = kTraceFormatVersion;
  const std::uint32_t sections = count32(2 + kBlockSections.size() * s.blocks);
  s.out.append(kTraceMagic);
  s.out.append(le_bytes(version));
  s.out.append(le_bytes(sections));
  s.write_section(kHeadTag, [&](SectionWriter& w) { head_section(trace, w); });
  s.write_section(kArenaTag, [&](SectionWriter& w) { arena_section(trace, w); });
  s.hand_over();
}

void TraceWriter::write_block(const Trace& block) {
  State& s = *state_;
  MCSWARM_ASSERT(s.begun && s.written < s.blocks, "trace blocks are written after begin(), as many as the header says");
  MCSWARM_ASSERT(block.header == s.header, "a trace block has the header of its trace");
  MCSWARM_ASSERT(block.initial_criticality.size() == block.robot_count() &&
                     block.criticality_changes.size() == block.robot_count() &&
                     block.map_changes.size() == block.robot_count() && block.target_changes.size() == block.robot_count(),
                 "a trace needs one event list per robot");
  const TraceBlockRange range = trace_block_range(s.header, s.written);
  s.write_section(kBlockTag, [&](SectionWriter& w) { block_section(range, w); });
  s.write_section(kPoseTag, [&](SectionWriter& w) { pose_section(block, range, s.pose_planes, w); });
  s.write_section(kSlotTag, [&](SectionWriter& w) { slot_section(block, range, w); });
  s.write_section(kCriticalityTag, [&](SectionWriter& w) { criticality_section(block, range, w); });
  s.write_section(kMapsTag, [&](SectionWriter& w) { maps_section(block, range, w); });
  s.write_section(kGoalTag, [&](SectionWriter& w) { goal_section(block, range, w); });
  s.write_section(kMetricsTag, [&](SectionWriter& w) { metrics_section(block, range, w); });
  s.hand_over();
  ++s.written;
}

bool TraceWriter::complete() const { return state_->begun && state_->written == state_->blocks; }

TraceBlockRange TraceWriter::next_block() const {
  MCSWARM_ASSERT(state_->begun && !complete(), "the next block of a trace writer that has begun and not completed");
  return trace_block_range(state_->header, state_->written);
}

std::size_t trace_block_count(const TraceHeader& header) {
  MCSWARM_ASSERT(header.block_length.count() >= 1, "a trace's block length is at least one tick");
  const std::int64_t length = header.block_length.count();
  return static_cast<std::size_t>(std::max<std::int64_t>(1, (header.end_tick.count() + length - 1) / length));
}

TraceBlockRange trace_block_range(const TraceHeader& header, std::size_t block) {
  MCSWARM_ASSERT(block < trace_block_count(header), "a block past the trace's end");
  const Ticks first = header.block_length * static_cast<std::int64_t>(block);
  return {Tick(first.count()), std::min(Tick((first + header.block_length).count()), header.end_tick)};
}

Trace trace_block(const Trace& whole, const TraceBlockRange& range) {
  Trace block;
  block.header = whole.header;
  block.arena = whole.arena;
  block.robot_radius = whole.robot_radius;
  block.grid = whole.grid;
  block.buffer_names = whole.buffer_names;
  const std::size_t robots = whole.robot_count();
  for (std::size_t f = 0; f < whole.pose_ticks.size(); ++f) {
    if (!holds(range, whole.pose_ticks[f])) continue;
    block.pose_ticks.push_back(whole.pose_ticks[f]);
    block.poses.insert(block.poses.end(), whole.poses.begin() + static_cast<std::ptrdiff_t>(f * robots),
                       whole.poses.begin() + static_cast<std::ptrdiff_t>((f + 1) * robots));
  }
  const std::size_t mask_bytes = whole.receiver_mask_bytes();
  for (std::size_t i = 0; i < whole.transmissions.size(); ++i) {
    if (!holds(range, whole.transmissions[i].tick)) continue;
    block.transmissions.push_back(whole.transmissions[i]);
    block.receiver_bits.insert(block.receiver_bits.end(), whole.receiver_bits.begin() + static_cast<std::ptrdiff_t>(i * mask_bytes),
                               whole.receiver_bits.begin() + static_cast<std::ptrdiff_t>((i + 1) * mask_bytes));
  }
  const auto in_block = [&](const auto& events) {
    std::remove_cvref_t<decltype(events)> out;
    for (const auto& event : events)
      if (holds(range, event.tick)) out.push_back(event);
    return out;
  };
  for (std::size_t r = 0; r < robots; ++r) {
    Criticality level = whole.initial_criticality[r];
    for (const CriticalityChange& change : whole.criticality_changes[r])
      if (change.tick <= range.first && range.first > Tick(0)) level = change.level;
    block.initial_criticality.push_back(level);
    block.criticality_changes.push_back(in_block(whole.criticality_changes[r]));
    block.map_changes.push_back(in_block(whole.map_changes[r]));
    block.target_changes.push_back(in_block(whole.target_changes[r]));
  }
  // Sample k (0-based) is the one of second k + 1, taken at tick 100 (k + 1).
  const std::size_t first_sample = static_cast<std::size_t>(range.first.count() / kTicksPerSecond);
  const std::size_t samples = samples_in(range);
  for (const TraceMetricColumn& column : whole.metrics) {
    TraceMetricColumn& part = block.metrics.emplace_back(TraceMetricColumn{column.name, {}});
    std::visit(
        [&](const auto& values) {
          MCSWARM_ASSERT(values.size() >= first_sample + samples, "a trace's metrics have a sample every whole second");
          part.values = std::remove_cvref_t<decltype(values)>(values.begin() + static_cast<std::ptrdiff_t>(first_sample),
                                                              values.begin() + static_cast<std::ptrdiff_t>(first_sample + samples));
        },
        column.values);
  }
  return block;
}

namespace {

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
  const std::uint64_t block_length = r.u64("block length");
  if (block_length == 0 || block_length > static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()))
    r.corrupt("block length {} is out of range (1..2^31 - 1 ticks)", block_length);
  trace.header.block_length = Ticks(static_cast<std::int64_t>(block_length));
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

/// Reads the ticks of a list of events of one block: differences from the block's start, never
/// decreasing, inside the block.
class TickReader {
 public:
  TickReader(ByteReader& r, const TraceBlockRange& range)
      : r_(r), lowest_(range.first == Tick(0) ? 0 : range.first.count() + 1), end_(range.last.count()), tick_(range.first.count()) {}
  Tick next(std::string_view what) {
    const std::uint64_t delta = r_.varint(what);
    if (delta > static_cast<std::uint64_t>(end_ - tick_)) r_.corrupt("{} goes past the block's end tick {}", what, end_);
    tick_ += static_cast<std::int64_t>(delta);
    if (tick_ < lowest_) r_.corrupt("{} {} is not after the block's start tick {}", what, tick_, lowest_ - 1);
    return Tick(tick_);
  }

 private:
  ByteReader& r_;
  std::int64_t lowest_;
  std::int64_t end_;
  std::int64_t tick_;
};

void read_poses(ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  const std::size_t robots = trace.robot_count();
  if (r.u32("robot count") != robots) r.corrupt("its robot count differs from the arena's ({})", robots);
  const std::size_t frames = r.count(r.u32("frame count"), 1 + 8 * kPoseComponents * robots, "frame count");
  TickReader ticks(r, range);
  const std::size_t first_frame = trace.pose_ticks.size();
  for (std::size_t f = 0; f < frames; ++f) trace.pose_ticks.push_back(ticks.next("frame tick"));
  const std::size_t values = kPoseComponents * robots * frames;
  const std::string_view planes = r.take(8 * values, "pose planes");
  trace.poses.resize((first_frame + frames) * robots);
  std::size_t index = 0;
  for (std::size_t robot = 0; robot < robots; ++robot) {
    for (std::size_t c = 0; c < kPoseComponents; ++c) {
      std::uint64_t bits = 0;
      for (std::size_t f = 0; f < frames; ++f, ++index) {
        std::uint64_t delta = 0;
        for (std::size_t b = 0; b < 8; ++b)
          delta |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(planes[b * values + index])) << (8 * b);
        bits ^= delta;
        Pose& pose = trace.poses[(first_frame + f) * robots + robot];
        const double value = std::bit_cast<double>(bits);
        if (c == 0) pose.position.x = value;
        else if (c == 1) pose.position.y = value;
        else pose.yaw = value;
      }
    }
  }
}

/// Whether this is the first block (whose sections set what later blocks must repeat).
bool first_block(const TraceBlockRange& range) { return range.first == Tick(0); }

void read_slots(ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  const std::size_t buffers = r.count(r.u32("buffer count"), 4, "buffer count");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < buffers; ++i) names.push_back(r.string("buffer name"));
  if (first_block(range)) trace.buffer_names = std::move(names);
  else if (names != trace.buffer_names) r.corrupt("its buffer names differ from those of the first block");
  const std::uint64_t ticks = r.u64("tick count");
  if (ticks != static_cast<std::uint64_t>((range.last - range.first).count()))
    r.corrupt("it covers {} ticks, but its block has {} (ticks {}..{})", ticks, (range.last - range.first).count(),
              range.first.count() + 1, range.last.count());
  (void)r.count(ticks, 1, "tick count");
  const std::size_t mask_bytes = trace.receiver_mask_bytes();
  const std::size_t robots = trace.robot_count();
  const std::size_t first_new = trace.transmissions.size();
  for (Tick t = range.first + Ticks(1); t <= range.last; ++t) {
    const std::size_t frames = r.count(r.varint("frames in a tick"), 2 + mask_bytes, "frames in tick");
    if (frames > robots) r.corrupt("tick {} has {} frames, more than the {} robots", t.count(), frames, robots);
    for (std::size_t i = 0; i < frames; ++i) trace.transmissions.push_back({t, NodeId{}, Transmission::kNoop});
  }
  const auto added = std::span(trace.transmissions).subspan(first_new);
  (void)r.count(added.size(), 2 + mask_bytes, "transmission count");
  for (Transmission& transmission : added) {
    const std::uint64_t sender = r.varint("sender");
    if (sender >= robots)
      r.corrupt("tick {}: sender {} is not a robot (0..{})", transmission.tick.count(), sender, robots - 1);
    transmission.sender = NodeId(static_cast<NodeId::rep_type>(sender));
  }
  for (Transmission& transmission : added) {
    transmission.kind = r.u8("frame kind");
    if (transmission.kind > buffers)
      r.corrupt("tick {}: frame kind {} names no buffer (0..{})", transmission.tick.count(), transmission.kind, buffers);
  }
  const std::string_view masks = r.take(added.size() * mask_bytes, "receivers");
  trace.receiver_bits.insert(trace.receiver_bits.end(), masks.begin(), masks.end());
  for (std::size_t i = first_new; i < trace.transmissions.size(); ++i) {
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

/// The per-robot event lists of a trace, made on the first block.
void make_event_lists(Trace& trace) {
  if (trace.criticality_changes.size() == trace.robot_count()) return;
  trace.criticality_changes.resize(trace.robot_count());
  trace.map_changes.resize(trace.robot_count());
  trace.target_changes.resize(trace.robot_count());
}

void read_criticality(ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  make_event_lists(trace);
  for (std::size_t robot = 0; robot < trace.robot_count(); ++robot) {
    const Criticality start = read_level(r, "level at the block's start");
    auto& changes = trace.criticality_changes[robot];
    if (first_block(range)) {
      trace.initial_criticality.push_back(start);
    } else if (const Criticality reached = changes.empty() ? trace.initial_criticality[robot] : changes.back().level;
               start != reached) {
      r.corrupt("robot {} starts the block at {}, but its changes so far left it at {}", robot, to_string(start), to_string(reached));
    }
    const std::size_t count = r.count(r.varint("change count"), 4, "change count");
    TickReader ticks(r, range);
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

void read_maps(ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  const std::uint32_t size = r.u32("grid size");
  if (size == 0 || size > 4096) r.corrupt("grid size {} is out of range (1..4096)", size);
  TraceGrid grid;
  grid.size = static_cast<int>(size);
  grid.cell_size = r.f64("cell size");
  grid.offset = r.i32("grid offset");
  if (first_block(range)) trace.grid = grid;
  else if (!(grid == trace.grid)) r.corrupt("its grid differs from that of the first block");
  for (std::size_t robot = 0; robot < trace.robot_count(); ++robot) {
    auto& changes = trace.map_changes[robot];
    const std::size_t count = r.count(r.varint("change count"), 2, "change count");
    TickReader ticks(r, range);
    for (std::size_t i = 0; i < count; ++i) {
      const Tick tick = ticks.next("change tick");
      const std::uint64_t code = r.varint("cell and status");
      changes.push_back({tick, read_cell(r, trace.grid, code / 4), static_cast<CellStatus>(code % 4)});
    }
  }
}

void read_goals(ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  for (std::size_t robot = 0; robot < trace.robot_count(); ++robot) {
    auto& changes = trace.target_changes[robot];
    const std::size_t count = r.count(r.varint("target count"), 2, "target count");
    TickReader ticks(r, range);
    for (std::size_t i = 0; i < count; ++i) {
      const Tick tick = ticks.next("target tick");
      changes.push_back({tick, read_cell(r, trace.grid, r.varint("target cell"))});
    }
  }
}

void read_metrics(ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  const std::size_t columns = r.count(r.u32("column count"), 5, "column count");
  std::vector<TraceMetricColumn> read;
  for (std::size_t i = 0; i < columns; ++i) {
    TraceMetricColumn column;
    column.name = r.string("column name");
    const std::uint8_t type = r.u8("column type");
    if (type == kFloat64Column) column.values = std::vector<double>{};
    else if (type == kUint64Column) column.values = std::vector<std::uint64_t>{};
    else r.corrupt("column '{}' has unknown type {}", column.name, type);
    read.push_back(std::move(column));
  }
  if (first_block(range)) {
    trace.metrics = std::move(read);
  } else if (!std::equal(read.begin(), read.end(), trace.metrics.begin(), trace.metrics.end(), [](const auto& a, const auto& b) {
               return a.name == b.name && a.values.index() == b.values.index();
             })) {
    r.corrupt("its columns differ from those of the first block");
  }
  const std::size_t rows = r.count(r.u32("row count"), 8 * std::max<std::size_t>(columns, 1), "row count");
  if (columns > 0 && rows != samples_in(range))
    r.corrupt("it has {} rows, but its ticks {}..{} hold {} whole seconds", rows, range.first.count(), range.last.count(),
              samples_in(range));
  for (TraceMetricColumn& column : trace.metrics) {
    std::visit(
        [&](auto& values) {
          for (std::size_t i = 0; i < rows; ++i) {
            if constexpr (std::is_same_v<std::decay_t<decltype(values)>, std::vector<double>>) values.push_back(r.f64("metric"));
            else values.push_back(r.u64("metric"));
          }
        },
        column.values);
  }
}

void read_block(ByteReader& r, const TraceBlockRange& expected) {
  const std::uint64_t first = r.u64("start tick");
  const std::uint64_t last = r.u64("end tick");
  if (first != static_cast<std::uint64_t>(expected.first.count()) || last != static_cast<std::uint64_t>(expected.last.count()))
    r.corrupt("it covers ticks {}..{}, but by the header this block covers {}..{}", first, last, expected.first.count(),
              expected.last.count());
}

/// Reads one section of a block into the trace.
void read_block_section(const Tag& tag, ByteReader& r, Trace& trace, const TraceBlockRange& range) {
  if (tag == kBlockTag) read_block(r, range);
  else if (tag == kPoseTag) read_poses(r, trace, range);
  else if (tag == kSlotTag) read_slots(r, trace, range);
  else if (tag == kCriticalityTag) read_criticality(r, trace, range);
  else if (tag == kMapsTag) read_maps(r, trace, range);
  else if (tag == kGoalTag) read_goals(r, trace, range);
  else read_metrics(r, trace, range);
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
  TraceWriter writer([&out](std::string_view bytes) { out.append(bytes); }, compression);
  writer.begin(trace);
  for (std::size_t b = 0; b < trace_block_count(trace.header); ++b)
    writer.write_block(trace_block(trace, trace_block_range(trace.header, b)));
  return out;
}

namespace {

/// Walks a file's sections one by one, checking each header against the bytes left and skipping
/// sections of tags this version does not know.
class SectionReader {
 public:
  SectionReader(std::string_view bytes, std::string_view name) : bytes_(bytes), name_(name) {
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
    count_ = le32(bytes, 12);
  }

  /// The next known section, which must have tag `expected` (`where` says what it is for, e.g.
  /// "block 3 of 120"); reads it into `trace` with `read`.
  template <class Read>
  void expect(const Tag& expected, std::string_view where, Read&& read) {
    while (true) {
      if (index_ == count_)
        fail("trace '{}' is incomplete: it ends after {} sections, without section {} ({})", name_, count_,
             tag_text(expected), where);
      const Section section = next();
      if (!is_known(section.tag)) continue;  // a section of a later addition: readers skip it
      if (section.tag != tag_text(expected))
        fail("trace '{}': section {} is {}, but {} ({}) should come here", name_, index_, section.tag, tag_text(expected), where);
      if (section.flags != 0)
        fail("trace '{}': section {} has flags {:#x}, but version 2 defines none", name_, section.tag, section.flags);
      const std::string raw = gunzip(section.stored, section.raw_size, name_, section.tag);
      ByteReader reader(raw, name_, section.tag);
      read(reader);
      reader.expect_end();
      return;
    }
  }

  /// After the last block: nothing but sections of unknown tags may follow.
  void expect_end() {
    while (index_ < count_) {
      const Section section = next();
      if (is_known(section.tag))
        fail("trace '{}': section {} ({}) comes after the last block the header announces", name_, index_, section.tag);
    }
    if (offset_ != bytes_.size())
      fail("trace '{}' is corrupt: {} bytes after its last section (byte {})", name_, bytes_.size() - offset_, offset_);
  }

 private:
  struct Section {
    std::string tag;
    std::uint32_t flags = 0;
    std::uint64_t raw_size = 0;
    std::string_view stored;
  };

  static bool is_known(std::string_view tag) {
    const auto known = [&](const Tag& t) { return tag_text(t) == tag; };
    return known(kHeadTag) || known(kArenaTag) || std::any_of(kBlockSections.begin(), kBlockSections.end(), known);
  }

  Section next() {
    ++index_;
    if (bytes_.size() - offset_ < kSectionHeaderSize)
      fail("trace '{}' is truncated: section {} of {} should start at byte {}, but the file ends at byte {}", name_, index_,
           count_, offset_, bytes_.size());
    Section section;
    section.tag = printable_tag(bytes_.substr(offset_, 4));
    section.flags = le32(bytes_, offset_ + 4);
    const std::uint64_t stored_size = le64(bytes_, offset_ + 8);
    section.raw_size = le64(bytes_, offset_ + 16);
    offset_ += kSectionHeaderSize;
    if (stored_size > bytes_.size() - offset_)
      fail("trace '{}' is truncated: section {} ({}) has {} bytes at byte {}, but the file ends at byte {}", name_, index_,
           section.tag, stored_size, offset_, bytes_.size());
    section.stored = bytes_.substr(offset_, static_cast<std::size_t>(stored_size));
    offset_ += static_cast<std::size_t>(stored_size);
    return section;
  }

  std::string_view bytes_;
  std::string_view name_;
  std::uint32_t count_ = 0;
  std::uint32_t index_ = 0;  ///< sections read so far
  std::size_t offset_ = kPreambleSize;
};

}  // namespace

Trace decode_trace(std::string_view bytes, std::string_view name) {
  SectionReader sections(bytes, name);
  Trace trace;
  sections.expect(kHeadTag, "the header", [&](ByteReader& r) { read_head(r, trace); });
  sections.expect(kArenaTag, "the arena", [&](ByteReader& r) { read_arena(r, trace); });
  const std::size_t blocks = trace_block_count(trace.header);
  for (std::size_t b = 0; b < blocks; ++b) {
    const TraceBlockRange range = trace_block_range(trace.header, b);
    const std::string where = fmt::format("block {} of {}, ticks {}..{}", b + 1, blocks, range.first.count(), range.last.count());
    for (const Tag& tag : kBlockSections)
      sections.expect(tag, where, [&](ByteReader& r) { read_block_section(tag, r, trace, range); });
  }
  sections.expect_end();
  return trace;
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
