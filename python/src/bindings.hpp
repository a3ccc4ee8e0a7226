// The parts of the extension module mcswarm._mcswarm, and what they share.
//
// The module is bound in four parts, one file each: errors (mcswarm::Error -> mcswarm.Error and
// mcswarm.ConfigError), configs and whole runs (Config, run, sweep), the seams through which Python
// code plugs into a run (python_seams.hpp: cohesion policies, controllers), and the step-by-step
// Simulation. The pure-Python package python/mcswarm/ wraps the results in pandas DataFrames and
// adds the per-robot controller form; docs/python.md is the user's reference.
//
// The GIL: C++ runs with the GIL released (a run, a sweep, a chunk of steps); every call back into
// Python (a policy, a controller, an observer) takes it for the call. An exception raised by
// Python code crosses the C++ code as pybind11's error_already_set and reaches the caller as the
// very exception it was, with a note saying which callback raised it and when.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

#include "mcswarm/experiment/config.hpp"
#include "mcswarm/sim/metrics.hpp"

namespace mcswarm::python {

namespace py = pybind11;

/// A config as Python holds it: the source document and the overrides applied by Config.set, in
/// order (kept here too, because the source's override type is the config module's business).
struct PyConfig {
  ConfigSource source;
  std::vector<std::pair<std::string, SweepValue>> settings;
};

/// What a run or a simulation is built from: the config with the run's overrides (policy name, k,
/// seed, duration) applied, and the Python objects that replace built-in parts (None if not).
struct RunRequest {
  PyConfig config;
  py::object policy;      ///< a Python cohesion policy (object or callable), or None
  py::object controller;  ///< a Python controller factory, or None
  py::object link;        ///< a Python link-model factory, or None
};

/// `config` (None: the paper's; a Config; or a path to a TOML file) with the keyword overrides
/// applied: policy (a built-in name, or a Python policy: a class is instantiated once per run),
/// k, seed and duration (seconds); controller and link replace the explorer and the config's link
/// model. Bad values are a ConfigError naming the key.
RunRequest make_run_request(const py::object& config, const py::object& policy, const py::object& k,
                            const py::object& seed, const py::object& duration, const py::object& controller,
                            const py::object& link);

/// The settings of a run: the request's config parsed, with the Python seams installed.
ExperimentConfig make_settings(const RunRequest& request);

/// A per-second series as {column name: numpy array}, columns in kMetricColumns order (doubles as
/// float64, counters as int64).
py::dict series_columns(const std::vector<SecondSample>& series);

/// `series_columns` as a pandas DataFrame.
py::object series_frame(const std::vector<SecondSample>& series);

/// Adds `note` to a Python exception raised inside a callback (not to KeyboardInterrupt or
/// SystemExit, which pass through untouched), so that the traceback says which callback of which
/// run raised it.
void add_note(py::error_already_set& error, const std::string& note);

/// Clears the writeable flag of `array` (a view into C++ state that Python must not change).
void make_read_only(py::array& array);

void bind_errors(py::module_& module);
void bind_config(py::module_& module);
void bind_seams(py::module_& module);
void bind_simulation(py::module_& module);

}  // namespace mcswarm::python
