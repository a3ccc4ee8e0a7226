// Log-distance path loss with log-normal shadowing and the IEEE 802.15.4 O-QPSK reception curve, in
// the manner of ns-3 (LogDistancePropagationLossModel and the LR-WPAN error model), and the same
// with obstacle attenuation.
//
// `LogDistanceLink`: the SNR of the link between nodes i and j at distance d, in dB, is
//
//     SNR = (P_tx - PL(d) - S_ij - A_ij) - N
//     PL(d) = PL(d_ref) + 10 n log10(max(d, d_ref) / d_ref)
//
// with P_tx the transmit power (dBm), PL(d_ref) the loss at the reference distance (dB), n the
// path-loss exponent, N the noise floor (dBm), S_ij the shadowing of the pair in dB (shadowing.hpp:
// a Gaussian field of standard deviation sigma over the link's midpoint and time, correlated over
// `correlation_distance_m` and `correlation_time_s`; 0 if sigma = 0) and A_ij the attenuation by
// obstacles (0 here; see ObstacleLink). The PDR is the probability that a frame of L bytes has no
// bit error at that SNR, for 2.4 GHz O-QPSK with DSSS (16 chip sequences of 32 chips, 250 kb/s;
// IEEE 802.15.4-2006 Annex E, the formula ns-3 uses):
//
//     BER(s) = (8/15) (1/16) sum_{k=2..16} (-1)^k C(16, k) exp(20 s (1/k - 1)),   s = 10^(SNR/10)
//     PDR    = (1 - BER)^(8 L)
//
// The curve is steep: for L = 32 bytes the PDR is 1% at -3.08 dB, 50% at -1.53 dB and 99% at
// +0.59 dB. Only the PSDU's bits count (the synchronisation header is not modelled, as in ns-3).
//
// Defaults (each a field below): P_tx = -25 dBm, the CC2420's lowest setting; PL(1 m) = 40.05 dB,
// the free-space (Friis) loss at 1 m and 2.4 GHz, 20 log10(4 pi f d / c); n = 4, as for antennas a
// few centimetres above the floor (beyond the two-ray breakpoint 4 h_t h_r / lambda, about 8 cm for
// 5 cm antennas, the loss grows with 40 log10 d); N = -95 dBm, which puts the 1% PER point of a
// 20-byte PSDU at -94.6 dBm, the CC2420's typical sensitivity (-95 dBm at 1% PER, 20 bytes);
// L = 32 bytes (a 16-byte payload and 16 bytes of header, ack bits and FCS); sigma = 4 dB; 1 m and
// 5 s. Without shadowing the PDR is above 99% up to 5.4 m, 50% at 6.1 m and below 1% beyond 6.7 m.
//
// `ObstacleLink`: the same with A_ij = wall_loss_db * (walls met) + obstacle_loss_db * (obstacles
// met), counting the walls and obstacles of the arena that the straight segment between the two
// nodes' positions meets (StaticScene::segment_crossings; touching counts). In a run without a
// scene there is nothing to meet.
//
// The exponentials and logarithms above are radio_math.hpp's deterministic ones, so every machine
// computes the same PDRs.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>

#include "mcswarm/radio/link_channel.hpp"

namespace mcswarm {

/// The O-QPSK bit error rate at linear SNR `snr` (> 0), from the formula above; in [0, 0.5].
[[nodiscard]] double oqpsk_bit_error_rate(double snr);
/// The probability that `bytes` bytes arrive without a bit error at `snr_db`: (1 - BER)^(8 bytes).
[[nodiscard]] double oqpsk_packet_delivery(double snr_db, std::uint32_t bytes);
/// From this SNR (dB) up, 1 - BER rounds to 1 in double precision: the PDR is exactly 1.
inline constexpr double kOqpskCertainSnrDb = 6.5;

struct LogDistanceLink {
  static constexpr std::string_view kName = "log-distance";

  double tx_power_dbm = -25.0;           ///< P_tx, dBm, finite
  double reference_loss_db = 40.05;      ///< PL(d_ref), dB, finite
  double reference_distance_m = 1.0;     ///< d_ref, m, > 0; closer links have PL(d_ref)
  double exponent = 4.0;                 ///< n, > 0 (2 free space, 3-4 indoors and near the floor)
  double noise_floor_dbm = -95.0;        ///< N, dBm, finite
  std::uint32_t packet_bytes = 32;       ///< L, 1..127 (the 802.15.4 PSDU limit)
  double shadowing_sigma_db = 4.0;       ///< sigma, dB, >= 0 (0: no shadowing)
  double correlation_distance_m = 1.0;   ///< D, m, > 0: lattice step of the shadowing over the link midpoint
  double correlation_time_s = 5.0;       ///< T, s, > 0: lattice step of the shadowing in time

  /// PL(d) in dB.
  [[nodiscard]] double path_loss_db(double distance) const;
  /// The SNR in dB at `distance` with shadowing `shadowing_db` and attenuation `attenuation_db`.
  [[nodiscard]] double snr_db(double distance, double shadowing_db, double attenuation_db) const {
    return (tx_power_dbm - path_loss_db(distance) - shadowing_db - attenuation_db) - noise_floor_dbm;
  }
  /// Throws Error naming `key_path` and the field.
  void validate(std::string_view key_path) const;
  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const;
};

struct ObstacleLink {
  static constexpr std::string_view kName = "obstacle";

  LogDistanceLink propagation{};  ///< the path loss, shadowing and reception curve (keys as for log-distance)
  double wall_loss_db = 10.0;     ///< dB per wall met, >= 0
  double obstacle_loss_db = 6.0;  ///< dB per obstacle met, >= 0

  void validate(std::string_view key_path) const;
  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const;
};

}  // namespace mcswarm
