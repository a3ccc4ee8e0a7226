#include "mcswarm/experiment/run.hpp"

#include <string>
#include <string_view>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/output_file.hpp"
#include "mcswarm/core/version.hpp"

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
    return make_run_record(config, run_experiment(config));
  };
}

Simulation run_experiment(const ExperimentConfig& config, const RunOptions& options) {
  Simulation simulation(config);
  // The trace goes to its file while the run goes on (a temporary, moved into place at the end,
  // so an interrupted or failed run leaves no partial trace).
  std::optional<OutputFile> trace_file;
  std::optional<TraceRecorder> recorder;
  if (options.trace) {
    trace_file.emplace(options.trace->path, "trace file");
    recorder.emplace(simulation.spec(), make_trace_header(config, options.trace->config_text),
                     [&trace_file](std::string_view bytes) { trace_file->write(bytes); }, options.trace->settings);
  }
  const auto observe = [&] {
    if (recorder) recorder->observe(simulation.spec(), simulation.state());
    if (options.observer) options.observer(simulation);
  };
  observe();
  const Tick end(config.duration.count());
  while (simulation.now() < end) {
    simulation.step();
    observe();
  }
  if (recorder) {
    MCSWARM_ASSERT(recorder->complete(), "the trace recorder saw the run to its end");
    trace_file->commit();
  }
  return simulation;
}

TraceHeader make_trace_header(const ExperimentConfig& config, std::string config_text) {
  TraceHeader header;
  header.program_version = std::string(program_version());
  header.seed = config.seed;
  header.config_text = std::move(config_text);
  header.policy = cohesion_policy_name(config.cohesion);
  header.link_k = link_k(config.link);
  return header;
}

}  // namespace mcswarm
