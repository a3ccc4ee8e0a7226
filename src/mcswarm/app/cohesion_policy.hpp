// Cohesion policies: when, and how strongly, a robot is pulled towards the other robots.
//
// Cohesion is the term of the target score that keeps the swarm within radio range: a candidate cell
// whose centre is d metres from the centroid of the other robots loses `coefficient * d^3` points
// (reference behaviour, sections 4.5 and 4.9). A policy decides, at each decision, whether the term
// applies and with which coefficient. The paper compares four:
//
//   none     (nc)  never
//   constant (cc)  always, 8 d^3
//   half     (hc)  always, d^3, which is 8 (d/2)^3: the paper's "half the centroid distance"
//   mixed    (mc)  8 d^3 while the node's MAC has been in HI at some tick of the last 300 ticks
//
// The set is closed, so a policy is a std::variant of small parameter structs and `cohesion_weight`
// is the one place that interprets them. To add a policy: add a struct, an alternative, a branch in
// `cohesion_weight`, a row in `kCohesionPolicies` (names and description), and the policy's config
// keys in experiment/config_keys.cpp (docs/architecture.md, "Adding things").
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <variant>

#include "mcswarm/core/tick.hpp"

namespace mcswarm {

struct NoCohesion {};
struct ConstantCohesion {
  double coefficient = 8.0;  ///< score points per m^3
};
struct HalfCohesion {
  double coefficient = 1.0;  ///< score points per m^3 (8 (d/2)^3 = d^3)
};
struct MixedCriticalityCohesion {
  double coefficient = 8.0;  ///< score points per m^3 while active
  Ticks window{300};         ///< active while the last HI tick is less than this old
};

using CohesionPolicy = std::variant<NoCohesion, ConstantCohesion, HalfCohesion, MixedCriticalityCohesion>;

/// The cohesion coefficient (points per m^3) to use at tick `now`, or nothing when the term is off.
/// `last_hi` is the most recent tick at which the node's MAC was in HI (none yet: never). "Off"
/// leaves the term out entirely, which matters while the centroid is undefined (NaN).
std::optional<double> cohesion_weight(const CohesionPolicy& policy, Tick now, std::optional<Tick> last_hi);

/// One row of the table of policies.
struct CohesionPolicyInfo {
  std::string_view name;         ///< used in configs and on the command line
  std::string_view alias;        ///< the reference's short name, also accepted
  std::string_view description;  ///< one line
  CohesionPolicy policy;         ///< the policy with its default parameters (config keys: experiment/config_keys.cpp)
};

inline constexpr std::array<CohesionPolicyInfo, 4> kCohesionPolicies{{
    {"none", "nc", "no cohesion term", NoCohesion{}},
    {"constant", "cc", "cohesion always applied: cost 8 d^3, d = distance to the centroid in m", ConstantCohesion{}},
    {"half", "hc", "cohesion always applied at half the centroid distance: cost 8 (d/2)^3 = d^3", HalfCohesion{}},
    {"mixed", "mc", "cohesion 8 d^3 only while the MAC was in HI within the last window (the paper's method)",
     MixedCriticalityCohesion{}},
}};

/// The policy called `name` (or its alias), with default parameters. Fails listing the valid names.
CohesionPolicy parse_cohesion_policy(std::string_view name);

/// The table row of a policy's kind.
const CohesionPolicyInfo& cohesion_policy_info(const CohesionPolicy& policy);

}  // namespace mcswarm
