// LinkChannel: a link model as the slot medium uses it during one run.
//
// The medium asks one question per sending node per tick: "what is the delivery probability (PDR)
// from this sender to every node, now?" and then draws each receiver independently against it with
// a keyed uniform (slot_medium.hpp). A channel answers from anything it is given: the tick, the
// sender and receiver ids, every node's position after this tick's motion, and the run's
// environment (the seed for keyed draws of its own, the arena's walls and obstacles). That is
// enough for distance laws, obstacle attenuation, shadowing that varies in space and time, bursty
// per-link channels and measured tables.
//
// Why a channel separate from the model's settings (link_model.hpp): settings are the fixed
// description of a run (the spec, shared by copies of a simulation); a channel may keep state that
// evolves during the run (a Gilbert-Elliott link's current state), which belongs to the run's
// changing state and is copied with it (`clone`). Stateful channels must still be deterministic:
// every random quantity comes from a key of (seed, stream kind, indices), so that the answers do not
// depend on the order or the number of questions asked.
//
// Why one call per sender and not per pair: the dispatch (a virtual call, or a Python call for a
// model written in Python) is paid once per transmission, and per-sender work (the sender's
// position, key prefixes) is done once for all receivers.
//
// Distance-only models (the paper's law, perfect, unit-disc) need none of this: a settings struct
// with `double delivery_probability(double metres) const` becomes a channel through DistanceChannel.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"

namespace mcswarm {

class StaticScene;

/// What a channel may consult besides the positions: fixed for the whole run.
struct LinkEnvironment {
  std::uint64_t seed = 1;              ///< the run's seed, for the channel's own keyed draws
  std::size_t node_count = 0;          ///< nodes 0..node_count-1 share the medium
  const StaticScene* scene = nullptr;  ///< the arena's walls and obstacles; null if there is no arena
};

class LinkChannel {
 public:
  virtual ~LinkChannel() = default;

  /// The PDR in [0, 1] from `sender` to every node in tick `t`, written to `pdr` (one entry per
  /// node; the sender's own entry is not read). `positions` has one entry per node, after motion.
  virtual void delivery_probabilities(Tick t, NodeId sender, std::span<const Vec2> positions,
                                      std::span<double> pdr) = 0;

  /// The PDR of the one directed link `from` -> `to` in tick `t` (e.g. for a unicast MAC's ack,
  /// which travels back). Equal to entry `to` of delivery_probabilities(t, from, ...). The default
  /// computes the whole row; channels override it when one link is cheaper.
  virtual double delivery_probability(Tick t, NodeId from, NodeId to, std::span<const Vec2> positions);

  /// A copy with the same state, for a copy of the simulation (branching a run).
  [[nodiscard]] virtual std::unique_ptr<LinkChannel> clone() const = 0;

 protected:
  LinkChannel() = default;
  LinkChannel(const LinkChannel&) = default;
  LinkChannel& operator=(const LinkChannel&) = default;

 private:
  std::vector<double> row_;  // scratch of the default delivery_probability
};

/// A model whose PDR depends on the distance only.
template <class Model>
concept DistanceLinkModel = requires(const Model& model, double metres) {
  { model.delivery_probability(metres) } -> std::convertible_to<double>;
};

/// The channel of a distance-only model: PDR(|to - from|), no state.
template <DistanceLinkModel Model>
class DistanceChannel final : public LinkChannel {
 public:
  explicit DistanceChannel(Model model) : model_(std::move(model)) {}

  void delivery_probabilities(Tick /*t*/, NodeId sender, std::span<const Vec2> positions,
                              std::span<double> pdr) override {
    MCSWARM_ASSERT(pdr.size() == positions.size() && sender.index() < positions.size(), "one PDR per node");
    const Vec2 from = positions[sender.index()];
    for (std::size_t r = 0; r < positions.size(); ++r) pdr[r] = model_.delivery_probability(link_distance(from, positions[r]));
  }
  double delivery_probability(Tick /*t*/, NodeId from, NodeId to, std::span<const Vec2> positions) override {
    return model_.delivery_probability(link_distance(positions[from.index()], positions[to.index()]));
  }
  [[nodiscard]] std::unique_ptr<LinkChannel> clone() const override { return std::make_unique<DistanceChannel>(*this); }

 private:
  // sqrt of the squared norm rather than hypot: the coordinates are metres, far from overflow.
  static double link_distance(Vec2 from, Vec2 to) { return std::sqrt(squared_norm(to - from)); }
  Model model_;
};

}  // namespace mcswarm
