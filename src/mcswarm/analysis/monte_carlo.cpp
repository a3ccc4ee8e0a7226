#include "mcswarm/analysis/monte_carlo.hpp"

#include <bitset>
#include <deque>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm::analysis {
namespace {

struct SimulatedBuffer {
  std::deque<std::int64_t> queue_ticks;  // periodic buffers
  std::bitset<64> acked;                 // peers that acked the head so far
};

}  // namespace

NodeStatistics simulate_node(const NodeModel& model, const MonteCarloOptions& options) {
  model.validate();
  const std::size_t buffers = model.buffers.size();
  const std::size_t peers = model.to_peer.size();
  RandomStream random(options.seed, StreamKind::kAnalysisMonteCarlo, options.stream_index);

  std::vector<SimulatedBuffer> state(buffers);
  bool hi = false;
  std::uint64_t busy = 0;
  std::uint64_t failed = 0;
  constexpr std::size_t kNothing = static_cast<std::size_t>(-1);
  std::size_t sent_last = kNothing;  // buffer whose head went out in the last own slot

  NodeStatistics stats;
  stats.buffers.resize(buffers);
  std::vector<double> offered(buffers, 0.0);
  std::vector<double> confirmed(buffers, 0.0), expired(buffers, 0.0), flushed(buffers, 0.0), refused(buffers, 0.0);
  double hi_rounds = 0.0, to_hi = 0.0, to_lo = 0.0, idle = 0.0, failures = 0.0;

  const auto is_empty = [&](std::size_t b) {
    if (model.arrivals[b].saturated) return hi && model.buffers[b].criticality == Criticality::kLo;
    return state[b].queue_ticks.empty();
  };
  const auto remove_head = [&](std::size_t b) {
    if (!model.arrivals[b].saturated) state[b].queue_ticks.pop_front();
    state[b].acked.reset();
  };

  for (std::size_t b = 0; b < buffers; ++b) {  // messages queued before the first own slot
    const ArrivalStream& stream = model.arrivals[b];
    if (stream.saturated) continue;
    for (std::int64_t i = 0; i < stream.queued_before(model.own_slot_tick(0)); ++i) {
      state[b].queue_ticks.push_back(stream.queue_tick(i));
    }
  }

  const std::int64_t total_rounds = options.warmup_rounds + options.rounds;
  for (std::int64_t k = 0; k < total_rounds; ++k) {
    const bool counted = k >= options.warmup_rounds;
    const double one = counted ? 1.0 : 0.0;
    const std::int64_t t = model.own_slot_tick(k);

    // Settle the transmission of the last own slot.
    if (sent_last != kNothing) {
      const std::size_t b = sent_last;
      sent_last = kNothing;
      const BufferSettings& settings = model.buffers[b];
      if (state[b].acked.count() >= settings.target_acks) {
        if (!model.arrivals[b].saturated) {
          const std::int64_t latency = t - state[b].queue_ticks.front();
          auto& histogram = stats.buffers[b].latency;
          if (counted) {
            if (histogram.size() <= static_cast<std::size_t>(latency)) histogram.resize(static_cast<std::size_t>(latency) + 1, 0.0);
            histogram[static_cast<std::size_t>(latency)] += 1.0;
          }
        }
        confirmed[b] += one;
        remove_head(b);
      } else {
        ++failed;
        failures += one;
        if (!hi && static_cast<double>(failed) > model.threshold_a + model.threshold_b * static_cast<double>(busy)) {
          hi = true;
          to_hi += one;
          for (std::size_t c = 0; c < buffers; ++c) {
            if (model.buffers[c].criticality != Criticality::kLo) continue;
            flushed[c] += one * static_cast<double>(state[c].queue_ticks.size());
            state[c].queue_ticks.clear();
            state[c].acked.reset();
          }
        }
        if ((hi || model.expiry == ExpiryPolicy::kAlways) && settings.ttl && !is_empty(b)) {
          const bool old_enough = model.arrivals[b].saturated || t - state[b].queue_ticks.front() >= settings.ttl->count();
          if (old_enough) {
            expired[b] += one;
            remove_head(b);
          }
        }
      }
    }

    // Select and send.
    std::size_t chosen = kNothing;
    for (std::size_t b = 0; b < buffers && chosen == kNothing; ++b) {
      const bool allowed = model.buffers[b].criticality == Criticality::kHi || !hi;
      if (allowed && !is_empty(b)) chosen = b;
    }
    if (chosen == kNothing) {
      if (hi) to_lo += one;
      hi = false;
      busy = 0;
      failed = 0;
      idle += one;
    } else {
      ++busy;
      sent_last = chosen;
      for (std::size_t i = 0; i < peers; ++i) {
        const bool reached = random.uniform01() < model.to_peer[i];
        const bool answered = random.uniform01() < model.from_peer[i];
        if (reached && answered) state[chosen].acked.set(i);
      }
      if (hi) hi_rounds += one;
    }

    // Messages queued before the next own slot.
    const std::int64_t t_next = model.own_slot_tick(k + 1);
    for (std::size_t b = 0; b < buffers; ++b) {
      const ArrivalStream& stream = model.arrivals[b];
      if (stream.saturated) continue;
      for (std::int64_t i = stream.queued_before(t); i < stream.queued_before(t_next); ++i) {
        offered[b] += one;
        if (hi && model.buffers[b].criticality == Criticality::kLo) {
          refused[b] += one;
        } else {
          state[b].queue_ticks.push_back(stream.queue_tick(i));
        }
      }
    }
  }

  const double rounds = static_cast<double>(options.rounds);
  for (std::size_t b = 0; b < buffers; ++b) {
    BufferStatistics& out = stats.buffers[b];
    out.saturated = model.arrivals[b].saturated;
    out.offered_per_round = offered[b] / rounds;
    out.confirmed_per_round = confirmed[b] / rounds;
    out.expired_per_round = expired[b] / rounds;
    if (!out.saturated && offered[b] > 0.0) {
      for (double& p : out.latency) p /= offered[b];
      out.confirmed = confirmed[b] / offered[b];
      out.expired = expired[b] / offered[b];
      out.flushed = flushed[b] / offered[b];
      out.refused = refused[b] / offered[b];
    } else {
      out.latency.clear();
    }
  }
  stats.hi_fraction = hi_rounds / rounds;
  stats.switches_to_hi_per_round = to_hi / rounds;
  stats.switches_to_lo_per_round = to_lo / rounds;
  stats.idle_fraction = idle / rounds;
  stats.failed_per_round = failures / rounds;
  return stats;
}

}  // namespace mcswarm::analysis
