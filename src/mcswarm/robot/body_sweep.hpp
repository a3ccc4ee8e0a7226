// Pairs of nearby robot bodies, found by sweep and prune along x.
//
// Both robot-robot queries of a tick ask for the pairs of bodies whose centres are close: the
// physics broadphase (which bodies may touch during the tick) and the rangefinders (which bodies a
// ray could hit). Testing every pair costs n (n - 1) / 2 per query, a third of a 1000-robot tick.
// `BodySweep` keeps the body indices sorted by x from one query to the next and, for each body,
// looks only at the bodies after it in that order whose x lies within the distance: bodies spread
// over an arena cost O(n) per query. The order is repaired by insertion sort, which costs about one
// comparison per body when the bodies have moved a few millimetres since the last query, as they
// do between ticks.
//
// The sweep proposes every pair whose x distance is within the limit (with a relative slack of
// 1e-12, so that rounding can never drop a pair whose squared distance is within the limit's
// square), and the caller's own exact test decides. The pairs come out sorted by (first, second),
// first < second, whatever the sweep order, so everything computed from them is independent of it.
#pragma once

#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include "mcswarm/robot/motion.hpp"

namespace mcswarm {

/// Two bodies by index, first < second.
struct BodyPair {
  std::uint32_t first = 0;
  std::uint32_t second = 0;
  friend constexpr auto operator<=>(const BodyPair&, const BodyPair&) = default;
};

class BodySweep {
 public:
  /// Fills `pairs` with the pairs (i < j) of `bodies` for which `accept(i, j)` holds, sorted, asking
  /// only about pairs whose x distance is at most `limit` (plus the slack); `accept` must reject
  /// every pair whose centres are farther apart than `limit`. Allocates only when `pairs` or the
  /// sort order reach a new size.
  template <class Accept>
  void find_pairs(std::span<const BodyState> bodies, double limit, Accept&& accept, std::vector<BodyPair>& pairs) {
    sort_by_x(bodies);
    pairs.clear();
    const double x_limit = limit * (1.0 + kRelativeSlack);
    const std::size_t count = order_.size();
    for (std::size_t a = 0; a < count; ++a) {
      const double x = xs_[a];
      for (std::size_t b = a + 1; b < count && xs_[b] - x <= x_limit; ++b) {
        const std::uint32_t i = std::min(order_[a], order_[b]);
        const std::uint32_t j = std::max(order_[a], order_[b]);
        if (accept(std::size_t{i}, std::size_t{j})) pairs.push_back({i, j});
      }
    }
    std::sort(pairs.begin(), pairs.end());
  }

 private:
  static constexpr double kRelativeSlack = 1e-12;

  /// Brings order_ (body indices) and xs_ (their x, in that order) up to date for `bodies`.
  void sort_by_x(std::span<const BodyState> bodies) {
    if (order_.size() != bodies.size()) {
      order_.resize(bodies.size());
      std::iota(order_.begin(), order_.end(), std::uint32_t{0});
      xs_.resize(bodies.size());
    }
    for (std::size_t a = 0; a < order_.size(); ++a) {
      const std::uint32_t index = order_[a];
      const double x = bodies[index].pose.position.x;
      std::size_t b = a;
      for (; b > 0 && xs_[b - 1] > x; --b) {
        xs_[b] = xs_[b - 1];
        order_[b] = order_[b - 1];
      }
      xs_[b] = x;
      order_[b] = index;
    }
  }

  std::vector<std::uint32_t> order_;  ///< body indices by increasing x (as of the last query)
  std::vector<double> xs_;            ///< their x coordinates, m
};

}  // namespace mcswarm
