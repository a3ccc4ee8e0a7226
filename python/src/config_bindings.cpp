// Configs, whole runs and studies: mcswarm.Config, the built-in run behind mcswarm.run, and the
// study behind mcswarm.sweep.
//
// A Config is a ConfigSource (the TOML text and its overrides). `set` appends an override and
// parses the whole config at once, so a bad key or value fails at the call, with the config
// module's own message naming the key, and leaves the Config as it was.
//
// A run with built-in parts only goes through the experiment layer's run function, the same code
// as `mcswarm run` and every sweep, so the numbers are the CLI's. A sweep runs the C++ study on a
// thread of its own while the calling thread waits with the GIL released, wakes every 0.1 s to
// copy the progress text to Python's sys.stderr and to let Python see Ctrl-C (PyErr_CheckSignals):
// on KeyboardInterrupt it sets the study's cancel flag, waits for the runs in progress to be
// stored, and raises KeyboardInterrupt; the same call later does the rest, like the CLI.
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <ostream>
#include <streambuf>
#include <thread>

#include "bindings.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/experiment/run.hpp"
#include "mcswarm/experiment/study.hpp"
#include "python_seams.hpp"

namespace mcswarm::python {

namespace {

/// A Python value as a config value: bool, int, float or str (numpy scalars included).
SweepValue to_config_value(const py::handle& value, const std::string& key) {
  if (PyBool_Check(value.ptr())) return value.cast<bool>();
  if (PyLong_Check(value.ptr())) return value.cast<std::int64_t>();
  if (PyFloat_Check(value.ptr())) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyIndex_Check(value.ptr())) return py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr())).cast<std::int64_t>();
  if (PyNumber_Check(value.ptr())) return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  throw py::type_error(fmt::format("config key '{}': a value must be a bool, int, float or str, not {}", key,
                                   py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

/// A key set from Python, and what an error in it blames: the call as the user wrote it.
struct PythonOverride {
  std::string key;
  SweepValue value;
  std::string origin;  ///< e.g. "k=-1" (a keyword argument) or "Config.set('radio.link.k', -1)"
};

/// Appends the overrides and checks the result by parsing it; on failure `config` is unchanged.
void apply_overrides(PyConfig& config, const std::vector<PythonOverride>& overrides) {
  ConfigSource candidate = config.source;
  for (const PythonOverride& o : overrides) candidate.overrides.emplace_back(o.key, o.value, o.origin);
  (void)parse_config(candidate);
  config.source = std::move(candidate);
  for (const PythonOverride& o : overrides) config.settings.emplace_back(o.key, o.value);
}

/// The Python literal of `value`, as in the call an error quotes.
std::string python_literal(const py::object& value) { return py::repr(value).cast<std::string>(); }

/// The override of `key` by the keyword argument `argument`, blamed on `argument=value`.
PythonOverride keyword_override(const char* argument, const char* key, const py::object& value) {
  return {key, to_config_value(value, key), fmt::format("{}={}", argument, python_literal(value))};
}

std::string repr(const PyConfig& config) {
  std::string text = fmt::format("mcswarm.Config({}", config.source.name);
  for (const auto& [key, value] : config.settings) text += fmt::format(", {}={}", key, toml_literal(value));
  return text + ")";
}

PyConfig config_from(const py::object& config) {
  if (config.is_none()) return PyConfig{builtin_config_source(), {}};
  if (py::isinstance<PyConfig>(config)) return config.cast<PyConfig>();
  if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
    return PyConfig{read_config_file(py::module_::import("os").attr("fspath")(config).cast<std::string>()), {}};
  }
  throw py::type_error("config must be an mcswarm.Config, a path to a TOML file, or None (the paper's config)");
}

/// Collects what the study writes (progress) for the waiting thread to pass on to Python.
class ProgressBuffer final : public std::streambuf {
 public:
  std::string take() {
    const std::lock_guard lock(mutex_);
    return std::exchange(text_, {});
  }

 protected:
  int_type overflow(int_type c) override {
    if (c != traits_type::eof()) {
      const std::lock_guard lock(mutex_);
      text_.push_back(traits_type::to_char_type(c));
    }
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const std::lock_guard lock(mutex_);
    text_.append(s, static_cast<std::size_t>(n));
    return n;
  }

 private:
  std::mutex mutex_;
  std::string text_;
};

py::dict outcome_dict(const StudyOutcome& outcome) {
  py::dict result;
  result["total"] = outcome.total;
  result["already_done"] = outcome.already_done;
  result["finished"] = outcome.finished;
  result["cancelled"] = outcome.cancelled;
  result["wall_seconds"] = outcome.wall_seconds;
  py::dict worker_times;  // seconds summed over the worker threads (batch_runner.hpp's WorkerTimes)
  worker_times["running"] = outcome.worker_times.running;
  worker_times["storing"] = outcome.worker_times.storing;
  worker_times["handing_out"] = outcome.worker_times.handing_out;
  worker_times["waiting"] = outcome.worker_times.waiting;
  result["worker_times"] = worker_times;
  return result;
}

py::dict sweep(const PyConfig& config, const py::object& db, unsigned jobs, std::optional<std::int64_t> arenas,
               bool progress) {
  const py::object stderr_stream = py::module_::import("sys").attr("stderr");
  ProgressBuffer buffer;
  std::ostream progress_out(&buffer);
  std::atomic<bool> cancel{false};
  StudyOptions options;
  options.database = py::module_::import("os").attr("fspath")(db).cast<std::string>();
  options.jobs = jobs;
  options.arenas = arenas;
  options.cancel = &cancel;
  if (progress && !stderr_stream.is_none()) {
    options.progress = &progress_out;
    options.terminal = py::hasattr(stderr_stream, "isatty") && stderr_stream.attr("isatty")().cast<bool>();
  }
  const auto pass_on_progress = [&] {
    const std::string text = buffer.take();
    if (text.empty() || options.progress == nullptr) return;
    stderr_stream.attr("write")(text);
    stderr_stream.attr("flush")();
  };

  std::mutex mutex;
  std::condition_variable finished_signal;
  bool finished = false;
  StudyOutcome outcome;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      outcome = run_study(config.source, options);
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    finished = true;
    finished_signal.notify_one();
  });
  // Whatever happens on this thread, the study stops and the worker is joined before the locals
  // it uses go away.
  struct JoinOnExit {
    std::thread& worker;
    std::atomic<bool>& cancel;
    ~JoinOnExit() {
      if (!worker.joinable()) return;
      cancel = true;
      const py::gil_scoped_release release;
      worker.join();
    }
  } join_on_exit{worker, cancel};

  std::optional<py::error_already_set> interrupt;
  for (;;) {
    bool done = false;
    {
      const py::gil_scoped_release release;
      std::unique_lock lock(mutex);
      done = finished_signal.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished; });
    }
    pass_on_progress();
    if (done) break;
    if (!interrupt && PyErr_CheckSignals() != 0) {
      interrupt.emplace();  // takes the pending KeyboardInterrupt (or whatever a handler raised)
      cancel = true;
    }
  }
  {
    const py::gil_scoped_release release;
    worker.join();
  }
  pass_on_progress();
  if (interrupt) throw *interrupt;
  if (failure) std::rethrow_exception(failure);
  return outcome_dict(outcome);
}

py::dict run_builtin(const RunRequest& request) {
  RunRecord record;
  {
    const py::gil_scoped_release release;
    record = make_run_function(request.config.source)(RunSpec{});
  }
  py::dict result;
  result["policy"] = record.policy;
  result["k"] = record.k;
  result["seed"] = record.seed;
  result["series"] = series_frame(record.series);
  return result;
}

}  // namespace

RunRequest make_run_request(const py::object& config, const py::object& policy, const py::object& k,
                            const py::object& seed, const py::object& duration, const py::object& controller,
                            const py::object& link) {
  RunRequest request{config_from(config), py::none(), controller, link};
  std::vector<PythonOverride> overrides;
  if (py::isinstance<py::str>(policy)) {
    overrides.push_back(keyword_override("policy", "explorer.cohesion", policy));
  } else if (PyType_Check(policy.ptr())) {
    request.policy = policy();  // a policy class: a fresh instance for this run
  } else {
    request.policy = policy;
  }
  if (!k.is_none()) overrides.push_back(keyword_override("k", "radio.link.k", k));
  if (!seed.is_none()) overrides.push_back(keyword_override("seed", "experiment.seed", seed));
  if (!duration.is_none()) overrides.push_back(keyword_override("duration", "experiment.duration_s", duration));
  if (!overrides.empty()) apply_overrides(request.config, overrides);
  return request;
}

ExperimentConfig make_settings(const RunRequest& request) {
  ExperimentConfig settings = parse_config(request.config.source);
  if (!request.policy.is_none()) settings.cohesion = CustomCohesion{make_python_cohesion(request.policy)};
  if (!request.controller.is_none()) settings.controller = make_python_controller_factory(request.controller);
  if (!request.link.is_none()) settings.link = CustomLinkModel{make_python_link_factory(request.link)};
  return settings;
}

py::dict series_columns(const std::vector<SecondSample>& series) {
  py::dict columns;
  for (const MetricColumn& column : kMetricColumns) {
    std::visit(
        [&](auto member) {
          using Value = std::remove_cvref_t<decltype(std::declval<SecondSample>().*member)>;
          using Stored = std::conditional_t<std::is_floating_point_v<Value>, double, std::int64_t>;
          py::array_t<Stored> values(static_cast<py::ssize_t>(series.size()));
          auto out = values.template mutable_unchecked<1>();
          for (std::size_t i = 0; i < series.size(); ++i) out(static_cast<py::ssize_t>(i)) = static_cast<Stored>(series[i].*member);
          columns[py::str(std::string(column.name))] = std::move(values);
        },
        column.member);
  }
  return columns;
}

py::object series_frame(const std::vector<SecondSample>& series) {
  return py::module_::import("pandas").attr("DataFrame")(series_columns(series));
}

void bind_config(py::module_& module) {
  py::class_<PyConfig>(module, "Config", R"doc(An experiment's config: a TOML document (the paper's, a file, or text) plus overrides.

Config.paper(), Config.load(path) and Config.from_text(text) make one; config.set(key, value)
overrides a key (checked at once: a bad key or value raises ConfigError naming it). docs/config.md
lists every key.)doc")
      .def_static("paper", [] { return PyConfig{builtin_config_source(), {}}; },
                  "The built-in config: configs/paper.toml, the paper's experiment and study.")
      .def_static(
          "load", [](const py::object& path) { return config_from(path); }, py::arg("path"),
          "The config in a TOML file (a ConfigError if it cannot be read or is not valid).")
      .def_static(
          "from_text",
          [](std::string text, std::string name) {
            PyConfig config{ConfigSource{std::move(text), std::move(name), {}}, {}};
            (void)parse_config(config.source);
            return config;
          },
          py::arg("text"), py::arg("name") = "<text>", "A config from TOML text; `name` is what errors call it.")
      .def(
          "set",
          [](PyConfig& config, const std::string& key, const py::object& value) -> PyConfig& {
            apply_overrides(config, {{key, to_config_value(value, key),
                                      fmt::format("Config.set({}, {})", python_literal(py::str(key)), python_literal(value))}});
            return config;
          },
          py::arg("key"), py::arg("value"),
          "Overrides `key` (a dotted path such as 'radio.link.k') with `value` (bool, int, float or str) and "
          "checks the whole config; returns the config, so calls chain. A bad key or value raises ConfigError "
          "and leaves the config unchanged.")
      .def("copy", [](const PyConfig& config) { return config; }, "An independent copy.")
      .def("__copy__", [](const PyConfig& config) { return config; })
      .def("__deepcopy__", [](const PyConfig& config, const py::object&) { return config; }, py::arg("memo"))
      .def_property_readonly("name", [](const PyConfig& config) { return config.source.name; },
                             "The file name, '<built-in paper.toml>' or the name given to from_text.")
      .def_property_readonly("text", [](const PyConfig& config) { return config.source.text; },
                             "The TOML text as written (without the overrides).")
      .def_property_readonly(
          "overrides",
          [](const PyConfig& config) {
            py::list items;
            for (const auto& [key, value] : config.settings) {
              items.append(py::make_tuple(key, std::visit([](const auto& v) { return py::cast(v); }, value)));
            }
            return items;
          },
          "The (key, value) pairs given to set, in order.")
      .def("toml", [](const PyConfig& config) { return resolved_config_text(config.source); },
           "The document with the overrides applied, as TOML.")
      .def("__repr__", &repr);

  module.def(
      "_run_builtin",
      [](const py::object& config, const py::object& policy, const py::object& k, const py::object& seed,
         const py::object& duration) { return run_builtin(make_run_request(config, policy, k, seed, duration, py::none(), py::none())); },
      py::arg("config"), py::arg("policy"), py::arg("k"), py::arg("seed"), py::arg("duration"));
  module.def("_sweep", &sweep, py::arg("config"), py::arg("db"), py::arg("jobs"), py::arg("arenas"), py::arg("progress"));
}

}  // namespace mcswarm::python
