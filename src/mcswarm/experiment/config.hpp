// The configuration of an experiment: everything a run depends on, read strictly from TOML.
//
// `ExperimentConfig` gathers the settings structs of every module (arena generator, link model,
// MAC, explorer, cohesion policy) plus the run's duration, seed and the sweep axes. Its defaults are
// the paper's experiment as the reference code runs it; `configs/paper.toml` spells every one of
// them out and is compiled into the program (`builtin_config_text()`), so the main job needs no file.
//
// Parsing is strict: an unknown key, a value of the wrong type or out of range is an Error that
// names the file, line and key path and what was allowed. Overrides (command-line flags, a sweep's
// per-run assignments) are applied to the TOML document before it is read, so they are checked by
// exactly the same rules and any key can be overridden or swept. docs/config.md lists every key.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mcswarm/experiment/sweep.hpp"
#include "mcswarm/sim/simulation_settings.hpp"

namespace mcswarm {

/// The settings of a run plus the sweep axes of the experiment.
struct ExperimentConfig : SimulationSettings {
  std::vector<SweepAxis> sweep;  ///< [[sweep.axes]]; empty: a single run
};

/// A config document: TOML text with a name for messages, plus overrides applied in order.
struct ConfigSource {
  std::string text;
  std::string name;                    ///< file name, or "<built-in paper.toml>"
  std::vector<Assignment> overrides;   ///< applied to the document before it is read
};

/// The built-in config (configs/paper.toml as it was at build time).
std::string_view builtin_config_text();
ConfigSource builtin_config_source();
/// Reads a config file; a missing or unreadable file is an Error naming it.
ConfigSource read_config_file(const std::string& path);

/// Parses the source (after its overrides and then `run_assignments`). Throws Error on bad input.
ExperimentConfig parse_config(const ConfigSource& source, std::span<const Assignment> run_assignments = {});

/// The document after its overrides, re-serialised without comments or layout: two sources that
/// mean the same experiment give the same text. This is what a result store records as the config.
std::string resolved_config_text(const ConfigSource& source);

/// The canonical text of one run's effective config: the document after its overrides and then
/// `run_assignments`, with the [sweep] table removed, re-serialised as TOML (keys sorted, comments
/// and layout dropped). Two runs that mean the same thing give the same text; with the behaviour
/// version it is a run's identity in a result store (experiment/result_store.hpp). With no
/// assignments it is a study's base config.
std::string effective_config_text(const ConfigSource& source, std::span<const Assignment> run_assignments);

/// Parses `key=value` as given to --set (value as TOML, or a bare word taken as a string).
Assignment parse_assignment(std::string_view text);

}  // namespace mcswarm
