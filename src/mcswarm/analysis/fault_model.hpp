// Deterministic timing bounds of the mixed-criticality MAC under a fault model, AirTight style.
//
// Fault model at criticality level X: "at most F(X) failed receptions in any window of W
// consecutive slots". A reception belongs to one of the node's transmissions: the frame reaching
// a peer in the node's slot, or that peer's next frame (which carries the ack bit) reaching the
// node before its next own slot; both count in the slot of the transmission they belong to, as
// AirTight counts a transmission whose ack is lost as one fault. (Counting an ack failure in its
// own slot instead shifts it by at most L - 1 slots, so that model is covered by this one with a
// window of W - (L - 1).) Transmissions of other nodes do not matter: every node sends a frame,
// with its ack bits, in every one of its slots, whatever it has queued.
//
// What a failure costs: a transmission of a message needing K of the M = N - 1 peers fails when
// at least M - K + 1 = N - K peers do not ack it; acks accumulate over retransmissions, so the
// adversary that blocks the same N - K peers every time fails every transmission of the message
// at that price, and none cheaper. With at most F failed receptions in any W slots, and at most
// c = floor((W - 1) / L) + 1 own slots in any W slots, at most A = floor(F / (N - K)) of any c
// consecutive transmissions fail, so among n consecutive own slots at most
//
//     f(n) = A floor(n / c) + min(A, n mod c)
//
// fail, and failing the first A of every block of c reaches f(n) for every n at once: that is the
// worst-case pattern (fault_injector.hpp produces it).
//
// Response time (the protocol's rules, section 3.4): buffers are served in strict priority, one
// transmission per own slot, the head of a buffer until it is confirmed; a transmission that gets
// all its acks is confirmed at the next own slot (lazy settlement); LO buffers are absent in HI.
// For buffer b at level X, from a critical instant q at which b and every buffer above it queue a
// message (later ones periodically, the given periods being minimum inter-arrival times) and the
// first own slot is q + w (w in 1..L; w = L, a message queued in an own slot after the node has
// sent, is the worst): own slot n is s_n = q + w + (n - 1) L, instance k of b (queued at q + k P_b)
// succeeds in the first slot n with
//
//     n - f(n) >= (k + 1) + sum over higher-priority buffers c of ceil((s_n - q) / P_c)
//
// and is confirmed one round later, so R_k = s_n + L - q - k P_b. The instances of the busy period
// that starts at q are checked until a slot finds nothing to send. Expiry of higher-priority
// heads (which only removes work) is ignored, so the bound is safe with any expiry policy; it is
// reached exactly when no higher-priority message expires (every TTL met).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/mixed_criticality_mac.hpp"

namespace mcswarm::analysis {

/// At most `failures` failed receptions in any window of `window` consecutive slots.
struct FaultModel {
  std::uint32_t failures = 0;
  std::int64_t window = 100;
  /// Throws Error naming `what` unless window >= 1.
  void validate(std::string_view what) const;
};

/// One node's situation, as the bounds see it.
struct BoundSettings {
  std::size_t nodes = 10;         ///< N; a message needing K acks fails at N - K failed receptions
  std::size_t table_length = 10;  ///< L; one own slot per node per table round
  std::vector<BufferSettings> buffers;  ///< in priority order
  std::vector<Ticks> periods;     ///< per buffer: minimum time between two of its messages
  Ticks wait{10};                 ///< queueing to the first own slot, 1..L (L: the worst case)
  /// Throws Error naming what is wrong.
  void validate() const;
};

/// Own slots in any window of `window` slots: floor((window - 1) / L) + 1.
std::int64_t own_slots_per_window(std::int64_t window, std::size_t table_length);

/// f(n): the most transmissions among `own_slots` consecutive own slots that can fail when every
/// failed transmission costs `cost` failed receptions.
std::int64_t max_failed_transmissions(const FaultModel& model, std::size_t table_length, std::uint32_t cost,
                                      std::int64_t own_slots);

struct ResponseBound {
  bool bounded = false;           ///< false: the busy period never ends (every slot may fail, or too much work)
  Ticks response{0};              ///< worst case from queueing to confirmation
  std::int64_t worst_instance = 0;  ///< which message of the busy period takes longest (0 = the first)
  std::int64_t busy_slots = 0;    ///< own slots of the level's busy period
  bool meets_ttl = true;          ///< response <= TTL (true for buffers without a TTL that are bounded)
  std::uint32_t cost = 0;         ///< failed receptions per failed transmission used
};

/// The worst-case response of `buffer`'s messages at criticality `level` (a LO buffer has none
/// at HI: Error). Every failed transmission is charged the cost of the cheapest buffer in the
/// busy period (N - K for the largest K), which is exact when they all need the same acks.
ResponseBound worst_case_response(const BoundSettings& settings, std::size_t buffer, Criticality level,
                                  const FaultModel& model);

/// The largest F such that, with at most F failed receptions in any `window` slots, `buffer` still
/// meets its TTL at `level` (or, for a buffer without a TTL, its response stays bounded); nullopt
/// if even F = 0 does not.
std::optional<std::uint32_t> largest_tolerable_failures(const BoundSettings& settings, std::size_t buffer,
                                                        Criticality level, std::int64_t window);

/// The switch rule failed > a + b busy under a LO fault model: the number of transmissions into
/// the node's LO busy period (from the critical instant of all buffers) after whose failed
/// evaluation the node switches to HI at the earliest, or nullopt if the model cannot make it
/// switch.
std::optional<std::int64_t> earliest_switch(const BoundSettings& settings, const FaultModel& lo, double threshold_a,
                                            double threshold_b);

/// The largest F such that at most F failed receptions in any `window` slots never switch a
/// node to HI. If the node does not switch even when every transmission fails (b >= 1), the
/// result is the F at which they all fail (more changes nothing). Nullopt if even F = 0 switches.
std::optional<std::uint32_t> largest_failures_without_switch(const BoundSettings& settings, std::int64_t window,
                                                             double threshold_a, double threshold_b);

}  // namespace mcswarm::analysis
