#include "mcswarm/analysis/fault_model.hpp"

#include <algorithm>

#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {
namespace {

constexpr std::int64_t kMaxBusySlots = 1'000'000;  // a busy period longer than this counts as unbounded

// Messages of a buffer with period `period` queued in [q, q + elapsed): at q, q + P, ...
std::int64_t queued_within(std::int64_t elapsed, std::int64_t period) {
  return elapsed <= 0 ? 0 : (elapsed + period - 1) / period;
}

// The buffers present at `level` among the first `through` + 1.
std::vector<std::size_t> present_buffers(const BoundSettings& settings, std::size_t through, Criticality level) {
  std::vector<std::size_t> present;
  for (std::size_t c = 0; c <= through; ++c) {
    if (level == Criticality::kLo || settings.buffers[c].criticality == Criticality::kHi) present.push_back(c);
  }
  return present;
}

std::uint32_t failure_cost(const BoundSettings& settings, const std::vector<std::size_t>& present) {
  std::uint32_t most_acks = 0;
  for (const std::size_t c : present) most_acks = std::max(most_acks, settings.buffers[c].target_acks);
  return static_cast<std::uint32_t>(settings.nodes) - most_acks;
}

// The level's busy period from the critical instant under the worst-case pattern: calls
// `on_slot(n, successes)` for every busy own slot n = 1, 2, ... and returns the number of busy
// slots, or nullopt if it does not end within kMaxBusySlots.
template <class OnSlot>
std::optional<std::int64_t> busy_period(const BoundSettings& settings, const std::vector<std::size_t>& present,
                                        const FaultModel& model, std::uint32_t cost, OnSlot&& on_slot) {
  const auto length = static_cast<std::int64_t>(settings.table_length);
  const std::int64_t wait = settings.wait.count();
  for (std::int64_t n = 1; n <= kMaxBusySlots; ++n) {
    const std::int64_t successes = n - max_failed_transmissions(model, settings.table_length, cost, n);
    on_slot(n, successes);
    const std::int64_t next_slot = wait + n * length;  // s_{n+1} - q
    std::int64_t released = 0;
    for (const std::size_t c : present) released += queued_within(next_slot, settings.periods[c].count());
    if (successes >= released) return n;  // own slot n + 1 finds nothing to send
  }
  return std::nullopt;
}

}  // namespace

void FaultModel::validate(std::string_view what) const {
  if (window < 1) fail("{}: the window must be at least 1 slot, not {}", what, window);
}

void BoundSettings::validate() const {
  if (table_length < 2) fail("the slot table needs at least 2 slots");
  if (nodes < 2 || nodes > table_length) fail("{} nodes do not fit one slot each in a table of {}", nodes, table_length);
  if (buffers.empty()) fail("the bounds need at least one buffer");
  if (periods.size() != buffers.size()) fail("{} periods for {} buffers", periods.size(), buffers.size());
  for (std::size_t b = 0; b < buffers.size(); ++b) {
    if (periods[b].count() < 1) fail("buffer '{}': the period must be at least 1 tick", buffers[b].name);
    if (buffers[b].target_acks < 1 || buffers[b].target_acks > nodes - 1) {
      fail("buffer '{}': target acks must be in 1..{}", buffers[b].name, nodes - 1);
    }
  }
  if (wait.count() < 1 || wait.count() > static_cast<std::int64_t>(table_length)) {
    fail("the wait for the first own slot must be 1..{} ticks, not {}", table_length, wait.count());
  }
}

std::int64_t own_slots_per_window(std::int64_t window, std::size_t table_length) {
  return (window - 1) / static_cast<std::int64_t>(table_length) + 1;
}

std::int64_t max_failed_transmissions(const FaultModel& model, std::size_t table_length, std::uint32_t cost,
                                      std::int64_t own_slots) {
  const std::int64_t block = own_slots_per_window(model.window, table_length);
  const std::int64_t per_block = cost == 0 ? block : static_cast<std::int64_t>(model.failures / cost);
  if (per_block >= block) return own_slots;
  return per_block * (own_slots / block) + std::min(per_block, own_slots % block);
}

ResponseBound worst_case_response(const BoundSettings& settings, std::size_t buffer, Criticality level,
                                  const FaultModel& model) {
  settings.validate();
  model.validate("fault model");
  if (buffer >= settings.buffers.size()) fail("no buffer {}", buffer);
  const BufferSettings& target = settings.buffers[buffer];
  if (level == Criticality::kHi && target.criticality == Criticality::kLo) {
    fail("buffer '{}' is LO: it has no messages in HI", target.name);
  }
  const std::vector<std::size_t> present = present_buffers(settings, buffer, level);
  ResponseBound bound;
  bound.cost = failure_cost(settings, present);
  const auto length = static_cast<std::int64_t>(settings.table_length);
  const std::int64_t period = settings.periods[buffer].count();
  std::int64_t instance = 0;
  std::int64_t worst = 0;
  const auto busy = busy_period(settings, present, model, bound.cost, [&](std::int64_t n, std::int64_t successes) {
    const std::int64_t slot = settings.wait.count() + (n - 1) * length;  // s_n - q
    std::int64_t ahead = 0;  // higher-priority messages queued before s_n
    for (const std::size_t c : present) {
      if (c != buffer) ahead += queued_within(slot, settings.periods[c].count());
    }
    if (successes >= instance + 1 + ahead) {  // at most one success per slot
      const std::int64_t response = slot + length - instance * period;
      if (response > worst) {
        worst = response;
        bound.worst_instance = instance;
      }
      ++instance;
    }
  });
  if (!busy) {
    bound.meets_ttl = false;
    return bound;
  }
  bound.bounded = true;
  bound.busy_slots = *busy;
  bound.response = Ticks(worst);
  bound.meets_ttl = !target.ttl || bound.response <= *target.ttl;
  return bound;
}

std::optional<std::uint32_t> largest_tolerable_failures(const BoundSettings& settings, std::size_t buffer,
                                                        Criticality level, std::int64_t window) {
  std::optional<std::uint32_t> largest;
  for (std::uint32_t f = 0;; ++f) {
    const ResponseBound bound = worst_case_response(settings, buffer, level, {.failures = f, .window = window});
    if (!bound.bounded || !bound.meets_ttl) return largest;
    largest = f;
  }
}

std::optional<std::int64_t> earliest_switch(const BoundSettings& settings, const FaultModel& lo, double threshold_a,
                                            double threshold_b) {
  settings.validate();
  lo.validate("LO fault model");
  const std::vector<std::size_t> present = present_buffers(settings, settings.buffers.size() - 1, Criticality::kLo);
  const std::uint32_t cost = failure_cost(settings, present);
  std::optional<std::int64_t> earliest;
  busy_period(settings, present, lo, cost, [&](std::int64_t n, std::int64_t /*successes*/) {
    // The evaluation of transmission n (at own slot n + 1) sees busy = n and failed = f(n).
    const std::int64_t failed = max_failed_transmissions(lo, settings.table_length, cost, n);
    if (!earliest && static_cast<double>(failed) > threshold_a + threshold_b * static_cast<double>(n)) earliest = n;
  });
  return earliest;
}

std::optional<std::uint32_t> largest_failures_without_switch(const BoundSettings& settings, std::int64_t window,
                                                             double threshold_a, double threshold_b) {
  // Beyond cost * (own slots per window) failures every transmission fails; nothing changes after.
  const std::vector<std::size_t> present = present_buffers(settings, settings.buffers.size() - 1, Criticality::kLo);
  const std::uint32_t cost = failure_cost(settings, present);
  const auto all_fail = static_cast<std::uint32_t>(cost * own_slots_per_window(window, settings.table_length));
  std::optional<std::uint32_t> largest;
  for (std::uint32_t f = 0; f <= all_fail; ++f) {
    if (earliest_switch(settings, {.failures = f, .window = window}, threshold_a, threshold_b)) return largest;
    largest = f;
  }
  return largest;
}

}  // namespace mcswarm::analysis
