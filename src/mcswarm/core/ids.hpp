// Strong identity types.
//
// A swarm member is one `NodeId` everywhere: its body in the world, its radio on the medium and its
// controller share the same index 0..N-1 (the reference names them "node0".."node9"). Wrapping the
// index in a type keeps it from being mixed up with counts, slots or cell indices.
#pragma once

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>

namespace mcswarm {

/// A small integer identity tagged with the kind of thing it identifies.
template <class Tag, class Rep>
class StrongId {
 public:
  using rep_type = Rep;
  constexpr StrongId() = default;
  constexpr explicit StrongId(Rep value) : value_(value) {}
  [[nodiscard]] constexpr Rep value() const { return value_; }
  /// The id as an index into per-node arrays.
  [[nodiscard]] constexpr std::size_t index() const { return static_cast<std::size_t>(value_); }
  friend constexpr auto operator<=>(StrongId, StrongId) = default;

 private:
  Rep value_{};
};

/// One swarm member (robot or static radio node), 0..N-1, in creation order.
using NodeId = StrongId<struct NodeIdTag, std::uint16_t>;

}  // namespace mcswarm

template <class Tag, class Rep>
struct std::hash<mcswarm::StrongId<Tag, Rep>> {
  std::size_t operator()(mcswarm::StrongId<Tag, Rep> id) const noexcept { return std::hash<Rep>{}(id.value()); }
};
