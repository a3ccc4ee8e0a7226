// Link (propagation) models: the probability that a frame from one node reaches another.
//
// The slot medium asks one question of a link model: for a sender-receiver distance d (metres),
// what is the packet delivery rate (PDR)? Each receiver is then drawn independently against it.
// Nothing here knows about obstacles, interference or fading: the reference models none of them.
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
// `LinkModel` is the closed set of these as a std::variant: a new model is a new struct with
// `delivery_probability(double) const` and `validate(key_path) const`, one more alternative here,
// and its declaration with its config keys in experiment/config_keys.cpp (which `mcswarm list`,
// `config show` and docs/config.md follow).
#pragma once

#include <cmath>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "mcswarm/core/geometry.hpp"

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

/// One of the link models above, chosen at configuration time.
class LinkModel {
 public:
  using Alternative = std::variant<PaperLinkModel, PerfectLink, UnitDiscLink>;

  LinkModel() = default;  ///< the paper's model with its defaults
  /// Any of the models above is a LinkModel (implicit on purpose: `LinkModel link = PerfectLink{};`).
  template <class Model>
    requires std::is_constructible_v<Alternative, Model>
  LinkModel(Model model) : model_(std::move(model)) {}  // NOLINT(google-explicit-constructor)

  /// PDR for two nodes `distance` metres apart, in [0, 1].
  [[nodiscard]] double delivery_probability(double distance) const {
    return std::visit([distance](const auto& m) { return m.delivery_probability(distance); }, model_);
  }
  [[nodiscard]] double delivery_probability(Vec2 from, Vec2 to) const {
    return delivery_probability(std::sqrt(squared_norm(to - from)));
  }

  [[nodiscard]] std::string_view name() const {
    return std::visit([](const auto& m) { return std::remove_cvref_t<decltype(m)>::kName; }, model_);
  }
  [[nodiscard]] const Alternative& alternative() const { return model_; }

  /// Throws Error naming `key_path` (e.g. "radio.link.pdr_max must be in (0, 1], not 1.5").
  void validate(std::string_view key_path = "radio.link") const {
    std::visit([key_path](const auto& m) { m.validate(key_path); }, model_);
  }

 private:
  Alternative model_;
};

}  // namespace mcswarm
