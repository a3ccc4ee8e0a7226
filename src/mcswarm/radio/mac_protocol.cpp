#include "mcswarm/radio/mac_protocol.hpp"

namespace mcswarm {
namespace {

template <class Settings>
using ProtocolOf = typename std::remove_cvref_t<Settings>::Protocol;

}  // namespace

std::string_view mac_name(const MacSettings& settings) {
  return std::visit([](const auto& s) { return ProtocolOf<decltype(s)>::kName; }, settings);
}

void validate(const MacSettings& settings, std::size_t node_count, std::string_view key_path) {
  std::visit([&](const auto& s) { s.validate(node_count, key_path); }, settings);
}

MacProtocol::MacProtocol(NodeId self, std::size_t node_count, const MacSettings& settings)
    : mac_(std::visit(
          [&](const auto& s) {
            return Alternative(std::in_place_type<ProtocolOf<decltype(s)>>, self, node_count, s);
          },
          settings)) {}

}  // namespace mcswarm
