#include "mcswarm/app/cohesion_policy.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <span>
#include <string>

#include "mcswarm/analysis/attempt_distribution.hpp"
#include "mcswarm/app/exploration_map.hpp"
#include "mcswarm/app/target_selection.hpp"
#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/frame.hpp"

namespace mcswarm {

std::optional<double> cohesion_weight(const CohesionPolicy& policy, const CohesionContext& context) {
  struct Weight {
    const CohesionContext& context;
    std::optional<double> operator()(const NoCohesion&) const { return std::nullopt; }
    std::optional<double> operator()(const ConstantCohesion& p) const { return p.coefficient; }
    std::optional<double> operator()(const HalfCohesion& p) const { return p.coefficient; }
    // The reference keeps lastHC as an unsigned tick that starts at 2^31, so that (t - lastHC) is
    // huge until the first HI; "no HI yet" is that case, stated directly.
    std::optional<double> operator()(const MixedCriticalityCohesion& p) const {
      if (context.last_hi && context.now - *context.last_hi < p.window) return p.coefficient;
      return std::nullopt;
    }
    std::optional<double> operator()(const PredictiveCohesion& p) const {
      MCSWARM_ASSERT(context.known != nullptr, "the predictive policy needs the robots the robot knows of");
      // Known robots are radio nodes of the run, so at most kMaxRadioNodes of them; only the first
      // `peers` entries are written and read.
      const std::span<const KnownRobot> known = context.known->entries();
      MCSWARM_ASSERT(known.size() <= kMaxRadioNodes, "more known robots than radio nodes");
      std::array<double, kMaxRadioNodes> distances;  // NOLINT(cppcoreguidelines-pro-type-member-init)
      std::size_t peers = 0;
      for (const KnownRobot& other : known) {
        distances[peers++] = std::sqrt(squared_norm(context.grid.cell_centre(other.current) - context.pose.position));
      }
      const double miss = analysis::predicted_deadline_miss(std::span<const double>(distances.data(), peers), p.link, p.prediction);
      if (miss > p.threshold) return p.coefficient;
      return std::nullopt;
    }
    std::optional<double> operator()(const CustomCohesion& p) const {
      const std::optional<double> weight = p.function->weight(context);
      if (weight && !std::isfinite(*weight)) {
        fail("cohesion policy '{}' returned the coefficient {} for node{} at tick {}: it must be finite (or none)",
             p.function->name(), *weight, context.robot.value(), context.now.count());
      }
      return weight;
    }
  };
  return std::visit(Weight{context}, policy);
}

CohesionPolicy bind_to_radio(CohesionPolicy policy, const LinkModel& link, const MacSettings& mac, std::size_t node_count) {
  auto* predictive = std::get_if<PredictiveCohesion>(&policy);
  if (predictive == nullptr) return policy;
  // Every robot predicts over the others it knows of, at most every other node of the network.
  static_assert(analysis::kMaxPeers + 1 == kMaxRadioNodes);
  const auto* mixed = std::get_if<MixedCriticalitySettings>(&mac);
  if (mixed == nullptr) fail("explorer.cohesion = \"predictive\" needs radio.mac.protocol = \"mixed-criticality\", not \"{}\"", mac_name(mac));
  const BufferSettings* position = nullptr;
  for (const BufferSettings& b : mixed->buffers) {
    if (b.name == "position") position = &b;
  }
  if (position == nullptr || !position->ttl) {
    fail("explorer.cohesion = \"predictive\" predicts the deadline misses of the buffer 'position', which needs a ttl_ticks in radio.mac.buffers");
  }
  try {
    predictive->link = analysis::distance_law(link);
  } catch (const Error& e) {
    fail("explorer.cohesion = \"predictive\": {}", e.what());
  }
  predictive->prediction = {.deadline = *position->ttl,
                            .table_length = mixed->slot_table.empty() ? node_count : mixed->slot_table.length,
                            .target_acks = position->target_acks};
  return policy;
}

std::string cohesion_policy_names() {
  std::string names;
  std::string aliases;
  for (const CohesionPolicyInfo& info : kCohesionPolicies) {
    names += fmt::format("{}{}", names.empty() ? "" : ", ", info.name);
    aliases += fmt::format("{}{}", aliases.empty() ? "" : ", ", info.alias);
  }
  return fmt::format("{} (or {})", names, aliases);
}

CohesionPolicy parse_cohesion_policy(std::string_view name) {
  for (const auto& info : kCohesionPolicies) {
    if (name == info.name || name == info.alias) return info.policy;
  }
  fail("unknown cohesion policy \"{}\"; valid names: {}", name, cohesion_policy_names());
}

const CohesionPolicyInfo* cohesion_policy_info(const CohesionPolicy& policy) {
  if (policy.index() >= kCohesionPolicies.size()) return nullptr;
  return &kCohesionPolicies[policy.index()];
}

std::string cohesion_policy_name(const CohesionPolicy& policy) {
  if (const auto* custom = std::get_if<CustomCohesion>(&policy)) return custom->function->name();
  return std::string(cohesion_policy_info(policy)->name);
}

}  // namespace mcswarm
