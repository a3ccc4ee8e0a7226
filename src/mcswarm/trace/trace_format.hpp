// The trace file format: writing a trace to bytes and reading it back, with clear errors.
//
// docs/trace-format.md documents every byte, so that anyone can write a reader (tools/read_trace.py
// is a small one in Python, viewer/js/trace_decoder.js the viewer's). In short: a 16-byte preamble
// (magic, format version, section count), then sections, each a 24-byte header (tag, flags, stored
// and raw length) followed by one gzip member (RFC 1952, zlib) of the section's bytes: the header
// and the arena, then the run in blocks of ticks (by default 1000, i.e. 10 s), each with its own
// poses, radio frames, criticality, map and target changes and metric samples. gzip because every
// browser decodes it natively (DecompressionStream), as do Python's and node's standard libraries,
// and it checks itself (CRC-32 and length), so corruption is caught, not read as data. Blocks
// because the recorder writes them while the run goes on: a trace never has to be held whole in
// memory, which on the machines this is tested on costs more than compressing it.
//
// TraceWriter is the one writer: the recorder feeds it block by block, `encode_trace` cuts a whole
// Trace into the same blocks, so both give the same bytes for the same run.
//
// Reading never trusts the file: every length is checked against what is left, inflating stops at
// the declared size, every count and value is range-checked. Anything wrong is an Error naming the
// file, the section and what is wrong (never a crash, never a hang); a format version other than
// kTraceFormatVersion is refused with a message saying which versions this program reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "mcswarm/trace/trace.hpp"

namespace mcswarm {

/// The version this program writes and the only one it reads.
inline constexpr std::uint32_t kTraceFormatVersion = 2;

/// The first 8 bytes of every trace: 0x89 "MCSTRC" 0x0A (the high byte and the line feed catch
/// transfers that strip the eighth bit or translate line ends).
inline constexpr std::string_view kTraceMagic{"\x89MCSTRC\n", 8};

/// How hard the writer compresses. Both give the same format, and readers cannot tell them apart.
enum class TraceCompression : std::uint8_t {
  kFastest,   ///< what recording uses: zlib level 1, the nearly random parts stored (docs/trace-format.md)
  kSmallest,  ///< zlib level 9 throughout: about a third smaller, for embedding (mcswarm view)
};

/// The ticks of one block: first < tick <= last, and tick 0 too in the first block.
struct TraceBlockRange {
  Tick first;
  Tick last;
  friend bool operator==(const TraceBlockRange&, const TraceBlockRange&) = default;
};
/// How many blocks a trace with this header has: max(1, ceil(end tick / block length)).
std::size_t trace_block_count(const TraceHeader& header);
/// The ticks of block `block` (< trace_block_count) of a trace with this header.
TraceBlockRange trace_block_range(const TraceHeader& header, std::size_t block);
/// Whether block `range` holds tick `tick` (the first block also holds tick 0).
[[nodiscard]] constexpr bool holds(const TraceBlockRange& range, Tick tick) {
  return (tick > range.first || (tick == Tick(0) && range.first == Tick(0))) && tick <= range.last;
}

/// The part of a whole trace that lies in block `range`: what the recorder holds while it records
/// that block (initial_criticality: the levels at the block's start).
Trace trace_block(const Trace& whole, const TraceBlockRange& range);

/// Writes a trace file as the trace is recorded. Call `begin` once with the header and the arena,
/// then `write_block` with every block in order; each call hands finished bytes to the sink (one
/// call per block, so a file sink writes in large pieces). Memory stays at about one block.
class TraceWriter {
 public:
  using Sink = std::function<void(std::string_view bytes)>;
  explicit TraceWriter(Sink sink, TraceCompression compression = TraceCompression::kFastest);
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;
  TraceWriter(TraceWriter&&) noexcept;
  TraceWriter& operator=(TraceWriter&&) noexcept;
  ~TraceWriter();

  /// The preamble, HEAD and ARNA of `trace` (its header, which fixes the blocks, and its arena).
  void begin(const Trace& trace);
  /// The next block: `block` has the header and arena given to `begin`, and holds exactly the data
  /// of the next block's ticks (its initial_criticality: the levels at the block's start).
  void write_block(const Trace& block);
  /// Whether every block has been written.
  [[nodiscard]] bool complete() const;
  /// The ticks of the block `write_block` takes next (after `begin`, until complete).
  [[nodiscard]] TraceBlockRange next_block() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// The trace as file bytes. Deterministic: the same trace and compression give the same bytes.
std::string encode_trace(const Trace& trace, TraceCompression compression = TraceCompression::kFastest);
/// Parses file bytes; `name` (a path) appears in error messages.
Trace decode_trace(std::string_view bytes, std::string_view name);

/// Reads and parses the trace at `path` (a usage Error if it is missing, unreadable or not valid).
Trace read_trace_file(const std::filesystem::path& path);

}  // namespace mcswarm
