#include "mcswarm/radio/mac_protocol.hpp"

namespace mcswarm {
namespace {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

MacProtocol::Alternative make_mac(NodeId self, std::size_t node_count, const MacSettings& settings) {
  return std::visit(Overloaded{
                        [&](const MixedCriticalitySettings& s) -> MacProtocol::Alternative {
                          return MixedCriticalityMac(self, node_count, s);
                        },
                        [&](const NaiveBroadcastSettings& s) -> MacProtocol::Alternative {
                          return NaiveBroadcastMac(self, node_count, s);
                        },
                    },
                    settings);
}

}  // namespace

std::string_view mac_name(const MacSettings& settings) {
  return std::visit(Overloaded{
                        [](const MixedCriticalitySettings&) { return MixedCriticalityMac::kName; },
                        [](const NaiveBroadcastSettings&) { return NaiveBroadcastMac::kName; },
                    },
                    settings);
}

void validate(const MacSettings& settings, std::size_t node_count, std::string_view key_path) {
  std::visit(Overloaded{
                 [&](const MixedCriticalitySettings& s) { s.validate(node_count, key_path); },
                 [&](const NaiveBroadcastSettings& s) { s.validate(key_path); },
             },
             settings);
}

MacProtocol::MacProtocol(NodeId self, std::size_t node_count, const MacSettings& settings)
    : mac_(make_mac(self, node_count, settings)) {}

}  // namespace mcswarm
