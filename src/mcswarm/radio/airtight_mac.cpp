#include "mcswarm/radio/airtight_mac.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/buffer_lookup.hpp"
#include "mcswarm/radio/settings_checks.hpp"

namespace mcswarm {

// --- the fault model ---------------------------------------------------------------------------

BinomialFaultModel::BinomialFaultModel(double assumed_pdr, double confidence)
    : fail_(1.0 - assumed_pdr * assumed_pdr), tail_limit_(1.0 - confidence) {
  MCSWARM_ASSERT(assumed_pdr > 0.0 && assumed_pdr <= 1.0 && confidence > 0.0 && confidence < 1.0,
                 "a fault model needs p in (0, 1] and a confidence in (0, 1)");
}

void BinomialFaultModel::restart() {
  n_ = 0;
  m_ = 0;
  tail_ = 0.0;  // P[Binomial(0, f) > 0]
  pmf_ = 1.0;   // P[Binomial(0, f) = 0]
}

std::uint32_t BinomialFaultModel::max_failures(std::uint32_t transmissions) {
  if (transmissions < n_) restart();
  while (n_ < transmissions) {
    // One more transmission: P[B(n+1) > m] = P[B(n) > m] + f P[B(n) = m], and
    // P[B(n+1) = m] = P[B(n) = m] (n + 1) / (n + 1 - m) (1 - f).
    tail_ += fail_ * pmf_;
    ++n_;
    pmf_ *= static_cast<double>(n_) / static_cast<double>(n_ - m_) * (1.0 - fail_);
    // Then the smallest m with P[B(n) > m] <= 1 - confidence: P[B(n) = m + 1] =
    // P[B(n) = m] (n - m) / (m + 1) f / (1 - f).
    while (tail_ > tail_limit_ && m_ < n_) {
      pmf_ *= static_cast<double>(n_ - m_) / static_cast<double>(m_ + 1) * fail_ / (1.0 - fail_);
      ++m_;
      tail_ -= pmf_;
    }
  }
  return m_;
}

// --- settings and analysis -----------------------------------------------------------------------

std::vector<AirTightBufferSettings> airtight_explorer_buffers() {
  return {
      {.name = "position", .criticality = Criticality::kHi, .period = Ticks(300), .recipient = std::nullopt},
      {.name = "coverage", .criticality = Criticality::kHi, .period = Ticks(100), .recipient = std::nullopt},
  };
}

namespace {

SlotTable effective_table(const AirTightSettings& settings, std::size_t node_count) {
  return settings.slot_table.empty() ? SlotTable::one_slot_per_node(node_count) : settings.slot_table;
}

/// Everything validate() checks except schedulability.
void check_structure(const AirTightSettings& s, std::size_t node_count, std::string_view key_path) {
  if (node_count < 2 || node_count > kMaxRadioNodes) {
    fail("{}: the AirTight MAC needs 2..{} nodes, not {}", key_path, kMaxRadioNodes, node_count);
  }
  const std::string table_key = fmt::format("{}.slot_table", key_path);
  if (!s.slot_table.empty()) s.slot_table.validate(node_count, table_key);
  const SlotTable table = effective_table(s, node_count);
  for (std::size_t i = 0; i < node_count; ++i) {
    if (table.own_slots[i].none()) fail("{}[{}] owns no slot: every AirTight node needs at least one", table_key, i);
  }
  if (s.buffers.empty()) fail("{}.buffers must list at least one buffer", key_path);
  if (s.buffers.size() > 255) fail("{}.buffers: at most 255 buffers, not {}", key_path, s.buffers.size());
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < s.buffers.size(); ++i) {
    const AirTightBufferSettings& b = s.buffers[i];
    if (b.name.empty()) fail("{}.buffers[{}].name must not be empty", key_path, i);
    if (!names.insert(b.name).second) fail("{}.buffers[{}].name \"{}\" is used twice", key_path, i, b.name);
    if (b.period.count() < 1) fail("{}.buffers[{}].period_ticks must be >= 1, not {}", key_path, i, b.period.count());
    if (b.recipient && b.recipient->index() >= node_count) {
      fail("{}.buffers[{}].recipient must be a node 0..{} or \"all\", not {}", key_path, i, node_count - 1,
           b.recipient->value());
    }
  }
  checks::probability_above_zero(s.lo_assumed_pdr, key_path, "lo_assumed_pdr");
  checks::probability_above_zero(s.hi_assumed_pdr, key_path, "hi_assumed_pdr");
  if (!(s.lo_confidence > 0.0 && s.lo_confidence < 1.0)) {
    fail("{}.lo_confidence must be in (0, 1), not {}", key_path, s.lo_confidence);
  }
  if (!(s.hi_confidence > 0.0 && s.hi_confidence < 1.0)) {
    fail("{}.hi_confidence must be in (0, 1), not {}", key_path, s.hi_confidence);
  }
}

/// Unicast copies per message of `buffer` at node `self`: its recipients other than itself.
std::uint64_t copies_per_message(const AirTightBufferSettings& buffer, NodeId self, std::size_t node_count) {
  if (!buffer.recipient) return node_count - 1;
  return *buffer.recipient == self ? 0 : 1;
}

std::uint64_t ceil_div(std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; }

}  // namespace

std::vector<AirTightResponseTimes> airtight_response_times(const AirTightSettings& settings, NodeId self,
                                                           std::size_t node_count, std::string_view key_path) {
  const SlotTable table = effective_table(settings, node_count);
  const std::uint64_t own = table.slots_of(self).count();
  const std::uint64_t length = table.length;
  MCSWARM_ASSERT(own >= 1, "check_structure guarantees an own slot");
  const auto supply = [&](std::uint64_t slots) { return 1 + ceil_div(slots, own) * length; };
  const std::vector<AirTightBufferSettings>& buffers = settings.buffers;
  std::vector<std::uint64_t> copies(buffers.size());
  for (std::size_t i = 0; i < buffers.size(); ++i) copies[i] = copies_per_message(buffers[i], self, node_count);

  // The least fixed point of x = c_i + faults(x) + interference(x), from below; gives up once x
  // exceeds the period (the reference's test). `faults` sees x only grow, as the model wants.
  const auto least_fixed_point = [&](std::size_t i, const auto& faults, const auto& interference) {
    const auto period = static_cast<std::uint64_t>(buffers[i].period.count());
    std::uint64_t x = copies[i] + faults(copies[i]);
    for (;;) {
      if (x > period) {
        fail("{}.buffers[{}] \"{}\" is unschedulable at node {}: the AirTight analysis needs {} or more slots "
             "for a message of {} unicast copies, more than its period_ticks = {}; give it a longer period, "
             "fewer recipients or more own slots",
             key_path, i, buffers[i].name, self.value(), x, copies[i], period);
      }
      const std::uint64_t next = copies[i] + faults(x) + interference(x);
      if (next == x) return x;
      x = next;
    }
  };

  std::vector<AirTightResponseTimes> times(buffers.size());
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    if (copies[i] == 0) continue;  // nothing to send: no demand, no response time
    BinomialFaultModel lo(settings.lo_assumed_pdr, settings.lo_confidence);
    const auto lo_faults = [&](std::uint64_t x) { return std::uint64_t{lo.max_failures(static_cast<std::uint32_t>(x))}; };
    const auto lo_interference = [&](std::uint64_t x) {
      std::uint64_t slots = 0;
      for (std::size_t k = 0; k < i; ++k) slots += copies[k] * ceil_div(supply(x), static_cast<std::uint64_t>(buffers[k].period.count()));
      return slots;
    };
    const std::uint64_t response_lo = supply(least_fixed_point(i, lo_faults, lo_interference));
    times[i].lo = Ticks(static_cast<std::int64_t>(response_lo));
    if (buffers[i].criticality != Criticality::kHi) continue;
    BinomialFaultModel hi(settings.hi_assumed_pdr, settings.hi_confidence);
    BinomialFaultModel lo_again(settings.lo_assumed_pdr, settings.lo_confidence);
    const auto hi_faults = [&](std::uint64_t x) {
      const auto n = static_cast<std::uint32_t>(x);
      return std::uint64_t{std::max(hi.max_failures(n), lo_again.max_failures(n))};
    };
    const auto hi_interference = [&](std::uint64_t x) {
      std::uint64_t slots = 0;
      for (std::size_t k = 0; k < i; ++k) {
        const auto period = static_cast<std::uint64_t>(buffers[k].period.count());
        // LO flows stop at the switch: only what they released within R_LO,i still interferes.
        const std::uint64_t window = buffers[k].criticality == Criticality::kHi ? supply(x) : response_lo;
        slots += copies[k] * ceil_div(window, period);
      }
      return slots;
    };
    times[i].hi = Ticks(static_cast<std::int64_t>(supply(least_fixed_point(i, hi_faults, hi_interference))));
  }
  return times;
}

void AirTightSettings::validate(std::size_t node_count, std::string_view key_path) const {
  check_structure(*this, node_count, key_path);
  // Nodes differ in the analysis only by their number of own slots and by being a buffer's
  // recipient themselves: analyse each such kind once.
  const SlotTable table = effective_table(*this, node_count);
  std::vector<std::pair<std::size_t, std::vector<bool>>> analysed;
  for (std::size_t i = 0; i < node_count; ++i) {
    const NodeId node(static_cast<NodeId::rep_type>(i));
    std::vector<bool> recipient_of(buffers.size());
    for (std::size_t b = 0; b < buffers.size(); ++b) recipient_of[b] = buffers[b].recipient == node;
    std::pair<std::size_t, std::vector<bool>> kind{table.own_slots[i].count(), std::move(recipient_of)};
    if (std::find(analysed.begin(), analysed.end(), kind) != analysed.end()) continue;
    (void)airtight_response_times(*this, node, node_count, key_path);
    analysed.push_back(std::move(kind));
  }
}

// --- the MAC -------------------------------------------------------------------------------------

namespace {

SlotTable checked_table(const AirTightSettings& settings, NodeId self, std::size_t node_count) {
  check_structure(settings, node_count, "radio.mac");
  MCSWARM_ASSERT(self.index() < node_count, "node id out of range");
  return effective_table(settings, node_count);
}

}  // namespace

AirTightMac::AirTightMac(NodeId self, std::size_t node_count, const AirTightSettings& settings)
    : self_(self),
      node_count_(node_count),
      clock_(checked_table(settings, self, node_count).length),
      own_slots_(effective_table(settings, node_count).slots_of(self)),
      lo_faults_(settings.lo_assumed_pdr, settings.lo_confidence),
      hi_faults_(settings.hi_assumed_pdr, settings.hi_confidence) {
  const std::vector<AirTightResponseTimes> times = airtight_response_times(settings, self, node_count);
  buffers_.reserve(settings.buffers.size());
  for (std::size_t i = 0; i < settings.buffers.size(); ++i) {
    Buffer& buffer = buffers_.emplace_back();
    buffer.settings = settings.buffers[i];
    buffer.response = times[i];
  }
}

const AirTightMac::Buffer& AirTightMac::get(BufferId buffer) const {
  MCSWARM_ASSERT(buffer.index() < buffers_.size(), "buffer id out of range");
  return buffers_[buffer.index()];
}

AirTightMac::Buffer& AirTightMac::get(BufferId buffer) {
  MCSWARM_ASSERT(buffer.index() < buffers_.size(), "buffer id out of range");
  return buffers_[buffer.index()];
}

BufferId AirTightMac::buffer_id(std::string_view name) const {
  return find_buffer(buffers_, name, [](const Buffer& b) -> const std::string& { return b.settings.name; });
}

std::size_t AirTightMac::queued_messages() const { return queued_in(buffers_); }

bool AirTightMac::queue(BufferId id, const Payload& payload, Tick now) {
  MCSWARM_ASSERT(!payload.empty(), "an empty payload cannot be queued");
  Buffer& buffer = get(id);
  const std::uint64_t copies = copies_per_message(buffer.settings, self_, node_count_);
  if (mode_ == Criticality::kHi && buffer.settings.criticality == Criticality::kLo) {
    buffer.counters.refused += copies;
    counters_.messages_refused += copies;
    return false;
  }
  if (copies == 0) return true;  // a message for this node itself: nothing to send
  // Release jitter control: at most one message per period.
  const Tick release = std::max(buffer.next_release, now);
  buffer.next_release = release + buffer.settings.period;
  if (buffer.settings.recipient) {
    buffer.queue.push_back({payload, release, *buffer.settings.recipient});
  } else {
    for (std::size_t r = 0; r < node_count_; ++r) {
      if (r != self_.index()) buffer.queue.push_back({payload, release, NodeId(static_cast<NodeId::rep_type>(r))});
    }
  }
  buffer.counters.queued += copies;
  return true;
}

std::uint32_t AirTightMac::hi_fault_bound(std::uint32_t transmissions) {
  return std::max(hi_faults_.max_failures(transmissions), lo_faults_.max_failures(transmissions));
}

std::optional<Frame> AirTightMac::act(Tick t) {
  last_settlement_.reset();
  // The ack of the previous tick's transmission is checked now, own slot or not (the reference).
  settle_last_transmission(t);
  if (!own_slots_.test(clock_.slot(t))) {
    count_tick_in_hi(t);
    return std::nullopt;
  }
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    Buffer& buffer = buffers_[i];
    const bool allowed = buffer.settings.criticality == Criticality::kHi || mode_ == Criticality::kLo;
    if (buffer.queue.empty() || !allowed || buffer.queue.front().queue_tick > t) continue;
    Copy& head = buffer.queue.front();
    const BufferId id(static_cast<BufferId::rep_type>(i));
    tx_buffer_ = id;
    tx_acked_ = false;
    ++busy_;
    ++counters_.payload_frames_sent;
    if (head.transmissions > 0) ++counters_.retransmissions;
    ++head.transmissions;
    count_tick_in_hi(t);
    return Frame{.sender = self_, .addressing = Addressing::kUnicast, .receiver = head.recipient,
                 .payload = head.payload, .buffer = id, .queue_tick = head.queue_tick};
  }
  // Idle own slot: the busy period ends, and so does HI. Nothing is sent.
  if (mode_ == Criticality::kHi) {
    mode_ = Criticality::kLo;
    ++counters_.switches_to_lo;
  }
  busy_ = 0;
  failed_ = 0;
  count_tick_in_hi(t);
  return std::nullopt;
}

void AirTightMac::count_tick_in_hi(Tick t) {
  if (mode_ == Criticality::kHi) {
    last_hi_tick_ = t;
    ++counters_.ticks_in_hi;
  }
}

void AirTightMac::settle_last_transmission(Tick t) {
  if (!tx_buffer_) return;
  const BufferId id = *tx_buffer_;
  tx_buffer_.reset();
  Buffer& buffer = get(id);
  MCSWARM_ASSERT(!buffer.queue.empty(), "the head sent in the previous tick must still be queued");
  if (tx_acked_) {
    remove_head(buffer, id, Settlement::Outcome::kConfirmed, t);
    return;
  }
  ++failed_;
  if (mode_ == Criticality::kLo && failed_ > lo_faults_.max_failures(busy_)) switch_to_hi();
  // Not an else: a node that has just switched may exceed the HI bound as well.
  if (mode_ == Criticality::kHi && !buffer.queue.empty() && failed_ > hi_fault_bound(busy_) && buffer.response.hi &&
      t - buffer.queue.front().queue_tick >= *buffer.response.hi) {
    remove_head(buffer, id, Settlement::Outcome::kExpired, t);
  }
}

void AirTightMac::remove_head(Buffer& buffer, BufferId id, Settlement::Outcome outcome, Tick t) {
  const Copy& head = buffer.queue.front();
  last_settlement_ = Settlement{.outcome = outcome, .buffer = id, .queue_tick = head.queue_tick, .settle_tick = t,
                                .transmissions = head.transmissions, .payload = head.payload};
  if (outcome == Settlement::Outcome::kConfirmed) {
    ++buffer.counters.confirmed;
    ++counters_.messages_confirmed;
  } else {
    ++buffer.counters.expired;
    ++counters_.messages_expired;
  }
  buffer.queue.pop_front();
}

void AirTightMac::switch_to_hi() {
  mode_ = Criticality::kHi;
  ++counters_.switches_to_hi;
  for (Buffer& buffer : buffers_) {
    if (buffer.settings.criticality != Criticality::kLo) continue;
    buffer.counters.flushed += buffer.queue.size();
    counters_.messages_flushed += buffer.queue.size();
    buffer.queue.clear();
  }
}

std::optional<ReceivedMessage> AirTightMac::receive(Tick /*t*/, const Reception& reception) {
  if (reception.transmitted) tx_acked_ = reception.acked;
  if (!reception.frame) return std::nullopt;
  const Frame& frame = *reception.frame;
  MCSWARM_ASSERT(frame.sender != self_, "the medium never hands a node its own frame");
  if (frame.addressing != Addressing::kUnicast || frame.receiver != self_ || frame.is_noop()) return std::nullopt;
  return ReceivedMessage{.sender = frame.sender, .buffer = frame.buffer, .queue_tick = frame.queue_tick,
                         .payload = frame.payload};
}

}  // namespace mcswarm
