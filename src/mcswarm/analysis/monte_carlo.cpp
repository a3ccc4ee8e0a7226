#include "mcswarm/analysis/monte_carlo.hpp"

#include <algorithm>
#include <bitset>
#include <deque>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm::analysis {
namespace {

struct SimulatedBuffer {
  std::deque<std::int64_t> queue_ticks;  // periodic buffers
  std::bitset<64> acked;                 // peers that acked the head so far
};

// The rules, own slot by own slot, for `rounds` rounds (k = 0 .. rounds - 1). What happens is
// reported to `observer`, which decides what to count:
//   confirmed(k, b, queue_tick, t)   head of b confirmed at own slot tick t (queue_tick < 0: saturated)
//   failed(k)                         an evaluation found the last transmission unconfirmed
//   switched_to_hi(k)                 LO -> HI
//   flushed(k, b, count)              LO buffer b emptied at the switch
//   expired(k, b)                     head of b expired
//   slot(k, t, idle, hi, was_hi)      the own slot's selection: idle or not, the mode after it
//                                     (the mode of the ticks t .. t + L - 1) and the mode before it
//   arrived(k, b, queue_tick, refused) a message of b queued (or refused, LO in HI) at queue_tick
template <class Observer>
void run_rules(const NodeModel& model, RandomStream& random, std::int64_t rounds, Observer& observer) {
  model.validate();
  const std::size_t buffers = model.buffers.size();
  const std::size_t peers = model.to_peer.size();

  std::vector<SimulatedBuffer> state(buffers);
  bool hi = false;
  std::uint64_t busy = 0;
  std::uint64_t failed = 0;
  constexpr std::size_t kNothing = static_cast<std::size_t>(-1);
  std::size_t sent_last = kNothing;  // buffer whose head went out in the last own slot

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
      observer.arrived(std::int64_t{-1}, b, stream.queue_tick(i), false);
    }
  }

  for (std::int64_t k = 0; k < rounds; ++k) {
    const std::int64_t t = model.own_slot_tick(k);

    // Settle the transmission of the last own slot.
    if (sent_last != kNothing) {
      const std::size_t b = sent_last;
      sent_last = kNothing;
      const BufferSettings& settings = model.buffers[b];
      if (state[b].acked.count() >= settings.target_acks) {
        observer.confirmed(k, b, model.arrivals[b].saturated ? std::int64_t{-1} : state[b].queue_ticks.front(), t);
        remove_head(b);
      } else {
        ++failed;
        observer.failed(k);
        if (!hi && static_cast<double>(failed) > model.threshold_a + model.threshold_b * static_cast<double>(busy)) {
          hi = true;
          observer.switched_to_hi(k);
          for (std::size_t c = 0; c < buffers; ++c) {
            if (model.buffers[c].criticality != Criticality::kLo) continue;
            observer.flushed(k, c, state[c].queue_ticks.size());
            state[c].queue_ticks.clear();
            state[c].acked.reset();
          }
        }
        if ((hi || model.expiry == ExpiryPolicy::kAlways) && settings.ttl && !is_empty(b)) {
          const bool old_enough = model.arrivals[b].saturated || t - state[b].queue_ticks.front() >= settings.ttl->count();
          if (old_enough) {
            observer.expired(k, b);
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
    const bool was_hi = hi;
    if (chosen == kNothing) {
      hi = false;
      busy = 0;
      failed = 0;
    } else {
      ++busy;
      sent_last = chosen;
      for (std::size_t i = 0; i < peers; ++i) {
        const bool reached = random.uniform01() < model.to_peer[i];
        const bool answered = random.uniform01() < model.from_peer[i];
        if (reached && answered) state[chosen].acked.set(i);
      }
    }
    observer.slot(k, t, chosen == kNothing, hi, was_hi);

    // Messages queued before the next own slot.
    const std::int64_t t_next = model.own_slot_tick(k + 1);
    for (std::size_t b = 0; b < buffers; ++b) {
      const ArrivalStream& stream = model.arrivals[b];
      if (stream.saturated) continue;
      for (std::int64_t i = stream.queued_before(t); i < stream.queued_before(t_next); ++i) {
        const bool refused = hi && model.buffers[b].criticality == Criticality::kLo;
        if (!refused) state[b].queue_ticks.push_back(stream.queue_tick(i));
        observer.arrived(k, b, stream.queue_tick(i), refused);
      }
    }
  }
}

// Long-run rates over the rounds from `warmup_rounds` on (simulate_node).
struct RateCounter {
  std::int64_t warmup_rounds;
  NodeStatistics stats;
  std::vector<double> offered_count, confirmed_count, expired_count, flushed_count, refused_count;
  double hi_rounds = 0.0, to_hi = 0.0, to_lo = 0.0, idle = 0.0, failures = 0.0;

  RateCounter(std::int64_t warmup, std::size_t buffers)
      : warmup_rounds(warmup), offered_count(buffers), confirmed_count(buffers), expired_count(buffers),
        flushed_count(buffers), refused_count(buffers) {
    stats.buffers.resize(buffers);
  }
  [[nodiscard]] bool counted(std::int64_t k) const { return k >= warmup_rounds; }

  void confirmed(std::int64_t k, std::size_t b, std::int64_t queue_tick, std::int64_t t) {
    if (!counted(k)) return;
    if (queue_tick >= 0) {
      const auto latency = static_cast<std::size_t>(t - queue_tick);
      auto& histogram = stats.buffers[b].latency;
      if (histogram.size() <= latency) histogram.resize(latency + 1, 0.0);
      histogram[latency] += 1.0;
    }
    confirmed_count[b] += 1.0;
  }
  void failed(std::int64_t k) { failures += counted(k) ? 1.0 : 0.0; }
  void switched_to_hi(std::int64_t k) { to_hi += counted(k) ? 1.0 : 0.0; }
  void flushed(std::int64_t k, std::size_t b, std::size_t count) {
    if (counted(k)) flushed_count[b] += static_cast<double>(count);
  }
  void expired(std::int64_t k, std::size_t b) { expired_count[b] += counted(k) ? 1.0 : 0.0; }
  void slot(std::int64_t k, std::int64_t /*t*/, bool is_idle, bool hi, bool was_hi) {
    if (!counted(k)) return;
    if (is_idle) {
      idle += 1.0;
      if (was_hi) to_lo += 1.0;
    } else if (hi) {
      hi_rounds += 1.0;
    }
  }
  void arrived(std::int64_t k, std::size_t b, std::int64_t /*queue_tick*/, bool refused) {
    if (!counted(k)) return;
    offered_count[b] += 1.0;
    if (refused) refused_count[b] += 1.0;
  }
};

// One run of the radio experiment's length (simulate_node_run).
struct RunRecorder {
  std::size_t node;
  std::int64_t end_tick;
  std::int64_t hi_from_tick;
  std::int64_t table_length;
  NodeRun run;
  std::vector<ObservedMessage>& messages;
  std::vector<std::vector<std::size_t>> open;  // per buffer: indices in `messages` of queued, unsettled messages (FIFO)
  std::vector<std::size_t> first_open;

  void confirmed(std::int64_t /*k*/, std::size_t b, std::int64_t queue_tick, std::int64_t t) {
    if (queue_tick < 0) return;
    ObservedMessage& m = messages[open[b][first_open[b]++]];
    MCSWARM_ASSERT(m.queued == queue_tick, "the Monte Carlo confirmed a message it did not record");
    if (t <= end_tick) m.confirmed = t;
  }
  void failed(std::int64_t /*k*/) {}
  void switched_to_hi(std::int64_t /*k*/) {}
  void flushed(std::int64_t /*k*/, std::size_t b, std::size_t count) { first_open[b] += count; }
  void expired(std::int64_t /*k*/, std::size_t b) { ++first_open[b]; }
  void slot(std::int64_t /*k*/, std::int64_t t, bool /*idle*/, bool hi, bool /*was_hi*/) {
    if (!hi) return;
    // The mode after the selection at t holds for ticks t .. t + L - 1.
    const std::int64_t from = std::max(t, hi_from_tick);
    const std::int64_t to = std::min(t + table_length - 1, end_tick);
    if (to >= from) run.hi_ticks += to - from + 1;
  }
  void arrived(std::int64_t /*k*/, std::size_t b, std::int64_t queue_tick, bool refused) {
    if (queue_tick > end_tick) return;
    if (refused) {
      ++run.refused[b];
      return;
    }
    ++run.queued[b];
    open[b].push_back(messages.size());
    messages.push_back({.sender = node, .buffer = b, .queued = queue_tick, .confirmed = std::nullopt});
  }
};

}  // namespace

NodeStatistics simulate_node(const NodeModel& model, const MonteCarloOptions& options) {
  const std::size_t buffers = model.buffers.size();
  RandomStream random(options.seed, StreamKind::kAnalysisMonteCarlo, options.stream_index);
  RateCounter counter(options.warmup_rounds, buffers);
  run_rules(model, random, options.warmup_rounds + options.rounds, counter);

  NodeStatistics stats = std::move(counter.stats);
  const double rounds = static_cast<double>(options.rounds);
  for (std::size_t b = 0; b < buffers; ++b) {
    BufferStatistics& out = stats.buffers[b];
    out.saturated = model.arrivals[b].saturated;
    const double offered = counter.offered_count[b];
    out.offered_per_round = offered / rounds;
    out.confirmed_per_round = counter.confirmed_count[b] / rounds;
    out.expired_per_round = counter.expired_count[b] / rounds;
    if (!out.saturated && offered > 0.0) {
      for (double& p : out.latency) p /= offered;
      out.confirmed = counter.confirmed_count[b] / offered;
      out.expired = counter.expired_count[b] / offered;
      out.flushed = counter.flushed_count[b] / offered;
      out.refused = counter.refused_count[b] / offered;
    } else {
      out.latency.clear();
    }
  }
  stats.hi_fraction = counter.hi_rounds / rounds;
  stats.switches_to_hi_per_round = counter.to_hi / rounds;
  stats.switches_to_lo_per_round = counter.to_lo / rounds;
  stats.idle_fraction = counter.idle / rounds;
  stats.failed_per_round = counter.failures / rounds;
  return stats;
}

NodeRun simulate_node_run(const NodeModel& model, const NodeRunOptions& options, std::vector<ObservedMessage>& messages) {
  for (const ArrivalStream& stream : model.arrivals) {
    if (stream.saturated) fail("a run of the radio experiment has no saturated buffers");
  }
  if (options.end_tick < 1) fail("a run needs at least one tick, not {}", options.end_tick);
  const std::size_t buffers = model.buffers.size();
  RandomStream random(options.seed, StreamKind::kAnalysisMonteCarlo, options.stream_index);
  RunRecorder recorder{.node = options.node,
                       .end_tick = options.end_tick,
                       .hi_from_tick = options.hi_from_tick,
                       .table_length = static_cast<std::int64_t>(model.table_length),
                       .run = {},
                       .messages = messages,
                       .open = std::vector<std::vector<std::size_t>>(buffers),
                       .first_open = std::vector<std::size_t>(buffers, 0)};
  recorder.run.queued.assign(buffers, 0);
  recorder.run.refused.assign(buffers, 0);
  // Rounds whose own slot lies in the run: ticks own_slot + 1 + k L <= end_tick.
  const auto rounds = (options.end_tick - model.own_slot_tick(0)) / static_cast<std::int64_t>(model.table_length) + 1;
  run_rules(model, random, std::max<std::int64_t>(rounds, 0), recorder);
  return std::move(recorder.run);
}

}  // namespace mcswarm::analysis
