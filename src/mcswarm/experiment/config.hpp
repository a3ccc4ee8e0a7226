// The configuration of an experiment: everything a run depends on, read strictly from TOML.
//
// `ExperimentConfig` gathers the settings structs of every module (arena generator, link model,
// MAC, explorer, cohesion policy) plus the run's duration, seed, the sweep axes and the set-up of
// `mcswarm radio` ([radio_experiment], which runs do not read). Every key is
// declared once, in the key table (config_keys.cpp): its type, unit, default, range and meaning.
// The defaults are the paper's experiment as the reference code runs it; `configs/paper.toml` adds
// the paper's study (the sweep) and is compiled into the program (`builtin_config_text()`), so the
// main job needs no file. docs/config.md is generated from the table (`mcswarm config docs`).
//
// Parsing is strict: an unknown key, a value of the wrong type or out of range is an Error that
// says where the value came from (file and line, or the flag that gave it) and what was allowed.
// Overrides (command-line flags, --set, a sweep run's assignments) are merged into the TOML
// document before it is read, so they are checked by exactly the same rules and any key can be
// overridden or swept, including the choices (radio.link.model, radio.mac.protocol,
// explorer.cohesion): switching to an alternative reads its own keys and ignores those of the
// others.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "mcswarm/experiment/radio_experiment_settings.hpp"
#include "mcswarm/experiment/sweep.hpp"
#include "mcswarm/sim/simulation_settings.hpp"

namespace mcswarm {

/// The settings of a run plus the sweep axes of the experiment.
struct ExperimentConfig : SimulationSettings {
  std::vector<SweepAxis> sweep;                ///< [[sweep.axes]]; empty: a single run
  RadioExperimentSettings radio_experiment{};  ///< [radio_experiment]: only `mcswarm radio` reads it
};

/// One override of a config key: a dotted key path, any TOML value as text, and where it came from.
struct Override {
  std::string key;         ///< e.g. "radio.link.k"
  std::string value_text;  ///< TOML: "0.5", "\"mixed\"", "[1, 2]", "{name = \"x\"}"; or a bare word, taken as a string
  std::string origin;      ///< what errors blame, e.g. "--set radio.link.k=0.5" or "--k 0.5"

  /// A value as TOML text; blamed on `where`, or on "override key=value" if that is empty.
  Override(std::string key_path, std::string toml_text, std::string where = {})
      : key(std::move(key_path)), value_text(std::move(toml_text)), origin(std::move(where)) {}
  /// A typed value: a boolean, a number or a SweepValue (whose strings are quoted).
  template <class Value>
    requires(!std::is_convertible_v<Value, std::string> && std::is_constructible_v<SweepValue, Value>)
  Override(std::string key_path, const Value& value, std::string where = {})
      : Override(std::move(key_path), toml_literal(SweepValue(value)), std::move(where)) {}
};

/// A config document: TOML text with a name for messages, plus overrides applied in order.
struct ConfigSource {
  std::string text;
  std::string name;                 ///< file name, or "<built-in paper.toml>"
  std::vector<Override> overrides;  ///< applied to the document before it is read
};

/// The built-in config (configs/paper.toml as it was at build time).
std::string_view builtin_config_text();
ConfigSource builtin_config_source();
/// Reads a config file; a missing, unreadable or oversized file is an Error naming it.
ConfigSource read_config_file(const std::string& path);

/// Parses the source (after its overrides and then `run_assignments`). Throws Error on bad input.
ExperimentConfig parse_config(const ConfigSource& source, std::span<const Assignment> run_assignments = {});

/// parse_config, then one command's own checks of the result (`mcswarm radio`: its nodes against
/// the MAC, its positions file). An Error they throw is located like the config's own: prefixed
/// with the file and line, or the flag, of every key path its message names.
ExperimentConfig parse_config(const ConfigSource& source, const std::function<void(const ExperimentConfig&)>& command_checks);

/// The canonical text of the effective config of one run: the source with its overrides and
/// `run_assignments` applied, every key written with its value (defaults filled in), only the
/// selected alternatives' keys, no [sweep], keys in the key table's fixed order, numbers in the
/// shortest text that reads back to the same value. Two sources that mean the same run give the
/// same bytes, and parsing the text gives the same settings. The result store uses it as a run's
/// identity. Throws Error on bad input, like parse_config.
std::string effective_config_text(const ConfigSource& source, std::span<const Assignment> run_assignments);

/// `mcswarm config show`: the effective config followed by the sweep axes, as TOML.
std::string config_show_text(const ConfigSource& source);

/// The document after its overrides, re-serialised by toml++ without comments or layout.
std::string resolved_config_text(const ConfigSource& source);

/// `key=value` as given to --set (value as TOML, or a bare word taken as a string), blamed on
/// "<flag> key=value". Fails naming the text if there is no '='.
Override parse_assignment(std::string_view text, std::string_view flag = "--set");

/// `key=value` with one scalar value (a boolean, a number, a string; a bare word is a string), for
/// conditions on stored runs (`export --where`). Fails naming the text if it is not of that form.
Assignment parse_scalar_assignment(std::string_view text);

}  // namespace mcswarm
