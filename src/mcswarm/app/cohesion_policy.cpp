#include "mcswarm/app/cohesion_policy.hpp"

#include <string>

#include "mcswarm/core/error.hpp"

namespace mcswarm {

// cohesion_policy_info looks a policy up by its variant index.
static_assert([] {
  for (std::size_t i = 0; i < kCohesionPolicies.size(); ++i)
    if (kCohesionPolicies[i].policy.index() != i) return false;
  return true;
}(), "kCohesionPolicies must list the policies in the order of the CohesionPolicy alternatives");

std::optional<double> cohesion_weight(const CohesionPolicy& policy, Tick now, std::optional<Tick> last_hi) {
  struct Weight {
    Tick now;
    std::optional<Tick> last_hi;
    std::optional<double> operator()(const NoCohesion&) const { return std::nullopt; }
    std::optional<double> operator()(const ConstantCohesion& p) const { return p.coefficient; }
    std::optional<double> operator()(const HalfCohesion& p) const { return p.coefficient; }
    // The reference keeps lastHC as an unsigned tick that starts at 2^31, so that (t - lastHC) is
    // huge until the first HI; "no HI yet" is that case, stated directly.
    std::optional<double> operator()(const MixedCriticalityCohesion& p) const {
      if (last_hi && now - *last_hi < p.window) return p.coefficient;
      return std::nullopt;
    }
  };
  return std::visit(Weight{now, last_hi}, policy);
}

CohesionPolicy parse_cohesion_policy(std::string_view name) {
  std::string valid;
  for (const auto& info : kCohesionPolicies) {
    if (name == info.name || name == info.alias) return info.policy;
    valid += valid.empty() ? "" : ", ";
    valid += std::string(info.name) + " (" + std::string(info.alias) + ")";
  }
  fail("unknown cohesion policy \"{}\"; valid names: {}", name, valid);
}

const CohesionPolicyInfo& cohesion_policy_info(const CohesionPolicy& policy) {
  return kCohesionPolicies[policy.index()];
}

}  // namespace mcswarm
