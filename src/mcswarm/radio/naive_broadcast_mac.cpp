#include "mcswarm/radio/naive_broadcast_mac.hpp"

#include <set>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/buffer_lookup.hpp"

namespace mcswarm {

void NaiveBroadcastSettings::validate(std::size_t /*node_count*/, std::string_view key_path) const {
  if (buffers.empty()) fail("{}.buffers must list at least one buffer name", key_path);
  if (buffers.size() > 255) fail("{}.buffers: at most 255 buffers, not {}", key_path, buffers.size());
  std::set<std::string_view> seen;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    if (buffers[i].empty()) fail("{}.buffers[{}] must not be empty", key_path, i);
    if (!seen.insert(buffers[i]).second) fail("{}.buffers[{}] \"{}\" is used twice", key_path, i, buffers[i]);
  }
  if (repeats > 1000) fail("{}.repeats must be <= 1000, not {}", key_path, repeats);
}

NaiveBroadcastMac::NaiveBroadcastMac(NodeId self, std::size_t node_count, const NaiveBroadcastSettings& settings)
    : self_(self),
      repeats_(settings.repeats),
      names_(settings.buffers),
      buffer_counters_(settings.buffers.size()),
      fifo_(64) {
  settings.validate(node_count);
  MCSWARM_ASSERT(self.index() < node_count, "node id out of range");
}

BufferId NaiveBroadcastMac::buffer_id(std::string_view name) const {
  return find_buffer(names_, name, [](const std::string& n) -> const std::string& { return n; });
}

std::string_view NaiveBroadcastMac::buffer_name(BufferId buffer) const {
  MCSWARM_ASSERT(buffer.index() < names_.size(), "buffer id out of range");
  return names_[buffer.index()];
}

const BufferCounters& NaiveBroadcastMac::buffer_counters(BufferId buffer) const {
  MCSWARM_ASSERT(buffer.index() < buffer_counters_.size(), "buffer id out of range");
  return buffer_counters_[buffer.index()];
}

bool NaiveBroadcastMac::queue(BufferId buffer, const Payload& payload, Tick now) {
  MCSWARM_ASSERT(!payload.empty(), "an empty payload cannot be queued");
  MCSWARM_ASSERT(buffer.index() < names_.size(), "buffer id out of range");
  for (std::uint32_t copy = 0; copy <= repeats_; ++copy) fifo_.push_back({payload, buffer, now, copy > 0});
  ++buffer_counters_[buffer.index()].queued;
  return true;
}

std::optional<Frame> NaiveBroadcastMac::act(Tick /*t*/) {
  if (fifo_.empty()) return std::nullopt;
  const Copy& head = fifo_.front();
  return Frame{.sender = self_,
               .payload = head.payload,
               .buffer = head.buffer,
               .queue_tick = head.queue_tick,
               .acks = {},
               .clear_channel_assessment = true};
}

std::optional<ReceivedMessage> NaiveBroadcastMac::receive(Tick /*t*/, const Reception& reception) {
  if (reception.transmitted) {
    MCSWARM_ASSERT(!fifo_.empty(), "the medium sent a frame this node did not offer");
    ++counters_.payload_frames_sent;
    if (fifo_.front().repeat) ++counters_.retransmissions;
    fifo_.pop_front();
  }
  if (!reception.frame || reception.frame->is_noop()) return std::nullopt;
  const Frame& frame = *reception.frame;
  MCSWARM_ASSERT(frame.sender != self_, "the medium never hands a node its own frame");
  return ReceivedMessage{.sender = frame.sender, .buffer = frame.buffer, .queue_tick = frame.queue_tick,
                         .payload = frame.payload};
}

}  // namespace mcswarm
