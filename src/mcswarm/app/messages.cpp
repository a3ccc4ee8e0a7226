#include "mcswarm/app/messages.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "mcswarm/core/assert.hpp"

namespace mcswarm {
namespace {

constexpr std::uint8_t kPositionSize = 16;
constexpr std::uint8_t kCoverageSize = 6;
constexpr int kExpiryBytes = 5;

/// Appends little-endian bytes to a payload.
class Writer {
 public:
  explicit Writer(MessageKind kind) { put(static_cast<std::uint8_t>(kind)); }
  void put(std::uint8_t byte) {
    MCSWARM_ASSERT(payload_.size < Payload::kCapacity, "message larger than a payload");
    payload_.bytes[payload_.size++] = byte;
  }
  void put_u16(std::uint16_t value) {
    for (int i = 0; i < 2; ++i) put(static_cast<std::uint8_t>(value >> (8 * i)));
  }
  void put_expiry(Tick expiry) {
    MCSWARM_ASSERT(expiry.count() >= 0, "encoding a negative expiry");
    const auto bits = static_cast<std::uint64_t>(std::min(expiry.count(), kNeverExpiresOnTheWire));
    for (int i = 0; i < kExpiryBytes; ++i) put(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  void put_cell(CellIndex cell) {
    MCSWARM_ASSERT(cell.cx >= 0 && cell.cx <= 0xFFFF && cell.cy >= 0 && cell.cy <= 0xFFFF,
                   "encoding a cell index beyond 16 bits");
    put_u16(static_cast<std::uint16_t>(cell.cx));
    put_u16(static_cast<std::uint16_t>(cell.cy));
  }
  [[nodiscard]] Payload payload() const { return payload_; }

 private:
  Payload payload_;
};

/// Reads little-endian bytes from a payload whose size has been checked.
class Reader {
 public:
  explicit Reader(const Payload& payload) : payload_(payload) {}
  std::uint8_t get() { return payload_.bytes[at_++]; }
  std::uint16_t get_u16() {
    std::uint16_t value = 0;
    for (int i = 0; i < 2; ++i) value = static_cast<std::uint16_t>(value | (get() << (8 * i)));
    return value;
  }
  Tick get_expiry() {
    std::uint64_t bits = 0;
    for (int i = 0; i < kExpiryBytes; ++i) bits |= static_cast<std::uint64_t>(get()) << (8 * i);
    const auto expiry = static_cast<std::int64_t>(bits);
    return Tick(expiry == kNeverExpiresOnTheWire ? std::numeric_limits<std::int64_t>::max() : expiry);
  }
  CellIndex get_cell() {
    const int cx = get_u16();
    const int cy = get_u16();
    return {cx, cy};
  }

 private:
  const Payload& payload_;
  std::size_t at_ = 1;  // past the kind byte
};

}  // namespace

std::string_view to_string(DecodeError error) {
  switch (error) {
    case DecodeError::kEmpty: return "empty payload";
    case DecodeError::kUnknownKind: return "unknown message kind";
    case DecodeError::kWrongSize: return "payload size does not match the message kind";
    case DecodeError::kCellOffGrid: return "cell outside the map's grid";
    case DecodeError::kInvalidStatus: return "coverage status is neither Free nor Occupied";
  }
  return "unknown decode error";
}

Payload encode(const PositionMessage& message) {
  Writer writer(MessageKind::kPosition);
  writer.put_u16(message.sender.value());
  writer.put_expiry(message.expiry);
  writer.put_cell(message.current);
  writer.put_cell(message.target);
  return writer.payload();
}

Payload encode(const CoverageMessage& message) {
  MCSWARM_ASSERT(is_known(message.status), "a coverage message carries Free or Occupied");
  Writer writer(MessageKind::kCoverage);
  writer.put_cell(message.cell);
  writer.put(static_cast<std::uint8_t>(message.status));
  return writer.payload();
}

DecodedMessage decode(const Payload& payload, MapGrid grid) {
  if (payload.empty()) return DecodeError::kEmpty;
  Reader reader(payload);
  switch (static_cast<MessageKind>(payload.bytes[0])) {
    case MessageKind::kPosition: {
      if (payload.size != kPositionSize) return DecodeError::kWrongSize;
      PositionMessage message;
      message.sender = NodeId(reader.get_u16());
      message.expiry = reader.get_expiry();
      message.current = reader.get_cell();
      message.target = reader.get_cell();
      if (!grid.contains(message.current) || !grid.contains(message.target)) return DecodeError::kCellOffGrid;
      return message;
    }
    case MessageKind::kCoverage: {
      if (payload.size != kCoverageSize) return DecodeError::kWrongSize;
      CoverageMessage message;
      message.cell = reader.get_cell();
      const std::uint8_t status = reader.get();
      if (!grid.contains(message.cell)) return DecodeError::kCellOffGrid;
      if (status != static_cast<std::uint8_t>(CellStatus::kFree) &&
          status != static_cast<std::uint8_t>(CellStatus::kOccupied))
        return DecodeError::kInvalidStatus;
      message.status = static_cast<CellStatus>(status);
      return message;
    }
  }
  return DecodeError::kUnknownKind;
}

}  // namespace mcswarm
