// What a run reports: one sample of the swarm's metrics per simulated second.
//
// `SecondSample` is the row type of every per-second output (CSV of `mcswarm run`, the result
// store's series table, the export). `kMetricColumns` is the one list of its columns, so writers and
// readers never spell the column set twice: add a metric by adding a field and a row here.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

namespace mcswarm {

struct SecondSample {
  double time_s = 0.0;           ///< simulated seconds at the sample (t / 100; 1, 2, ..., 1200)
  double coverage = 0.0;         ///< reference metric: mean over robots of the known (Free or Occupied) fraction of the own 61x61 map
  double coverage_union = 0.0;   ///< fraction of the truly free cells that at least one robot has marked Free
  double hi_fraction = 0.0;      ///< fraction of robots whose MAC is in HI at the sample
  std::uint64_t messages_sent = 0;       ///< cumulative payload frames sent by all robots (first sends and retransmissions)
  std::uint64_t messages_confirmed = 0;  ///< cumulative messages confirmed by all peers
  std::uint64_t messages_expired = 0;    ///< cumulative messages dropped by their time-to-live
  std::uint64_t false_occupied = 0;      ///< cells marked Occupied (summed over robots' maps) that contain no obstacle or wall
};

/// A column of SecondSample: its name in CSV/SQL and a pointer to the member.
struct MetricColumn {
  std::string_view name;
  std::variant<double SecondSample::*, std::uint64_t SecondSample::*> member;
};

inline constexpr std::array<MetricColumn, 8> kMetricColumns{{
    {"time_s", &SecondSample::time_s},
    {"coverage", &SecondSample::coverage},
    {"coverage_union", &SecondSample::coverage_union},
    {"hi_fraction", &SecondSample::hi_fraction},
    {"messages_sent", &SecondSample::messages_sent},
    {"messages_confirmed", &SecondSample::messages_confirmed},
    {"messages_expired", &SecondSample::messages_expired},
    {"false_occupied", &SecondSample::false_occupied},
}};

/// The value of one column of a sample as a double (for SQL and plotting).
inline double column_value(const SecondSample& sample, const MetricColumn& column) {
  return std::visit([&](auto member) { return static_cast<double>(sample.*member); }, column.member);
}

}  // namespace mcswarm

namespace mcswarm {

/// "time_s,coverage,..." : the names of kMetricColumns joined by commas.
std::string metric_csv_header();
/// One sample as CSV fields in kMetricColumns order; doubles in the shortest text that reads back
/// to the same value, so CSV round-trips exactly.
std::string metric_csv_fields(const SecondSample& sample);

}  // namespace mcswarm
