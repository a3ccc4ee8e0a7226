// The key table: every config key, declared once (config_keys.cpp); the limits its ranges use are
// in config_limits.hpp.
//
// Internal to the config implementation.
#pragma once

#include <functional>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/experiment/config_limits.hpp"
#include "mcswarm/experiment/config_schema.hpp"

namespace mcswarm {

/// The root of the key table: [experiment], [arena], [radio.link], [radio.mac], [explorer],
/// [radio_experiment], [sweep].
const config_schema::Members<ExperimentConfig>& config_schema_root();

/// The root without [radio_experiment] and [sweep]: what the effective config of one run consists of.
const config_schema::Members<ExperimentConfig>& run_schema();

/// The checks that involve several keys (robots inside the walls, slot table against robots, ...),
/// run after every key has been read; errors are located at the keys they name.
void check_settings(const ExperimentConfig& config, const ConfigDocument& document);

/// Runs `check`; an Error it throws is thrown again prefixed with the document's location of every
/// key path its message names (the file and line, or the flag that set it), or with the document's
/// sources if it names none.
void check_located(const ConfigDocument& document, const std::function<void()>& check);

}  // namespace mcswarm
