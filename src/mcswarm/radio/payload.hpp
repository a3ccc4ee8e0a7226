// The application data carried by one radio frame.
//
// The radio treats a payload as opaque bytes, as a real radio does; the application encodes and
// decodes its own messages (app/messages.hpp). A fixed capacity keeps frames plain values: queueing
// and delivering them never allocates, which keeps the per-tick path allocation-free.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace mcswarm {

struct Payload {
  static constexpr std::size_t kCapacity = 16;  ///< bytes

  std::array<std::uint8_t, kCapacity> bytes{};
  std::uint8_t size = 0;  ///< bytes in use; 0 means "no payload" (a no-op frame)

  [[nodiscard]] bool empty() const { return size == 0; }
  [[nodiscard]] std::span<const std::uint8_t> data() const { return {bytes.data(), size}; }
  friend bool operator==(const Payload&, const Payload&) = default;
};

}  // namespace mcswarm
