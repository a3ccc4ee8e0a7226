#include "mcswarm/radio/gilbert_elliott_link.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"
#include "mcswarm/radio/radio_math.hpp"
#include "mcswarm/radio/settings_checks.hpp"

namespace mcswarm {

void GilbertElliottLink::validate(std::string_view key_path) const {
  good.validate(key_path);
  checks::probability(bad_pdr_factor, key_path, "bad_pdr_factor");
  const double one_tick = 1.0 / static_cast<double>(kTicksPerSecond);
  if (!(std::isfinite(mean_good_s) && mean_good_s >= one_tick)) {
    fail("{}.mean_good_s must be a finite number of seconds >= {} (one tick), not {}", key_path, one_tick, mean_good_s);
  }
  if (!(std::isfinite(mean_bad_s) && mean_bad_s >= one_tick)) {
    fail("{}.mean_bad_s must be a finite number of seconds >= {} (one tick), not {}", key_path, one_tick, mean_bad_s);
  }
}

namespace {

class GilbertElliottChannel final : public LinkChannel {
 public:
  GilbertElliottChannel(const GilbertElliottLink& model, const LinkEnvironment& environment)
      : model_(model),
        seed_(environment.seed),
        node_count_(environment.node_count),
        log_stay_{radio_math::det_log1p(-1.0 / (model.mean_good_s * kTicksPerSecond)),
                  radio_math::det_log1p(-1.0 / (model.mean_bad_s * kTicksPerSecond))},
        pairs_(environment.node_count < 2 ? 0 : environment.node_count * (environment.node_count - 1) / 2) {}

  void delivery_probabilities(Tick t, NodeId sender, std::span<const Vec2> positions, std::span<double> pdr) override {
    MCSWARM_ASSERT(pdr.size() == positions.size() && sender.index() < positions.size(), "one PDR per node");
    const std::size_t s = sender.index();
    for (std::size_t r = 0; r < positions.size(); ++r) pdr[r] = r == s ? 0.0 : link_pdr(t, s, r, positions);
  }
  double delivery_probability(Tick t, NodeId from, NodeId to, std::span<const Vec2> positions) override {
    return link_pdr(t, from.index(), to.index(), positions);
  }
  [[nodiscard]] std::unique_ptr<LinkChannel> clone() const override {
    return std::make_unique<GilbertElliottChannel>(*this);
  }

 private:
  /// One pair's current sojourn: ticks [first, last] in state `bad`.
  struct Sojourn {
    std::uint32_t index = kNotStarted;
    bool bad = false;
    std::int64_t first = 0;
    std::int64_t last = -1;
  };
  static constexpr std::uint32_t kNotStarted = std::numeric_limits<std::uint32_t>::max();

  double link_pdr(Tick t, std::size_t a, std::size_t b, std::span<const Vec2> positions) {
    const double good = model_.good.delivery_probability(std::sqrt(squared_norm(positions[b] - positions[a])));
    return in_bad_state(t, std::min(a, b), std::max(a, b)) ? model_.bad_pdr_factor * good : good;
  }

  bool in_bad_state(Tick t, std::size_t lo, std::size_t hi) {
    MCSWARM_ASSERT(t.count() >= 1 && lo < hi && hi < node_count_, "a pair of distinct nodes, from tick 1");
    // Pairs (lo, hi) with lo < hi in row-major order of the upper triangle.
    const std::size_t index = lo * node_count_ - lo * (lo + 1) / 2 + (hi - lo - 1);
    const std::uint64_t pair = lo * node_count_ + hi;
    Sojourn& sojourn = pairs_[index];
    if (sojourn.index == kNotStarted || t.count() < sojourn.first) {
      sojourn.index = 0;
      sojourn.bad = counter_uniform(stream_key(seed_, StreamKind::kGilbertElliott, pair, 0, 1)) < model_.bad_fraction();
      sojourn.first = 1;
      sojourn.last = length(pair, 0, sojourn.bad);
    }
    while (t.count() > sojourn.last) {
      ++sojourn.index;
      sojourn.bad = !sojourn.bad;
      sojourn.first = sojourn.last + 1;
      sojourn.last = sojourn.first + length(pair, sojourn.index, sojourn.bad) - 1;
    }
    return sojourn.bad;
  }

  /// Sojourn `index` of `pair`, in state `bad`: geometric on 1, 2, ... by inversion of a keyed draw.
  [[nodiscard]] std::int64_t length(std::uint64_t pair, std::uint32_t index, bool bad) const {
    const double log_stay = log_stay_[bad ? 1 : 0];
    if (log_stay == -std::numeric_limits<double>::infinity()) return 1;  // a mean of one tick
    const double u = 1.0 - counter_uniform(stream_key(seed_, StreamKind::kGilbertElliott, pair, index));  // (0, 1]
    return 1 + static_cast<std::int64_t>(std::floor(radio_math::det_log(u) / log_stay));
  }

  GilbertElliottLink model_;
  std::uint64_t seed_;
  std::size_t node_count_;
  std::array<double, 2> log_stay_;  // ln(1 - q) in the good and the bad state
  std::vector<Sojourn> pairs_;
};

}  // namespace

std::unique_ptr<LinkChannel> GilbertElliottLink::make_channel(const LinkEnvironment& environment) const {
  return std::make_unique<GilbertElliottChannel>(*this, environment);
}

}  // namespace mcswarm
