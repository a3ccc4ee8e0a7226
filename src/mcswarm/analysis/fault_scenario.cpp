#include "mcswarm/analysis/fault_scenario.hpp"

#include <algorithm>
#include <deque>

#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {
namespace {

Payload message_number(std::uint32_t index) {
  Payload payload;
  payload.size = 4;
  for (std::size_t i = 0; i < 4; ++i) payload.bytes[i] = static_cast<std::uint8_t>(index >> (8 * i));
  return payload;
}

std::uint32_t number_of(const Payload& payload) {
  std::uint32_t index = 0;
  for (std::size_t i = 0; i < 4; ++i) index |= static_cast<std::uint32_t>(payload.bytes[i]) << (8 * i);
  return index;
}

}  // namespace

std::optional<Ticks> ScenarioOutcome::worst_response(std::size_t buffer) const {
  std::optional<Ticks> worst;
  for (const auto& r : responses[buffer]) {
    if (r && (!worst || *r > *worst)) worst = r;
  }
  return worst;
}

ScenarioOutcome run_scenario(const ScenarioSettings& settings, const ReceptionRule& rule) {
  const std::size_t n = settings.nodes;
  if (settings.victim.index() >= n) fail("scenario: the victim is not one of the {} nodes", n);
  if (settings.periods.size() != settings.mac.buffers.size()) fail("scenario: one period per buffer is needed");
  std::vector<MixedCriticalityMac> macs;
  for (std::size_t i = 0; i < n; ++i) macs.emplace_back(NodeId(static_cast<std::uint16_t>(i)), n, settings.mac);
  MixedCriticalityMac& victim = macs[settings.victim.index()];
  const std::size_t buffers = settings.mac.buffers.size();

  ScenarioOutcome outcome;
  outcome.responses.resize(buffers);
  std::vector<std::uint32_t> queued(buffers, 0);
  std::deque<std::int64_t> failures;  // ticks of failed payload receptions within the last window
  std::vector<std::optional<Frame>> sent(n);
  std::vector<Reception> received(n);
  for (Tick t(1); t <= settings.end; ++t) {
    for (std::size_t i = 0; i < n; ++i) sent[i] = macs[i].act(t);
    if (!outcome.first_hi_tick && victim.criticality() == Criticality::kHi) outcome.first_hi_tick = t;
    if (const auto& settled = victim.last_settlement(); settled && settled->outcome == Settlement::Outcome::kConfirmed) {
      outcome.responses[settled->buffer.index()][number_of(settled->payload)] = settled->settle_tick - settled->queue_tick;
    }
    for (std::size_t r = 0; r < n; ++r) {
      received[r] = Reception{};
      int heard = 0;
      for (std::size_t s = 0; s < n; ++s) {
        if (s == r || !sent[s]) continue;
        const bool ok = rule(t, NodeId(static_cast<std::uint16_t>(s)), NodeId(static_cast<std::uint16_t>(r)));
        if (!ok && !sent[s]->is_noop()) failures.push_back(t.count());
        if (ok && ++heard == 1) received[r].frame = FrameRef(*sent[s]);
      }
      if (heard > 1) received[r].frame.reset();  // a collision: nothing
    }
    while (!failures.empty() && failures.front() <= t.count() - settings.window) failures.pop_front();
    outcome.failed_receptions_per_window =
        std::max(outcome.failed_receptions_per_window, static_cast<std::int64_t>(failures.size()));
    for (std::size_t i = 0; i < n; ++i) (void)macs[i].receive(t, received[i]);
    for (std::size_t b = 0; b < buffers; ++b) {
      const std::int64_t since = (t - settings.release).count();
      if (since < 0 || since % settings.periods[b].count() != 0) continue;
      if (victim.queue(BufferId(static_cast<BufferId::rep_type>(b)), message_number(queued[b]), t)) {
        outcome.responses[b].emplace_back();
        ++queued[b];
      }
    }
  }
  for (std::size_t b = 0; b < buffers; ++b) outcome.counters.push_back(victim.buffer_counters(BufferId(static_cast<BufferId::rep_type>(b))));
  outcome.switches_to_hi = victim.counters().switches_to_hi;
  return outcome;
}

}  // namespace mcswarm::analysis
