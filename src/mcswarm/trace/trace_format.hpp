// The trace file format: writing a Trace to bytes and reading it back, with clear errors.
//
// docs/trace-format.md documents every byte, so that anyone can write a reader (tools/read_trace.py
// is a small one in Python, viewer/js/trace_decoder.js the viewer's). In short: a 16-byte preamble
// (magic, format version, section count), then sections, each a 24-byte header (tag, flags, stored
// and raw length) followed by one gzip member (RFC 1952, zlib) of the section's bytes. gzip because
// every browser decodes it natively (DecompressionStream), as do Python's and node's standard
// libraries, and it checks itself (CRC-32 and length), so corruption is caught, not read as data.
//
// Reading never trusts the file: every length is checked against what is left, inflating stops at
// the declared size, every count and value is range-checked. Anything wrong is an Error naming the
// file, the section and what is wrong (never a crash, never a hang); a format version other than
// kTraceFormatVersion is refused with a message saying which versions this program reads.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "mcswarm/trace/trace.hpp"

namespace mcswarm {

/// The version this program writes and the only one it reads.
inline constexpr std::uint32_t kTraceFormatVersion = 1;

/// The first 8 bytes of every trace: 0x89 "MCSTRC" 0x0A (the high byte and the line feed catch
/// transfers that strip the eighth bit or translate line ends).
inline constexpr std::string_view kTraceMagic{"\x89MCSTRC\n", 8};

/// How hard the writer compresses. Both give the same format, and readers cannot tell them apart.
enum class TraceCompression : std::uint8_t {
  kFastest,   ///< what recording uses: zlib level 1, the nearly random parts stored (docs/trace-format.md)
  kSmallest,  ///< zlib level 9 throughout: about a third smaller, for embedding (mcswarm view)
};

/// The trace as file bytes. Deterministic: the same trace and compression give the same bytes.
std::string encode_trace(const Trace& trace, TraceCompression compression = TraceCompression::kFastest);
/// Parses file bytes; `name` (a path) appears in error messages.
Trace decode_trace(std::string_view bytes, std::string_view name);

/// Writes the trace to `path` (a runtime Error if the file cannot be written).
void write_trace_file(const std::filesystem::path& path, const Trace& trace);
/// Reads and parses the trace at `path` (a usage Error if it is missing, unreadable or not valid).
Trace read_trace_file(const std::filesystem::path& path);

}  // namespace mcswarm
