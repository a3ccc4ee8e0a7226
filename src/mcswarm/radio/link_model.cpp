#include "mcswarm/radio/link_model.hpp"

#include <type_traits>

#include "mcswarm/core/error.hpp"

namespace mcswarm {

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

}  // namespace mcswarm
