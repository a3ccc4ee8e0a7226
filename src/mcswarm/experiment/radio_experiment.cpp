#include "mcswarm/experiment/radio_experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <ostream>
#include <string_view>
#include <variant>

#include "mcswarm/app/traffic_controller.hpp"
#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/text_numbers.hpp"
#include "mcswarm/robot/pipuck_spec.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm {

namespace {

/// The number of MAC buffers, whichever protocol the settings are for.
std::size_t buffer_count_of(const MacSettings& mac) {
  return std::visit([](const auto& settings) { return settings.buffers.size(); }, mac);
}

}  // namespace

std::vector<Vec2> line_layout(std::size_t nodes, double spacing) {
  std::vector<Vec2> positions(nodes);
  for (std::size_t i = 0; i < nodes; ++i) positions[i] = {spacing * static_cast<double>(i), 0.0};
  return positions;
}

std::vector<Vec2> grid_layout(std::size_t nodes, double spacing) {
  std::size_t columns = 1;
  while (columns * columns < nodes) ++columns;
  std::vector<Vec2> positions(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    positions[i] = {spacing * static_cast<double>(i % columns), spacing * static_cast<double>(i / columns)};
  }
  return positions;
}

std::vector<Vec2> circle_layout(std::size_t nodes, double radius) {
  std::vector<Vec2> positions(nodes);
  for (std::size_t i = 0; i < nodes; ++i) {
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(nodes);
    positions[i] = radius * unit_vector(angle);
  }
  return positions;
}

TrafficBuffer parse_traffic_buffer(std::string_view spec, std::size_t nodes) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const auto colon = spec.find(':', start);
    fields.push_back(spec.substr(start, colon == std::string_view::npos ? std::string_view::npos : colon - start));
    if (colon == std::string_view::npos) break;
    start = colon + 1;
  }
  if (fields.size() != 5) fail("--buffer '{}': expected NAME:CRIT:TTL:ACKS:PERIOD (5 fields), got {}", spec, fields.size());
  TrafficBuffer buffer;
  if (fields[0].empty()) fail("--buffer '{}': the name is empty", spec);
  buffer.settings.name = std::string(fields[0]);
  if (fields[1] == "hi") {
    buffer.settings.criticality = Criticality::kHi;
  } else if (fields[1] == "lo") {
    buffer.settings.criticality = Criticality::kLo;
  } else {
    fail("--buffer '{}': criticality must be lo or hi, not '{}'", spec, fields[1]);
  }
  if (fields[2] != "never") {
    const auto ttl = parse_whole_integer(fields[2]);
    if (!ttl || *ttl < 0) fail("--buffer '{}': TTL must be a number of ticks >= 0 or 'never', not '{}'", spec, fields[2]);
    buffer.settings.ttl = Ticks(*ttl);
  }
  if (fields[3] == "all") {
    buffer.settings.target_acks = static_cast<std::uint32_t>(nodes > 0 ? nodes - 1 : 0);
  } else {
    const auto acks = parse_whole_integer(fields[3]);
    if (!acks || *acks < 1) fail("--buffer '{}': ACKS must be a number >= 1 or 'all', not '{}'", spec, fields[3]);
    if (static_cast<std::uint64_t>(*acks) >= nodes) {
      fail("--buffer '{}': ACKS {} is more than the {} other nodes could give", spec, *acks, nodes - 1);
    }
    buffer.settings.target_acks = static_cast<std::uint32_t>(*acks);
  }
  const auto period = parse_whole_integer(fields[4]);
  if (!period || *period < 1) fail("--buffer '{}': PERIOD must be a number of ticks >= 1, not '{}'", spec, fields[4]);
  buffer.period = Ticks(*period);
  return buffer;
}

std::vector<Vec2> read_positions_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) fail("{}: cannot open the positions file", file.string());
  std::vector<Vec2> positions;
  std::string line;
  bool first_content_line = true;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string_view text = trim_blanks(line);
    if (text.empty() || text.front() == '#') continue;
    const bool header = first_content_line && text == "x,y";
    first_content_line = false;
    if (header) continue;
    const auto comma = text.find(',');
    const std::optional<double> x = comma == std::string_view::npos ? std::nullopt : parse_finite_number(text.substr(0, comma));
    const std::optional<double> y = comma == std::string_view::npos ? std::nullopt : parse_finite_number(text.substr(comma + 1));
    if (!x || !y) fail("{}:{}: expected two numbers 'x,y' in metres, got '{}'", file.string(), number, text);
    positions.push_back({*x, *y});
  }
  if (positions.empty()) fail("{}: no positions (expected one 'x,y' line per node)", file.string());
  return positions;
}

void RadioExperimentConfig::validate() const {
  if (positions.size() < 2 || positions.size() > kMaxRadioNodes) {
    fail("a radio experiment needs 2..{} nodes, not {}", kMaxRadioNodes, positions.size());
  }
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y)) fail("node {}: position is not finite", i);
  }
  // The nodes are Pi-Puck bodies standing still; overlapping bodies would push each other apart.
  const double diameter = 2.0 * PiPuckSpec{}.body_radius;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    for (std::size_t j = i + 1; j < positions.size(); ++j) {
      const double apart = distance(positions[i], positions[j]);
      if (apart < diameter) {
        fail("nodes {} and {} are {} m apart: every node is a Pi-Puck body and needs at least {} m (two body radii)",
             i, j, apart, diameter);
      }
    }
  }
  link.validate("radio.link");
  mcswarm::validate(mac, positions.size(), "radio.mac");
  const std::size_t buffer_count = buffer_count_of(mac);
  if (periods.size() != buffer_count) {
    fail("traffic: {} periods for {} MAC buffers (one period per buffer)", periods.size(), buffer_count);
  }
  for (std::size_t b = 0; b < periods.size(); ++b) {
    if (periods[b].count() < 1) fail("traffic: buffer {} has period {} ticks; it must be >= 1", b, periods[b].count());
  }
  if (duration.count() < 1) fail("the duration must be at least 1 tick");
}

RadioExperimentConfig radio_experiment_config(const ExperimentConfig& config) {
  const RadioExperimentSettings& settings = config.radio_experiment;
  const auto nodes = static_cast<std::size_t>(config.arena.robot_count);
  RadioExperimentConfig experiment;
  switch (settings.layout) {
    case NodeLayout::kLine: experiment.positions = line_layout(nodes, settings.spacing); break;
    case NodeLayout::kGrid: experiment.positions = grid_layout(nodes, settings.spacing); break;
    case NodeLayout::kCircle: experiment.positions = circle_layout(nodes, settings.radius); break;
    case NodeLayout::kFile: {
      if (settings.positions_file.empty()) {
        fail("radio_experiment.layout = \"file\" needs radio_experiment.positions_file, a CSV of 'x,y' lines");
      }
      try {
        experiment.positions = read_positions_csv(settings.positions_file);
      } catch (const Error& e) {
        fail("radio_experiment.positions_file: {}", e.what());
      }
      if (experiment.positions.size() != nodes) {
        fail("radio_experiment.positions_file '{}' has {} positions, but arena.robot_count is {} (one node per robot)",
             settings.positions_file, experiment.positions.size(), nodes);
      }
      break;
    }
  }
  if (std::holds_alternative<ObstacleLink>(config.link.alternative())) {
    fail("radio.link.model = \"obstacle\" has nothing to attenuate in mcswarm radio, whose nodes stand in a plane "
         "without walls or obstacles; use \"log-distance\", the same model without them");
  }
  experiment.link = config.link;
  experiment.mac = config.mac;
  const std::size_t buffers = buffer_count_of(config.mac);
  if (settings.periods.size() == 1) {
    experiment.periods.assign(buffers, settings.periods.front());
  } else if (settings.periods.size() == buffers) {
    experiment.periods = settings.periods;
  } else {
    fail("radio_experiment.period_ticks gives {} periods for the {} buffers of radio.mac.buffers: give one period for "
         "every buffer or one per buffer",
         settings.periods.size(), buffers);
  }
  experiment.duration = config.duration;
  experiment.seed = config.seed;
  experiment.validate();
  return experiment;
}

RadioExperimentConfig parse_radio_experiment_config(const ConfigSource& source) {
  RadioExperimentConfig experiment;
  (void)parse_config(source, [&experiment](const ExperimentConfig& config) { experiment = radio_experiment_config(config); });
  return experiment;
}

double BufferReport::delivery_ratio() const {
  return counters.queued == 0 ? 0.0 : static_cast<double>(counters.confirmed) / static_cast<double>(counters.queued);
}

double BufferReport::received_by_all_ratio() const {
  return messages == 0 ? 0.0 : static_cast<double>(received_by_all) / static_cast<double>(messages);
}

std::string describe_link(const LinkModel& link) {
  const auto& model = link.alternative();
  if (const auto* paper = std::get_if<PaperLinkModel>(&model)) {
    return fmt::format("paper (pdr_max {}, d0 {} m, k {} /m = 1/dropoff_factor {} m)", paper->pdr_max, paper->d0,
                       1.0 / paper->dropoff_factor, paper->dropoff_factor);
  }
  if (const auto* disc = std::get_if<UnitDiscLink>(&model)) {
    return fmt::format("unit-disc (range {} m, pdr {})", disc->range, disc->pdr);
  }
  return std::string(link.name());
}

namespace {

// One message a node queued: when, whether the MAC took it, and which peers have heard it so far.
struct MessageRecord {
  std::uint8_t buffer = 0;
  Tick queued{};
  bool accepted = false;
  std::vector<bool> heard_by{};  // per node
  std::size_t heard_count = 0;
  std::optional<Tick> heard_by_all{};
  std::uint32_t confirmed_copies = 0;  // AirTight confirms each unicast copy on its own
  std::optional<Tick> confirmed{};     // the tick the last copy was confirmed
};

// Follows every message of a run, tick by tick, from what the state shows after each step.
class MessageTracker {
 public:
  /// `copies[i][b]`: the copies of a message of node i in buffer b that the MAC confirms one by one
  /// (AirTight: one per recipient; the broadcast MACs: 1).
  MessageTracker(std::size_t nodes, std::vector<std::vector<std::uint32_t>> copies)
      : records_(nodes), copies_(std::move(copies)) {}

  void observe(const SimulationState& state) {
    const std::size_t n = records_.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (const auto& settled = state.macs[i].last_settlement();
          settled && settled->outcome == Settlement::Outcome::kConfirmed) {
        MessageRecord& r = record(decode_traffic(settled->payload));
        if (++r.confirmed_copies == copies_[i][r.buffer]) r.confirmed = settled->settle_tick;
      }
      if (const auto& message = state.messages[i]) {
        MessageRecord& r = record(decode_traffic(message->payload));
        if (!r.heard_by[i]) {
          r.heard_by[i] = true;
          if (++r.heard_count == n - 1) r.heard_by_all = state.now;
        }
      }
      for (const OutgoingMessage& queued : state.outputs[i].messages) {
        const TrafficMessageId id = decode_traffic(queued.payload);
        MCSWARM_ASSERT(id.sender.index() == i && id.number == records_[i].size(), "traffic messages are numbered in order");
        records_[i].push_back({.buffer = static_cast<std::uint8_t>(queued.buffer.index()),
                               .queued = state.now,
                               .accepted = queued.accepted,
                               .heard_by = std::vector<bool>(n, false)});
      }
    }
  }
  /// Per sender, in the order queued.
  [[nodiscard]] const std::vector<std::vector<MessageRecord>>& records() const { return records_; }

 private:
  MessageRecord& record(TrafficMessageId id) {
    MCSWARM_ASSERT(id.sender.index() < records_.size() && id.number < records_[id.sender.index()].size(),
                   "every message seen was queued before");
    return records_[id.sender.index()][id.number];
  }
  std::vector<std::vector<MessageRecord>> records_;
  std::vector<std::vector<std::uint32_t>> copies_;
};

// Per node and buffer, the copies of one message that the MAC confirms one by one.
std::vector<std::vector<std::uint32_t>> confirmed_copies_per_message(const MacSettings& mac, std::size_t nodes) {
  const std::size_t buffers = buffer_count_of(mac);
  std::vector<std::vector<std::uint32_t>> copies(nodes, std::vector<std::uint32_t>(buffers, 1));
  if (const auto* airtight = std::get_if<AirTightSettings>(&mac)) {
    for (std::size_t i = 0; i < nodes; ++i) {
      for (std::size_t b = 0; b < buffers; ++b) {
        const std::optional<NodeId>& recipient = airtight->buffers[b].recipient;
        copies[i][b] = !recipient ? static_cast<std::uint32_t>(nodes - 1) : recipient->index() == i ? 0 : 1;
      }
    }
  }
  return copies;
}

// Static nodes as robots of an arena without walls or obstacles.
Arena static_node_arena(const std::vector<Vec2>& positions) {
  Arena arena;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    arena.robots.push_back({.id = NodeId(static_cast<std::uint16_t>(i)), .position = positions[i], .yaw_deg = 0});
  }
  return arena;
}

// Linear interpolation between order statistics, as numpy.percentile does by default.
double percentile(const std::vector<double>& sorted, double q) {
  const double rank = q * static_cast<double>(sorted.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(rank));
  const std::size_t upper = std::min(lower + 1, sorted.size() - 1);
  return sorted[lower] + (rank - static_cast<double>(lower)) * (sorted[upper] - sorted[lower]);
}

LatencySummary summarise(std::vector<double> latencies) {
  if (latencies.empty()) return {};
  std::sort(latencies.begin(), latencies.end());
  return {.count = latencies.size(),
          .median = percentile(latencies, 0.5),
          .p95 = percentile(latencies, 0.95),
          .max = latencies.back()};
}

}  // namespace

RadioExperimentReport run_radio_experiment(const RadioExperimentConfig& config) {
  config.validate();
  const std::size_t n = config.positions.size();
  SimulationSettings settings;
  settings.duration = config.duration;
  settings.seed = config.seed;
  settings.link = config.link;
  settings.mac = config.mac;
  settings.controller = std::make_shared<TrafficControllerFactory>(config.periods);
  Simulation simulation(settings, static_node_arena(config.positions));
  MessageTracker tracker(n, confirmed_copies_per_message(config.mac, n));
  simulation.add_observer(Ticks(1), [&](const SimulationSpec&, const SimulationState& state) { tracker.observe(state); });
  simulation.run();

  const std::vector<MacProtocol>& macs = simulation.state().macs;
  const std::size_t buffer_count = macs.front().buffer_count();
  RadioExperimentReport report;
  report.link_description = describe_link(config.link);
  report.mac_name = std::string(macs.front().name());
  report.confirms = std::holds_alternative<MixedCriticalitySettings>(config.mac) ||
                    std::holds_alternative<AirTightSettings>(config.mac);
  report.counts_copies = std::holds_alternative<AirTightSettings>(config.mac);
  report.duration = config.duration;
  report.seed = config.seed;
  report.collisions = simulation.state().medium.collisions();
  const auto ticks = static_cast<double>(config.duration.count());

  std::vector<std::vector<double>> confirmation(buffer_count);
  std::vector<std::vector<double>> reception(buffer_count);
  std::vector<std::uint64_t> received_by_all(buffer_count, 0);
  std::vector<std::uint64_t> messages(buffer_count, 0);
  std::vector<std::uint64_t> heard(n, 0);
  std::vector<std::uint64_t> audible(n, 0);  // messages node i could have heard (sent by others)
  for (std::size_t sender = 0; sender < n; ++sender) {
    for (const MessageRecord& record : tracker.records()[sender]) {
      if (!record.accepted) continue;
      ++messages[record.buffer];
      report.messages.push_back({.sender = static_cast<std::uint16_t>(sender),
                                 .buffer = record.buffer,
                                 .queued = record.queued,
                                 .confirmed = record.confirmed});
      if (record.confirmed) confirmation[record.buffer].push_back(static_cast<double>((*record.confirmed - record.queued).count()));
      if (record.heard_by_all) {
        ++received_by_all[record.buffer];
        reception[record.buffer].push_back(static_cast<double>((*record.heard_by_all - record.queued).count()));
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (i == sender) continue;
        ++audible[i];
        heard[i] += record.heard_by[i] ? 1 : 0;
      }
    }
  }

  for (std::size_t b = 0; b < buffer_count; ++b) {
    const BufferId id(static_cast<BufferId::rep_type>(b));
    BufferReport buffer{.name = std::string(macs.front().buffer_name(id)), .period = config.periods[b]};
    if (const auto* mixed = std::get_if<MixedCriticalitySettings>(&config.mac)) buffer.settings = mixed->buffers[b];
    for (const MacProtocol& mac : macs) {
      const BufferCounters& c = mac.buffer_counters(id);
      buffer.counters.queued += c.queued;
      buffer.counters.refused += c.refused;
      buffer.counters.confirmed += c.confirmed;
      buffer.counters.expired += c.expired;
      buffer.counters.flushed += c.flushed;
    }
    if (report.confirms) {
      buffer.pending = buffer.counters.queued - buffer.counters.confirmed - buffer.counters.expired - buffer.counters.flushed;
    }
    buffer.confirmation_latency = summarise(std::move(confirmation[b]));
    buffer.messages = messages[b];
    buffer.received_by_all = received_by_all[b];
    buffer.reception_latency = summarise(std::move(reception[b]));
    report.buffers.push_back(std::move(buffer));
  }

  std::uint64_t ticks_in_hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const MacCounters& c = macs[i].counters();
    ticks_in_hi += c.ticks_in_hi;
    report.switches_to_hi += c.switches_to_hi;
    report.switches_to_lo += c.switches_to_lo;
    report.totals.payload_frames_sent += c.payload_frames_sent;
    report.totals.retransmissions += c.retransmissions;
    report.totals.noop_frames_sent += c.noop_frames_sent;
    report.totals.messages_confirmed += c.messages_confirmed;
    report.totals.messages_expired += c.messages_expired;
    report.totals.messages_flushed += c.messages_flushed;
    report.totals.messages_refused += c.messages_refused;
    report.totals.ticks_in_hi += c.ticks_in_hi;
    report.totals.switches_to_hi += c.switches_to_hi;
    report.totals.switches_to_lo += c.switches_to_lo;
    report.nodes.push_back({.position = config.positions[i],
                            .hi_fraction = static_cast<double>(c.ticks_in_hi) / ticks,
                            .switches_to_hi = c.switches_to_hi,
                            .received_fraction = audible[i] == 0 ? 0.0 : static_cast<double>(heard[i]) / static_cast<double>(audible[i])});
  }
  report.hi_fraction = static_cast<double>(ticks_in_hi) / (static_cast<double>(n) * ticks);
  return report;
}

namespace {

std::string ttl_text(const BufferReport& b) {
  if (!b.settings) return "-";
  return b.settings->ttl ? fmt::format("{}", b.settings->ttl->count()) : "never";
}

// Whole ticks without decimals, interpolated percentiles with one.
std::string ticks_text(double ticks) {
  return ticks == std::floor(ticks) ? fmt::format("{:.0f}", ticks) : fmt::format("{:.1f}", ticks);
}

// "median / p95 / max" in ticks, with the median in ms.
std::string latency_text(const LatencySummary& s) {
  if (s.count == 0) return "-";
  return fmt::format("{} / {} / {}  ({} ms)", ticks_text(s.median), ticks_text(s.p95), ticks_text(s.max),
                     ticks_text(s.median * 1000.0 / kTicksPerSecond));
}

}  // namespace

std::string format_radio_report(const RadioExperimentReport& report) {
  std::string out;
  const auto ticks = report.duration.count();
  out += fmt::format("mcswarm radio: {} nodes, link {}, MAC {}, {} s ({} ticks), seed {}\n\n", report.nodes.size(),
                     report.link_description, report.mac_name, static_cast<double>(ticks) / kTicksPerSecond, ticks,
                     report.seed);

  out += "Per buffer, at the sender (latency: queue -> removed as confirmed, in ticks of 10 ms):\n";
  out += fmt::format("  {:<10} {:>4} {:>5} {:>4} {:>6} {:>7} {:>7} {:>9} {:>6}  {:<34} {:>7} {:>7} {:>7}\n", "buffer", "crit",
                     "ttl", "acks", "period", "queued", "refused", "confirmed", "ratio", "latency median / p95 / max",
                     "expired", "flushed", "pending");
  for (const BufferReport& b : report.buffers) {
    const std::string crit = b.settings ? std::string(b.settings->criticality == Criticality::kHi ? "hi" : "lo") : "-";
    const std::string acks = b.settings ? fmt::format("{}", b.settings->target_acks) : "-";
    if (report.confirms) {
      out += fmt::format("  {:<10} {:>4} {:>5} {:>4} {:>6} {:>7} {:>7} {:>9} {:>6.3f}  {:<34} {:>7} {:>7} {:>7}\n", b.name,
                         crit, ttl_text(b), acks, b.period.count(), b.counters.queued, b.counters.refused,
                         b.counters.confirmed, b.delivery_ratio(), latency_text(b.confirmation_latency),
                         b.counters.expired, b.counters.flushed, b.pending);
    } else {
      out += fmt::format("  {:<10} {:>4} {:>5} {:>4} {:>6} {:>7} {:>7} {:>9} {:>6}  {:<34} {:>7} {:>7} {:>7}\n", b.name, crit,
                         ttl_text(b), acks, b.period.count(), b.counters.queued, b.counters.refused, "-", "-",
                         "- (this MAC never confirms)", "-", "-", "-");
    }
  }

  if (report.counts_copies) {
    out += "  (queued ... pending count unicast copies, one per recipient; a message is confirmed, and its latency "
           "ends, when its last copy is)\n";
  }
  out += "\nPer buffer, at the receivers (latency: queue -> the last peer's first reception, in ticks):\n";
  out += fmt::format("  {:<10} {:>15} {:>6}  {:<34}\n", "buffer", "received by all", "ratio", "latency median / p95 / max");
  for (const BufferReport& b : report.buffers) {
    out += fmt::format("  {:<10} {:>15} {:>6.3f}  {:<34}\n", b.name, b.received_by_all, b.received_by_all_ratio(),
                       latency_text(b.reception_latency));
  }

  out += fmt::format("\nHI fraction {:.4f} (ticks in HI / (nodes x ticks)); switches to HI {}, to LO {}\n",
                     report.hi_fraction, report.switches_to_hi, report.switches_to_lo);
  out += fmt::format("Frames: {} payload ({} retransmissions), {} no-op; {} receiver-ticks lost to collisions\n",
                     report.totals.payload_frames_sent, report.totals.retransmissions, report.totals.noop_frames_sent,
                     report.collisions);

  out += "\nPer node (received: share of the other nodes' messages heard at least once):\n";
  out += fmt::format("  {:>4} {:>8} {:>8} {:>11} {:>13} {:>9}\n", "node", "x (m)", "y (m)", "HI fraction", "switches->HI",
                     "received");
  for (std::size_t i = 0; i < report.nodes.size(); ++i) {
    const NodeReport& node = report.nodes[i];
    out += fmt::format("  {:>4} {:>8.3f} {:>8.3f} {:>11.4f} {:>13} {:>9.4f}\n", i, node.position.x, node.position.y,
                       node.hi_fraction, node.switches_to_hi, node.received_fraction);
  }
  return out;
}

void write_radio_report_csv(const RadioExperimentReport& report, std::ostream& out) {
  out << "buffer,criticality,ttl_ticks,target_acks,period_ticks,queued,refused,confirmed,delivery_ratio,"
         "latency_median_ticks,latency_p95_ticks,latency_max_ticks,expired,flushed,pending,received_by_all,"
         "received_by_all_ratio,reception_latency_median_ticks,reception_latency_p95_ticks,"
         "reception_latency_max_ticks,hi_fraction,switches_to_hi,switches_to_lo,nodes,duration_ticks,seed\n";
  // Numbers that do not apply (a MAC without confirmations, no latencies yet) are empty fields.
  const auto latency = [](const LatencySummary& s) {
    return s.count == 0 ? std::string(",,") : fmt::format("{},{},{}", s.median, s.p95, s.max);
  };
  for (const BufferReport& b : report.buffers) {
    const std::string crit = b.settings ? std::string(b.settings->criticality == Criticality::kHi ? "hi" : "lo") : "";
    const std::string ttl = b.settings ? ttl_text(b) : "";
    const std::string acks = b.settings ? fmt::format("{}", b.settings->target_acks) : "";
    out << fmt::format("{},{},{},{},{},{},{},", b.name, crit, ttl, acks, b.period.count(), b.counters.queued,
                       b.counters.refused);
    if (report.confirms) {
      out << fmt::format("{},{},{},{},{},{},", b.counters.confirmed, b.delivery_ratio(), latency(b.confirmation_latency),
                         b.counters.expired, b.counters.flushed, b.pending);
    } else {
      out << ",,,,,,,,";
    }
    out << fmt::format("{},{},{},{},{},{},{},{},{}\n", b.received_by_all, b.received_by_all_ratio(),
                       latency(b.reception_latency), report.hi_fraction, report.switches_to_hi, report.switches_to_lo,
                       report.nodes.size(), report.duration.count(), report.seed);
  }
}

}  // namespace mcswarm
