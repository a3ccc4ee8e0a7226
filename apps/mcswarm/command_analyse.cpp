// `mcswarm analyse`: the timing analysis of the mixed-criticality MAC for static nodes
// (src/mcswarm/analysis, docs/analysis.md): per buffer the latency distribution, its percentiles
// and the deadline-miss probability, per node the time in HI; the deterministic bounds under a
// fault model with the worst-case injector run against the real MAC; optionally the same network
// simulated by the radio experiment for comparison; and --find, which inverts the analysis.
//
// The network is the one `mcswarm radio` would run: the link model and MAC settings from the
// config (or the built-in paper config), nodes from --layout/--spacing/--positions, traffic of
// the radio experiment (every node queues one message per buffer and period, node i first at
// 1 + floor(i P / N)).
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "config_options.hpp"
#include "mcswarm/analysis/boundary_search.hpp"
#include "mcswarm/analysis/deadline_prediction.hpp"
#include "mcswarm/analysis/fault_injector.hpp"
#include "mcswarm/analysis/fault_model.hpp"
#include "mcswarm/analysis/fault_scenario.hpp"
#include "mcswarm/analysis/network_analysis.hpp"
#include "mcswarm/analysis/rules_calibration.hpp"
#include "mcswarm/analysis/simulation_comparison.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"
#include "mcswarm/experiment/radio_observation.hpp"

namespace mcswarm::cli {
namespace {

using namespace mcswarm::analysis;
using Json = nlohmann::ordered_json;

struct AnalyseOptions {
  ConfigOptions config;
  std::optional<std::size_t> nodes;
  std::string layout = "line";
  double spacing = 0.5;
  double radius = 1.0;
  std::string positions_file;
  std::optional<double> k;
  std::vector<std::string> buffers;  // NAME:CRIT:TTL:ACKS:PERIOD, as `mcswarm radio --buffer`
  std::vector<std::int64_t> periods;
  bool saturated = false;
  std::optional<std::int64_t> deadline;
  bool approximation = false;
  bool json = false;

  std::string find;
  double miss = 1e-3;
  std::string target;

  std::uint32_t faults_lo = 0;
  std::uint32_t faults_hi = 0;
  std::int64_t window = 100;

  double simulate_s = 0.0;
  double warmup_s = 60.0;
  std::uint64_t seed = 1;
  std::uint64_t runs = 1;
  std::size_t calibrate = 0;

  CLI::Option* layout_option = nullptr;
  CLI::Option* spacing_option = nullptr;
  CLI::Option* radius_option = nullptr;
};

// Everything the analysis of one network needs, as read from the config and the flags.
struct Setup {
  std::string layout;                   // "line", "grid", "circle" or "file"
  std::size_t nodes = 10;
  LinkModel link;
  MixedCriticalitySettings mac;
  std::vector<BufferTraffic> traffic;
  std::vector<Vec2> positions;

  [[nodiscard]] std::size_t table_length() const { return mac.slot_table.empty() ? nodes : mac.slot_table.length; }
  [[nodiscard]] NetworkModel network() const {
    return {.pdr = DeliveryMatrix::from_positions(positions, link), .mac = mac, .traffic = traffic};
  }
  [[nodiscard]] std::vector<Vec2> layout_with(double spacing, double radius) const {
    if (layout == "grid") return grid_layout(nodes, spacing);
    if (layout == "circle") return circle_layout(nodes, radius);
    return line_layout(nodes, spacing);
  }
};

Setup make_setup(const AnalyseOptions& o) {
  Setup setup;
  const bool from_file = !o.positions_file.empty();
  setup.layout = from_file && o.layout_option->count() == 0 ? "file" : o.layout;
  if (setup.layout == "file" && !from_file) fail("--layout file needs --positions FILE");
  if (setup.layout != "file" && from_file) fail("--positions applies only to --layout file");
  if (o.spacing_option->count() > 0 && setup.layout != "line" && setup.layout != "grid") {
    fail("--spacing applies only to --layout line or grid");
  }
  if (o.radius_option->count() > 0 && setup.layout != "circle") fail("--radius applies only to --layout circle");
  if (!(o.spacing > 0.0 && std::isfinite(o.spacing))) fail("--spacing must be a distance > 0 m, not {}", o.spacing);
  if (!(o.radius > 0.0 && std::isfinite(o.radius))) fail("--radius must be a distance > 0 m, not {}", o.radius);
  if (from_file) setup.positions = read_positions_csv(o.positions_file);

  ConfigSource source = o.config.source();
  setup.nodes = from_file ? setup.positions.size() : o.nodes.value_or(0);
  if (from_file && o.nodes && *o.nodes != setup.nodes) {
    fail("--nodes {} but {} has {} positions", *o.nodes, o.positions_file, setup.positions.size());
  }
  // The config's buffers are checked against the node count, unless --buffer replaces them (then
  // the replacements are checked below).
  if (setup.nodes > 0 && o.buffers.empty()) source.overrides.push_back({"arena.robot_count", static_cast<std::int64_t>(setup.nodes)});
  if (o.k) source.overrides.push_back({"radio.link.k", *o.k});
  const ExperimentConfig config = parse_config(source);
  if (setup.nodes == 0) setup.nodes = static_cast<std::size_t>(config.arena.robot_count);
  if (!from_file) setup.positions = setup.layout_with(o.spacing, o.radius);
  setup.link = config.link;
  const auto* mixed = std::get_if<MixedCriticalitySettings>(&config.mac);
  if (mixed == nullptr) fail("radio.mac.protocol: the analysis is of the mixed-criticality MAC, not {}", mac_name(config.mac));
  setup.mac = *mixed;

  if (!o.buffers.empty()) {
    if (!o.periods.empty()) fail("--period applies only without --buffer (a --buffer spec has its own period)");
    setup.mac.buffers.clear();
    for (const std::string& spec : o.buffers) {
      const TrafficBuffer t = parse_traffic_buffer(spec, setup.nodes);
      setup.mac.buffers.push_back(t.settings);
      setup.traffic.push_back({.saturated = o.saturated, .period = t.period});
    }
  } else {
    const std::size_t count = setup.mac.buffers.size();
    if (o.periods.size() > 1 && o.periods.size() != count) {
      fail("--period: give one period for every buffer or one for all ({} buffers), not {}", count, o.periods.size());
    }
    for (std::size_t b = 0; b < count; ++b) {
      const std::int64_t period = o.periods.empty() ? 100 : o.periods[o.periods.size() == 1 ? 0 : b];
      if (period < 1) fail("--period must be at least 1 tick, not {}", period);
      setup.traffic.push_back({.saturated = o.saturated, .period = Ticks(period)});
    }
  }
  setup.mac.validate(setup.nodes);
  return setup;
}

std::int64_t deadline_of(const AnalyseOptions& o, const BufferSettings& buffer) {
  if (o.deadline) return *o.deadline;
  return buffer.ttl ? buffer.ttl->count() : -1;  // -1: no deadline to report
}

std::string ticks_or_dash(std::int64_t ticks) { return ticks < 0 ? "-" : fmt::format("{}", ticks); }
std::string probability_text(double p) { return p == 0.0 ? "0" : fmt::format("{:.4g}", p); }

std::string describe_network(const Setup& s, const AnalyseOptions& o) {
  std::string where = s.layout == "file" ? fmt::format("from {}", o.positions_file)
                      : s.layout == "circle" ? fmt::format("circle, radius {} m", o.radius)
                                             : fmt::format("{}, {} m apart", s.layout, o.spacing);
  std::string traffic;
  for (std::size_t b = 0; b < s.traffic.size(); ++b) {
    traffic += fmt::format("{}{} {}", b == 0 ? "" : ", ", s.mac.buffers[b].name,
                           s.traffic[b].saturated ? "saturated" : fmt::format("every {} ticks", s.traffic[b].period.count()));
  }
  return fmt::format("{} nodes ({}), link {}, MAC mixed-criticality (switch when failed > {} + {} busy, expiry {}); traffic: {}",
                     s.nodes, where, describe_link(s.link), s.mac.threshold_a, s.mac.threshold_b, to_string(s.mac.expiry), traffic);
}

// --- probabilistic analysis ------------------------------------------------------------------

Json analysis_json(const Setup& setup, const NetworkAnalysis& a, const AnalyseOptions& o) {
  Json buffers = Json::array();
  for (const BufferAnalysis& b : a.buffers) {
    const std::int64_t deadline = deadline_of(o, b.settings);
    buffers.push_back({{"name", b.name},
                       {"criticality", b.settings.criticality == Criticality::kHi ? "hi" : "lo"},
                       {"ttl_ticks", b.settings.ttl ? Json(b.settings.ttl->count()) : Json("never")},
                       {"target_acks", b.settings.target_acks},
                       {"saturated", b.traffic.saturated},
                       {"period_ticks", b.traffic.period.count()},
                       {"deadline_ticks", deadline < 0 ? Json(nullptr) : Json(deadline)},
                       {"miss_probability", deadline < 0 ? Json(nullptr) : Json(b.miss_probability(deadline))},
                       {"confirmed", b.confirmed},
                       {"expired", b.expired},
                       {"flushed", b.flushed},
                       {"refused", b.refused},
                       {"unbounded", b.unbounded},
                       {"mean_latency_ticks", b.mean_latency},
                       {"p50", b.p50},
                       {"p95", b.p95},
                       {"p99", b.p99},
                       {"p999", b.p999},
                       {"latency_pmf", b.latency}});
  }
  Json nodes = Json::array();
  for (std::size_t j = 0; j < a.nodes.size(); ++j) {
    const NodeAnalysis& n = a.nodes[j];
    Json per_buffer = Json::array();
    for (std::size_t b = 0; b < n.statistics.buffers.size(); ++b) {
      const std::int64_t deadline = deadline_of(o, a.buffers[b].settings);
      const BufferStatistics& s = n.statistics.buffers[b];
      per_buffer.push_back({{"backlogged", n.backlogged[b] || s.saturated},
                            {"mean_attempts", std::isfinite(n.mean_attempts[b]) ? Json(n.mean_attempts[b]) : Json(nullptr)},
                            {"miss_probability", deadline < 0 ? Json(nullptr)
                                                              : Json(n.backlogged[b] ? 1.0 : s.miss_probability(deadline))},
                            {"confirmed", s.confirmed},
                            {"expired", s.expired},
                            {"latency_pmf", s.latency}});
    }
    nodes.push_back({{"x", setup.positions[j].x},
                     {"y", setup.positions[j].y},
                     {"method", to_string(n.method)},
                     {"note", n.note},
                     {"load", std::isfinite(n.load) ? Json(n.load) : Json(nullptr)},
                     {"hi_fraction", n.statistics.hi_fraction},
                     {"switches_to_hi_per_round", n.statistics.switches_to_hi_per_round},
                     {"rounds", n.chain.rounds},
                     {"states", n.chain.peak_states},
                     {"truncated_per_round", n.chain.truncated_per_round},
                     {"buffers", std::move(per_buffer)}});
  }
  return {{"exact", a.exact},
          {"hi_fraction", a.hi_fraction},
          {"switches_to_hi_per_round", a.switches_to_hi_per_round},
          {"buffers", std::move(buffers)},
          {"nodes", std::move(nodes)}};
}

void print_analysis(const Setup& setup, const NetworkAnalysis& a, const AnalyseOptions& o) {
  fmt::print("Per buffer, all nodes (latency: queueing -> confirmed by enough peers, in ticks of 10 ms, of the confirmed\n"
             "messages; miss: not confirmed within the deadline, i.e. late, expired, flushed, refused or unbounded):\n");
  fmt::print("  {:<10} {:>4} {:>5} {:>4} {:>6} {:>8} {:>10} {:>9} {:>8} {:>8} {:>8} {:>9} {:>7} {:>5} {:>5} {:>5} {:>6}\n", "buffer",
             "crit", "ttl", "acks", "period", "deadline", "P(miss)", "confirmed", "expired", "flushed", "refused", "unbounded",
             "mean", "p50", "p95", "p99", "p99.9");
  for (std::size_t b = 0; b < a.buffers.size(); ++b) {
    const BufferAnalysis& x = a.buffers[b];
    const std::int64_t deadline = deadline_of(o, x.settings);
    const bool any = x.confirmed > 0.0;
    fmt::print("  {:<10} {:>4} {:>5} {:>4} {:>6} {:>8} {:>10} {:>9.5f} {:>8.5f} {:>8.5f} {:>8.5f} {:>9.3f} {:>7} {:>5} {:>5} {:>5} {:>6}\n",
               x.name, x.settings.criticality == Criticality::kHi ? "hi" : "lo",
               x.settings.ttl ? fmt::format("{}", x.settings.ttl->count()) : "never", x.settings.target_acks,
               x.traffic.saturated ? "sat" : fmt::format("{}", x.traffic.period.count()), ticks_or_dash(deadline),
               deadline < 0 ? "-" : probability_text(x.miss_probability(deadline)), x.confirmed, x.expired, x.flushed, x.refused,
               x.unbounded, any ? fmt::format("{:.2f}", x.mean_latency) : "-", ticks_or_dash(any ? x.p50 : -1),
               ticks_or_dash(any ? x.p95 : -1), ticks_or_dash(any ? x.p99 : -1), ticks_or_dash(any ? x.p999 : -1));
  }
  fmt::print("\nPer node (load: transmissions per round needed without expiry; method: exact chain, exact with overloaded\n"
             "buffers always backlogged, or the no-backlog approximation):\n");
  std::string header = fmt::format("  {:>4} {:>8} {:>8} {:<17} {:>6} {:>9} {:>12}", "node", "x (m)", "y (m)", "method", "load",
                                   "HI frac", "to HI/round");
  for (const BufferAnalysis& x : a.buffers) header += fmt::format(" {:>14}", fmt::format("miss {}", x.name.substr(0, 9)));
  fmt::print("{}\n", header);
  for (std::size_t j = 0; j < a.nodes.size(); ++j) {
    const NodeAnalysis& n = a.nodes[j];
    std::string line = fmt::format("  {:>4} {:>8.3f} {:>8.3f} {:<17} {:>6.3f} {:>9.5f} {:>12.6f}", j, setup.positions[j].x,
                                   setup.positions[j].y, to_string(n.method), n.load, n.statistics.hi_fraction,
                                   n.statistics.switches_to_hi_per_round);
    for (std::size_t b = 0; b < a.buffers.size(); ++b) {
      const std::int64_t deadline = deadline_of(o, a.buffers[b].settings);
      const double miss = n.backlogged[b] ? 1.0 : n.statistics.buffers[b].miss_probability(deadline);
      line += fmt::format(" {:>14}", deadline < 0 ? (n.backlogged[b] ? "backlogged" : "-") : probability_text(miss));
    }
    fmt::print("{}{}\n", line, n.note.empty() ? "" : "  (" + n.note + ")");
  }
  const double per_second =
      a.switches_to_hi_per_round * static_cast<double>(kTicksPerSecond) / static_cast<double>(setup.table_length());
  fmt::print("\nNetwork: HI fraction {:.5f} (mean over nodes); {:.6f} switches to HI per node and round ({:.4f} per node and s){}\n",
             a.hi_fraction, a.switches_to_hi_per_round, per_second,
             a.exact ? "" : "; APPROXIMATE at the nodes marked 'approximation'");
}

// --- deterministic bounds ----------------------------------------------------------------------

BoundSettings bound_settings(const Setup& s) {
  BoundSettings b{.nodes = s.nodes, .table_length = s.table_length(), .buffers = s.mac.buffers, .periods = {},
                  .wait = Ticks(static_cast<std::int64_t>(s.table_length()))};
  for (const BufferTraffic& t : s.traffic) b.periods.push_back(t.period);
  return b;
}

// The worst case response the injector produces on the real MAC (node 0 as the victim, queueing
// in one of its own slots after it sent), or nullopt if no message of the buffer was confirmed.
std::optional<Ticks> injected_worst(const Setup& s, const BoundSettings& b, std::size_t buffer, const FaultModel& model) {
  std::uint32_t most_acks = 0;
  for (const BufferSettings& x : s.mac.buffers) most_acks = std::max(most_acks, x.target_acks);
  const auto length = static_cast<std::int64_t>(b.table_length);
  const Tick release(1 + length);  // node 0 owns slot 0 in the default table
  const WorstCaseFaultInjector injector({.nodes = s.nodes, .table_length = b.table_length, .victim = NodeId(0),
                                         .first_own_slot = release + Ticks(length), .model = model, .target_acks = most_acks});
  std::int64_t longest_period = 0;
  for (const Ticks p : b.periods) longest_period = std::max(longest_period, p.count());
  const ScenarioOutcome run = run_scenario({.nodes = s.nodes, .mac = s.mac, .victim = NodeId(0), .periods = b.periods,
                                            .release = release, .end = release + Ticks(20 * std::max(longest_period, length * 20)),
                                            .window = model.window},
                                           [&](Tick t, NodeId from, NodeId to) { return injector.delivered(t, from, to); });
  return run.worst_response(buffer);
}

Json bounds(const Setup& s, const AnalyseOptions& o, bool print) {
  const BoundSettings settings = bound_settings(s);
  const bool default_table = s.mac.slot_table.empty();
  if (print) {
    fmt::print("\nDeterministic bounds: at most F failed receptions in any {} slots (the fault model of each level), worst\n"
               "queueing phase (a message queued in an own slot just after the node sent); 'injector': the worst-case fault\n"
               "pattern against node 0 on the real MAC; 'largest F': the most failures per {} slots that still meet the TTL\n"
               "(or keep the response bounded):\n", o.window, o.window);
    fmt::print("  {:<10} {:>5} {:>4} {:>10} {:>8} {:>10} {:>10}\n", "buffer", "level", "F", "response", "TTL met", "injector",
               "largest F");
  }
  Json rows = Json::array();
  for (std::size_t b = 0; b < s.mac.buffers.size(); ++b) {
    for (const Criticality level : {Criticality::kLo, Criticality::kHi}) {
      if (level == Criticality::kHi && s.mac.buffers[b].criticality == Criticality::kLo) continue;
      const FaultModel model{.failures = level == Criticality::kLo ? o.faults_lo : o.faults_hi, .window = o.window};
      const ResponseBound bound = worst_case_response(settings, b, level, model);
      const auto largest = largest_tolerable_failures(settings, b, level, o.window);
      // The injector's check uses the default table (node 0 in slot 0) and the paper's expiry rules.
      std::int64_t injected = -1;  // -1: not run, or nothing confirmed
      if (default_table && bound.bounded) {
        if (const std::optional<Ticks> worst = injected_worst(s, settings, b, model)) injected = worst->count();
      }
      const std::string level_name = level == Criticality::kHi ? "HI" : "LO";
      if (print) {
        fmt::print("  {:<10} {:>5} {:>4} {:>10} {:>8} {:>10} {:>10}\n", s.mac.buffers[b].name, level_name, model.failures,
                   bound.bounded ? fmt::format("{}", bound.response.count()) : "unbounded", bound.meets_ttl ? "yes" : "no",
                   ticks_or_dash(injected), largest ? fmt::format("{}", *largest) : "none");
      }
      rows.push_back({{"buffer", s.mac.buffers[b].name},
                      {"level", level_name},
                      {"failures", model.failures},
                      {"window", model.window},
                      {"bounded", bound.bounded},
                      {"response_ticks", bound.bounded ? Json(bound.response.count()) : Json(nullptr)},
                      {"meets_ttl", bound.meets_ttl},
                      {"injector_ticks", injected < 0 ? Json(nullptr) : Json(injected)},
                      {"largest_failures_meeting_ttl", largest ? Json(*largest) : Json(nullptr)}});
    }
  }
  const FaultModel lo{.failures = o.faults_lo, .window = o.window};
  const auto first_switch = earliest_switch(settings, lo, s.mac.threshold_a, s.mac.threshold_b);
  const auto largest_no_switch = largest_failures_without_switch(settings, o.window, s.mac.threshold_a, s.mac.threshold_b);
  if (print) {
    fmt::print("  switch to HI (failed > {} + {} busy) under F(LO) = {}: {}; the largest F(LO) that never switches: {}\n",
               s.mac.threshold_a, s.mac.threshold_b, o.faults_lo,
               first_switch ? fmt::format("possible, at the earliest after {} transmissions", *first_switch) : "impossible",
               largest_no_switch ? fmt::format("{}", *largest_no_switch) : "none");
  }
  return {{"rows", std::move(rows)},
          {"earliest_switch_transmissions", first_switch ? Json(*first_switch) : Json(nullptr)},
          {"largest_lo_failures_without_switch", largest_no_switch ? Json(*largest_no_switch) : Json(nullptr)}};
}

// --- against the simulated protocol ------------------------------------------------------------

RadioExperimentConfig radio_config(const Setup& s, Ticks duration, std::uint64_t seed) {
  RadioExperimentConfig c;
  c.positions = s.positions;
  c.link = s.link;
  c.mac = s.mac;
  c.periods.clear();
  for (const BufferTraffic& t : s.traffic) c.periods.push_back(t.period);
  c.duration = duration;
  c.seed = seed;
  return c;
}

Json simulate(const Setup& s, const NetworkAnalysis& a, const AnalyseOptions& o, bool print) {
  for (const BufferTraffic& t : s.traffic) {
    if (t.saturated) fail("--simulate needs periodic traffic (the radio experiment has no saturated buffers)");
  }
  const auto ticks = [](double seconds) { return Ticks(static_cast<std::int64_t>(std::llround(seconds * kTicksPerSecond))); };
  const Ticks duration = ticks(o.simulate_s);
  const Ticks warmup = ticks(o.warmup_s);
  std::vector<std::int64_t> deadlines;
  std::int64_t longest = 0;
  for (const BufferSettings& b : s.mac.buffers) {
    const std::int64_t d = deadline_of(o, b);
    deadlines.push_back(d < 0 ? std::int64_t{1} << 40 : d);
    longest = std::max(longest, d < 0 ? 0 : d);
  }
  const auto length = static_cast<std::int64_t>(s.table_length());
  if (warmup.count() < 0 || duration.count() <= warmup.count() + longest + length) {
    fail("--simulate {} s is too short for --warmup {} s and a deadline of {} ticks", o.simulate_s, o.warmup_s, longest);
  }
  std::vector<Observation> runs;
  for (std::uint64_t run = 0; run < o.runs; ++run) {
    runs.push_back(observe_radio_experiment(radio_config(s, duration, o.seed + run), warmup, Ticks(longest + length)));
  }
  const RunsComparison c = compare_runs(a, runs, deadlines);
  std::optional<Calibration> calibration;
  if (o.calibrate > 0) {
    calibration = calibrate_comparison(s.network(), a,
                                       {.end_tick = duration.count(),
                                        .first_tick = runs.front().first_tick,
                                        .last_tick = runs.front().last_tick,
                                        .runs = o.runs,
                                        .replicates = o.calibrate,
                                        .seed = o.seed},
                                       deadlines);
  }
  const auto with_error = [&](const Estimate& e, int digits) {
    return o.runs < 2 ? fmt::format("{:.{}f}", e.mean, digits) : fmt::format("{:.{}f} +- {:.{}f}", e.mean, digits, e.standard_error, digits);
  };
  if (print) {
    fmt::print("\nAgainst the simulated protocol (the radio experiment on the same network: {} run(s) of {} s, seeds {}..{}, messages\n"
               "queued after {} s; KS: distance between the analytic and simulated latency CDFs of the confirmed messages of\n"
               "the nodes with a steady state, all runs together; tolerance 1.95 / sqrt(messages), 99.9% for independent\n"
               "messages; +-: standard error over the runs):\n",
               o.runs, o.simulate_s, o.seed, o.seed + o.runs - 1, o.warmup_s);
    if (calibration) {
      fmt::print("Calibrated ('rules'): {} replicates of the same {} run(s) with the Monte Carlo of the analysed rules from the\n"
                 "empty network (analysis/rules_calibration.hpp): the effective number of independent messages (the count\n"
                 "whose Kolmogorov median is the replicates' median KS), the replicates' 99.9% KS quantile as the tolerance\n"
                 "(their largest KS with fewer than 1000), the fraction of replicates with a KS at least the simulated one\n"
                 "(p), the replicates' mean and standard deviation of the miss ratio and the HI fraction.\n",
                 o.calibrate, o.runs);
    }
    fmt::print("  {:<10} {:>9} {:>9} {:>10} {:>12} {:>22}", "buffer", "messages", "KS", "tolerance", "miss analysed",
               "miss simulated");
    if (calibration) fmt::print(" {:>10} {:>10} {:>7} {:>22}", "effective", "rules tol.", "p", "miss rules");
    fmt::print("\n");
    for (std::size_t b = 0; b < c.pooled.buffers.size(); ++b) {
      const BufferComparison& x = c.pooled.buffers[b];
      const bool has_deadline = deadline_of(o, s.mac.buffers[b]) >= 0;
      fmt::print("  {:<10} {:>9} {:>9.4f} {:>10.4f} {:>12} {:>22}", s.mac.buffers[b].name, x.compared, x.ks_distance,
                 x.ks_tolerance, has_deadline ? probability_text(x.predicted_miss) : "-",
                 has_deadline ? with_error(c.observed_miss[b], 5) : "-");
      if (calibration) {
        const NullDistribution& miss = calibration->miss[b];
        const NullDistribution& ks = calibration->ks[b];
        fmt::print(" {:>10.0f} {:>10.4f} {:>7.3f} {:>22}", effective_messages(ks), calibrated_ks_tolerance(ks),
                   ks.fraction_at_least(x.ks_distance),
                   has_deadline ? fmt::format("{:.5f} +- {:.5f}", miss.mean(), miss.standard_deviation()) : "-");
      }
      fmt::print("\n");
    }
    fmt::print("  HI fraction: analysed {:.5f}, simulated {}", c.pooled.predicted_hi_fraction, with_error(c.observed_hi_fraction, 5));
    if (calibration) {
      fmt::print(", rules {:.5f} +- {:.5f}", calibration->hi_fraction.mean(), calibration->hi_fraction.standard_deviation());
    }
    fmt::print("; per node (analysed/simulated):");
    for (std::size_t j = 0; j < s.nodes; ++j) fmt::print(" {:.4f}/{:.4f}", c.pooled.predicted_node_hi[j], c.observed_node_hi[j].mean);
    fmt::print("\n");
  }
  const auto null_json = [](const NullDistribution& d) {
    return Json{{"mean", d.mean()}, {"standard_deviation", d.standard_deviation()}, {"q0005", d.quantile(0.0005)},
                {"q9995", d.quantile(0.9995)}};
  };
  const auto estimate_json = [](const Estimate& e) { return Json{{"mean", e.mean}, {"standard_error", e.standard_error}}; };
  Json buffers = Json::array();
  for (std::size_t b = 0; b < c.pooled.buffers.size(); ++b) {
    const BufferComparison& x = c.pooled.buffers[b];
    buffers.push_back({{"name", s.mac.buffers[b].name},
                       {"messages", x.compared},
                       {"ks_distance", x.ks_distance},
                       {"ks_tolerance", x.ks_tolerance},
                       {"offered", x.offered},
                       {"predicted_miss", x.predicted_miss},
                       {"observed_miss", estimate_json(c.observed_miss[b])},
                       {"predicted_latency", x.predicted},
                       {"observed_latency_counts", x.observed}});
    if (calibration) {
      const NullDistribution& ks = calibration->ks[b];
      const double effective = effective_messages(ks);
      buffers.back()["rules_effective_messages"] = std::isfinite(effective) ? Json(effective) : Json(nullptr);
      buffers.back()["rules_ks_tolerance"] = calibrated_ks_tolerance(ks);
      buffers.back()["rules_ks_median"] = ks.quantile(0.5);
      buffers.back()["rules_ks_q99"] = ks.quantile(0.99);
      buffers.back()["rules_ks_q999"] = ks.quantile(0.999);
      buffers.back()["rules_ks_p_value"] = ks.fraction_at_least(x.ks_distance);
      buffers.back()["rules_miss"] = null_json(calibration->miss[b]);
    }
  }
  Json node_hi = Json::array();
  for (const Estimate& e : c.observed_node_hi) node_hi.push_back(estimate_json(e));
  Json result{{"duration_s", o.simulate_s},
              {"warmup_s", o.warmup_s},
              {"seed", o.seed},
              {"runs", o.runs},
              {"calibration_replicates", o.calibrate},
              {"buffers", std::move(buffers)},
              {"predicted_hi_fraction", c.pooled.predicted_hi_fraction},
              {"observed_hi_fraction", estimate_json(c.observed_hi_fraction)},
              {"predicted_node_hi", c.pooled.predicted_node_hi},
              {"observed_node_hi", std::move(node_hi)}};
  if (calibration) result["rules_hi_fraction"] = null_json(calibration->hi_fraction);
  return result;
}

// --- --find ------------------------------------------------------------------------------------

std::size_t target_buffer(const Setup& s, const AnalyseOptions& o) {
  if (!o.target.empty()) {
    for (std::size_t b = 0; b < s.mac.buffers.size(); ++b) {
      if (s.mac.buffers[b].name == o.target) return b;
    }
    fail("--target '{}' is not one of the MAC buffers", o.target);
  }
  for (std::size_t b = 0; b < s.mac.buffers.size(); ++b) {
    if (s.mac.buffers[b].ttl) return b;
  }
  return 0;
}

Json find(const Setup& setup, const AnalyseOptions& o, bool print) {
  const bool spacing = o.find == "max-spacing";
  if (spacing && setup.layout != "line" && setup.layout != "grid") fail("--find max-spacing needs --layout line or grid");
  if (!spacing && !std::holds_alternative<PaperLinkModel>(setup.link.alternative())) {
    fail("--find {} needs the paper link model (radio.link.model = \"paper\")", o.find);
  }
  if (!(o.miss > 0.0 && o.miss < 1.0)) fail("--miss must be a probability in (0, 1), not {}", o.miss);
  const std::size_t target = target_buffer(setup, o);
  const std::int64_t deadline = deadline_of(o, setup.mac.buffers[target]);
  if (deadline < 0) fail("--find: buffer '{}' has no TTL; give --deadline", setup.mac.buffers[target].name);
  if (setup.traffic[target].saturated) fail("--find: a saturated buffer has no deadline to meet");

  const auto network_at = [&](double x) {
    Setup s = setup;
    if (spacing) {
      s.positions = s.layout_with(x, o.radius);
    } else {
      PaperLinkModel link = std::get<PaperLinkModel>(setup.link.alternative());
      link.dropoff_factor = 1.0 / x;
      s.link = link;
    }
    return s.network();
  };
  AnalysisOptions options;
  options.force_approximation = o.approximation;
  const auto worst = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  const auto exact_miss = [&](double x) { return worst(analyse_network(network_at(x), options).node_miss_probabilities(target, deadline)); };
  // For the first buffer the no-backlog closed form is a lower bound of the exact miss
  // probability: where it misses, the exact analysis misses too. It brackets the search cheaply.
  const auto closed_miss = [&](double x) {
    const NetworkModel model = network_at(x);
    double m = 0.0;
    for (std::size_t j = 0; j < setup.nodes; ++j) m = std::max(m, no_backlog_miss(model.node(j), target, deadline));
    return m;
  };
  const std::function<double(double)> bracket = target == 0 ? std::function<double(double)>(closed_miss) : exact_miss;
  double misses = spacing ? o.spacing : 1.0 / std::get<PaperLinkModel>(setup.link.alternative()).dropoff_factor;
  for (int i = 0; bracket(misses) <= o.miss; ++i, misses *= 2.0) {
    if (i == 40) fail("--find {}: the deadline is met with P(miss) <= {} even at {}", o.find, o.miss, misses);
  }
  if (target == 0) {
    // Close in on the closed form's boundary first: the exact boundary lies below it, and near
    // it every node is lightly loaded, so the exact analyses there are quick.
    double low = misses;
    for (int i = 0; closed_miss(low) > o.miss; ++i, low /= 2.0) {
      if (i == 60) fail("--find {}: the deadline is missed with P(miss) > {} even at {}", o.find, o.miss, low);
    }
    misses = find_boundary(closed_miss, low, misses, o.miss, 1e-6).misses;
  }
  double meets = target == 0 ? misses / 1.02 : misses;
  for (int i = 0; exact_miss(meets) > o.miss; ++i, meets /= target == 0 ? 1.02 : 1.5) {
    if (i == 200) fail("--find {}: the deadline is missed with P(miss) > {} even at {}", o.find, o.miss, meets);
  }
  const Boundary b = find_boundary(exact_miss, meets, misses, o.miss, 1e-4);
  const std::string what = spacing ? "spacing" : "k";
  const std::string unit = spacing ? "m" : "1/m";
  if (print) {
    fmt::print("--find {}: buffer '{}', deadline {} ticks, P(miss) <= {} at every node:\n", o.find, setup.mac.buffers[target].name,
               deadline, o.miss);
    fmt::print("  {} {:.6g} {} meets it (worst node P(miss) {:.6g}); {} {:.6g} {} misses it ({:.6g}); {} analyses\n", what, b.meets,
               unit, b.miss_at_meets, what, b.misses, unit, b.miss_at_misses, b.evaluations);
    if (!spacing) fmt::print("  a larger k is a weaker radio: the weakest radio that meets the deadline has k = {:.6g} 1/m\n", b.meets);
  }
  return {{"parameter", what},
          {"buffer", setup.mac.buffers[target].name},
          {"deadline_ticks", deadline},
          {"miss_threshold", o.miss},
          {"value", b.meets},
          {"miss_at_value", b.miss_at_meets},
          {"above", b.misses},
          {"miss_above", b.miss_at_misses},
          {"analyses", b.evaluations}};
}

void run_analyse(const AnalyseOptions& o) {
  if (o.calibrate > 0 && !(o.simulate_s > 0.0)) fail("--calibrate {} needs --simulate SECONDS (it calibrates that comparison)", o.calibrate);
  if (!o.find.empty()) {
    const Setup setup = make_setup(o);
    const Json result = find(setup, o, !o.json);
    if (o.json) fmt::print("{}\n", Json{{"network", describe_network(setup, o)}, {"find", result}}.dump(2));
    return;
  }
  const Setup setup = make_setup(o);
  if (!o.json) fmt::print("mcswarm analyse: {}\n\n", describe_network(setup, o));
  AnalysisOptions options;
  options.force_approximation = o.approximation;
  const NetworkAnalysis analysis = analyse_network(setup.network(), options);
  if (!o.json) print_analysis(setup, analysis, o);
  Json out{{"network", describe_network(setup, o)}, {"analysis", analysis_json(setup, analysis, o)}};
  const bool periodic = std::none_of(setup.traffic.begin(), setup.traffic.end(), [](const BufferTraffic& t) { return t.saturated; });
  if (periodic) out["bounds"] = bounds(setup, o, !o.json);
  if (o.simulate_s > 0.0) out["simulation"] = simulate(setup, analysis, o, !o.json);
  if (o.json) fmt::print("{}\n", out.dump(2));
}

void add_analyse_command(CLI::App& app) {
  auto o = std::make_shared<AnalyseOptions>();
  CLI::App* command = app.add_subcommand(
      "analyse",
      "Timing analysis of the mixed-criticality MAC for static nodes (docs/analysis.md): per buffer the distribution of "
      "the time from queueing to confirmation (mean, p50/p95/p99/p99.9) and the probability of missing the deadline, per "
      "node the fraction of time in HI and the switches to HI, from an exact Markov chain of the protocol's rules; the "
      "worst-case response times under a fault model, checked with the worst-case fault injector on the real MAC; "
      "--simulate compares with the simulated protocol; --find inverts the analysis. "
      "Example: mcswarm analyse --nodes 10 --spacing 0.5 --k 0.5");
  command->footer(
      "Traffic as in `mcswarm radio`: every node queues one message per buffer every --period ticks (node i first at\n"
      "1 + floor(i P / N)), or --saturated: every buffer always backlogged. --buffer NAME:CRIT:TTL:ACKS:PERIOD (as in\n"
      "`mcswarm radio`) replaces the config's buffers.\n"
      "--find max-spacing: the widest line or grid whose messages of the target buffer (default: the first with a TTL)\n"
      "meet the deadline (default: its TTL) with P(miss) <= --miss at every node. --find max-k (or min-k, the same\n"
      "boundary): the largest fall-off k, i.e. the weakest radio, that still does.");
  o->config.add_to(*command, false);
  const auto* nodes_group = "Nodes";
  command->add_option("--nodes", o->nodes, "Number of nodes, 2..64 (default: the config's arena.robot_count)")
      ->check(CLI::Range(2, 64))
      ->group(nodes_group);
  o->layout_option = command->add_option("--layout", o->layout, "line, grid, circle or file (see mcswarm radio --help)")
                         ->capture_default_str()
                         ->check(CLI::IsMember({"line", "grid", "circle", "file"}))
                         ->group(nodes_group);
  o->spacing_option = command->add_option("--spacing", o->spacing, "line, grid: distance between neighbours (m)")
                          ->capture_default_str()
                          ->group(nodes_group);
  o->radius_option = command->add_option("--radius", o->radius, "circle: radius (m)")->capture_default_str()->group(nodes_group);
  command->add_option("--positions", o->positions_file, "CSV file with one 'x,y' (m) per node; implies --layout file")
      ->type_name("FILE")
      ->group(nodes_group);
  const auto* model_group = "Radio and traffic";
  command->add_option("--k", o->k, "Link fall-off k (1/m); sets radio.link.k")->check(CLI::PositiveNumber)->group(model_group);
  command->add_option("--buffer", o->buffers, "A MAC buffer and its traffic, NAME:CRIT:TTL:ACKS:PERIOD (repeatable)")
      ->type_name("SPEC")
      ->group(model_group);
  command->add_option("--period", o->periods, "Ticks between two messages of a node in each buffer (one for all, or one per buffer; default 100)")
      ->group(model_group);
  command->add_flag("--saturated", o->saturated, "Every buffer always backlogged instead of periodic traffic")->group(model_group);
  const auto* output_group = "Analysis";
  command->add_option("--deadline", o->deadline, "Deadline in ticks for the miss probabilities (default: each buffer's TTL)")
      ->check(CLI::NonNegativeNumber)
      ->group(output_group);
  command->add_flag("--approximation", o->approximation, "Use the no-backlog approximation at every node instead of the chain")
      ->group(output_group);
  command->add_flag("--json", o->json, "Print everything as one JSON document (with the latency distributions)")->group(output_group);
  command->add_option("--find", o->find, "Invert: max-spacing, or max-k / min-k (see below)")
      ->check(CLI::IsMember({"max-spacing", "max-k", "min-k"}))
      ->group(output_group);
  command->add_option("--miss", o->miss, "--find: the largest acceptable miss probability")->capture_default_str()->group(output_group);
  command->add_option("--target", o->target, "--find: the buffer whose deadline counts (default: the first with a TTL)")
      ->group(output_group);
  const auto* bounds_group = "Deterministic bounds";
  command->add_option("--faults-lo", o->faults_lo, "F(LO): failed receptions allowed in any --window slots in LO")
      ->capture_default_str()
      ->group(bounds_group);
  command->add_option("--faults-hi", o->faults_hi, "F(HI): the same in HI")->capture_default_str()->group(bounds_group);
  command->add_option("--window", o->window, "W: the window of the fault model, in slots")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->group(bounds_group);
  const auto* simulation_group = "Against the simulated protocol";
  command->add_option("--simulate", o->simulate_s, "Also simulate this many seconds with the radio experiment and compare")
      ->check(CLI::NonNegativeNumber)
      ->group(simulation_group);
  command->add_option("--warmup", o->warmup_s, "--simulate: seconds left out at the start")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber)
      ->group(simulation_group);
  command->add_option("--seed", o->seed, "--simulate: seed of the link draws (of the first run)")
      ->capture_default_str()
      ->group(simulation_group);
  command->add_option("--runs", o->runs, "--simulate: independent runs, seeds --seed, --seed + 1, ...")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000))
      ->group(simulation_group);
  command->add_option("--calibrate", o->calibrate,
                      "--simulate: also run this many replicates of the same runs with the Monte Carlo of the analysed rules, "
                      "for the KS tolerance and spreads that account for correlated messages and the warm-up (docs/analysis.md, "
                      "section 8); 1000 for a 99.9% tolerance")
      ->check(CLI::Range(0, 100000))
      ->group(simulation_group);
  command->callback([o] { run_analyse(*o); });
}

}  // namespace
}  // namespace mcswarm::cli

MCSWARM_COMMAND(45, mcswarm::cli::add_analyse_command)
