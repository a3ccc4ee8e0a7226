#include "mcswarm/radio/link_channel.hpp"

namespace mcswarm {

double LinkChannel::delivery_probability(Tick t, NodeId from, NodeId to, std::span<const Vec2> positions) {
  row_.resize(positions.size());
  delivery_probabilities(t, from, positions, row_);
  return row_[to.index()];
}

}  // namespace mcswarm
