// Inverting the analysis: the largest value of a parameter (a formation's spacing, the link
// model's fall-off k) at which a miss probability still stays within a threshold.
//
// The search is a bisection on a bracket [meets, misses]: the miss probability at `meets` is at
// most the threshold, at `misses` above it. It returns the boundary to a relative tolerance: the
// largest value known to meet the threshold and the smallest known to miss it, with the miss
// probabilities at both. If the miss probability is continuous in the parameter (it is for the
// chain: every transition probability is continuous in the PDRs, and the PDR in the distance and
// k), the probability at the returned value is the threshold to within what the tolerance allows.
#pragma once

#include <functional>

namespace mcswarm::analysis {

struct Boundary {
  double meets = 0.0;          ///< largest value found with miss <= threshold
  double misses = 0.0;         ///< smallest value found with miss > threshold
  double miss_at_meets = 0.0;
  double miss_at_misses = 0.0;
  int evaluations = 0;
};

/// Bisection of [meets, misses] (miss(meets) <= threshold < miss(misses), checked: Error
/// otherwise) until misses - meets <= relative_tolerance * misses.
Boundary find_boundary(const std::function<double(double)>& miss, double meets, double misses, double threshold,
                       double relative_tolerance = 1e-4);

}  // namespace mcswarm::analysis
