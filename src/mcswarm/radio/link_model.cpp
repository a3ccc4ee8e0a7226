#include "mcswarm/radio/link_model.hpp"

#include <cmath>
#include <type_traits>

#include "mcswarm/core/error.hpp"

namespace mcswarm {
namespace {

void require_probability(double value, std::string_view key_path, std::string_view field) {
  if (!(value > 0.0 && value <= 1.0)) fail("{}.{} must be in (0, 1], not {}", key_path, field, value);
}

}  // namespace

void PaperLinkModel::validate(std::string_view key_path) const {
  require_probability(pdr_max, key_path, "pdr_max");
  if (!(std::isfinite(d0) && d0 >= 0.0)) fail("{}.d0 must be a finite distance >= 0 m, not {}", key_path, d0);
  if (!(std::isfinite(dropoff_factor) && dropoff_factor > 0.0)) {
    fail("{}.dropoff_factor must be a finite distance > 0 m (F = 1/k), not {}", key_path, dropoff_factor);
  }
}

void CustomLinkModel::validate(std::string_view key_path) const {
  if (factory == nullptr) fail("{}: a custom link model needs a factory of channels", key_path);
}

std::unique_ptr<LinkChannel> LinkModel::make_channel(const LinkEnvironment& environment) const {
  validate();
  return std::visit(
      [&](const auto& model) -> std::unique_ptr<LinkChannel> {
        using Model = std::remove_cvref_t<decltype(model)>;
        if constexpr (DistanceLinkModel<Model>) {
          return std::make_unique<DistanceChannel<Model>>(model);
        } else {
          return model.make_channel(environment);
        }
      },
      model_);
}

void UnitDiscLink::validate(std::string_view key_path) const {
  if (!(std::isfinite(range) && range >= 0.0)) fail("{}.range must be a finite distance >= 0 m, not {}", key_path, range);
  require_probability(pdr, key_path, "pdr");
}

}  // namespace mcswarm
