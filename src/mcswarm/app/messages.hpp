// The explorer's two radio messages and their byte encoding.
//
// Robots share two things (reference behaviour, section 4.7):
//  * a position message: who I am, where I am and which cell I am heading for (receivers use the
//    target for separation and cohesion), with an expiry tick after which it is ignored;
//  * a coverage message: one cell and what I found it to be (Free or Occupied).
// They travel as the radio's opaque 16-byte Payload. The first byte says which message it is; the
// rest is little-endian and fixed-size:
//
//   position  [0]=1 [1..2]=sender [3..10]=expiry tick (int64) [11,12]=current cx,cy [13,14]=target cx,cy
//   coverage  [0]=2 [1,2]=cx,cy [3]=status (2 = Free, 3 = Occupied)
//
// Decoding checks the kind, the exact size, that cells lie on the grid and that a coverage status
// is Free or Occupied; anything else is a DecodeError (the reference treats a payload of an unknown
// type as an error).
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
  kCellOffGrid,    ///< a cell index outside 0..60
  kInvalidStatus,  ///< a coverage status other than Free or Occupied
};

std::string_view to_string(DecodeError error);

using DecodedMessage = std::variant<PositionMessage, CoverageMessage, DecodeError>;

/// Both require valid cells (and, for coverage, a Free or Occupied status).
Payload encode(const PositionMessage& message);
Payload encode(const CoverageMessage& message);

DecodedMessage decode(const Payload& payload);

}  // namespace mcswarm
