// mcswarm.Simulation: one run, step by step, with read-only numpy views into its state.
//
// The Python object owns an mcswarm::Simulation, which owns its spec through a shared_ptr (the
// state points into the spec) and its state by value. Views (poses, map(i)) point straight into
// that state, never copied, and name the Python object as their base, so the simulation lives as
// long as any view of it; they are read-only, and they show the state as it is now (a view taken
// before a step shows the state after it: the storage does not move during a run).
//
// Stepping releases the GIL, in chunks of at most one simulated second, between which Python's
// signal handlers run (Ctrl-C stops a long step with KeyboardInterrupt and leaves the simulation
// consistent at a whole tick). An error inside a step (an exception from Python code, or an Error
// from a seam's checks) stops the run: the state may be half-way through a tick, so further steps
// are refused with a message saying why; everything can still be read. Observers, policies and
// controllers may read the simulation but not step it (they run inside its step).
#include <pybind11/stl.h>

#include <cstddef>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/sim/simulation.hpp"

namespace mcswarm::python {

namespace {

// The poses view is a strided view over state.bodies: x, y and yaw are the first three doubles of
// each BodyState, one BodyState per row.
static_assert(std::is_standard_layout_v<BodyState> && std::is_standard_layout_v<Pose>);
static_assert(offsetof(BodyState, pose) == 0 && offsetof(Pose, position) == 0 && offsetof(Vec2, x) == 0 &&
              offsetof(Vec2, y) == sizeof(double) && offsetof(Pose, yaw) == 2 * sizeof(double));
static_assert(sizeof(CellStatus) == 1, "the map view is an array of uint8");

class PySimulation {
 public:
  explicit PySimulation(Simulation simulation) : simulation_(std::move(simulation)) {}

  [[nodiscard]] const Simulation& simulation() const { return simulation_; }
  [[nodiscard]] std::size_t robot_count() const { return simulation_.spec().robot_count(); }

  void step(std::int64_t ticks) {
    if (ticks < 0) throw py::value_error(fmt::format("step(ticks={}): ticks must be at least 0", ticks));
    check_can_step("step");
    const Stepping stepping(stepping_);
    for (std::int64_t left = ticks; left > 0;) {
      const std::int64_t chunk = std::min<std::int64_t>(left, kTicksPerSecond);
      try {
        const py::gil_scoped_release release;
        for (std::int64_t i = 0; i < chunk; ++i) simulation_.step();
      } catch (py::error_already_set& error) {
        failure_ = fmt::format("{}: {}", py::str(error.type().attr("__name__")).cast<std::string>(), error.what());
        throw;
      } catch (const std::exception& error) {
        failure_ = error.what();
        throw;
      }
      left -= chunk;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  void run() { step(std::max<std::int64_t>(0, simulation_.spec().settings.duration.count() - simulation_.now().count())); }

  [[nodiscard]] PySimulation copy() const {
    if (failure_) fail_runtime("this simulation stopped with an error ({}); a copy of it could not continue either", *failure_);
    return PySimulation(simulation_.copy());
  }

  void add_observer(const py::object& self, py::object callback, std::int64_t every) {
    if (!PyCallable_Check(callback.ptr())) throw py::type_error("an observer must be callable: observer(simulation)");
    if (every < 1) throw py::value_error(fmt::format("an observer's interval must be at least 1 tick, not {}", every));
    check_can_step("add_observer");
    // The observer lives inside this object, so it refers to it without owning a reference (which
    // would keep it alive forever).
    PyObject* const borrowed_self = self.ptr();
    auto shared_callback = std::shared_ptr<py::object>(new py::object(std::move(callback)), [](py::object* object) {
      const py::gil_scoped_acquire gil;
      delete object;
    });
    simulation_.add_observer(Ticks(every), [borrowed_self, shared_callback](const SimulationSpec&, const SimulationState& state) {
      const py::gil_scoped_acquire gil;
      try {
        (*shared_callback)(py::handle(borrowed_self));
      } catch (py::error_already_set& error) {
        add_note(error, fmt::format("raised by an observer at tick {}", state.now.count()));
        throw;
      }
    });
  }

  [[nodiscard]] std::size_t robot_index(std::int64_t robot) const {
    if (robot < 0 || static_cast<std::size_t>(robot) >= robot_count()) {
      throw py::index_error(fmt::format("robot {} does not exist: the robots are 0..{}", robot, robot_count() - 1));
    }
    return static_cast<std::size_t>(robot);
  }

 private:
  /// Marks the simulation as stepping for the lifetime of the guard.
  class Stepping {
   public:
    explicit Stepping(bool& flag) : flag_(flag) { flag_ = true; }
    Stepping(const Stepping&) = delete;
    Stepping& operator=(const Stepping&) = delete;
    ~Stepping() { flag_ = false; }

   private:
    bool& flag_;
  };

  void check_can_step(const char* what) const {
    if (stepping_) {
      throw py::value_error(fmt::format("{}() was called while this simulation is stepping (from its own observer, "
                                        "policy or controller, or from another thread); they may read the simulation "
                                        "but not change it",
                                        what));
    }
    if (failure_) {
      fail_runtime("this simulation stopped at tick {} with an error ({}); it cannot continue: make a new one",
                   simulation_.now().count(), *failure_);
    }
  }

  Simulation simulation_;
  bool stepping_ = false;
  std::optional<std::string> failure_;
};

py::object sample_dict(const SecondSample& sample) {
  py::dict values;
  for (const MetricColumn& column : kMetricColumns) {
    std::visit([&](auto member) { values[py::str(std::string(column.name))] = sample.*member; }, column.member);
  }
  return values;
}

}  // namespace

void bind_simulation(py::module_& module) {
  py::class_<PySimulation>(module, "Simulation", R"doc(One run, step by step.

Simulation(config=None, *, seed=None, k=None, duration=None, policy=None, controller=None, link=None) takes the
same arguments as mcswarm.run. step(ticks=1) advances it (10 ms per tick) with the GIL released;
poses, map(i) are read-only numpy views into its state; copy() branches it.)doc")
      .def(py::init([](const py::object& config, const py::object& seed, const py::object& k, const py::object& duration,
                       const py::object& policy, const py::object& controller, const py::object& link) {
             const RunRequest request = make_run_request(config, policy, k, seed, duration, controller, link);
             return PySimulation(Simulation(make_settings(request)));
           }),
           py::arg("config") = py::none(), py::kw_only(), py::arg("seed") = py::none(), py::arg("k") = py::none(),
           py::arg("duration") = py::none(), py::arg("policy") = py::none(), py::arg("controller") = py::none(),
           py::arg("link") = py::none())
      .def("step", &PySimulation::step, py::arg("ticks") = 1,
           "Advances the run by `ticks` ticks (10 ms each), then the observers due; the GIL is released meanwhile.")
      .def("run", &PySimulation::run, "Steps to the end of the configured duration.")
      .def("copy", &PySimulation::copy,
           "A copy with the same state (controller deep-copied, observers not copied): both have the same future.")
      .def("__copy__", &PySimulation::copy)
      .def("__deepcopy__", [](const PySimulation& s, const py::object&) { return s.copy(); }, py::arg("memo"))
      .def(
          "add_observer",
          [](const py::object& self, py::object callback, std::int64_t every) {
            self.cast<PySimulation&>().add_observer(self, std::move(callback), every);
          },
          py::arg("callback"), py::arg("every") = kTicksPerSecond,
          "Calls callback(simulation) after every step whose tick is a multiple of `every` (default 100: once a "
          "simulated second). The callback may read the simulation, not step it.")
      .def_property_readonly("tick", [](const PySimulation& s) { return s.simulation().now().count(); },
                             "The tick of the last step (0 before the first).")
      .def_property_readonly("time_s", [](const PySimulation& s) { return s.simulation().now().seconds(); },
                             "Simulated seconds so far (tick / 100).")
      .def_property_readonly("duration",
                             [](const PySimulation& s) { return s.simulation().spec().settings.duration.count(); },
                             "The configured length of the run in ticks.")
      .def_property_readonly("robot_count", &PySimulation::robot_count)
      .def_property_readonly("seed", [](const PySimulation& s) { return s.simulation().spec().settings.seed; })
      .def_property_readonly("k", [](const PySimulation& s) { return link_k(s.simulation().spec().settings.link); },
                             "The link model's k in 1/m (0 for models without one).")
      .def_property_readonly(
          "policy", [](const PySimulation& s) { return cohesion_policy_name(s.simulation().spec().settings.cohesion); },
          "The name of the cohesion policy.")
      .def_property_readonly(
          "poses",
          [](const py::object& self) {
            const auto& bodies = self.cast<const PySimulation&>().simulation().state().bodies;
            py::array view(py::dtype::of<double>(), {static_cast<py::ssize_t>(bodies.size()), py::ssize_t{3}},
                           {static_cast<py::ssize_t>(sizeof(BodyState)), static_cast<py::ssize_t>(sizeof(double))},
                           &bodies.data()->pose.position.x, self);
            make_read_only(view);
            return view;
          },
          "N x 3 float64, (x, y, yaw) of every robot in m and rad: a read-only view of the state, no copy.")
      .def_property_readonly(
          "criticality",
          [](const PySimulation& s) {
            const auto& macs = s.simulation().state().macs;
            py::array_t<std::uint8_t> values(static_cast<py::ssize_t>(macs.size()));
            auto out = values.mutable_unchecked<1>();
            for (std::size_t i = 0; i < macs.size(); ++i) {
              out(static_cast<py::ssize_t>(i)) = static_cast<std::uint8_t>(macs[i].criticality());
            }
            return values;
          },
          "N uint8, each robot's MAC criticality now: 0 (mcswarm.LO) or 1 (mcswarm.HI).")
      .def(
          "map",
          [](const py::object& self, std::int64_t robot) {
            const auto& s = self.cast<const PySimulation&>();
            const std::size_t index = s.robot_index(robot);
            const ExplorationMap* map =
                s.simulation().state().controller->map(NodeId(static_cast<NodeId::rep_type>(index)));
            if (map == nullptr) throw py::value_error("the run's controller keeps no exploration map");
            if (!map->is_single_tile()) throw py::value_error("maps larger than 64 x 64 cells (the paper's is 61 x 61) have no zero-copy view");
            const py::ssize_t side = map->grid().size();
            py::array view(py::dtype::of<std::uint8_t>(), {side, side},
                           {py::ssize_t{ExplorationMap::kTileSide}, py::ssize_t{1}}, map->single_tile_cells().data(), self);
            make_read_only(view);
            return view;
          },
          py::arg("robot"),
          "Robot `robot`'s 61 x 61 exploration map as uint8 cell states (0 Unknown, 1 Frontier, 2 Free, 3 Occupied), "
          "indexed [cx, cy] (cell centre ((cx - 30) / 10, (cy - 30) / 10) m): a read-only view, no copy.")
      .def(
          "metrics",
          [](const PySimulation& s) -> py::object {
            const auto& series = s.simulation().series();
            if (series.empty()) return py::none();
            return sample_dict(series.back());
          },
          "This second's sample of the per-second metrics as a dict (None before the first whole second).")
      .def("series", [](const PySimulation& s) { return series_frame(s.simulation().series()); },
           "Every per-second sample so far as a DataFrame (the columns of mcswarm.run).")
      .def(
          "mac_counters",
          [](const PySimulation& s, std::int64_t robot) {
            return s.simulation().state().macs[s.robot_index(robot)].counters();
          },
          py::arg("robot"), "Robot `robot`'s MAC counters now (a copy).")
      .def(
          "last_hi",
          [](const PySimulation& s, std::int64_t robot) -> std::optional<std::int64_t> {
            const auto tick = s.simulation().state().macs[s.robot_index(robot)].last_hi_tick();
            return tick ? std::optional(tick->count()) : std::nullopt;
          },
          py::arg("robot"), "The last tick robot `robot`'s MAC was in HI, None if never.")
      .def("__repr__", [](const PySimulation& s) {
        return fmt::format("mcswarm.Simulation(seed={}, policy={}, tick={}/{})", s.simulation().spec().settings.seed,
                           cohesion_policy_name(s.simulation().spec().settings.cohesion), s.simulation().now().count(),
                           s.simulation().spec().settings.duration.count());
      });
}

}  // namespace mcswarm::python
