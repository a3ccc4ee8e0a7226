#include "mcswarm/analysis/deadline_prediction.hpp"

#include <array>
#include <type_traits>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {
namespace {

// The transmissions that fit: attempt r goes out at w + (r - 1) L and is confirmed a round later.
std::uint32_t attempts_within(const DeadlinePrediction& settings, std::int64_t wait) {
  const std::int64_t spare = settings.deadline.count() - wait;
  return spare < 0 ? 0 : static_cast<std::uint32_t>(spare / static_cast<std::int64_t>(settings.table_length));
}

}  // namespace

double deadline_miss_after_wait(std::span<const double> ack_probabilities, const DeadlinePrediction& settings,
                                std::int64_t wait) {
  if (ack_probabilities.size() < settings.target_acks) return 1.0;
  return unconfirmed_after(ack_probabilities, settings.target_acks, attempts_within(settings, wait));
}

double deadline_miss(std::span<const double> ack_probabilities, const DeadlinePrediction& settings) {
  if (settings.table_length < 1) fail("the slot table needs at least one slot");
  if (ack_probabilities.size() < settings.target_acks) return 1.0;
  // r(w) changes at most once over w = 1..L: evaluate each distinct value once.
  const auto length = static_cast<std::int64_t>(settings.table_length);
  double sum = 0.0;
  std::int64_t w = 1;
  while (w <= length) {
    const std::uint32_t r = attempts_within(settings, w);
    std::int64_t same = w;
    while (same + 1 <= length && attempts_within(settings, same + 1) == r) ++same;
    sum += static_cast<double>(same - w + 1) * unconfirmed_after(ack_probabilities, settings.target_acks, r);
    w = same + 1;
  }
  return sum / static_cast<double>(length);
}

DistanceLaw distance_law(const LinkModel& link) {
  return std::visit(
      [&link](const auto& model) -> DistanceLaw {
        if constexpr (std::is_constructible_v<DistanceLaw, decltype(model)>) {
          return model;
        } else {
          fail("the deadline prediction needs a link model whose PDR depends on the distance only, not '{}'", link.name());
        }
      },
      link.alternative());
}

double delivery_probability(const DistanceLaw& law, double metres) {
  return std::visit([metres](const auto& model) { return model.delivery_probability(metres); }, law);
}

double predicted_deadline_miss(std::span<const double> peer_distances, const DistanceLaw& link,
                               const DeadlinePrediction& settings) {
  if (peer_distances.size() > kMaxPeers) fail("at most {} peers, not {}", kMaxPeers, peer_distances.size());
  std::array<double, kMaxPeers> q;  // the first `peers` are written, then read
  for (std::size_t i = 0; i < peer_distances.size(); ++i) {
    const double p = delivery_probability(link, peer_distances[i]);
    q[i] = p * p;
  }
  return deadline_miss(std::span<const double>(q.data(), peer_distances.size()), settings);
}

double no_backlog_miss(const NodeModel& node, std::size_t buffer, std::int64_t deadline) {
  node.validate();
  const ArrivalStream& stream = node.arrivals[buffer];
  if (stream.saturated) fail("a saturated buffer has no deadline to meet");
  const std::vector<double> q = node.ack_probabilities();
  const DeadlinePrediction settings{.deadline = Ticks(deadline), .table_length = node.table_length,
                                    .target_acks = node.buffers[buffer].target_acks};
  const std::vector<std::int64_t> waits = node.waits(buffer);
  double sum = 0.0;
  for (const std::int64_t wait : waits) sum += deadline_miss_after_wait(q, settings, wait);
  return sum / static_cast<double>(waits.size());
}

}  // namespace mcswarm::analysis
