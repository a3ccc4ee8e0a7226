// Bursty losses: a two-state Gilbert-Elliott channel per link pair on top of the paper's PDR law.
//
// Each unordered pair of nodes {i, j} is, at every tick, in a good or a bad state (one state for
// both directions, as a fade affects frames and acks alike). In the good state the PDR is the
// paper's law of the distance, PDR_good(d) (distance_links.hpp, with this model's `good`
// settings); in the bad state it is bad_pdr_factor * PDR_good(d) (0 by default: nothing gets
// through during a burst). The state alternates in sojourns whose lengths in ticks are geometric,
//
//     P(L = k) = (1 - q)^(k - 1) q,  k = 1, 2, ...,   q = 1 / (mean sojourn in ticks),
//
// with the mean mean_good_s or mean_bad_s (in seconds; 1 s = 100 ticks): this is the Markov chain
// that leaves the good state with probability 1 / mean_good and the bad one with 1 / mean_bad in
// every tick. The first sojourn starts at tick 1 in the bad state with the stationary probability
// mean_bad / (mean_good + mean_bad); so the long-run PDR is
// PDR_good(d) * (1 - (1 - bad_pdr_factor) * mean_bad / (mean_good + mean_bad)).
//
// Determinism: sojourn k of pair p has length 1 + floor(ln(u) / ln(1 - q)) (logarithms from
// radio_math.hpp, the same bits on every machine) with u a keyed uniform from
// (seed, kGilbertElliott, p, k) (the initial state from (seed, kGilbertElliott, p, 0, 1)), so
// the state at any tick is a function of the seed alone. The channel keeps each pair's current
// sojourn and advances it lazily to the tick asked (and restarts from sojourn 0 if asked about an
// earlier tick), so the answers depend neither on how often nor in which order it is asked; the
// kept sojourns (24 bytes per pair, n (n - 1) / 2 pairs) are the run's state, copied with it.
#pragma once

#include <memory>
#include <string_view>

#include "mcswarm/radio/distance_links.hpp"
#include "mcswarm/radio/link_channel.hpp"

namespace mcswarm {

struct GilbertElliottLink {
  static constexpr std::string_view kName = "gilbert-elliott";

  PaperLinkModel good{};        ///< the good state's PDR (keys as for the paper's model: pdr_max, d0, k or dropoff_factor)
  double bad_pdr_factor = 0.0;  ///< the bad state's PDR as a fraction of the good state's, in [0, 1]
  double mean_good_s = 10.0;    ///< mean time in the good state, s, >= 0.01 (one tick)
  double mean_bad_s = 0.5;      ///< mean burst length (time in the bad state), s, >= 0.01

  /// The long-run fraction of ticks a pair spends in the bad state.
  [[nodiscard]] double bad_fraction() const { return mean_bad_s / (mean_good_s + mean_bad_s); }
  /// Throws Error naming `key_path` and the field.
  void validate(std::string_view key_path) const;
  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const;
};

}  // namespace mcswarm
