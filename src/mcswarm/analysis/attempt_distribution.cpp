#include "mcswarm/analysis/attempt_distribution.hpp"

#include <array>
#include <limits>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {
namespace {

constexpr double kNegligibleSurvival = 1e-30;
constexpr std::uint32_t kMaxTabulated = 65536;

// The two tails of the number of peers that have not acked, given each peer's probability
// `unacked[i]` of not having acked: confirmed = P(count <= peers - target_acks), unconfirmed =
// P(count > peers - target_acks). A dynamic programme over the peers in which every term is a
// product of probabilities, so neither tail is computed as 1 minus the other. It counts whichever
// side needs the shorter table: the un-acked peers up to the `peers - target_acks` a confirmation
// tolerates (9 of 9 peers: none), or the acked ones up to target_acks - 1 (9 of 999), so its cost
// is peers * (1 + the smaller of the two), at most peers * (1 + (peers - 1) / 2).
struct Tails {
  double confirmed = 0.0;
  double unconfirmed = 0.0;
};

Tails ack_tails(std::span<const double> unacked, std::uint32_t target_acks) {
  MCSWARM_ASSERT(unacked.size() <= kMaxPeers && target_acks >= 1 && target_acks <= unacked.size(),
                 "1 <= target_acks <= peers <= kMaxPeers");
  const std::size_t allowed = unacked.size() - target_acks;  // un-acked peers a confirmation tolerates
  const bool count_acked = target_acks - 1 < allowed;
  const std::size_t cap = count_acked ? target_acks - 1 : allowed;  // allowed + target_acks - 1 = peers - 1
  std::array<double, kMaxPeers / 2 + 1> count;  // count[c] = P(c peers (un-)acked so far), c <= cap
  count[0] = 1.0;
  for (std::size_t c = 1; c <= cap; ++c) count[c] = 0.0;
  double overflow = 0.0;  // P(more than `cap` (un-)acked so far)
  for (const double x : unacked) {
    const double counted = count_acked ? 1.0 - x : x;
    const double not_counted = count_acked ? x : 1.0 - x;
    overflow += count[cap] * counted;
    for (std::size_t c = cap; c >= 1; --c) count[c] = count[c] * not_counted + count[c - 1] * counted;
    count[0] *= not_counted;
  }
  double at_most_cap = 0.0;
  for (std::size_t c = 0; c <= cap; ++c) at_most_cap += count[c];
  return count_acked ? Tails{.confirmed = overflow, .unconfirmed = at_most_cap}
                     : Tails{.confirmed = at_most_cap, .unconfirmed = overflow};
}

void check_inputs(std::span<const double> ack_probabilities, std::uint32_t target_acks) {
  if (ack_probabilities.empty() || ack_probabilities.size() > kMaxPeers) {
    fail("an attempt distribution needs 1..{} peers, not {}", kMaxPeers, ack_probabilities.size());
  }
  if (target_acks < 1 || target_acks > ack_probabilities.size()) {
    fail("target acks must be in 1..{} (the number of peers), not {}", ack_probabilities.size(), target_acks);
  }
  for (std::size_t i = 0; i < ack_probabilities.size(); ++i) {
    const double q = ack_probabilities[i];
    if (!(q >= 0.0 && q <= 1.0)) fail("ack probability of peer {} must be in [0, 1], not {}", i, q);
  }
}

}  // namespace

double unconfirmed_after(std::span<const double> ack_probabilities, std::uint32_t target_acks,
                         std::uint32_t transmissions) {
  check_inputs(ack_probabilities, target_acks);
  if (transmissions == 0) return 1.0;  // nothing sent, nothing confirmed (what the tails give too)
  std::array<double, kMaxPeers> unacked;  // the first `peers` are written, then read
  for (std::size_t i = 0; i < ack_probabilities.size(); ++i) {
    double x = 1.0;
    for (std::uint32_t r = 0; r < transmissions; ++r) x *= 1.0 - ack_probabilities[i];
    unacked[i] = x;
  }
  return ack_tails(std::span<const double>(unacked.data(), ack_probabilities.size()), target_acks).unconfirmed;
}

AttemptDistribution::AttemptDistribution(std::vector<double> ack_probabilities, std::uint32_t target_acks)
    : ack_probabilities_(std::move(ack_probabilities)), target_acks_(target_acks) {
  check_inputs(ack_probabilities_, target_acks_);
  std::uint32_t able = 0;
  for (const double q : ack_probabilities_) able += q > 0.0 ? 1 : 0;
  survival_.push_back(1.0);
  if (able < target_acks_) {
    never_confirmed_ = true;
    mean_ = std::numeric_limits<double>::infinity();
    return;
  }
  const std::size_t peers = ack_probabilities_.size();
  std::vector<double> unacked(peers, 1.0);
  double confirmed_before = 0.0;  // P(T <= r)
  while (survival_.size() < kMaxTabulated) {
    for (std::size_t i = 0; i < peers; ++i) unacked[i] *= 1.0 - ack_probabilities_[i];
    const Tails next = ack_tails(unacked, target_acks_);
    const double survival_before = survival_.back();
    // P(T = r + 1) from the smaller tail, where the difference does not cancel.
    pmf_.push_back(survival_before <= 0.5 ? survival_before - next.unconfirmed : next.confirmed - confirmed_before);
    survival_.push_back(next.unconfirmed);
    confirmed_before = next.confirmed;
    if (next.unconfirmed < kNegligibleSurvival) break;
  }
  for (const double s : survival_) mean_ += s;
  for (std::size_t r = pmf_.size() - 1; r > 0; --r) {
    const double h = hazard(static_cast<std::uint32_t>(r));
    const double before = hazard(static_cast<std::uint32_t>(r - 1));
    const double change = h > before ? h - before : before - h;
    if (change > 1e-12 * h) {
      constant_hazard_from_ = static_cast<std::uint32_t>(r);
      break;
    }
  }
  const double last_hazard = hazard(static_cast<std::uint32_t>(pmf_.size()));
  mean_ += survival_.back() * (1.0 - last_hazard) / last_hazard;  // geometric tail beyond the table
}

double AttemptDistribution::survival(std::uint32_t r) const {
  if (never_confirmed_) return 1.0;
  if (r < survival_.size()) return survival_[r];
  // Beyond the table the hazard is constant: a geometric tail.
  double s = survival_.back();
  const double keep = 1.0 - hazard(r);
  for (std::size_t i = survival_.size() - 1; i < r && s > 0.0; ++i) s *= keep;
  return s;
}

double AttemptDistribution::probability(std::uint32_t r) const {
  MCSWARM_ASSERT(r >= 1, "a message needs at least one transmission");
  if (never_confirmed_) return 0.0;
  if (r - 1 < pmf_.size()) return pmf_[r - 1];
  return survival(r - 1) * hazard(r - 1);
}

double AttemptDistribution::hazard(std::uint32_t r) const {
  if (never_confirmed_) return 0.0;
  const std::size_t i = r < pmf_.size() ? r : pmf_.size() - 1;
  return pmf_[i] / survival_[i];
}

double AttemptDistribution::mean() const { return mean_; }

}  // namespace mcswarm::analysis
