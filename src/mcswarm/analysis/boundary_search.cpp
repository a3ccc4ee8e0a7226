#include "mcswarm/analysis/boundary_search.hpp"

#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {

Boundary find_boundary(const std::function<double(double)>& miss, double meets, double misses, double threshold,
                       double relative_tolerance) {
  Boundary b{.meets = meets, .misses = misses, .miss_at_meets = miss(meets), .miss_at_misses = miss(misses), .evaluations = 2};
  if (!(b.miss_at_meets <= threshold)) {
    fail("the miss probability is already {:.4g} > {} at {}: nothing meets the threshold", b.miss_at_meets, threshold, meets);
  }
  if (!(b.miss_at_misses > threshold)) {
    fail("the miss probability is only {:.4g} <= {} at {}: the threshold is met throughout", b.miss_at_misses, threshold, misses);
  }
  while (b.misses - b.meets > relative_tolerance * b.misses) {
    const double mid = b.meets + (b.misses - b.meets) / 2.0;
    const double m = miss(mid);
    ++b.evaluations;
    if (m <= threshold) {
      b.meets = mid;
      b.miss_at_meets = m;
    } else {
      b.misses = mid;
      b.miss_at_misses = m;
    }
  }
  return b;
}

}  // namespace mcswarm::analysis
