#include "mcswarm/sim/metrics.hpp"

#include <fmt/format.h>

namespace mcswarm {

std::string metric_csv_header() {
  std::string header;
  for (const MetricColumn& column : kMetricColumns) {
    if (!header.empty()) header += ',';
    header += column.name;
  }
  return header;
}

std::string metric_csv_fields(const SecondSample& sample) {
  std::string fields;
  for (const MetricColumn& column : kMetricColumns) {
    if (!fields.empty()) fields += ',';
    std::visit([&](auto member) { fields += fmt::format("{}", sample.*member); }, column.member);
  }
  return fields;
}

}  // namespace mcswarm
