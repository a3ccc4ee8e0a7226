#include "mcswarm/radio/log_distance_link.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mcswarm/core/assert.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/radio/radio_math.hpp"
#include "mcswarm/radio/settings_checks.hpp"
#include "mcswarm/radio/shadowing.hpp"
#include "mcswarm/world/raycast.hpp"

namespace mcswarm {

using radio_math::det_exp;
using radio_math::det_log;
using radio_math::det_log10;

double oqpsk_bit_error_rate(double snr) {
  // (-1)^k C(16, k) for k = 2..16.
  constexpr std::array<double, 15> kSignedBinomial{120,   -560,  1820, -4368, 8008, -11440, 12870, -11440,
                                                   8008, -4368, 1820, -560,  120,  -16,    1};
  double sum = 0.0;
  for (std::size_t i = 0; i < kSignedBinomial.size(); ++i) {
    const double k = static_cast<double>(i + 2);
    sum += kSignedBinomial[i] * det_exp(20.0 * snr * (1.0 / k - 1.0));
  }
  // The alternating sum loses a few ulps to cancellation at low SNR; the BER stays in [0, 0.5].
  return std::clamp(8.0 / 15.0 * (1.0 / 16.0) * sum, 0.0, 0.5);
}

double oqpsk_packet_delivery(double snr_db, std::uint32_t bytes) {
  // From 6.5 dB up the BER is below 4 exp(-44.7) = 1.6e-19, so 1 - BER rounds to 1 and so does the
  // PDR: answer without the 15 exponentials (a test checks the formula gives exactly 1 there).
  if (snr_db >= kOqpskCertainSnrDb) return 1.0;
  // 10^(SNR/10) = e^(SNR ln(10) / 10); (1 - BER)^(8 L) = e^(8 L ln(1 - BER)), 1 - BER rounded first
  // as in the formula (so a BER below half an ulp of 1 gives exactly 1).
  constexpr double kLn10Over10 = 0x1.d791c5f888822p-3;  // ln(10) / 10, rounded
  const double ber = oqpsk_bit_error_rate(det_exp(snr_db * kLn10Over10));
  return det_exp(8.0 * static_cast<double>(bytes) * det_log(1.0 - ber));
}

double LogDistanceLink::path_loss_db(double distance) const {
  return reference_loss_db + 10.0 * exponent * det_log10(std::max(distance, reference_distance_m) / reference_distance_m);
}

void LogDistanceLink::validate(std::string_view key_path) const {
  checks::finite(tx_power_dbm, key_path, "tx_power_dbm", "dBm");
  checks::finite(reference_loss_db, key_path, "reference_loss_db", "dB");
  checks::positive(reference_distance_m, key_path, "reference_distance_m", "metres");
  checks::positive(exponent, key_path, "exponent", "(path-loss exponent)");
  checks::finite(noise_floor_dbm, key_path, "noise_floor_dbm", "dBm");
  if (packet_bytes < 1 || packet_bytes > 127) {
    fail("{}.packet_bytes must be 1..127 (an IEEE 802.15.4 PSDU), not {}", key_path, packet_bytes);
  }
  checks::non_negative(shadowing_sigma_db, key_path, "shadowing_sigma_db", "dB");
  checks::positive(correlation_distance_m, key_path, "correlation_distance_m", "metres");
  checks::positive(correlation_time_s, key_path, "correlation_time_s", "seconds");
}

void ObstacleLink::validate(std::string_view key_path) const {
  propagation.validate(key_path);
  checks::non_negative(wall_loss_db, key_path, "wall_loss_db", "dB");
  checks::non_negative(obstacle_loss_db, key_path, "obstacle_loss_db", "dB");
}

namespace {

/// Walls and obstacles seen by an ObstacleLink (no scene: nothing in the way).
struct Attenuation {
  const StaticScene* scene = nullptr;
  double wall_loss_db = 0.0;
  double obstacle_loss_db = 0.0;

  [[nodiscard]] double between(Vec2 a, Vec2 b) const {
    if (scene == nullptr) return 0.0;
    const SegmentCrossings met = scene->segment_crossings(a, b);
    return wall_loss_db * static_cast<double>(met.walls) + obstacle_loss_db * static_cast<double>(met.obstacles);
  }
};

/// The channel of both models: SNR from path loss, shadowing and (for ObstacleLink) attenuation.
class SnrChannel final : public LinkChannel {
 public:
  SnrChannel(const LogDistanceLink& model, const LinkEnvironment& environment, Attenuation attenuation)
      : model_(model),
        shadowing_(environment.seed, model.shadowing_sigma_db, model.correlation_distance_m, model.correlation_time_s),
        node_count_(environment.node_count),
        attenuation_(attenuation) {}

  void delivery_probabilities(Tick t, NodeId sender, std::span<const Vec2> positions, std::span<double> pdr) override {
    MCSWARM_ASSERT(pdr.size() == positions.size() && sender.index() < positions.size(), "one PDR per node");
    const std::size_t s = sender.index();
    for (std::size_t r = 0; r < positions.size(); ++r) pdr[r] = r == s ? 0.0 : link_pdr(t, s, r, positions);
  }
  double delivery_probability(Tick t, NodeId from, NodeId to, std::span<const Vec2> positions) override {
    return link_pdr(t, from.index(), to.index(), positions);
  }
  [[nodiscard]] std::unique_ptr<LinkChannel> clone() const override { return std::make_unique<SnrChannel>(*this); }

 private:
  double link_pdr(Tick t, std::size_t a, std::size_t b, std::span<const Vec2> positions) const {
    // Everything from the lower id to the higher, so that both directions give the same bits.
    const std::size_t lo = std::min(a, b);
    const std::size_t hi = std::max(a, b);
    const Vec2 pa = positions[lo];
    const Vec2 pb = positions[hi];
    const double distance = std::sqrt(squared_norm(pb - pa));
    const double shadowing_db = shadowing_.at(lo * node_count_ + hi, (pa + pb) * 0.5, t);
    return oqpsk_packet_delivery(model_.snr_db(distance, shadowing_db, attenuation_.between(pa, pb)), model_.packet_bytes);
  }

  LogDistanceLink model_;
  ShadowingField shadowing_;
  std::size_t node_count_;
  Attenuation attenuation_;
};

}  // namespace

std::unique_ptr<LinkChannel> LogDistanceLink::make_channel(const LinkEnvironment& environment) const {
  return std::make_unique<SnrChannel>(*this, environment, Attenuation{});
}

std::unique_ptr<LinkChannel> ObstacleLink::make_channel(const LinkEnvironment& environment) const {
  return std::make_unique<SnrChannel>(
      propagation, environment,
      Attenuation{.scene = environment.scene, .wall_loss_db = wall_loss_db, .obstacle_loss_db = obstacle_loss_db});
}

}  // namespace mcswarm
