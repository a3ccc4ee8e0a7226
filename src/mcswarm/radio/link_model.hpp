// Link (propagation) models: the settings of the model that decides whether a frame reaches a node.
//
// A link model here is its fixed description (a settings struct, read from the config); during a run
// the slot medium asks a LinkChannel made from it (link_channel.hpp) for the delivery probability
// (PDR) from each sender to every node, and draws each receiver independently against it.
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
//  * `CustomLinkModel`: a model written outside the library (C++ or Python), given as a factory of
//    channels. It cannot be chosen from a config file, only by code.
//
// `LinkModel` is the set of these as a std::variant. A new built-in model is a settings struct with
// `validate(key_path) const` and either `double delivery_probability(double metres) const` (a
// distance-only model: the channel comes for free) or
// `std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment&) const`; one more alternative
// here; and its declaration with its config keys in experiment/config_keys.cpp (which `mcswarm
// list`, `config show` and docs/config.md follow).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "mcswarm/radio/link_channel.hpp"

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

/// Makes the channels of a link model defined outside the library.
class LinkModelFactory {
 public:
  virtual ~LinkModelFactory() = default;
  /// One line for people: the model and its parameters.
  [[nodiscard]] virtual std::string describe() const = 0;
  /// The channel of one run (called once per run, and never during one).
  [[nodiscard]] virtual std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const = 0;
};

struct CustomLinkModel {
  static constexpr std::string_view kName = "custom";

  std::shared_ptr<const LinkModelFactory> factory;

  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const {
    return factory->make_channel(environment);
  }
  void validate(std::string_view key_path) const;
};

/// One of the link models above, chosen at configuration time.
class LinkModel {
 public:
  using Alternative = std::variant<PaperLinkModel, PerfectLink, UnitDiscLink, CustomLinkModel>;

  LinkModel() = default;  ///< the paper's model with its defaults
  /// Any of the models above is a LinkModel (implicit on purpose: `LinkModel link = PerfectLink{};`).
  template <class Model>
    requires std::is_constructible_v<Alternative, Model>
  LinkModel(Model model) : model_(std::move(model)) {}  // NOLINT(google-explicit-constructor)

  /// The channel of one run in `environment` (validates the settings first).
  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const;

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
