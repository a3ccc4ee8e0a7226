// A protocol-only experiment: static radio nodes, periodic traffic, no exploring robots.
//
// `mcswarm radio` runs this, set up from the experiment config like every other command
// (`radio_experiment_config`): arena.robot_count nodes placed as [radio_experiment] says, the link
// model radio.link, the MAC and its buffers radio.mac, a queueing period per buffer from
// [radio_experiment], experiment.duration_s and experiment.seed. It places N nodes (on a line, a
// grid, a circle, or from a file), gives
// every node the same MAC and every buffer a queueing period, and runs the simulation's own tick
// (sim/simulation.hpp) with the nodes as Pi-Puck bodies that stand still in an arena without walls
// and a TrafficController (app/traffic_controller.hpp) as their application; an observer follows
// every message after each step.
// It answers the protocol researcher's questions without the exploration application on top: how
// many messages does the network confirm, how long do they take, how much time do the nodes
// spend in HI, as the distance (or the link model, or the threshold) changes.
//
// What is measured, per buffer:
//  * at the sender (what the MAC itself knows): messages queued, refused (LO in HI), confirmed
//    (enough acks; mixed-criticality only), expired, flushed (LO buffers at a switch to HI), still
//    pending at the end; latency from the queue tick to the tick the head was removed as confirmed;
//  * at the receivers (ground truth the MAC cannot see): messages that every other node received at
//    least once, and the latency from the queue tick to the tick the last of them first got it.
// Per node: the fraction of ticks in HI, switches to HI, and the fraction of the other nodes'
// messages it received at least once. Latencies are in ticks (1 tick = 10 ms); percentiles
// interpolate linearly between order statistics (numpy's default).
//
// Traffic: for buffer b with period P, node i queues one message at ticks 1 + floor(i P / N) + m P
// (m = 0, 1, ...), in the control phase, so the nodes' messages are spread evenly over the period.
// Each payload names its sender and number, which is how receptions are attributed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/experiment/config.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/mac_protocol.hpp"

namespace mcswarm {

/// Node i at (i * spacing, 0): a line along x starting at the origin.
std::vector<Vec2> line_layout(std::size_t nodes, double spacing);
/// Node i at ((i mod c) * spacing, (i div c) * spacing) with c = ceil(sqrt(N)) columns: a square
/// grid filled row by row from the origin (10 nodes: rows of 4, 4 and 2).
std::vector<Vec2> grid_layout(std::size_t nodes, double spacing);
/// Node i at radius * (cos(2 pi i / N), sin(2 pi i / N)): evenly spaced on a circle round the origin.
std::vector<Vec2> circle_layout(std::size_t nodes, double radius);
/// One node per line "x,y" (metres). Blank lines, lines starting with '#' and a first line "x,y"
/// are skipped. Errors name the file and line, e.g. "nodes.csv:3: expected two numbers 'x,y'".
std::vector<Vec2> read_positions_csv(const std::filesystem::path& file);

/// One buffer of traffic as `mcswarm radio --buffer` gives it: "NAME:CRIT:TTL:ACKS:PERIOD" with
/// CRIT lo|hi, TTL a number of ticks or "never", ACKS a number or "all" (= nodes - 1), PERIOD the
/// queueing period in ticks. E.g. "position:hi:80:9:100". Errors quote the spec.
struct TrafficBuffer {
  BufferSettings settings;
  Ticks period{100};
};
TrafficBuffer parse_traffic_buffer(std::string_view spec, std::size_t nodes);

struct RadioExperimentConfig {
  std::vector<Vec2> positions;                     ///< metres, one per node (2..kMaxRadioNodes nodes, at least two body radii apart)
  LinkModel link;                                  ///< propagation model
  MacSettings mac = MixedCriticalitySettings{};    ///< protocol and buffers, the same for every node
  std::vector<Ticks> periods{Ticks(100), Ticks(100)};  ///< per MAC buffer: every node queues one message per period
  Ticks duration = seconds_to_ticks(60);           ///< length of the run
  std::uint64_t seed = 1;                          ///< seeds the link draws

  /// Throws Error naming what is wrong (node count, periods, MAC and link settings).
  void validate() const;
};

/// The radio experiment that an experiment config describes: the nodes of [radio_experiment]
/// (arena.robot_count of them), its link model, MAC, periods, duration and seed, validated. Throws
/// Error naming the keys at fault, e.g. a positions file that cannot be read or has another number
/// of nodes, periods that do not match the buffers, or a link model that needs an arena
/// ("obstacle": the nodes stand in an empty plane).
RadioExperimentConfig radio_experiment_config(const ExperimentConfig& config);

/// parse_config and radio_experiment_config in one, with the latter's errors located like the
/// config's own (at the file and line, or the flag, that set the keys they name).
RadioExperimentConfig parse_radio_experiment_config(const ConfigSource& source);

/// Order statistics of a set of latencies, in ticks; all 0 when there are none (count = 0).
struct LatencySummary {
  std::size_t count = 0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};

struct BufferReport {
  std::string name;
  std::optional<BufferSettings> settings{};  ///< criticality, TTL, acks (mixed-criticality only)
  Ticks period{0};
  BufferCounters counters{};                 ///< summed over the nodes (AirTight: unicast copies)
  std::uint64_t messages = 0;                ///< messages the MAC accepted (AirTight: each as one copy per recipient)
  std::uint64_t pending = 0;                 ///< still queued at the end (the MACs that confirm)
  LatencySummary confirmation_latency{};     ///< queue -> removed as confirmed (AirTight: its last copy), at the sender
  std::uint64_t received_by_all = 0;         ///< messages every other node received at least once
  LatencySummary reception_latency{};        ///< queue -> the last peer's first reception

  /// Confirmed messages (AirTight: copies) per accepted one (0 if none were queued).
  [[nodiscard]] double delivery_ratio() const;
  /// Messages received by every peer per accepted message (0 if none were queued).
  [[nodiscard]] double received_by_all_ratio() const;
};

struct NodeReport {
  Vec2 position{};
  double hi_fraction = 0.0;        ///< ticks in HI / ticks
  std::uint64_t switches_to_hi = 0;
  double received_fraction = 0.0;  ///< the other nodes' messages it received at least once, per message
};

/// One message of the run, for analyses that need more than the summaries (e.g. whole latency
/// distributions): who queued it in which buffer when, and when the sender removed it as confirmed.
struct RadioMessage {
  std::uint16_t sender = 0;
  std::uint8_t buffer = 0;
  Tick queued{};
  std::optional<Tick> confirmed{};  ///< AirTight: its last copy; nullopt: expired, flushed or still queued at the end
};

struct RadioExperimentReport {
  std::string link_description;    ///< e.g. "paper (pdr_max 0.95, d0 0.5 m, k 0.25 /m)"
  std::string mac_name;
  bool confirms = false;           ///< whether the MAC confirms messages (mixed-criticality, AirTight)
  bool counts_copies = false;      ///< whether the buffer counters count unicast copies (AirTight)
  Ticks duration{0};
  std::uint64_t seed = 0;
  std::vector<BufferReport> buffers;
  std::vector<NodeReport> nodes;
  double hi_fraction = 0.0;        ///< ticks in HI summed over nodes / (nodes * ticks)
  std::uint64_t switches_to_hi = 0;
  std::uint64_t switches_to_lo = 0;
  MacCounters totals;              ///< summed over the nodes
  std::uint64_t collisions = 0;    ///< receiver-ticks lost to two frames at once (see SlotMedium)
  std::vector<RadioMessage> messages;  ///< every accepted message: sender by sender, each in queueing order
};

/// Runs the experiment (validates the config first).
RadioExperimentReport run_radio_experiment(const RadioExperimentConfig& config);

/// The report as the readable tables `mcswarm radio` prints.
std::string format_radio_report(const RadioExperimentReport& report);

/// The per-buffer numbers as CSV: a header, then one row per buffer; the run-wide numbers
/// (hi_fraction, switches) are repeated on every row so that each row stands alone.
void write_radio_report_csv(const RadioExperimentReport& report, std::ostream& out);

/// A one-line description of a link model and its parameters.
std::string describe_link(const LinkModel& link);

}  // namespace mcswarm
