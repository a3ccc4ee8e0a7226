// How many transmissions a broadcast message needs before enough peers have acknowledged it.
//
// The protocol's delayed acknowledgements (reference behaviour 3.5-3.6) make one transmission of a
// message by node j count as acknowledged by peer i when two links work: j's frame reaches i in
// j's slot, and i's next frame, which carries bit j, reaches j before j's next own slot. With
// independent link draws (the medium keys every draw by tick, sender and receiver) that happens
// with probability q_i = PDR(j -> i) * PDR(i -> j), independently for every peer and every
// transmission. Acks accumulate across retransmissions of the same head, so a message that needs
// K distinct peers is confirmed after the first transmission r at which at least K peers have
// acked at least once. With M peers, peer i has not acked after r transmissions with probability
// x_i(r) = (1 - q_i)^r, and
//
//     P(T > r) = P(at least M - K + 1 of the M peers have not acked after r transmissions),
//
// a Poisson-binomial tail. For K = M (every peer, the paper's 9 of 9) this is
// 1 - prod_i (1 - (1 - q_i)^r); with every q_i = p^2 the first transmission succeeds with
// probability (p^2)^M, and T is the maximum of M independent geometric attempt counts.
//
// Everything here is +, -, * and / in a fixed order (no libm), so the numbers are the same bytes
// on every machine. Sums are arranged so that no term cancels: both tails of the Poisson binomial
// are accumulated separately, and P(T = r + 1) is taken from whichever tail is the smaller.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mcswarm/radio/frame.hpp"

namespace mcswarm::analysis {

/// The most peers these distributions take: every other node of the largest network.
inline constexpr std::size_t kMaxPeers = kMaxRadioNodes - 1;

/// P(T > r): the probability that a message needing `target_acks` of the peers is not yet
/// confirmed after `transmissions` transmissions, peer i acking each one with probability
/// `ack_probabilities[i]`. A closed form of cost O(peers * (transmissions + min(target_acks,
/// peers - target_acks + 1))), cheap enough for a controller's tick loop.
double unconfirmed_after(std::span<const double> ack_probabilities, std::uint32_t target_acks,
                         std::uint32_t transmissions);

/// The distribution of T, tabulated once: survival, probabilities and hazards for r = 0, 1, ...
/// until P(T > r) drops below 1e-30 (or 65536 transmissions; beyond the table the hazard is held at
/// its last value, which the hazard approaches geometrically).
class AttemptDistribution {
 public:
  /// Throws Error unless every probability is in [0, 1] and 1 <= target_acks <= peers.
  AttemptDistribution(std::vector<double> ack_probabilities, std::uint32_t target_acks);

  /// P(T > r); 1 for r = 0.
  [[nodiscard]] double survival(std::uint32_t r) const;
  /// P(T = r) for r >= 1.
  [[nodiscard]] double probability(std::uint32_t r) const;
  /// P(T = r + 1 | T > r): the chance that transmission r + 1 confirms a head already sent r times
  /// in vain. 0 if the message can never be confirmed.
  [[nodiscard]] double hazard(std::uint32_t r) const;
  /// E[T]; +infinity if fewer than target_acks peers can ever ack.
  [[nodiscard]] double mean() const;
  /// True if fewer than target_acks peers have a non-zero ack probability: T is infinite.
  [[nodiscard]] bool never_confirmed() const { return never_confirmed_; }

  [[nodiscard]] const std::vector<double>& ack_probabilities() const { return ack_probabilities_; }
  [[nodiscard]] std::uint32_t target_acks() const { return target_acks_; }
  /// The number of tabulated transmissions (survival(r) for r < size is exact).
  [[nodiscard]] std::uint32_t tabulated() const { return static_cast<std::uint32_t>(survival_.size()); }
  /// The smallest r from which on the hazard changes by less than 1e-12 of itself (over the
  /// table, and by construction beyond it): a head sent r or more times can be treated alike.
  [[nodiscard]] std::uint32_t constant_hazard_from() const { return constant_hazard_from_; }

 private:
  std::vector<double> ack_probabilities_;
  std::uint32_t target_acks_;
  bool never_confirmed_ = false;
  std::vector<double> survival_;  // survival_[r] = P(T > r)
  std::vector<double> pmf_;       // pmf_[r] = P(T = r + 1)
  double mean_ = 0.0;
  std::uint32_t constant_hazard_from_ = 0;
};

}  // namespace mcswarm::analysis
