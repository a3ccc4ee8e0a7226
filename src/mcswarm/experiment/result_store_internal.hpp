// Pieces of the result store shared by its own source files (result_store*.cpp), not an API.
#pragma once

#include <string>
#include <vector>

#include "mcswarm/experiment/result_store_sqlite.hpp"
#include "mcswarm/sim/metrics.hpp"

namespace mcswarm::store_detail {

/// "time_s, coverage, ...": the series columns (kMetricColumns) for SQL.
[[nodiscard]] std::string series_column_list();

/// The sample in the kMetricColumns columns of `row` that start at column `first`.
[[nodiscard]] SecondSample read_sample(const Statement& row, int first);

/// Whether two series are the same bit for bit (every column of every sample).
[[nodiscard]] bool same_series(const std::vector<SecondSample>& a, const std::vector<SecondSample>& b);

}  // namespace mcswarm::store_detail
