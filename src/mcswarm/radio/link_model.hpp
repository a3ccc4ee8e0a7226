// Link (propagation) models: the settings of the model that decides whether a frame reaches a node.
//
// A link model here is its fixed description (a settings struct, read from the config); during a run
// the slot medium asks a LinkChannel made from it (link_channel.hpp) for the delivery probability
// (PDR) from each sender to every node, and draws each receiver independently against it. The
// models, each documented with its formula and parameters in its header:
//
//  * distance only (distance_links.hpp): `PaperLinkModel` (the paper's, the default),
//    `PerfectLink`, `UnitDiscLink`;
//  * `LogDistanceLink` (log_distance_link.hpp): log-distance path loss with log-normal shadowing
//    correlated in space and time, and the IEEE 802.15.4 O-QPSK curve of PDR against SNR;
//  * `ObstacleLink` (log_distance_link.hpp): the same plus a loss in dB per wall and per obstacle
//    on the straight line between the two nodes;
//  * `GilbertElliottLink` (gilbert_elliott_link.hpp): bursty losses, a two-state channel per pair
//    on top of the paper's law;
//  * `MeasuredTraceLink` (trace_link.hpp): a measured table of PDR against distance, interpolated;
//  * `CustomLinkModel`: a model written outside the library (C++ or Python), given as a factory of
//    channels. It cannot be chosen from a config file, only by code.
//
// `LinkModel` is the set of these as a std::variant. A new built-in model is a settings struct with
// `validate(key_path) const` and either `double delivery_probability(double metres) const` (a
// distance-only model: the channel comes for free) or
// `std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment&) const`; one more alternative
// here; and its declaration with its config keys in experiment/config_keys.cpp (which `mcswarm
// list`, `config show` and docs/config.md follow). Every settings struct lists its fields with
// units, defaults and valid ranges, which is what its keys are.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "mcswarm/radio/distance_links.hpp"
#include "mcswarm/radio/gilbert_elliott_link.hpp"
#include "mcswarm/radio/link_channel.hpp"
#include "mcswarm/radio/log_distance_link.hpp"
#include "mcswarm/radio/trace_link.hpp"

namespace mcswarm {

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
  using Alternative = std::variant<PaperLinkModel, PerfectLink, UnitDiscLink, LogDistanceLink, ObstacleLink,
                                   GilbertElliottLink, MeasuredTraceLink, CustomLinkModel>;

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
