#include "mcswarm/radio/mixed_criticality_mac.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/buffer_lookup.hpp"

namespace mcswarm {

std::string_view to_string(ExpiryPolicy policy) {
  return policy == ExpiryPolicy::kAlways ? "always" : "hi-only";
}

ExpiryPolicy parse_expiry_policy(std::string_view text, std::string_view key_path) {
  if (text == "hi-only") return ExpiryPolicy::kHiOnly;
  if (text == "always") return ExpiryPolicy::kAlways;
  fail("{} must be \"hi-only\" or \"always\", not \"{}\"", key_path, text);
}

std::vector<BufferSettings> paper_buffers() {
  return {
      {.name = "position", .criticality = Criticality::kHi, .ttl = Ticks(80), .target_acks = 9},
      {.name = "coverage", .criticality = Criticality::kHi, .ttl = std::nullopt, .target_acks = 9},
  };
}

void MixedCriticalitySettings::validate(std::size_t node_count, std::string_view key_path) const {
  if (node_count < 2 || node_count > kMaxRadioNodes) {
    fail("{}: the mixed-criticality MAC needs 2..{} nodes, not {}", key_path, kMaxRadioNodes, node_count);
  }
  // An empty table is one slot per node, which fits any node count allowed above.
  if (!slot_table.empty()) slot_table.validate(node_count, fmt::format("{}.slot_table", key_path));
  if (buffers.empty()) fail("{}.buffers must list at least one buffer", key_path);
  if (buffers.size() > 255) fail("{}.buffers: at most 255 buffers, not {}", key_path, buffers.size());
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const BufferSettings& b = buffers[i];
    if (b.name.empty()) fail("{}.buffers[{}].name must not be empty", key_path, i);
    if (!names.insert(b.name).second) fail("{}.buffers[{}].name \"{}\" is used twice", key_path, i, b.name);
    if (b.ttl && b.ttl->count() < 0) fail("{}.buffers[{}].ttl_ticks must be >= 0, not {}", key_path, i, b.ttl->count());
    if (b.target_acks < 1) fail("{}.buffers[{}].target_acks must be >= 1", key_path, i);
    if (b.target_acks > node_count - 1) {
      fail("{}.buffers[{}].target_acks must be <= {} (the number of other nodes), not {}", key_path, i,
           node_count - 1, b.target_acks);
    }
  }
  if (!(std::isfinite(threshold_a) && threshold_a >= 0.0)) {
    fail("{}.switch_threshold_a must be finite and >= 0, not {}", key_path, threshold_a);
  }
  if (!(std::isfinite(threshold_b) && threshold_b >= 0.0)) {
    fail("{}.switch_threshold_b must be finite and >= 0, not {}", key_path, threshold_b);
  }
}

namespace {

SlotTable validated_slot_table(const MixedCriticalitySettings& settings, NodeId self, std::size_t node_count) {
  settings.validate(node_count);
  MCSWARM_ASSERT(self.index() < node_count, "node id out of range");
  return settings.slot_table.empty() ? SlotTable::one_slot_per_node(node_count) : settings.slot_table;
}

}  // namespace

MixedCriticalityMac::MixedCriticalityMac(NodeId self, std::size_t node_count, const MixedCriticalitySettings& settings)
    : MixedCriticalityMac(self, node_count, settings, validated_slot_table(settings, self, node_count)) {}

MixedCriticalityMac::MixedCriticalityMac(NodeId self, std::size_t node_count, const MixedCriticalitySettings& settings,
                                         const SlotTable& table)
    : self_(self),
      clock_(table.length),
      own_slots_(table.slots_of(self)),
      threshold_a_(settings.threshold_a),
      threshold_b_(settings.threshold_b),
      expiry_(settings.expiry),
      pending_acks_(table.length) {
  buffers_.reserve(settings.buffers.size());
  for (const BufferSettings& b : settings.buffers) {
    Buffer& buffer = buffers_.emplace_back();
    buffer.settings = b;
    buffer.acked_by = BitField(node_count);
  }
}

const MixedCriticalityMac::Buffer& MixedCriticalityMac::get(BufferId buffer) const {
  MCSWARM_ASSERT(buffer.index() < buffers_.size(), "buffer id out of range");
  return buffers_[buffer.index()];
}

MixedCriticalityMac::Buffer& MixedCriticalityMac::get(BufferId buffer) {
  MCSWARM_ASSERT(buffer.index() < buffers_.size(), "buffer id out of range");
  return buffers_[buffer.index()];
}

BufferId MixedCriticalityMac::buffer_id(std::string_view name) const {
  return find_buffer(buffers_, name, [](const Buffer& b) -> const std::string& { return b.settings.name; });
}

std::size_t MixedCriticalityMac::queued_messages() const { return queued_in(buffers_); }

bool MixedCriticalityMac::queue(BufferId id, const Payload& payload, Tick now) {
  MCSWARM_ASSERT(!payload.empty(), "an empty payload cannot be queued (empty means no-op)");
  Buffer& buffer = get(id);
  if (mode_ == Criticality::kHi && buffer.settings.criticality == Criticality::kLo) {
    ++buffer.counters.refused;
    ++counters_.messages_refused;
    return false;
  }
  buffer.queue.push_back({payload, now});
  ++buffer.counters.queued;
  return true;
}

std::optional<Frame> MixedCriticalityMac::act(Tick t) {
  last_settlement_.reset();
  const std::size_t slot = clock_.slot(t);
  // Every node forgets slot s at the start of every slot-s tick, own slot or not, so a bit always
  // refers to the most recent tick of its slot.
  pending_acks_.reset(slot);
  if (!own_slots_.test(slot)) {
    count_tick_in_hi(t);
    return std::nullopt;  // not via a local std::optional<Frame>: g++ zeroes all 200 bytes of one
  }
  settle_last_transmission(t);
  std::optional<Frame> frame(select_frame(t));
  count_tick_in_hi(t);
  return frame;
}

void MixedCriticalityMac::count_tick_in_hi(Tick t) {
  if (mode_ == Criticality::kHi) {
    last_hi_tick_ = t;
    ++counters_.ticks_in_hi;
  }
}

void MixedCriticalityMac::settle_last_transmission(Tick t) {
  if (!tx_buffer_) return;  // the last own slot sent a no-op
  const BufferId id = *tx_buffer_;
  tx_buffer_.reset();
  Buffer& buffer = get(id);
  MCSWARM_ASSERT(!buffer.queue.empty(), "the head sent in the last own slot must still be queued");
  if (buffer.acked_by.count() >= buffer.settings.target_acks) {
    // Success leaves busy and failed alone: only an idle slot ends a busy period.
    remove_head(buffer, id, Settlement::Outcome::kConfirmed, t);
    return;
  }
  ++failed_;
  if (mode_ == Criticality::kLo &&
      static_cast<double>(failed_) > threshold_a_ + threshold_b_ * static_cast<double>(busy_)) {
    switch_to_hi();
  }
  // Expiry looks only at the buffer just sent (it may have been a LO buffer emptied just now).
  const bool expiry_applies = mode_ == Criticality::kHi || expiry_ == ExpiryPolicy::kAlways;
  if (expiry_applies && buffer.settings.ttl && !buffer.queue.empty() &&
      t - buffer.queue.front().queue_tick >= *buffer.settings.ttl) {
    remove_head(buffer, id, Settlement::Outcome::kExpired, t);
  }
}

void MixedCriticalityMac::remove_head(Buffer& buffer, BufferId id, Settlement::Outcome outcome, Tick t) {
  const QueuedPayload& head = buffer.queue.front();
  last_settlement_ = Settlement{.outcome = outcome,
                                .buffer = id,
                                .queue_tick = head.queue_tick,
                                .settle_tick = t,
                                .transmissions = buffer.head_transmissions,
                                .payload = head.payload};
  if (outcome == Settlement::Outcome::kConfirmed) {
    ++buffer.counters.confirmed;
    ++counters_.messages_confirmed;
  } else {
    ++buffer.counters.expired;
    ++counters_.messages_expired;
  }
  buffer.queue.pop_front();
  buffer.acked_by.clear();
  buffer.head_transmissions = 0;
}

void MixedCriticalityMac::switch_to_hi() {
  mode_ = Criticality::kHi;
  ++counters_.switches_to_hi;
  for (Buffer& buffer : buffers_) {
    if (buffer.settings.criticality != Criticality::kLo) continue;
    buffer.counters.flushed += buffer.queue.size();
    counters_.messages_flushed += buffer.queue.size();
    buffer.queue.clear();
    buffer.acked_by.clear();
    buffer.head_transmissions = 0;
  }
}

Frame MixedCriticalityMac::select_frame(Tick t) {
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    Buffer& buffer = buffers_[i];
    const bool allowed = buffer.settings.criticality == Criticality::kHi || mode_ == Criticality::kLo;
    if (buffer.queue.empty() || !allowed || buffer.queue.front().queue_tick > t) continue;
    const QueuedPayload& head = buffer.queue.front();
    const BufferId id(static_cast<BufferId::rep_type>(i));
    tx_buffer_ = id;
    ++busy_;
    ++counters_.payload_frames_sent;
    if (buffer.head_transmissions > 0) ++counters_.retransmissions;
    ++buffer.head_transmissions;
    // The ack bits are copied afresh into every (re)transmission.
    return Frame{.sender = self_, .payload = head.payload, .buffer = id, .queue_tick = head.queue_tick, .acks = pending_acks_};
  }
  // Idle own slot: the busy period ends, HI ends, and a no-op frame still carries the ack bits.
  if (mode_ == Criticality::kHi) {
    mode_ = Criticality::kLo;
    ++counters_.switches_to_lo;
  }
  busy_ = 0;
  failed_ = 0;
  ++counters_.noop_frames_sent;
  return Frame{.sender = self_, .payload = {}, .buffer = BufferId(0), .queue_tick = Tick(0), .acks = pending_acks_};
}

std::optional<ReceivedMessage> MixedCriticalityMac::receive(Tick t, const Reception& reception) {
  if (!reception.frame) return std::nullopt;
  const Frame& frame = *reception.frame;
  MCSWARM_ASSERT(frame.sender != self_, "the medium never hands a node its own frame");
  // Any own slot's bit acknowledges the last payload sent (section 2.4); see the header for an ack
  // that arrives while nothing is outstanding.
  if (tx_buffer_ && frame.acks.intersects(own_slots_)) get(*tx_buffer_).acked_by.set(frame.sender.index());
  if (frame.is_noop()) return std::nullopt;
  pending_acks_.set(clock_.slot(t));
  return ReceivedMessage{.sender = frame.sender, .buffer = frame.buffer, .queue_tick = frame.queue_tick,
                         .payload = frame.payload};
}

}  // namespace mcswarm
