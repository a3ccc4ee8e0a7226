// The distance-only link models: the PDR is a function of the sender-receiver distance alone.
//
//  * `PaperLinkModel` (the paper's, section 2.2 of the reference behaviour):
//
//        PDR(d) = pdr_max                                  for d <  d0
//        PDR(d) = pdr_max / (1 + ((d - d0) / F)^2)         for d >= d0
//
//    an inverse-square fall-off beyond d0, written as in the reference's `slot_radio` medium
//    (pdrModifier, dropoffStart, dropoffFactor). The paper writes it as
//    pdr_max / (1 + (k * max(0, d - d0))^2), so k = 1/F: k = 1 <-> F = 1, k = 1/8 <-> F = 8.
//    At d = d0 + F the PDR has halved. The dfrontier sweep uses pdr_max = 0.95, d0 = 0.5 m,
//    F in {1, 2, 4, 8}; even at distance 0 the PDR is pdr_max, never 1.
//  * `PerfectLink`: every frame arrives (PDR 1 at any distance), to test protocols and controllers
//    without losses.
//  * `UnitDiscLink`: PDR `pdr` up to `range`, 0 beyond, the classic connectivity-only model.
//
// Each becomes a LinkChannel through DistanceChannel (link_channel.hpp); measured tables of PDR
// against distance are in trace_link.hpp.
#pragma once

#include <string_view>

namespace mcswarm {

struct PaperLinkModel {
  static constexpr std::string_view kName = "paper";

  double pdr_max = 0.95;        ///< PDR up to d0 (the reference's pdrModifier), in (0, 1]
  double d0 = 0.5;              ///< metres; distance where the fall-off starts (dropoffStart)
  double dropoff_factor = 4.0;  ///< metres; F = 1/k (dropoffFactor; default k = 1/4); the PDR halves at d0 + F

  /// The model for the paper's k (k = 1/F), with the other parameters at their defaults.
  static PaperLinkModel with_k(double k) { return PaperLinkModel{.dropoff_factor = 1.0 / k}; }

  [[nodiscard]] double delivery_probability(double distance) const {
    if (distance < d0) return pdr_max;
    const double x = (distance - d0) / dropoff_factor;
    return pdr_max / (1.0 + x * x);
  }
  void validate(std::string_view key_path) const;
};

struct PerfectLink {
  static constexpr std::string_view kName = "perfect";

  [[nodiscard]] double delivery_probability(double /*distance*/) const { return 1.0; }
  void validate(std::string_view /*key_path*/) const {}
};

struct UnitDiscLink {
  static constexpr std::string_view kName = "unit-disc";

  double range = 2.0;  ///< metres; receivers at distance <= range can hear the sender
  double pdr = 1.0;    ///< PDR inside the range, in (0, 1]

  [[nodiscard]] double delivery_probability(double distance) const { return distance <= range ? pdr : 0.0; }
  void validate(std::string_view key_path) const;
};

}  // namespace mcswarm
