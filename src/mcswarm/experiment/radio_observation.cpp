#include "mcswarm/experiment/radio_observation.hpp"

#include <cmath>

#include "mcswarm/core/error.hpp"

namespace mcswarm {

analysis::Observation observe_radio_experiment(const RadioExperimentConfig& config, Ticks warmup, Ticks deadline_margin) {
  if (warmup.count() < 0 || config.duration <= warmup + deadline_margin) {
    fail("a run of {} ticks is too short for a warm-up of {} and a deadline margin of {} ticks", config.duration.count(),
         warmup.count(), deadline_margin.count());
  }
  const RadioExperimentReport full = run_radio_experiment(config);
  RadioExperimentConfig head_config = config;
  head_config.duration = warmup;
  const std::optional<RadioExperimentReport> head =
      warmup.count() > 0 ? std::optional<RadioExperimentReport>(run_radio_experiment(head_config)) : std::nullopt;

  analysis::Observation observed;
  observed.first_tick = warmup.count() + 1;
  observed.last_tick = (config.duration - deadline_margin).count();
  observed.messages.reserve(full.messages.size());
  for (const RadioMessage& m : full.messages) {
    observed.messages.push_back({.sender = m.sender, .buffer = m.buffer, .queued = m.queued.count(),
                                 .confirmed = m.confirmed ? std::optional<std::int64_t>(m.confirmed->count()) : std::nullopt});
  }
  const auto span = static_cast<double>((config.duration - warmup).count());
  for (std::size_t j = 0; j < full.nodes.size(); ++j) {
    // hi_fraction = ticks in HI / ticks, so the products are whole numbers up to rounding.
    double hi_ticks = std::round(full.nodes[j].hi_fraction * static_cast<double>(config.duration.count()));
    if (head) hi_ticks -= std::round(head->nodes[j].hi_fraction * static_cast<double>(warmup.count()));
    observed.hi_fraction.push_back(hi_ticks / span);
  }
  for (const BufferReport& b : full.buffers) {
    const double offered = static_cast<double>(b.counters.queued + b.counters.refused);
    observed.refused.push_back(offered > 0.0 ? static_cast<double>(b.counters.refused) / offered : 0.0);
  }
  return observed;
}

}  // namespace mcswarm
