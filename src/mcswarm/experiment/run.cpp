#include "mcswarm/experiment/run.hpp"

namespace mcswarm {

RunSummary summarise(const Simulation& simulation) {
  RunSummary summary;
  std::uint64_t hi_ticks = 0;
  for (const MacProtocol& mac : simulation.state().macs) {
    const MacCounters& counters = mac.counters();
    hi_ticks += counters.ticks_in_hi;
    summary.switches_to_hi += counters.switches_to_hi;
    summary.messages_sent += counters.payload_frames_sent;
    summary.messages_confirmed += counters.messages_confirmed;
    summary.messages_expired += counters.messages_expired;
  }
  const auto robot_ticks = static_cast<double>(simulation.state().macs.size()) * static_cast<double>(simulation.now().count());
  summary.hi_time_fraction = robot_ticks > 0 ? static_cast<double>(hi_ticks) / robot_ticks : 0.0;
  return summary;
}

std::optional<double> coverage_at(const std::vector<SecondSample>& series, int second) {
  if (second < 1 || static_cast<std::size_t>(second) > series.size()) return std::nullopt;
  return series[static_cast<std::size_t>(second) - 1].coverage;
}

RunRecord make_run_record(const ExperimentConfig& config, const Simulation& simulation) {
  RunRecord record;
  record.policy = cohesion_policy_name(config.cohesion);
  record.k = link_k(config.link);
  record.seed = config.seed;
  record.series = simulation.series();
  return record;
}

RunFunction make_run_function(ConfigSource source) {
  return [source = std::move(source)](const RunSpec& spec) {
    const ExperimentConfig config = parse_config(source, spec.assignments);
    Simulation simulation(config);
    simulation.run();
    return make_run_record(config, simulation);
  };
}

}  // namespace mcswarm
