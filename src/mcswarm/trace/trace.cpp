#include "mcswarm/trace/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>

#include "mcswarm/core/error.hpp"

namespace mcswarm {

std::vector<SecondSample> trace_samples(const Trace& trace) {
  std::vector<SecondSample> samples;
  bool sized = false;
  for (const MetricColumn& column : kMetricColumns) {
    const auto found = std::find_if(trace.metrics.begin(), trace.metrics.end(),
                                    [&](const TraceMetricColumn& c) { return c.name == column.name; });
    if (found == trace.metrics.end()) fail("the trace has no '{}' metric column", column.name);
    std::visit(
        [&](const auto& values, auto member) {
          using Value = typename std::decay_t<decltype(values)>::value_type;
          using Member = std::decay_t<decltype(std::declval<SecondSample>().*member)>;
          if constexpr (!std::is_same_v<Value, Member>) {
            fail("the trace's '{}' metric column has the wrong type", column.name);
          } else {
            if (!sized) {
              samples.resize(values.size());
              sized = true;
            }
            if (values.size() != samples.size())
              fail("the trace's '{}' metric column has {} values, not {}", column.name, values.size(), samples.size());
            for (std::size_t i = 0; i < values.size(); ++i) samples[i].*member = values[i];
          }
        },
        found->values, column.member);
  }
  return samples;
}

std::string first_series_difference(const std::vector<SecondSample>& expected, const std::vector<SecondSample>& actual) {
  const std::size_t common = std::min(expected.size(), actual.size());
  for (std::size_t i = 0; i < common; ++i) {
    for (const MetricColumn& column : kMetricColumns) {
      const std::string difference = std::visit(
          [&](auto member) -> std::string {
            const auto a = expected[i].*member;
            const auto b = actual[i].*member;
            // Bit for bit: a stored NaN equals a re-simulated NaN, and 0.0 differs from -0.0.
            if constexpr (std::is_same_v<std::decay_t<decltype(a)>, double>) {
              if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return {};
            } else if (a == b) {
              return {};
            }
            return fmt::format("t = {} s, {}: {} against {}", expected[i].time_s, column.name, a, b);
          },
          column.member);
      if (!difference.empty()) return difference;
    }
  }
  if (expected.size() != actual.size())
    return fmt::format("the series have {} and {} samples", expected.size(), actual.size());
  return {};
}

}  // namespace mcswarm
