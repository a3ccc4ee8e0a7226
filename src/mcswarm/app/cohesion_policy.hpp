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
// A policy is asked at every decision (15 000 to 30 000 times in a 1200 s run of 10 robots), with a
// CohesionContext: the robot, the tick, its MAC's criticality and counters, the last tick it saw its
// MAC in HI, its pose and what it knows of the other robots. The built-in policies are a std::variant
// of small parameter structs, and `cohesion_weight` is the one place that interprets them. A
// researcher's own policy (C++ or Python) is a CohesionFunction given as `CustomCohesion`; it cannot
// be chosen by name from a config file, only by code. To add a built-in policy: a struct, an
// alternative, a branch in `cohesion_weight`, a row in `kCohesionPolicies` and its keys in the
// config's key table.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/mac_counters.hpp"

namespace mcswarm {

class KnownRobots;

/// What a policy is told at a decision.
struct CohesionContext {
  NodeId robot{};
  Tick now{};
  Criticality criticality = Criticality::kLo;  ///< the robot's MAC, after this tick's act
  std::optional<Tick> last_hi{};               ///< the last tick the robot saw its MAC in HI (none yet: never)
  const MacCounters* mac_counters = nullptr;   ///< the MAC's counters; null only in unit tests without a MAC
  Pose pose{};                                 ///< the robot's pose now
  const KnownRobots* known = nullptr;          ///< what the robot knows of the others (never null in a run)
};

/// A cohesion policy written outside the library. One instance serves every robot of a run (the
/// context says which robot asks) and is shared by copies of a simulation.
class CohesionFunction {
 public:
  virtual ~CohesionFunction() = default;
  /// The name runs are recorded under, e.g. "failure-rate".
  [[nodiscard]] virtual std::string name() const = 0;
  /// The coefficient in points per m^3, or nothing when the term is off.
  [[nodiscard]] virtual std::optional<double> weight(const CohesionContext& context) const = 0;
};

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

struct CustomCohesion {
  std::shared_ptr<const CohesionFunction> function;
};

using CohesionPolicy = std::variant<NoCohesion, ConstantCohesion, HalfCohesion, MixedCriticalityCohesion, CustomCohesion>;

/// The cohesion coefficient (points per m^3) to use in `context`, or nothing when the term is off.
/// "Off" leaves the term out entirely, which matters while the centroid is undefined (NaN). A custom
/// function's answer is checked: a coefficient that is not finite is an Error naming the policy.
std::optional<double> cohesion_weight(const CohesionPolicy& policy, const CohesionContext& context);

/// One row of the table of policies.
struct CohesionPolicyInfo {
  std::string_view name;         ///< used in configs and on the command line
  std::string_view alias;        ///< the reference's short name, also accepted
  std::string_view description;  ///< one line
  std::string_view parameters;   ///< the parameters and their defaults, human-readable
  CohesionPolicy policy;         ///< the policy with its default parameters
};

inline constexpr std::array<CohesionPolicyInfo, 4> kCohesionPolicies{{
    {"none", "nc", "no cohesion term", "-", NoCohesion{}},
    {"constant", "cc", "cohesion always applied: cost 8 d^3, d = distance to the centroid in m", "coefficient = 8 /m^3",
     ConstantCohesion{}},
    {"half", "hc", "cohesion always applied at half the centroid distance: cost 8 (d/2)^3 = d^3",
     "coefficient = 1 /m^3", HalfCohesion{}},
    {"mixed", "mc", "cohesion 8 d^3 only while the MAC was in HI within the last window (the paper's method)",
     "coefficient = 8 /m^3, window = 300 ticks", MixedCriticalityCohesion{}},
}};

/// The policy called `name` (or its alias), with default parameters. Fails listing the valid names.
CohesionPolicy parse_cohesion_policy(std::string_view name);

/// The table row of a built-in policy's kind; nullptr for a custom policy.
const CohesionPolicyInfo* cohesion_policy_info(const CohesionPolicy& policy);

/// The name runs are recorded under: the table's name, or the custom function's.
std::string cohesion_policy_name(const CohesionPolicy& policy);

}  // namespace mcswarm
