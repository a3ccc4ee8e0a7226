#include "mcswarm/radio/trace_link.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "mcswarm/core/error.hpp"
#include "mcswarm/core/text_numbers.hpp"

namespace mcswarm {

MeasuredTraceLink MeasuredTraceLink::parse_csv(std::string_view text, std::string_view source) {
  MeasuredTraceLink trace{.source = std::string(source), .points = {}};
  std::size_t previous_line = 0;
  bool first_content_line = true;
  std::size_t number = 0;
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t newline = text.find('\n', start);
    const std::string_view line = trim_blanks(text.substr(start, newline == std::string_view::npos ? std::string_view::npos : newline - start));
    start = newline == std::string_view::npos ? text.size() + 1 : newline + 1;
    ++number;
    if (line.empty() || line.front() == '#') continue;
    const bool header = first_content_line && line == "distance_m,pdr";
    first_content_line = false;
    if (header) continue;
    const auto comma = line.find(',');
    const std::optional<double> distance = comma == std::string_view::npos ? std::nullopt : parse_finite_number(line.substr(0, comma));
    const std::optional<double> pdr = comma == std::string_view::npos ? std::nullopt : parse_finite_number(line.substr(comma + 1));
    if (!distance || !pdr) fail("{}:{}: expected 'distance_m,pdr' (two numbers), got '{}'", source, number, line);
    if (*distance < 0.0) fail("{}:{}: distance {} m is negative", source, number, *distance);
    if (*pdr < 0.0 || *pdr > 1.0) fail("{}:{}: PDR {} is not in [0, 1]", source, number, *pdr);
    if (!trace.points.empty() && *distance <= trace.points.back().distance_m) {
      fail("{}:{}: distance {} m is not greater than the {} m of line {} (distances must increase)", source, number,
           *distance, trace.points.back().distance_m, previous_line);
    }
    trace.points.push_back({.distance_m = *distance, .pdr = *pdr});
    previous_line = number;
  }
  if (trace.points.empty()) fail("{}: no 'distance_m,pdr' points (at least one is needed)", source);
  return trace;
}

MeasuredTraceLink MeasuredTraceLink::from_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("{}: cannot open the PDR trace file", file.string());
  std::ostringstream text;
  text << in.rdbuf();
  return parse_csv(text.str(), file.string());
}

double MeasuredTraceLink::delivery_probability(double distance) const {
  // The first point beyond `distance`; the segment before it holds the distance.
  const auto after = std::upper_bound(points.begin(), points.end(), distance,
                                      [](double d, const TracePoint& point) { return d < point.distance_m; });
  if (after == points.begin()) return points.front().pdr;
  if (after == points.end()) return points.back().pdr;
  const TracePoint& lo = *(after - 1);
  const TracePoint& hi = *after;
  return lo.pdr + (hi.pdr - lo.pdr) * (distance - lo.distance_m) / (hi.distance_m - lo.distance_m);
}

void MeasuredTraceLink::validate(std::string_view key_path) const {
  const std::string where = source.empty() ? std::string(key_path) : fmt::format("{} ({})", key_path, source);
  if (points.empty()) fail("{}: the PDR trace has no points", where);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TracePoint& p = points[i];
    if (!(std::isfinite(p.distance_m) && p.distance_m >= 0.0)) {
      fail("{}: point {} has distance {} m; distances must be finite and >= 0", where, i, p.distance_m);
    }
    if (!(p.pdr >= 0.0 && p.pdr <= 1.0)) fail("{}: point {} has PDR {}; it must be in [0, 1]", where, i, p.pdr);
    if (i > 0 && !(p.distance_m > points[i - 1].distance_m)) {
      fail("{}: point {} at {} m does not come after point {} at {} m (distances must increase)", where, i,
           p.distance_m, i - 1, points[i - 1].distance_m);
    }
  }
}

}  // namespace mcswarm
