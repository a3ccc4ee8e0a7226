#include "mcswarm/analysis/node_model.hpp"

#include <numeric>

#include "mcswarm/analysis/node_statistics.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {

ArrivalStream ArrivalStream::periodic(std::int64_t period, std::size_t node, std::size_t nodes) {
  if (period < 1) fail("a buffer's period must be >= 1 tick, not {}", period);
  const auto offset = static_cast<std::int64_t>(node) * period / static_cast<std::int64_t>(nodes);
  return {.saturated = false, .first_tick = 1 + offset, .period = period};
}

std::int64_t NodeModel::wait_after(std::int64_t queued) const {
  const auto length = static_cast<std::int64_t>(table_length);
  const std::int64_t since_slot = ((queued - static_cast<std::int64_t>(own_slot) - 1) % length + length) % length;
  return length - since_slot;
}

std::vector<std::int64_t> NodeModel::waits(std::size_t buffer) const {
  const ArrivalStream& stream = arrivals[buffer];
  if (stream.saturated) fail("a saturated buffer has no waits");
  const auto length = static_cast<std::int64_t>(table_length);
  std::vector<std::int64_t> result;
  for (std::int64_t i = 0; i < length / std::gcd(length, stream.period); ++i) result.push_back(wait_after(stream.queue_tick(i)));
  return result;
}

std::vector<double> NodeModel::ack_probabilities() const {
  std::vector<double> q(to_peer.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = to_peer[i] * from_peer[i];
  return q;
}

void NodeModel::validate() const {
  if (table_length < 2 || table_length > kMaxSlots) fail("the slot table needs 2..{} slots, not {}", kMaxSlots, table_length);
  if (own_slot >= table_length) fail("own slot {} is outside a table of {} slots", own_slot, table_length);
  if (buffers.empty() || buffers.size() > kMaxAnalysedBuffers) {
    fail("the analysis handles 1..{} buffers per node, not {}", kMaxAnalysedBuffers, buffers.size());
  }
  if (arrivals.size() != buffers.size()) fail("{} arrival streams for {} buffers", arrivals.size(), buffers.size());
  if (to_peer.empty() || to_peer.size() != from_peer.size()) fail("one PDR per peer in each direction is needed");
  for (std::size_t i = 0; i < to_peer.size(); ++i) {
    if (!(to_peer[i] >= 0.0 && to_peer[i] <= 1.0) || !(from_peer[i] >= 0.0 && from_peer[i] <= 1.0)) {
      fail("peer {}: delivery probabilities must be in [0, 1]", i);
    }
  }
  for (std::size_t b = 0; b < buffers.size(); ++b) {
    if (buffers[b].target_acks < 1 || buffers[b].target_acks > to_peer.size()) {
      fail("buffer '{}' needs {} acks but the node has {} peers", buffers[b].name, buffers[b].target_acks, to_peer.size());
    }
    if (!arrivals[b].saturated && arrivals[b].period < 1) fail("buffer '{}': the period must be >= 1 tick", buffers[b].name);
  }
}

double BufferStatistics::confirmed_within(std::int64_t deadline) const {
  double p = 0.0;
  for (std::int64_t l = 0; l <= deadline && l < static_cast<std::int64_t>(latency.size()); ++l) {
    p += latency[static_cast<std::size_t>(l)];
  }
  return p;
}

double BufferStatistics::miss_probability(std::int64_t deadline) const {
  if (saturated) return 1.0;
  // A sum of the outcomes that miss rather than 1 - confirmed_within: no cancellation when the
  // miss probability is small. (The outcomes of the offered messages add up to 1.)
  double miss = expired + flushed + refused;
  for (std::size_t l = deadline < 0 ? 0 : static_cast<std::size_t>(deadline) + 1; l < latency.size(); ++l) miss += latency[l];
  return miss;
}

}  // namespace mcswarm::analysis
