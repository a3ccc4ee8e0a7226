// MacProtocol: the one interface through which the simulation and the application use a node's MAC.
//
// The MAC protocols are a closed set, so this is a std::variant of them behind a thin class, not a
// virtual base: a call is a branch on a small index rather than an indirect call (every node's MAC
// is called three times per tick), and the MAC lives by value inside the run state (no heap object
// per node).
//
// Adding a protocol: a class with the members MacProtocol forwards to below (name kName,
// constructor `(NodeId self, std::size_t node_count, const Settings&)`, buffer_id, buffer_count,
// buffer_name, queue, act, receive, criticality, last_hi_tick, counters, buffer_counters,
// last_settlement, queued_messages), a settings struct with `using Protocol = TheClass;` and
// `validate(node_count, key_path) const`, one more alternative of `MacSettings`, and its keys in the
// config's key table. Everything here follows from the settings variant.
//
// The per-tick protocol, in the tick order of section 1.2 of the reference behaviour:
//
//   act phase      frame = mac.act(t)                  // what node i offers the medium this tick
//   medium         medium.deliver(t, frames, positions, receptions)
//   sense phase    msg = mac.receive(t, receptions[i]) // at most one payload for the application
//                  mac.queue(buffer, payload, t)       // zero or more; false = refused (LO in HI)
//   observe        mac.criticality(), mac.last_hi_tick(), mac.counters(), mac.last_settlement()
//
// Resolve buffer names once (buffer_id) and queue by BufferId in the loop.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "mcswarm/radio/mixed_criticality_mac.hpp"
#include "mcswarm/radio/naive_broadcast_mac.hpp"

namespace mcswarm {

/// The settings of the protocol to run; the alternative chosen selects the protocol.
using MacSettings = std::variant<MixedCriticalitySettings, NaiveBroadcastSettings>;

namespace detail {
template <class>
struct ProtocolsOf;
template <class... Settings>
struct ProtocolsOf<std::variant<Settings...>> {
  using type = std::variant<typename Settings::Protocol...>;
};
}  // namespace detail

/// The protocol name ("mixed-criticality", "naive-broadcast") that `settings` selects.
std::string_view mac_name(const MacSettings& settings);
/// Throws Error naming the offending key under `key_path`.
void validate(const MacSettings& settings, std::size_t node_count, std::string_view key_path = "radio.mac");

class MacProtocol {
 public:
  /// One protocol class per alternative of MacSettings, in the same order.
  using Alternative = detail::ProtocolsOf<MacSettings>::type;

 private:
  // Defined before the public members that use them (their return types are deduced).
  template <class F>
  decltype(auto) visit(F&& f) {
    return std::visit(std::forward<F>(f), mac_);
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), mac_);
  }

 public:
  /// The MAC of node `self` among `node_count` nodes. Validates `settings` (throws Error).
  MacProtocol(NodeId self, std::size_t node_count, const MacSettings& settings);

  [[nodiscard]] std::string_view name() const {
    return std::visit([](const auto& m) { return std::remove_cvref_t<decltype(m)>::kName; }, mac_);
  }
  [[nodiscard]] NodeId id() const { return visit([](const auto& m) { return m.id(); }); }

  [[nodiscard]] BufferId buffer_id(std::string_view name) const {
    return visit([name](const auto& m) { return m.buffer_id(name); });
  }
  [[nodiscard]] std::size_t buffer_count() const { return visit([](const auto& m) { return m.buffer_count(); }); }
  [[nodiscard]] std::string_view buffer_name(BufferId buffer) const {
    return visit([buffer](const auto& m) { return m.buffer_name(buffer); });
  }

  bool queue(BufferId buffer, const Payload& payload, Tick now) {
    return visit([&](auto& m) { return m.queue(buffer, payload, now); });
  }
  /// Looks the buffer up by name first: for configuration and tests, not for the per-tick path.
  bool queue(std::string_view buffer, const Payload& payload, Tick now) { return queue(buffer_id(buffer), payload, now); }
  [[nodiscard]] std::optional<Frame> act(Tick t) {
    return visit([t](auto& m) { return m.act(t); });
  }
  [[nodiscard]] std::optional<ReceivedMessage> receive(Tick t, const Reception& reception) {
    return visit([&](auto& m) { return m.receive(t, reception); });
  }

  [[nodiscard]] Criticality criticality() const { return visit([](const auto& m) { return m.criticality(); }); }
  [[nodiscard]] std::optional<Tick> last_hi_tick() const {
    return visit([](const auto& m) { return m.last_hi_tick(); });
  }
  [[nodiscard]] const MacCounters& counters() const {
    return visit([](const auto& m) -> const MacCounters& { return m.counters(); });
  }
  [[nodiscard]] const BufferCounters& buffer_counters(BufferId buffer) const {
    return visit([buffer](const auto& m) -> const BufferCounters& { return m.buffer_counters(buffer); });
  }
  [[nodiscard]] const std::optional<Settlement>& last_settlement() const {
    return visit([](const auto& m) -> const std::optional<Settlement>& { return m.last_settlement(); });
  }
  [[nodiscard]] std::size_t queued_messages() const {
    return visit([](const auto& m) { return m.queued_messages(); });
  }

  /// The concrete protocol, for protocol-specific state (e.g. busy/failed counters).
  [[nodiscard]] const Alternative& alternative() const { return mac_; }

 private:
  Alternative mac_;
};

}  // namespace mcswarm
