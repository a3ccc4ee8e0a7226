// Parameter sweeps: which runs an experiment consists of, and what one finished run produced.
//
// A sweep is a list of axes; each axis names one config parameter by its TOML dotted key path
// ("explorer.cohesion", "radio.link.k", "arena.seed") and lists the values it takes. The runs of
// the sweep are the cartesian product of the axes, in a fixed order: the first axis varies slowest
// and the last fastest, like the digits of a number. A run's position in that order is only for
// handing runs out (shards, MPI messages) and for messages: what a run IS, and its id in a result
// store, is its effective config plus the behaviour version (experiment/result_store.hpp), so the
// same run has the same id in any sweep that contains it, however the sweep grew.
//
// This file knows nothing about the simulation: a RunSpec is only a list of (key path, value)
// assignments. The config module applies them to an ExperimentConfig, and the simulation turns the
// result into a RunRecord (the resolved policy, k and seed plus the per-second series).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mcswarm/sim/metrics.hpp"

namespace mcswarm {

/// One value of a swept parameter: the TOML scalar types a config uses.
using SweepValue = std::variant<bool, std::int64_t, double, std::string>;

/// The value as it appears in a run key and in CSV: `true`, `3`, `0.25`, `mixed` (strings bare,
/// doubles in the shortest text that reads back to the same double).
[[nodiscard]] std::string display_text(const SweepValue& value);

/// The value as a TOML literal, ready to splice into a TOML document: `true`, `3`, `1.0`,
/// `"mixed"` (strings quoted and escaped, doubles always with a '.', an exponent, inf or nan).
[[nodiscard]] std::string toml_literal(const SweepValue& value);

/// The name of the value's type as the errors and the result store spell it:
/// "bool", "integer", "float" or "string".
[[nodiscard]] std::string_view type_name(const SweepValue& value);

/// One swept parameter: a dotted key path and the values it takes, in sweep order.
struct SweepAxis {
  std::string key;                 ///< TOML dotted key path, e.g. "radio.link.k"
  std::vector<SweepValue> values;  ///< at least one, pairwise distinct, all of one type

  /// The axis `key` over the integers first, first + 1, ..., last (e.g. seeds 1..100).
  [[nodiscard]] static SweepAxis integers(std::string key, std::int64_t first, std::int64_t last);
};

/// One parameter of one run.
struct Assignment {
  std::string key;   ///< the axis' key path
  SweepValue value;  ///< the value this run gives it
  friend bool operator==(const Assignment&, const Assignment&) = default;
};

/// One run of a sweep: where it is in the expansion, its id, and the value of every axis.
struct RunSpec {
  std::size_t position = 0;             ///< 0-based position in the sweep's expansion
  std::string run_id;                   ///< the run's identity hash (run_id_for); empty until a study identifies it
  std::vector<Assignment> assignments;  ///< one per axis, in axis order

  /// Canonical text naming the run, e.g. `explorer.cohesion=mixed;radio.link.k=0.25;arena.seed=1`
  /// (assignments in axis order, values as display_text). Unique within a sweep.
  [[nodiscard]] std::string key() const;

  /// The value assigned to `key`, or nullptr if the run does not sweep that key.
  [[nodiscard]] const SweepValue* find(std::string_view key) const;

  friend bool operator==(const RunSpec&, const RunSpec&) = default;
};

/// The cartesian product of `axes`, first axis slowest, positions 0, 1, ... (run ids empty). No axes give one run
/// with no assignments (the config as written). Fails (mcswarm::Error naming the axis) on an axis
/// with no values, a key path that is not dotted bare keys, a key path used twice, values of
/// different types in one axis, or a value listed twice in one axis.
[[nodiscard]] std::vector<RunSpec> expand_sweep(const std::vector<SweepAxis>& axes);

/// A human-readable description of the axes, one line per axis: `radio.link.k = [0.125, 0.25]`
/// (values as TOML literals), for the result store's metadata and `mcswarm sweep --dry-run`.
[[nodiscard]] std::string describe_sweep(const std::vector<SweepAxis>& axes);

/// What a finished run produced: its spec (with its run id), the resolved values the export and the
/// figures group by, and the per-second series. The run function fills policy, k, seed and series; the batch
/// runner sets spec (to the spec it handed out) and wall_seconds (measured around the call).
struct RunRecord {
  RunSpec spec;
  std::string policy;                ///< cohesion policy: "none", "constant", "half" or "mixed"
  double k = 0.0;                    ///< link-model scaling factor k of the run, 1/m
  std::uint64_t seed = 0;            ///< arena (and run) seed
  std::vector<SecondSample> series;  ///< one sample per simulated second, time ascending
  double wall_seconds = 0.0;         ///< wall-clock time the run took, s (not part of the results)
};

}  // namespace mcswarm
