#include "mcswarm/radio/flooding_mac.hpp"

#include <set>

#include <fmt/format.h>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/buffer_lookup.hpp"
#include "mcswarm/radio/settings_checks.hpp"

namespace mcswarm {

void FloodingSettings::validate(std::size_t node_count, std::string_view key_path) const {
  if (node_count < 2 || node_count > kMaxRadioNodes) {
    fail("{}: the flooding MAC needs 2..{} nodes, not {}", key_path, kMaxRadioNodes, node_count);
  }
  if (!slot_table.empty()) slot_table.validate(node_count, fmt::format("{}.slot_table", key_path));
  if (buffers.empty()) fail("{}.buffers must list at least one buffer name", key_path);
  if (buffers.size() > 255) fail("{}.buffers: at most 255 buffers, not {}", key_path, buffers.size());
  std::set<std::string_view> seen;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    if (buffers[i].empty()) fail("{}.buffers[{}] must not be empty", key_path, i);
    if (!seen.insert(buffers[i]).second) fail("{}.buffers[{}] \"{}\" is used twice", key_path, i, buffers[i]);
  }
  if (repeats > 1000) fail("{}.repeats must be 0..1000, not {}", key_path, repeats);
  if (transmissions < 1 || transmissions > 100) fail("{}.transmissions must be 1..100, not {}", key_path, transmissions);
  if (relay_steps < 1 || relay_steps > 200) fail("{}.relay_steps must be 1..200, not {}", key_path, relay_steps);
  checks::probability(alignment, key_path, "alignment");
}

FloodShape FloodingSettings::shape() const {
  return FloodShape{.transmissions = static_cast<std::uint8_t>(transmissions),
                    .relay_steps = static_cast<std::uint8_t>(relay_steps),
                    .alignment = alignment};
}

namespace {

SlotTable validated_table(const FloodingSettings& settings, NodeId self, std::size_t node_count) {
  settings.validate(node_count);
  MCSWARM_ASSERT(self.index() < node_count, "node id out of range");
  return settings.slot_table.empty() ? SlotTable::one_slot_per_node(node_count) : settings.slot_table;
}

}  // namespace

FloodingMac::FloodingMac(NodeId self, std::size_t node_count, const FloodingSettings& settings)
    : self_(self),
      clock_(validated_table(settings, self, node_count).length),
      own_slots_((settings.slot_table.empty() ? SlotTable::one_slot_per_node(node_count) : settings.slot_table).slots_of(self)),
      repeats_(settings.repeats),
      shape_(settings.shape()) {
  buffers_.reserve(settings.buffers.size());
  for (const std::string& name : settings.buffers) buffers_.emplace_back().name = name;
}

const FloodingMac::Buffer& FloodingMac::get(BufferId buffer) const {
  MCSWARM_ASSERT(buffer.index() < buffers_.size(), "buffer id out of range");
  return buffers_[buffer.index()];
}

FloodingMac::Buffer& FloodingMac::get(BufferId buffer) {
  MCSWARM_ASSERT(buffer.index() < buffers_.size(), "buffer id out of range");
  return buffers_[buffer.index()];
}

BufferId FloodingMac::buffer_id(std::string_view name) const {
  return find_buffer(buffers_, name, [](const Buffer& b) -> const std::string& { return b.name; });
}

std::size_t FloodingMac::queued_messages() const { return queued_in(buffers_); }

bool FloodingMac::queue(BufferId id, const Payload& payload, Tick now) {
  MCSWARM_ASSERT(!payload.empty(), "an empty payload cannot be queued");
  Buffer& buffer = get(id);
  for (std::uint32_t copy = 0; copy <= repeats_; ++copy) buffer.queue.push_back({payload, now, copy > 0});
  ++buffer.counters.queued;
  return true;
}

std::optional<Frame> FloodingMac::act(Tick t) {
  if (!own_slots_.test(clock_.slot(t))) return std::nullopt;
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    Buffer& buffer = buffers_[i];
    if (buffer.queue.empty() || buffer.queue.front().queue_tick > t) continue;
    const Copy head = buffer.queue.front();
    buffer.queue.pop_front();
    ++counters_.payload_frames_sent;
    if (head.repeat) ++counters_.retransmissions;
    return Frame{.sender = self_, .addressing = Addressing::kFlood, .payload = head.payload,
                 .buffer = BufferId(static_cast<BufferId::rep_type>(i)), .queue_tick = head.queue_tick,
                 .flood = shape_};
  }
  return std::nullopt;  // an idle round: no flood
}

std::optional<ReceivedMessage> FloodingMac::receive(Tick /*t*/, const Reception& reception) {
  if (!reception.frame) return std::nullopt;
  const Frame& frame = *reception.frame;
  MCSWARM_ASSERT(frame.sender != self_, "the medium never hands a node its own frame");
  if (frame.addressing != Addressing::kFlood || frame.is_noop()) return std::nullopt;
  return ReceivedMessage{.sender = frame.sender, .buffer = frame.buffer, .queue_tick = frame.queue_tick,
                         .payload = frame.payload};
}

}  // namespace mcswarm
