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
// and mcswarm adds one that looks ahead instead of back (issue 13, docs/analysis.md section 5):
//
//   predictive (pc) 8 d^3 while the predicted probability that the robot's position messages miss
//                   their deadline exceeds a threshold (default 0.01). The prediction is the
//                   analysis's no-backlog closed form, P(T > r) of the attempt count T for the
//                   distances to the positions the robot has received (the centres of the cells
//                   the others last said they were in): about 70 multiplications, no solver. It
//                   needs what the robot knows of its radio, the link model's law and the position
//                   buffer's TTL and target acks and the slot table's length, which `bind_to_radio`
//                   fills in from the run's settings when the swarm is built.
//
// A policy is asked at every decision (15 000 to 30 000 times in a 1200 s run of 10 robots), with a
// CohesionContext: the robot, the tick, its MAC's criticality and counters, the last tick it saw its
// MAC in HI, its pose and what it knows of the other robots. The built-in policies are a std::variant
// of small parameter structs, and `cohesion_weight` is the one place that interprets them. A
// researcher's own policy (C++ or Python) is a CohesionFunction given as `CustomCohesion`; it cannot
// be chosen by name from a config file, only by code. To add a built-in policy: a struct, an
// alternative, a branch in `cohesion_weight`, a row in `kCohesionPolicies` and its keys in
// experiment/config_keys.cpp (docs/architecture.md, "Adding things").
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "mcswarm/analysis/deadline_prediction.hpp"
#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/core/geometry.hpp"
#include "mcswarm/core/ids.hpp"
#include "mcswarm/core/tick.hpp"
#include "mcswarm/radio/criticality.hpp"
#include "mcswarm/radio/link_model.hpp"
#include "mcswarm/radio/mac_counters.hpp"
#include "mcswarm/radio/mac_protocol.hpp"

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
  MapGrid grid = kPaperGrid;                   ///< the grid of the robot's map, on which `known` gives cells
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

struct PredictiveCohesion {
  double coefficient = 8.0;  ///< score points per m^3 while active
  double threshold = 0.01;   ///< active while the predicted P(miss) of positions exceeds this, in [0, 1)
  /// The robot's model of its links and of the position messages' deadline (TTL, slot table
  /// length, target acks): the paper's defaults here, the run's own after `bind_to_radio`.
  analysis::DistanceLaw link = PaperLinkModel{};
  analysis::DeadlinePrediction prediction{};
};

struct CustomCohesion {
  std::shared_ptr<const CohesionFunction> function;
};

using CohesionPolicy =
    std::variant<NoCohesion, ConstantCohesion, HalfCohesion, MixedCriticalityCohesion, PredictiveCohesion, CustomCohesion>;

/// The cohesion coefficient (points per m^3) to use in `context`, or nothing when the term is off.
/// "Off" leaves the term out entirely, which matters while the centroid is undefined (NaN). A custom
/// function's answer is checked: a coefficient that is not finite is an Error naming the policy.
std::optional<double> cohesion_weight(const CohesionPolicy& policy, const CohesionContext& context);

/// One row of the table of policies.
struct CohesionPolicyInfo {
  std::string_view name;         ///< used in configs and on the command line
  std::string_view alias;        ///< the reference's short name, also accepted
  std::string_view description;  ///< one line
  CohesionPolicy policy;         ///< the policy with its default parameters (config keys: experiment/config_keys.cpp)
};

// constinit rather than constexpr: a constexpr table would need its destructor to be a constant
// expression, which a variant with CustomCohesion's shared_ptr is not to g++ 12 under UBSan.
// The order (row i is alternative i) is checked by cohesion_policy_test.
inline constinit const std::array<CohesionPolicyInfo, 5> kCohesionPolicies{{
    {"none", "nc", "no cohesion term", NoCohesion{}},
    {"constant", "cc", "cohesion always applied: cost 8 d^3, d = distance to the centroid in m", ConstantCohesion{}},
    {"half", "hc", "cohesion always applied at half the centroid distance: cost 8 (d/2)^3 = d^3", HalfCohesion{}},
    {"mixed", "mc", "cohesion 8 d^3 only while the MAC was in HI within the last window (the paper's method)",
     MixedCriticalityCohesion{}},
    {"predictive", "pc",
     "cohesion 8 d^3 while the predicted probability that positions miss their deadline (from the distances to "
     "the received positions) exceeds a threshold (docs/analysis.md)",
     PredictiveCohesion{}},
}};

/// `policy` with what it must know of the run's radio: for `predictive`, the distance law of
/// `link` and, from `mac`, the TTL and target acks of the buffer called "position" and the slot
/// table's length (one slot per node if the table is empty). An Error if the link model is not
/// distance-only, the MAC is not the mixed-criticality one or it has no position buffer with a TTL.
/// Other policies are returned unchanged.
CohesionPolicy bind_to_radio(CohesionPolicy policy, const LinkModel& link, const MacSettings& mac, std::size_t node_count);

/// The built-in policies' names and aliases as a reader is told them: "none, constant, ... (or nc,
/// cc, ...)", from kCohesionPolicies (for the command line's help and the parser's error).
[[nodiscard]] std::string cohesion_policy_names();

/// The policy called `name` (or its alias), with default parameters. Fails listing the valid names.
CohesionPolicy parse_cohesion_policy(std::string_view name);

/// The table row of a built-in policy's kind; nullptr for a custom policy.
const CohesionPolicyInfo* cohesion_policy_info(const CohesionPolicy& policy);

/// The name runs are recorded under: the table's name, or the custom function's.
std::string cohesion_policy_name(const CohesionPolicy& policy);

}  // namespace mcswarm
