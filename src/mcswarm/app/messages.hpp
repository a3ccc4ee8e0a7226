// The explorer's two radio messages and their byte encoding.
//
// Robots share two things (reference behaviour, section 4.7):
//  * a position message: who I am, where I am and which cell I am heading for (receivers use the
//    target for separation and cohesion), with an expiry tick after which it is ignored;
//  * a coverage message: one cell and what I found it to be (Free or Occupied).
// They travel as the radio's opaque 16-byte Payload. The first byte says which message it is; the
// rest is little-endian and fixed-size, with 16-bit cell indices (maps of large arenas have hundreds
// of cells per side):
//
//   position  [0]=1 [1..2]=sender [3..7]=expiry tick (40 bits) [8..11]=current cx,cy [12..15]=target cx,cy
//   coverage  [0]=2 [1..4]=cx,cy [5]=status (2 = Free, 3 = Occupied)
//
// 40 bits of expiry reach 2^40 - 2 ticks (348 years); a later expiry is sent as 2^40 - 1, which
// means "never" and decodes as the largest Tick. No run gets that far (experiment.duration_s is at
// most 10^7 s, 2^30 ticks), so a receiver's "expiry >= now" comes out the same as with the exact
// expiry. Nothing in the radio depends on payload sizes (frames take one slot whatever they carry).
//
// Decoding checks the kind, the exact size, that cells lie on the receiver's grid and that a
// coverage status is Free or Occupied; anything else is a DecodeError (the reference treats a
// payload of an unknown type as an error).
#pragma once

#include <cstdint>
#include <string_view>
#include <variant>

#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/payload.hpp"

namespace mcswarm {

struct PositionMessage {
  NodeId sender;
  Tick expiry;       ///< receivers ignore the message after this tick
  CellIndex current; ///< the sender's cell when it queued the message
  CellIndex target;  ///< the cell it is heading for
  friend bool operator==(const PositionMessage&, const PositionMessage&) = default;
};

struct CoverageMessage {
  CellIndex cell;
  CellStatus status = CellStatus::kFree;  ///< Free or Occupied
  friend bool operator==(const CoverageMessage&, const CoverageMessage&) = default;
};

enum class MessageKind : std::uint8_t { kPosition = 1, kCoverage = 2 };

enum class DecodeError : std::uint8_t {
  kEmpty,          ///< a payload of size 0
  kUnknownKind,    ///< the first byte is not a MessageKind
  kWrongSize,      ///< the size does not match the kind
  kCellOffGrid,    ///< a cell outside the receiver's grid
  kInvalidStatus,  ///< a coverage status other than Free or Occupied
};

std::string_view to_string(DecodeError error);

using DecodedMessage = std::variant<PositionMessage, CoverageMessage, DecodeError>;

/// The expiry sent for every expiry at or beyond it: "never" (see the header comment).
inline constexpr std::int64_t kNeverExpiresOnTheWire = (std::int64_t{1} << 40) - 1;

/// Both require cells with indices 0..65535 and a non-negative expiry (and, for coverage, a Free or
/// Occupied status).
Payload encode(const PositionMessage& message);
Payload encode(const CoverageMessage& message);

/// The message in `payload`, with its cells checked against `grid` (the receiver's map).
DecodedMessage decode(const Payload& payload, MapGrid grid);

}  // namespace mcswarm
