// Measured traces: a table of PDR against distance, from a researcher's own radio measurements.
//
// The table is a list of points (d_k, p_k) with strictly increasing distances (metres) and PDRs in
// [0, 1]. Between two points the PDR is interpolated linearly,
//
//     PDR(d) = p_k + (p_{k+1} - p_k) (d - d_k) / (d_{k+1} - d_k)     for d_k <= d <= d_{k+1},
//
// and outside the table it is held at the end values (PDR(d) = p_0 for d < d_0 and p_last beyond
// the last point; end the table with a PDR of 0 to cut the range off). A single point is a constant
// PDR. It is a distance-only model, so its channel is a DistanceChannel.
//
// The CSV file has one "distance_m,pdr" pair per line; blank lines, lines starting with '#' and a
// first line "distance_m,pdr" are skipped. Every error names the file and line, e.g.
// "pdr.csv:4: distance 1.5 m is not greater than the 2 m of line 3".
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mcswarm {

struct TracePoint {
  double distance_m = 0.0;  ///< m, finite, >= 0
  double pdr = 0.0;         ///< in [0, 1]
  friend bool operator==(const TracePoint&, const TracePoint&) = default;
};

struct MeasuredTraceLink {
  static constexpr std::string_view kName = "trace";

  std::string source;               ///< where the table came from (the file; "" if built in code), for messages
  std::vector<TracePoint> points;   ///< at least one, distances strictly increasing

  /// Reads the table from a CSV file (config key: `file`). Throws Error naming the file and line.
  static MeasuredTraceLink from_csv(const std::filesystem::path& file);
  /// The same from CSV text; `source` names it in errors.
  static MeasuredTraceLink parse_csv(std::string_view text, std::string_view source);

  [[nodiscard]] double delivery_probability(double distance) const;
  /// Throws Error naming `key_path` (and the source) unless the table is as described above.
  void validate(std::string_view key_path) const;
};

}  // namespace mcswarm
