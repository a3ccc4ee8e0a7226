// A run of the radio experiment as an observation for the timing analysis
// (analysis/simulation_comparison.hpp): its messages and, per node, the fraction of time in HI,
// after a warm-up.
#pragma once

#include <cstdint>

#include "mcswarm/analysis/simulation_comparison.hpp"
#include "mcswarm/experiment/radio_experiment.hpp"

namespace mcswarm {

/// Runs `config` and keeps what happened after `warmup`: messages queued from the tick after the
/// warm-up until `deadline_margin` ticks before the end (so that each had its full deadline within
/// the run), and each node's HI fraction from the warm-up to the end. (The HI time after the
/// warm-up is that of the whole run minus that of a run of the warm-up alone: the same seed gives
/// the same first ticks.)
analysis::Observation observe_radio_experiment(const RadioExperimentConfig& config, Ticks warmup, Ticks deadline_margin);

}  // namespace mcswarm
