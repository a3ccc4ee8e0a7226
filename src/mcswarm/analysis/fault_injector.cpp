#include "mcswarm/analysis/fault_injector.hpp"

#include "mcswarm/core/error.hpp"

namespace mcswarm::analysis {

WorstCaseFaultInjector::WorstCaseFaultInjector(const Settings& settings) : settings_(settings) {
  settings.model.validate("fault injector");
  if (settings.nodes < 2 || settings.victim.index() >= settings.nodes) fail("fault injector: victim outside the {} nodes", settings.nodes);
  if (settings.target_acks < 1 || settings.target_acks > settings.nodes - 1) {
    fail("fault injector: target acks must be in 1..{}", settings.nodes - 1);
  }
  const auto cost = static_cast<std::uint32_t>(settings.nodes - settings.target_acks);
  block_ = own_slots_per_window(settings.model.window, settings.table_length);
  per_block_ = static_cast<std::int64_t>(settings.model.failures / cost);
  // The `cost` highest ids other than the victim's.
  first_blocked_ = settings.nodes - cost;
  if (settings.victim.index() >= first_blocked_) --first_blocked_;
}

bool WorstCaseFaultInjector::delivered(Tick t, NodeId sender, NodeId receiver) const {
  if (sender != settings_.victim || t < settings_.first_own_slot) return true;
  const std::int64_t since = (t - settings_.first_own_slot).count();
  const auto length = static_cast<std::int64_t>(settings_.table_length);
  if (since % length != 0) return true;  // not one of the victim's own slots
  if ((since / length) % block_ >= per_block_) return true;
  return receiver.index() < first_blocked_ || receiver == settings_.victim;
}

}  // namespace mcswarm::analysis
