#include "mcswarm/analysis/protocol_chain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"

namespace mcswarm::analysis {
namespace {

// Limits of the packed state: 15 bits of busy, 16 of failed, 12 of each queue length and head
// transmission count. Mass that would leave them is dropped and reported as truncated.
constexpr std::uint32_t kBusyMax = 0x7FFF;
constexpr std::uint32_t kFailedMax = 0xFFFF;
constexpr std::uint32_t kCountMax = 0xFFF;

struct ChainState {
  bool hi = false;
  std::uint32_t busy = 0;
  std::uint32_t failed = 0;
  std::array<std::uint32_t, kMaxAnalysedBuffers> queued{};  // periodic buffers only
  std::array<std::uint32_t, kMaxAnalysedBuffers> sent{};    // transmissions of the head so far

  [[nodiscard]] bool fits() const {
    if (busy > kBusyMax || failed > kFailedMax) return false;
    for (std::size_t b = 0; b < kMaxAnalysedBuffers; ++b) {
      if (queued[b] > kCountMax || sent[b] > kCountMax) return false;
    }
    return true;
  }
};

// A state packed into 128 bits: word 0 = hi | busy << 1 | failed << 16 | buffer 0 << 32,
// word 1 = buffers 1..3, each buffer as queued | sent << 12.
struct Key {
  std::uint64_t low = 0;
  std::uint64_t high = 0;
  friend bool operator==(const Key& a, const Key& b) { return a.low == b.low && a.high == b.high; }
};

std::uint64_t hash_of(const Key& key) { return mix64(key.low ^ mix64(key.high + 0x9e3779b97f4a7c15ULL)); }

Key pack(const ChainState& s) {
  MCSWARM_ASSERT(s.fits(), "a state outside the packed limits");
  const auto field = [&s](std::size_t b) { return std::uint64_t{s.queued[b]} | (std::uint64_t{s.sent[b]} << 12); };
  Key key;
  key.low = (s.hi ? 1u : 0u) | (std::uint64_t{s.busy} << 1) | (std::uint64_t{s.failed} << 16) | (field(0) << 32);
  key.high = field(1) | (field(2) << 24) | (field(3) << 48);
  return key;
}

ChainState unpack(const Key& key) {
  ChainState s;
  s.hi = (key.low & 1u) != 0;
  s.busy = static_cast<std::uint32_t>((key.low >> 1) & kBusyMax);
  s.failed = static_cast<std::uint32_t>((key.low >> 16) & kFailedMax);
  const std::uint64_t fields[kMaxAnalysedBuffers] = {key.low >> 32, key.high, key.high >> 24, key.high >> 48};
  for (std::size_t b = 0; b < kMaxAnalysedBuffers; ++b) {
    s.queued[b] = static_cast<std::uint32_t>(fields[b] & kCountMax);
    s.sent[b] = static_cast<std::uint32_t>((fields[b] >> 12) & kCountMax);
  }
  return s;
}

// Keys to values, stored densely in insertion order with an open-addressing index (linear
// probing) on top. Iteration is in insertion order, so every sum over states is taken in the same
// order on every machine and for any capacity, and it walks memory sequentially.
template <class Value>
class KeyTable {
 public:
  KeyTable() : slots_(1024, 0), mask_(1023) {}

  /// The value of `key`, inserted as `fresh` if absent.
  Value& find_or_insert(const Key& key, Value fresh) {
    std::size_t i = hash_of(key) & mask_;
    while (slots_[i] != 0) {
      const std::uint32_t at = slots_[i] - 1;
      if (keys_[at] == key) return values_[at];
      i = (i + 1) & mask_;
    }
    keys_.push_back(key);
    values_.push_back(fresh);
    slots_[i] = static_cast<std::uint32_t>(keys_.size());
    if (keys_.size() * 2 > slots_.size()) reindex(slots_.size() * 2);
    return values_.back();
  }

  [[nodiscard]] const Value* find(const Key& key) const {
    for (std::size_t i = hash_of(key) & mask_; slots_[i] != 0; i = (i + 1) & mask_) {
      const std::uint32_t at = slots_[i] - 1;
      if (keys_[at] == key) return &values_[at];
    }
    return nullptr;
  }

  void clear() {
    keys_.clear();
    values_.clear();
    std::fill(slots_.begin(), slots_.end(), 0u);
  }

  [[nodiscard]] std::size_t size() const { return keys_.size(); }

  template <class F>
  void for_each(F&& f) const {
    for (std::size_t i = 0; i < keys_.size(); ++i) f(keys_[i], values_[i]);
  }

 private:
  void reindex(std::size_t capacity) {
    slots_.assign(capacity, 0u);
    mask_ = capacity - 1;
    for (std::size_t at = 0; at < keys_.size(); ++at) {
      std::size_t i = hash_of(keys_[at]) & mask_;
      while (slots_[i] != 0) i = (i + 1) & mask_;
      slots_[i] = static_cast<std::uint32_t>(at + 1);
    }
  }

  std::vector<Key> keys_;
  std::vector<Value> values_;
  std::vector<std::uint32_t> slots_;  // 1 + index into keys_, 0 = empty
  std::size_t mask_;
};

// A probability distribution over chain states, and its total mass.
class StateMap {
 public:
  void add(const Key& key, double p) {
    total_ += p;
    table_.find_or_insert(key, 0.0) += p;
  }
  [[nodiscard]] double get(const Key& key) const {
    const double* p = table_.find(key);
    return p == nullptr ? 0.0 : *p;
  }
  void clear() {
    table_.clear();
    total_ = 0.0;
  }
  [[nodiscard]] std::size_t size() const { return table_.size(); }
  [[nodiscard]] double total() const { return total_; }
  template <class F>
  void for_each(F&& f) const {
    table_.for_each(f);
  }

 private:
  KeyTable<double> table_;
  double total_ = 0.0;
};

// L1 distance between two distributions, each normalised by its own total.
double l1_distance(const StateMap& a, const StateMap& b) {
  double distance = 0.0;
  double b_seen = 0.0;
  a.for_each([&](const Key& key, double p) {
    const double q = b.get(key) / b.total();
    const double d = p / a.total() - q;
    distance += d < 0.0 ? -d : d;
    b_seen += q;
  });
  const double b_unseen = 1.0 - b_seen;
  return distance + (b_unseen > 0.0 ? b_unseen : 0.0);
}

// Sums over one accounting period (a cycle of the steady state, or the groups of the
// approximation), each event weighted by the probability of the state it happened in.
struct Accumulator {
  explicit Accumulator(std::size_t buffers)
      : latency(buffers), confirmed(buffers, 0.0), expired(buffers, 0.0), flushed(buffers, 0.0),
        refused(buffers, 0.0), offered(buffers, 0.0) {}

  std::vector<std::vector<double>> latency;  // [b][l]: confirmations l ticks after queueing
  std::vector<double> confirmed;             // confirmations (saturated buffers: only these)
  std::vector<double> expired, flushed, refused, offered;
  double hi = 0.0, to_hi = 0.0, to_lo = 0.0, idle = 0.0, failed = 0.0;
  double truncated_max = 0.0;
  double capped_max = 0.0;
  double lumped_max = 0.0;

  void add_latency(std::size_t b, std::int64_t ticks, double w) {
    MCSWARM_ASSERT(ticks >= 0, "a message is confirmed after it was queued");
    auto& v = latency[b];
    const auto l = static_cast<std::size_t>(ticks);
    if (v.size() <= l) v.resize(l + 1, 0.0);
    v[l] += w;
    confirmed[b] += w;
  }
};

// How the (busy, failed) counters of LO states are merged: when the thresholds are dyadic, b =
// failed_step / busy_step in lowest terms, and (busy, failed) has the same slack as (busy -
// busy_step, failed - failed_step); every comparison the MAC makes is then exact in doubles too.
struct SlackLumping {
  bool enabled = false;
  std::uint32_t busy_step = 1;
  std::uint32_t failed_step = 0;
};

bool is_integer(double x) { return x >= 0.0 && x < 0x1.0p52 && static_cast<double>(static_cast<std::int64_t>(x)) == x; }

SlackLumping lumping_for(double a, double b) {
  for (int bits = 0; bits <= 20; ++bits) {
    const double scale = static_cast<double>(std::int64_t{1} << bits);
    if (!is_integer(a * scale) || !is_integer(b * scale)) continue;
    const auto numerator = static_cast<std::int64_t>(b * scale);
    const std::int64_t denominator = std::int64_t{1} << bits;
    const std::int64_t g = numerator == 0 ? denominator : std::gcd(numerator, denominator);
    if (denominator / g > kBusyMax || numerator / g > kBusyMax) return {};
    return {.enabled = true,
            .busy_step = static_cast<std::uint32_t>(denominator / g),
            .failed_step = static_cast<std::uint32_t>(numerator / g)};
  }
  return {};
}

// Distributions as vectors over a growing list of states, for the extrapolation.
class StateBasis {
 public:
  /// The normalised distribution as a vector; states not seen before are appended to the basis.
  std::vector<double> vector_of(const StateMap& map) {
    std::vector<double> v(keys_.size(), 0.0);
    map.for_each([&](const Key& key, double p) {
      const auto fresh = static_cast<std::uint32_t>(keys_.size());
      const std::uint32_t i = index_.find_or_insert(key, fresh);
      if (i == fresh) {
        keys_.push_back(key);
        v.push_back(0.0);
      }
      v[i] = p / map.total();
    });
    return v;
  }
  [[nodiscard]] const std::vector<Key>& keys() const { return keys_; }

 private:
  KeyTable<std::uint32_t> index_;
  std::vector<Key> keys_;
};

// Reduced rank extrapolation (Sidi): from iterates x_0 .. x_{m+1} of a fixed-point iteration, the
// combination s = sum_j g_j x_j (sum_j g_j = 1, j = 0..m) whose residual sum_j g_j (x_{j+1} - x_j)
// has the least Euclidean norm; for a linear iteration this is the Krylov (GMRES-like) estimate
// of the fixed point. The least-squares problem is solved through a modified Gram-Schmidt QR of
// the differences (std::sqrt is correctly rounded, so this is deterministic too); negative entries
// are clipped and the result renormalised. Nullopt if the differences are degenerate.
std::optional<std::vector<double>> reduced_rank_extrapolation(std::vector<std::vector<double>> x) {
  std::size_t n = 0;
  for (const auto& v : x) n = std::max(n, v.size());
  for (auto& v : x) v.resize(n, 0.0);
  const std::size_t differences = x.size() - 1;
  std::vector<std::vector<double>> q;
  std::vector<std::vector<double>> r(differences, std::vector<double>(differences, 0.0));
  const auto dot = [n](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
    return s;
  };
  for (std::size_t j = 0; j < differences; ++j) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = x[j + 1][i] - x[j][i];
    const double original = std::sqrt(dot(v, v));
    for (std::size_t i = 0; i < q.size(); ++i) {
      r[i][j] = dot(q[i], v);
      for (std::size_t e = 0; e < n; ++e) v[e] -= r[i][j] * q[i][e];
    }
    const double norm = std::sqrt(dot(v, v));
    if (!(norm > 1e-12 * original) || !(original > 0.0)) break;  // the rest adds nothing
    r[j][j] = norm;
    for (double& e : v) e /= norm;
    q.push_back(std::move(v));
  }
  const std::size_t used = q.size();
  if (used == 0) return std::nullopt;
  // R^T R d = 1, then g = d / sum(d).
  std::vector<double> d(used, 1.0);
  for (std::size_t i = 0; i < used; ++i) {
    for (std::size_t j = 0; j < i; ++j) d[i] -= r[j][i] * d[j];
    d[i] /= r[i][i];
  }
  for (std::size_t i = used; i-- > 0;) {
    for (std::size_t j = i + 1; j < used; ++j) d[i] -= r[i][j] * d[j];
    d[i] /= r[i][i];
  }
  double sum = 0.0;
  for (const double e : d) sum += e;
  if (!(sum != 0.0) || !(sum == sum)) return std::nullopt;
  std::vector<double> s(n, 0.0);
  for (std::size_t j = 0; j < used; ++j) {
    const double g = d[j] / sum;
    for (std::size_t i = 0; i < n; ++i) s[i] += g * x[j][i];
  }
  double total = 0.0;
  for (double& e : s) {
    if (e < 0.0) e = 0.0;
    total += e;
  }
  if (!(total > 0.0)) return std::nullopt;
  for (double& e : s) e /= total;
  return s;
}

class ChainStepper {
 public:
  ChainStepper(const NodeModel& model, const ChainOptions& options)
      : model_(model), options_(options), lumping_(lumping_for(model.threshold_a, model.threshold_b)) {
    model.validate();
    const std::vector<double> q = model.ack_probabilities();
    for (const BufferSettings& b : model.buffers) {
      attempts_.emplace_back(q, b.target_acks);
      // A head sent this often has the hazard of every later transmission (to 1e-12): its count
      // stops there, which is exact to that precision and keeps long heads from spreading out.
      sent_cap_.push_back(std::min<std::uint32_t>(std::max<std::uint32_t>(attempts_.back().constant_hazard_from(), 1), kCountMax));
      lumped_.push_back(attempts_.back().constant_hazard_from() > kCountMax);
    }
  }

  void start(const ChainState& initial) {
    current_.clear();
    current_.add(pack(canonical(initial)), 1.0);
  }

  // One round: from the state before own slot k's selection to the state before own slot k + 1's.
  void step(std::int64_t k, Accumulator* acc) {
    const std::size_t buffers = model_.buffers.size();
    const std::int64_t t_now = model_.own_slot_tick(k);
    const std::int64_t t_next = model_.own_slot_tick(k + 1);
    std::array<std::uint32_t, kMaxAnalysedBuffers> arriving{};
    std::array<std::int64_t, kMaxAnalysedBuffers> queued_before_next{};
    for (std::size_t b = 0; b < buffers; ++b) {
      const ArrivalStream& stream = model_.arrivals[b];
      if (stream.saturated) continue;
      queued_before_next[b] = stream.queued_before(t_next);
      arriving[b] = static_cast<std::uint32_t>(queued_before_next[b] - stream.queued_before(t_now));
      if (acc != nullptr) acc->offered[b] += arriving[b];
    }
    // The queue tick of the head of periodic buffer b when `queued` messages wait at t_next.
    const auto head_tick = [&](std::size_t b, std::uint32_t queued) {
      return model_.arrivals[b].queue_tick(queued_before_next[b] - queued);
    };

    next_.clear();
    double truncated = 0.0;
    const double mass = current_.total();
    double capped = 0.0;
    double lumped = 0.0;
    const auto keep = [&](const ChainState& state, double w) {
      ChainState c = canonical(state);
      if (hold_slack(c)) capped += w;
      if (c.fits()) {
        next_.add(pack(c), w);
      } else {
        truncated += w;
      }
    };
    current_.for_each([&](const Key& key, double p) {
      const double w = p / mass;
      if (w < options_.prune) {
        truncated += w;
        return;
      }
      ChainState s = unpack(key);
      const std::optional<std::size_t> chosen = select(s);
      if (!chosen) {  // idle own slot: a no-op frame; the busy period ends
        if (acc != nullptr) {
          acc->idle += w;
          if (s.hi) acc->to_lo += w;
        }
        s.hi = false;
        s.busy = 0;
        s.failed = 0;
        arrive(s, arriving, w, acc);
        keep(s, w);
        return;
      }
      const std::size_t b = *chosen;
      if (acc != nullptr && s.hi) acc->hi += w;
      if (!s.hi) ++s.busy;
      arrive(s, arriving, w, acc);
      const double h = attempts_[b].hazard(s.sent[b]);
      if (h > 0.0) {  // the transmission collected its last missing ack: confirmed at t_next
        ChainState ok = s;
        const double wo = w * h;
        if (model_.arrivals[b].saturated) {
          if (acc != nullptr) acc->confirmed[b] += wo;
        } else {
          if (acc != nullptr) acc->add_latency(b, t_next - head_tick(b, ok.queued[b]), wo);
          --ok.queued[b];
        }
        ok.sent[b] = 0;
        keep(ok, wo);
      }
      if (h < 1.0) {  // still unconfirmed at t_next
        ChainState bad = s;
        const double wf = w * (1.0 - h);
        if (bad.sent[b] < sent_cap_[b]) {
          ++bad.sent[b];
        } else if (lumped_[b]) {
          lumped += wf;  // the count is held where the hazard has not quite settled
        }
        if (acc != nullptr) acc->failed += wf;
        if (!bad.hi) {
          ++bad.failed;
          if (static_cast<double>(bad.failed) > model_.threshold_a + model_.threshold_b * static_cast<double>(bad.busy)) {
            switch_to_hi(bad, wf, acc);
          }
        }
        const BufferSettings& settings = model_.buffers[b];
        const bool expiry_applies = bad.hi || model_.expiry == ExpiryPolicy::kAlways;
        if (expiry_applies && settings.ttl && !empty(bad, b)) {
          const bool old_enough = model_.arrivals[b].saturated ||
                                  t_next - head_tick(b, bad.queued[b]) >= settings.ttl->count();
          if (old_enough) {
            if (acc != nullptr) acc->expired[b] += wf;
            if (!model_.arrivals[b].saturated) --bad.queued[b];
            bad.sent[b] = 0;
          }
        }
        keep(bad, wf);
      }
    });
    std::swap(current_, next_);
    if (acc != nullptr) {
      acc->truncated_max = std::max(acc->truncated_max, truncated);
      acc->capped_max = std::max(acc->capped_max, capped);
      acc->lumped_max = std::max(acc->lumped_max, lumped);
    }
    peak_states_ = std::max(peak_states_, current_.size());
  }

  /// Replaces the distribution by `map`.
  void replace(const StateMap& map) { current_ = map; }

  /// Replaces the distribution by `p` over the states of `basis` (zero entries are left out).
  void replace(const StateBasis& basis, const std::vector<double>& p) {
    current_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i] > 0.0) current_.add(basis.keys()[i], p[i]);
    }
  }

  [[nodiscard]] const StateMap& current() const { return current_; }
  /// Rounds after which the LO slack can be back in the same lattice class.
  [[nodiscard]] std::uint32_t lattice_period() const { return lumping_.enabled ? lumping_.busy_step : 1; }
  [[nodiscard]] std::size_t peak_states() const { return peak_states_; }
  [[nodiscard]] const NodeModel& model() const { return model_; }

 private:
  // A buffer is non-empty if it holds messages or is saturated; saturated LO buffers are empty
  // in HI (their messages are refused).
  [[nodiscard]] bool empty(const ChainState& s, std::size_t b) const {
    if (model_.arrivals[b].saturated) return s.hi && model_.buffers[b].criticality == Criticality::kLo;
    return s.queued[b] == 0;
  }

  [[nodiscard]] std::optional<std::size_t> select(const ChainState& s) const {
    for (std::size_t b = 0; b < model_.buffers.size(); ++b) {
      const bool allowed = model_.buffers[b].criticality == Criticality::kHi || !s.hi;
      MCSWARM_ASSERT(allowed || s.queued[b] == 0, "LO buffers are empty in HI");
      if (allowed && !empty(s, b)) return b;
    }
    return std::nullopt;
  }

  // The messages queued during the round join their buffers; LO ones are refused in HI.
  void arrive(ChainState& s, const std::array<std::uint32_t, kMaxAnalysedBuffers>& arriving, double w,
              Accumulator* acc) const {
    for (std::size_t b = 0; b < model_.buffers.size(); ++b) {
      if (arriving[b] == 0) continue;
      if (s.hi && model_.buffers[b].criticality == Criticality::kLo) {
        if (acc != nullptr) acc->refused[b] += w * arriving[b];
        continue;
      }
      s.queued[b] += arriving[b];
    }
  }

  void switch_to_hi(ChainState& s, double w, Accumulator* acc) const {
    s.hi = true;
    if (acc != nullptr) acc->to_hi += w;
    for (std::size_t c = 0; c < model_.buffers.size(); ++c) {
      if (model_.buffers[c].criticality != Criticality::kLo) continue;
      if (acc != nullptr) acc->flushed[c] += w * s.queued[c];
      s.queued[c] = 0;
      s.sent[c] = 0;
    }
  }

  // Holds a LO state's slack at options_.slack_cap by reducing busy; true if it did.
  bool hold_slack(ChainState& s) const {
    if (!options_.slack_cap || s.hi || !(model_.threshold_b > 0.0)) return false;
    const double slack = model_.threshold_a + model_.threshold_b * static_cast<double>(s.busy) - static_cast<double>(s.failed);
    if (!(slack > *options_.slack_cap)) return false;
    const double busy = (*options_.slack_cap - model_.threshold_a + static_cast<double>(s.failed)) / model_.threshold_b;
    s.busy = busy > 0.0 ? static_cast<std::uint32_t>(busy) : 0;
    s = canonical(s);
    return true;
  }

  // HI never compares the counters (HI -> LO resets them); LO merges equal slacks.
  [[nodiscard]] ChainState canonical(ChainState s) const {
    if (s.hi) {
      s.busy = 0;
      s.failed = 0;
    } else if (lumping_.enabled) {
      std::uint32_t t = s.busy / lumping_.busy_step;
      if (lumping_.failed_step > 0) t = std::min(t, s.failed / lumping_.failed_step);
      s.busy -= t * lumping_.busy_step;
      s.failed -= t * lumping_.failed_step;
    }
    return s;
  }

  const NodeModel& model_;
  ChainOptions options_;
  SlackLumping lumping_;
  std::vector<AttemptDistribution> attempts_;
  std::vector<std::uint32_t> sent_cap_;  // per buffer: the head transmission count is held here
  std::vector<bool> lumped_;             // per buffer: ... before its hazard is constant
  StateMap current_;
  StateMap next_;
  std::size_t peak_states_ = 0;
};

// Rounds after which the arrival pattern of the periodic buffers repeats; nullopt if longer than
// `limit`.
std::optional<std::int64_t> cycle_rounds(const NodeModel& model, std::int64_t limit) {
  const auto length = static_cast<std::int64_t>(model.table_length);
  std::int64_t ticks = length;
  for (const ArrivalStream& stream : model.arrivals) {
    if (stream.saturated || stream.period >= ArrivalStream::kNever) continue;
    ticks = std::lcm(ticks, stream.period);
    if (ticks / length > limit) return std::nullopt;
  }
  return ticks / length;
}

NodeStatistics statistics_of(const NodeModel& model, const Accumulator& acc, std::int64_t rounds) {
  NodeStatistics stats;
  const auto per_round = 1.0 / static_cast<double>(rounds);
  for (std::size_t b = 0; b < model.buffers.size(); ++b) {
    BufferStatistics buffer;
    buffer.saturated = model.arrivals[b].saturated;
    buffer.offered_per_round = acc.offered[b] * per_round;
    buffer.confirmed_per_round = acc.confirmed[b] * per_round;
    buffer.expired_per_round = acc.expired[b] * per_round;
    if (!buffer.saturated && acc.offered[b] > 0.0) {
      const double per_offered = 1.0 / acc.offered[b];
      buffer.latency = acc.latency[b];
      for (double& p : buffer.latency) p *= per_offered;
      buffer.confirmed = acc.confirmed[b] * per_offered;
      buffer.expired = acc.expired[b] * per_offered;
      buffer.flushed = acc.flushed[b] * per_offered;
      buffer.refused = acc.refused[b] * per_offered;
    }
    stats.buffers.push_back(std::move(buffer));
  }
  stats.hi_fraction = acc.hi * per_round;
  stats.switches_to_hi_per_round = acc.to_hi * per_round;
  stats.switches_to_lo_per_round = acc.to_lo * per_round;
  stats.idle_fraction = acc.idle * per_round;
  stats.failed_per_round = acc.failed * per_round;
  return stats;
}

}  // namespace

ChainResult solve_steady_state(const NodeModel& model, const ChainOptions& options) {
  ChainStepper stepper(model, options);
  ChainResult result;
  // The LO slack moves on a lattice of step 1 / busy_step and changes at every transmission, so a
  // node that never idles can alternate between lattice classes from round to round: the state
  // is compared after whole multiples of busy_step arrival cycles.
  const std::optional<std::int64_t> cycle = [&]() -> std::optional<std::int64_t> {
    const auto rounds = cycle_rounds(model, options.max_cycle_rounds);
    if (!rounds) return std::nullopt;
    return *rounds * static_cast<std::int64_t>(stepper.lattice_period());
  }();
  if (!cycle) {
    result.failure = fmt::format("the arrival pattern repeats only after more than {} rounds", options.max_cycle_rounds);
    return result;
  }
  result.cycle_rounds = *cycle;

  // Round 0 starts with the messages queued before the first own slot, in LO.
  ChainState initial;
  for (std::size_t b = 0; b < model.buffers.size(); ++b) {
    if (!model.arrivals[b].saturated) {
      initial.queued[b] = static_cast<std::uint32_t>(model.arrivals[b].queued_before(model.own_slot_tick(0)));
    }
  }
  stepper.start(initial);

  // Power iteration over whole cycles, accelerated by reduced rank extrapolation every `window`
  // cycles. An extrapolation is kept only if the cycle after it changes the distribution less
  // than the cycle before it did; otherwise (as when mass is still travelling, which no linear
  // extrapolation captures) the distribution goes back to where it was and extrapolations become
  // half as frequent. Convergence is always judged on a plain cycle: the distribution must come
  // back to itself within the tolerance, scaled by the observed contraction per cycle (an L1
  // change d with contraction c leaves the distribution within about d / (1 - c) of the fixed
  // point).
  std::size_t window = 12;
  const std::size_t buffers = model.buffers.size();
  StateBasis basis;
  std::vector<std::vector<double>> iterates{basis.vector_of(stepper.current())};
  std::optional<StateMap> before_extrapolation;
  double change_before_extrapolation = 0.0;
  double contraction = 0.0;
  double previous_change = -1.0;  // of the previous plain cycle; < 0 right after an extrapolation
  std::int64_t k = 0;
  double work = 0.0;
  for (;;) {
    if (k >= options.max_rounds) {
      result.failure = fmt::format("no steady state within {} rounds (change {:.3g} per cycle)", options.max_rounds, result.change);
      break;
    }
    if (work > options.max_state_steps) {
      result.failure = fmt::format("no steady state after {:.3g} state updates ({} rounds, change {:.3g} per cycle)", work, k,
                                   result.change);
      break;
    }
    const StateMap snapshot = stepper.current();
    work += static_cast<double>(snapshot.size()) * static_cast<double>(*cycle);
    Accumulator cycle_sums(buffers);
    for (std::int64_t i = 0; i < *cycle; ++i) stepper.step(k++, &cycle_sums);
    result.rounds = k;
    if (stepper.current().size() > options.max_states) {
      result.failure = fmt::format("more than {} states after {} rounds", options.max_states, k);
      break;
    }
    result.change = l1_distance(stepper.current(), snapshot);
    if (before_extrapolation) {
      const bool worse = !(result.change < change_before_extrapolation);
      if (worse) {
        // Back to the distribution before the extrapolation (same phase: a whole cycle later).
        stepper.replace(*before_extrapolation);
        window *= 2;
        before_extrapolation.reset();
        iterates.assign(1, basis.vector_of(stepper.current()));
        continue;
      }
      before_extrapolation.reset();
    }
    result.statistics = statistics_of(model, cycle_sums, *cycle);
    result.truncated_per_round = cycle_sums.truncated_max;
    result.capped_per_round = cycle_sums.capped_max;
    result.lumped_per_round = cycle_sums.lumped_max;
    const bool measured = previous_change >= 0.0;  // a contraction needs two plain cycles in a row
    if (measured && result.change > 0.0) {
      const double ratio = previous_change > 0.0 ? result.change / previous_change : 1.0;
      contraction = std::min(0.999999, std::max(contraction, ratio));
    }
    previous_change = result.change;
    if (measured && result.change < options.tolerance * (1.0 - contraction)) {
      result.converged = true;
      break;
    }
    iterates.push_back(basis.vector_of(stepper.current()));
    if (iterates.size() >= window + 2) {
      if (const auto extrapolated = reduced_rank_extrapolation(iterates)) {
        before_extrapolation = stepper.current();
        change_before_extrapolation = result.change;
        stepper.replace(basis, *extrapolated);
      }
      iterates.assign(1, basis.vector_of(stepper.current()));
      previous_change = -1.0;
      contraction = 0.0;
    }
  }
  result.peak_states = stepper.peak_states();
  return result;
}

ChainResult solve_isolated_groups(const NodeModel& model, const ChainOptions& options) {
  model.validate();
  ChainResult result;
  for (const ArrivalStream& stream : model.arrivals) {
    if (stream.saturated) fail("the no-backlog approximation needs periodic traffic, not saturated buffers");
  }
  const std::optional<std::int64_t> cycle = cycle_rounds(model, options.max_cycle_rounds);
  if (!cycle) {
    result.failure = fmt::format("the arrival pattern repeats only after more than {} rounds", options.max_cycle_rounds);
    return result;
  }
  result.cycle_rounds = *cycle;

  // One cycle of arrivals, late enough that every stream has started, grouped by tick.
  std::int64_t latest_first = 0;
  for (const ArrivalStream& stream : model.arrivals) latest_first = std::max(latest_first, stream.first_tick);
  const auto length = static_cast<std::int64_t>(model.table_length);
  const std::int64_t k0 = latest_first / length + 1;
  const std::int64_t begin = model.own_slot_tick(k0);
  const std::int64_t end = model.own_slot_tick(k0 + *cycle);
  std::map<std::int64_t, std::vector<std::size_t>> groups;  // tick -> buffers queued in it
  for (std::size_t b = 0; b < model.buffers.size(); ++b) {
    const ArrivalStream& stream = model.arrivals[b];
    for (std::int64_t i = stream.queued_before(begin); stream.queue_tick(i) < end; ++i) {
      groups[stream.queue_tick(i)].push_back(b);
    }
  }

  const std::size_t buffers = model.buffers.size();
  Accumulator sums(buffers);
  NodeModel isolated = model;
  for (const auto& [tick, members] : groups) {
    for (std::size_t b = 0; b < buffers; ++b) isolated.arrivals[b] = ArrivalStream::none();
    for (const std::size_t b : members) {
      isolated.arrivals[b] = ArrivalStream::single(tick);
      sums.offered[b] += 1.0;
    }
    ChainStepper stepper(isolated, options);
    stepper.start(ChainState{});
    // The round whose window [t_k, t_k+1) holds the group's tick finds the node idle and queues it.
    std::int64_t k = (tick - static_cast<std::int64_t>(model.own_slot) - 1) / length;
    stepper.step(k++, nullptr);
    const Key drained = pack(ChainState{});
    std::int64_t steps = 0;
    for (; steps < options.max_rounds; ++steps, ++k) {
      stepper.step(k, &sums);
      if (stepper.current().size() == 1 && stepper.current().get(drained) > 0.0) break;
    }
    result.rounds += steps;
    result.peak_states = std::max(result.peak_states, stepper.peak_states());
    if (steps == options.max_rounds) {
      result.failure = fmt::format("a busy period from tick {} did not end within {} rounds", tick, options.max_rounds);
      return result;
    }
  }
  // The drain rounds after each busy period count as idle above; idleness is what is left over.
  sums.idle = 0.0;
  result.statistics = statistics_of(model, sums, *cycle);
  double transmissions = result.statistics.failed_per_round;
  for (const BufferStatistics& b : result.statistics.buffers) transmissions += b.confirmed_per_round;
  result.statistics.idle_fraction = 1.0 - transmissions;
  result.truncated_per_round = sums.truncated_max;
  result.converged = true;
  return result;
}

}  // namespace mcswarm::analysis
