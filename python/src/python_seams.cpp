#include "python_seams.hpp"

#include <pybind11/stl.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "mcswarm/app/target_selection.hpp"
#include "mcswarm/core/error.hpp"
#include "mcswarm/core/random.hpp"
#include "mcswarm/radio/payload.hpp"

namespace mcswarm::python {

namespace {

/// The name a Python callback is reported under: its `name` attribute if it is a string, else
/// the function's or the class's name.
std::string callback_name(const py::handle& object) {
  if (py::hasattr(object, "name")) {
    const py::object name = object.attr("name");
    if (py::isinstance<py::str>(name)) return name.cast<std::string>();
  }
  if (py::hasattr(object, "__name__")) return py::str(object.attr("__name__")).cast<std::string>();
  return py::str(py::type::of(object).attr("__name__")).cast<std::string>();
}

std::string type_name(const py::handle& object) { return py::str(py::type::of(object).attr("__name__")).cast<std::string>(); }

/// Drops Python references while holding the GIL (the C++ owners may be destroyed without it).
template <class... Objects>
void release_with_gil(Objects&... objects) {
  const py::gil_scoped_acquire gil;
  (static_cast<void>(std::exchange(objects, Objects())), ...);
}

// ---- cohesion policies ----------------------------------------------------------------------

/// What a Python policy is given: a copy of the CohesionContext (so the policy may keep it).
struct PolicyContext {
  std::uint16_t robot = 0;
  std::int64_t tick = 0;
  int criticality = 0;
  std::optional<std::int64_t> last_hi;
  MacCounters counters;
  Pose pose;
  KnownRobots known;
};

class PythonCohesion final : public CohesionFunction {
 public:
  explicit PythonCohesion(const py::object& policy)
      : weight_(py::hasattr(policy, "weight") ? policy.attr("weight") : policy),
        name_(callback_name(policy)) {
    if (!PyCallable_Check(weight_.ptr())) {
      throw py::type_error(fmt::format("a cohesion policy must have a weight(ctx) method or be callable, and {} is neither",
                                       type_name(policy)));
    }
  }
  PythonCohesion(const PythonCohesion&) = delete;
  PythonCohesion& operator=(const PythonCohesion&) = delete;
  ~PythonCohesion() override { release_with_gil(weight_); }

  [[nodiscard]] std::string name() const override { return name_; }

  [[nodiscard]] std::optional<double> weight(const CohesionContext& context) const override {
    const py::gil_scoped_acquire gil;
    PolicyContext copy{.robot = context.robot.value(),
                       .tick = context.now.count(),
                       .criticality = static_cast<int>(context.criticality),
                       .last_hi = context.last_hi ? std::optional(context.last_hi->count()) : std::nullopt,
                       .counters = context.mac_counters != nullptr ? *context.mac_counters : MacCounters{},
                       .pose = context.pose,
                       .known = context.known != nullptr ? *context.known : KnownRobots{}};
    py::object result;
    try {
      result = weight_(py::cast(std::move(copy)));
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("raised by cohesion policy '{}' for node{} at tick {}", name_, context.robot.value(),
                                  context.now.count()));
      throw;
    }
    if (result.is_none()) return std::nullopt;
    if (PyBool_Check(result.ptr()) || !PyNumber_Check(result.ptr()) || py::isinstance<py::str>(result)) {
      throw py::type_error(fmt::format("cohesion policy '{}' returned {} ({}) for node{} at tick {}: expected a "
                                       "coefficient (a real number, points per m^3) or None",
                                       name_, py::repr(result).cast<std::string>(), type_name(result),
                                       context.robot.value(), context.now.count()));
    }
    try {
      return py::float_(result).cast<double>();
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("converting what cohesion policy '{}' returned for node{} at tick {} to a float",
                                  name_, context.robot.value(), context.now.count()));
      throw;
    }
  }

 private:
  py::object weight_;  ///< the policy's bound weight method (which keeps the policy alive), or the callable
  std::string name_;
};

// ---- controllers ----------------------------------------------------------------------------

/// What every controller of one run shares: the swarm's size and its MAC's buffers.
struct SwarmLayout {
  std::size_t robots = 0;
  std::vector<std::string> buffers;  ///< names by BufferId
};

class PythonSwarmController final : public SwarmController {
 public:
  PythonSwarmController(std::string name, py::object controller, std::shared_ptr<const SwarmLayout> layout)
      : name_(std::move(name)), layout_(std::move(layout)), controller_(std::move(controller)) {
    if (!py::hasattr(controller_, "step") || !PyCallable_Check(controller_.attr("step").ptr())) {
      throw py::type_error(fmt::format("controller '{}': the controller object ({}) has no step(obs) method", name_,
                                       type_name(controller_)));
    }
    step_ = controller_.attr("step");
    const auto n = static_cast<py::ssize_t>(layout_->robots);
    py::array_t<double> poses({n, py::ssize_t{3}});
    py::array_t<double> ranges({n, static_cast<py::ssize_t>(kRangefinderCount)});
    py::array_t<std::uint8_t> criticality(n);
    poses_data_ = poses.mutable_data();
    ranges_data_ = ranges.mutable_data();
    criticality_data_ = criticality.mutable_data();
    make_read_only(poses);
    make_read_only(ranges);
    make_read_only(criticality);
    observation_ = py::module_::import("types").attr("SimpleNamespace")(
        py::arg("tick") = 0, py::arg("poses") = poses, py::arg("ranges") = ranges, py::arg("criticality") = criticality,
        py::arg("received") = py::list());
  }
  PythonSwarmController(const PythonSwarmController&) = delete;
  PythonSwarmController& operator=(const PythonSwarmController&) = delete;
  ~PythonSwarmController() override { release_with_gil(observation_, step_, controller_); }

  void step(std::span<const Perception> perceptions, std::span<ControlOutput> outputs) override {
    const py::gil_scoped_acquire gil;
    const Tick now = perceptions.empty() ? Tick{} : perceptions.front().now;
    py::list received;
    for (std::size_t i = 0; i < perceptions.size(); ++i) {
      const Perception& p = perceptions[i];
      poses_data_[3 * i] = p.pose.position.x;
      poses_data_[3 * i + 1] = p.pose.position.y;
      poses_data_[3 * i + 2] = p.pose.yaw;
      std::memcpy(ranges_data_ + kRangefinderCount * i, p.ranges.data(), sizeof(double) * kRangefinderCount);
      criticality_data_[i] = static_cast<std::uint8_t>(p.criticality);
      if (p.received != nullptr) {
        const ReceivedMessage& m = *p.received;
        received.append(py::make_tuple(i, m.sender.value(), m.buffer.index(), m.queue_tick.count(),
                                       py::bytes(reinterpret_cast<const char*>(m.payload.bytes.data()), m.payload.size)));
      }
    }
    observation_.attr("tick") = now.count();
    observation_.attr("received") = received;
    py::object result;
    try {
      result = step_(observation_);
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("raised by controller '{}' at tick {}", name_, now.count()));
      throw;
    }
    read_outputs(result, now, outputs);
  }

  [[nodiscard]] std::unique_ptr<SwarmController> clone() const override {
    const py::gil_scoped_acquire gil;
    py::object copy;
    try {
      copy = py::module_::import("copy").attr("deepcopy")(controller_);
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("Simulation.copy() deep-copies controller '{}' (copy.deepcopy), and that failed", name_));
      throw;
    }
    return std::make_unique<PythonSwarmController>(name_, std::move(copy), layout_);
  }

 private:
  [[noreturn]] void wrong(const std::string& what, Tick now) const {
    throw py::value_error(fmt::format("controller '{}' at tick {}: {}", name_, now.count(), what));
  }

  void read_outputs(const py::object& result, Tick now, std::span<ControlOutput> outputs) const {
    if (!py::isinstance<py::tuple>(result) || py::len(result) != 2) {
      throw py::type_error(fmt::format("controller '{}' at tick {}: step(obs) must return (wheels, messages), not {}",
                                       name_, now.count(), type_name(result)));
    }
    const py::tuple pair = py::reinterpret_borrow<py::tuple>(result);
    const auto wheels = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(pair[0]);
    if (!wheels) {
      throw py::type_error(fmt::format("controller '{}' at tick {}: wheels ({}) are not an array of numbers", name_,
                                       now.count(), type_name(pair[0])));
    }
    const auto n = static_cast<py::ssize_t>(layout_->robots);
    if (wheels.ndim() != 2 || wheels.shape(0) != n || wheels.shape(1) != 2) {
      std::string shape;
      for (py::ssize_t d = 0; d < wheels.ndim(); ++d) shape += fmt::format("{}{}", d == 0 ? "" : ", ", wheels.shape(d));
      wrong(fmt::format("wheels have shape ({}), expected ({}, 2): (left, right) in m/s for every robot", shape, n), now);
    }
    const auto w = wheels.unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i) outputs[static_cast<std::size_t>(i)].wheels = {w(i, 0), w(i, 1)};
    if (pair[1].is_none()) return;
    for (const py::handle item : py::iter(pair[1])) read_message(item, now, outputs);
  }

  void read_message(const py::handle& item, Tick now, std::span<ControlOutput> outputs) const {
    if (!(py::isinstance<py::tuple>(item) || py::isinstance<py::list>(item)) || py::len(item) != 3) {
      throw py::type_error(fmt::format("controller '{}' at tick {}: a message must be (robot, buffer, bytes), not {}",
                                       name_, now.count(), py::repr(item).cast<std::string>()));
    }
    const py::sequence message = py::reinterpret_borrow<py::sequence>(item);
    const py::object robot_object = message[0];
    if (!PyIndex_Check(robot_object.ptr()) || PyBool_Check(robot_object.ptr())) {
      throw py::type_error(fmt::format("controller '{}' at tick {}: a message's robot must be an int, not {}", name_,
                                       now.count(), type_name(robot_object)));
    }
    const auto robot = robot_object.cast<std::int64_t>();
    if (robot < 0 || static_cast<std::size_t>(robot) >= layout_->robots) {
      wrong(fmt::format("a message for robot {}, but the robots are 0..{}", robot, layout_->robots - 1), now);
    }
    const BufferId buffer = buffer_of(message[1], now);
    const py::object data = message[2];
    if (py::isinstance<py::str>(data)) {
      throw py::type_error(fmt::format("controller '{}' at tick {}: node{}'s payload is a str; encode it to bytes",
                                       name_, now.count(), robot));
    }
    const auto bytes = py::reinterpret_steal<py::object>(PyBytes_FromObject(data.ptr()));
    if (!bytes) {
      PyErr_Clear();
      throw py::type_error(fmt::format("controller '{}' at tick {}: node{}'s payload ({}) is not bytes-like", name_,
                                       now.count(), robot, type_name(data)));
    }
    const auto size = static_cast<std::size_t>(PyBytes_GET_SIZE(bytes.ptr()));
    if (size > Payload::kCapacity) {
      wrong(fmt::format("node{}'s payload has {} bytes; a radio frame carries at most {}", robot, size, Payload::kCapacity),
            now);
    }
    Payload payload;
    payload.size = static_cast<std::uint8_t>(size);
    std::memcpy(payload.bytes.data(), PyBytes_AS_STRING(bytes.ptr()), size);
    outputs[static_cast<std::size_t>(robot)].messages.push(buffer, payload);
  }

  BufferId buffer_of(const py::handle& buffer, Tick now) const {
    const std::vector<std::string>& names = layout_->buffers;
    std::string listed;
    for (std::size_t b = 0; b < names.size(); ++b) listed += fmt::format("{}{} = '{}'", b == 0 ? "" : ", ", b, names[b]);
    if (py::isinstance<py::str>(buffer)) {
      const auto name = buffer.cast<std::string>();
      for (std::size_t b = 0; b < names.size(); ++b) {
        if (names[b] == name) return BufferId(static_cast<BufferId::rep_type>(b));
      }
      wrong(fmt::format("no MAC buffer is called '{}' (buffers: {})", name, listed), now);
    }
    if (!PyIndex_Check(buffer.ptr()) || PyBool_Check(buffer.ptr())) {
      throw py::type_error(fmt::format("controller '{}' at tick {}: a message's buffer must be an index or a name, not {}",
                                       name_, now.count(), type_name(buffer)));
    }
    const auto index = buffer.cast<std::int64_t>();
    if (index < 0 || static_cast<std::size_t>(index) >= names.size()) {
      wrong(fmt::format("no MAC buffer {} (buffers: {})", index, listed), now);
    }
    return BufferId(static_cast<BufferId::rep_type>(index));
  }

  std::string name_;
  std::shared_ptr<const SwarmLayout> layout_;
  py::object controller_;
  py::object step_;
  py::object observation_;  ///< the `obs` namespace, reused every tick
  double* poses_data_ = nullptr;
  double* ranges_data_ = nullptr;
  std::uint8_t* criticality_data_ = nullptr;
};

class PythonControllerFactory final : public ControllerFactory {
 public:
  explicit PythonControllerFactory(const py::object& factory) : factory_(factory), name_(callback_name(factory)) {
    if (!PyCallable_Check(factory_.ptr())) {
      throw py::type_error(fmt::format("controller must be a class or a callable that makes the controller of a run, "
                                       "not {}",
                                       type_name(factory_)));
    }
  }
  PythonControllerFactory(const PythonControllerFactory&) = delete;
  PythonControllerFactory& operator=(const PythonControllerFactory&) = delete;
  ~PythonControllerFactory() override { release_with_gil(factory_); }

  [[nodiscard]] std::string name() const override { return name_; }

  [[nodiscard]] std::unique_ptr<SwarmController> make(const ControllerContext& context) const override {
    const py::gil_scoped_acquire gil;
    auto layout = std::make_shared<SwarmLayout>();
    layout->robots = context.robots.size();
    py::list buffers;
    for (std::size_t b = 0; b < context.mac.buffer_count(); ++b) {
      layout->buffers.emplace_back(context.mac.buffer_name(BufferId(static_cast<BufferId::rep_type>(b))));
      buffers.append(layout->buffers.back());
    }
    py::array_t<double> start_poses({static_cast<py::ssize_t>(layout->robots), py::ssize_t{3}});
    auto poses = start_poses.mutable_unchecked<2>();
    for (std::size_t i = 0; i < layout->robots; ++i) {
      const Pose pose = context.robots[i].pose();
      const auto row = static_cast<py::ssize_t>(i);
      poses(row, 0) = pose.position.x;
      poses(row, 1) = pose.position.y;
      poses(row, 2) = pose.yaw;
    }
    const py::object namespace_type = py::module_::import("types").attr("SimpleNamespace");
    const py::object python_context = namespace_type(
        py::arg("robot_count") = layout->robots, py::arg("seed") = context.seed,
        py::arg("max_wheel_speed") = context.robot.max_wheel_speed, py::arg("buffers") = buffers,
        py::arg("start_poses") = start_poses, py::arg("payload_capacity") = Payload::kCapacity,
        py::arg("message_capacity") = OutgoingMessages::kCapacity);
    py::object controller;
    try {
      controller = factory_(python_context);
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("raised while making controller '{}' for a run", name_));
      throw;
    }
    return std::make_unique<PythonSwarmController>(name_, std::move(controller), std::move(layout));
  }

 private:
  py::object factory_;
  std::string name_;
};

// ---- link models ----------------------------------------------------------------------------

class PythonLinkChannel final : public LinkChannel {
 public:
  PythonLinkChannel(std::string name, py::object model, std::size_t nodes)
      : name_(std::move(name)), nodes_(nodes), model_(std::move(model)) {
    if (!py::hasattr(model_, "delivery_probabilities") || !PyCallable_Check(model_.attr("delivery_probabilities").ptr())) {
      throw py::type_error(fmt::format("link model '{}': the model object ({}) has no "
                                       "delivery_probabilities(tick, sender, positions) method",
                                       name_, type_name(model_)));
    }
    method_ = model_.attr("delivery_probabilities");
    py::array_t<double> positions({static_cast<py::ssize_t>(nodes_), py::ssize_t{2}});
    positions_data_ = positions.mutable_data();
    make_read_only(positions);
    positions_ = std::move(positions);
  }
  PythonLinkChannel(const PythonLinkChannel&) = delete;
  PythonLinkChannel& operator=(const PythonLinkChannel&) = delete;
  ~PythonLinkChannel() override { release_with_gil(positions_, method_, model_); }

  void delivery_probabilities(Tick t, NodeId sender, std::span<const Vec2> positions, std::span<double> pdr) override {
    const py::gil_scoped_acquire gil;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      positions_data_[2 * i] = positions[i].x;
      positions_data_[2 * i + 1] = positions[i].y;
    }
    py::object result;
    try {
      result = method_(t.count(), sender.value(), positions_);
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("raised by link model '{}' for sender node{} at tick {}", name_, sender.value(), t.count()));
      throw;
    }
    const auto row = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
    if (!row) {
      throw py::type_error(fmt::format("link model '{}' at tick {}: delivery_probabilities returned {}, not an array of "
                                       "numbers",
                                       name_, t.count(), type_name(result)));
    }
    if (row.ndim() != 1 || static_cast<std::size_t>(row.shape(0)) != pdr.size()) {
      throw py::value_error(fmt::format("link model '{}' at tick {}: delivery_probabilities returned {} values in {} "
                                        "dimension(s), expected one per node ({})",
                                        name_, t.count(), row.size(), row.ndim(), pdr.size()));
    }
    const auto values = row.unchecked<1>();
    for (std::size_t r = 0; r < pdr.size(); ++r) {
      const double p = values(static_cast<py::ssize_t>(r));
      if (r != sender.index() && !(p >= 0.0 && p <= 1.0)) {
        throw py::value_error(fmt::format("link model '{}' at tick {}: the delivery probability from node{} to node{} "
                                          "is {}, not in [0, 1]",
                                          name_, t.count(), sender.value(), r, p));
      }
      pdr[r] = p;
    }
  }

  [[nodiscard]] std::unique_ptr<LinkChannel> clone() const override {
    const py::gil_scoped_acquire gil;
    py::object copy;
    try {
      copy = py::module_::import("copy").attr("deepcopy")(model_);
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("Simulation.copy() deep-copies link model '{}' (copy.deepcopy), and that failed", name_));
      throw;
    }
    return std::make_unique<PythonLinkChannel>(name_, std::move(copy), nodes_);
  }

 private:
  std::string name_;
  std::size_t nodes_;
  py::object model_;
  py::object method_;
  py::object positions_;  ///< nodes x 2, read-only for Python, refilled before every call
  double* positions_data_ = nullptr;
};

class PythonLinkFactory final : public LinkModelFactory {
 public:
  explicit PythonLinkFactory(const py::object& factory) : factory_(factory), name_(callback_name(factory)) {
    if (!PyCallable_Check(factory_.ptr())) {
      throw py::type_error(fmt::format("link must be a class or a callable that makes the link model of a run, not {}",
                                       type_name(factory_)));
    }
  }
  PythonLinkFactory(const PythonLinkFactory&) = delete;
  PythonLinkFactory& operator=(const PythonLinkFactory&) = delete;
  ~PythonLinkFactory() override { release_with_gil(factory_); }

  [[nodiscard]] std::string describe() const override { return fmt::format("Python link model '{}'", name_); }

  [[nodiscard]] std::unique_ptr<LinkChannel> make_channel(const LinkEnvironment& environment) const override {
    const py::gil_scoped_acquire gil;
    const py::object context = py::module_::import("types").attr("SimpleNamespace")(
        py::arg("seed") = environment.seed, py::arg("node_count") = environment.node_count);
    py::object model;
    try {
      model = factory_(context);
    } catch (py::error_already_set& error) {
      add_note(error, fmt::format("raised while making link model '{}' for a run", name_));
      throw;
    }
    return std::make_unique<PythonLinkChannel>(name_, std::move(model), environment.node_count);
  }

 private:
  py::object factory_;
  std::string name_;
};

}  // namespace

std::shared_ptr<const LinkModelFactory> make_python_link_factory(const py::object& factory) {
  return std::make_shared<const PythonLinkFactory>(factory);
}

std::shared_ptr<const CohesionFunction> make_python_cohesion(const py::object& policy) {
  return std::make_shared<const PythonCohesion>(policy);
}

std::shared_ptr<const ControllerFactory> make_python_controller_factory(const py::object& factory) {
  return std::make_shared<const PythonControllerFactory>(factory);
}

void bind_seams(py::module_& module) {
  module.attr("LO") = static_cast<int>(Criticality::kLo);
  module.attr("HI") = static_cast<int>(Criticality::kHi);

  py::class_<MacCounters>(module, "MacCounters", "Cumulative counters of one node's MAC since the start of the run.")
      .def_readonly("payload_frames_sent", &MacCounters::payload_frames_sent, "frames with a payload, first sends and retransmissions")
      .def_readonly("retransmissions", &MacCounters::retransmissions, "payload frames that repeated one already sent")
      .def_readonly("noop_frames_sent", &MacCounters::noop_frames_sent, "idle own slots (no-op frames carrying only ack bits)")
      .def_readonly("messages_confirmed", &MacCounters::messages_confirmed, "heads removed because enough peers acknowledged them")
      .def_readonly("messages_expired", &MacCounters::messages_expired, "heads dropped by their time-to-live")
      .def_readonly("messages_flushed", &MacCounters::messages_flushed, "LO messages dropped when the node switched to HI")
      .def_readonly("messages_refused", &MacCounters::messages_refused, "queue() calls refused (LO buffer while in HI)")
      .def_readonly("ticks_in_hi", &MacCounters::ticks_in_hi, "ticks at whose act() the node ended in HI")
      .def_readonly("switches_to_hi", &MacCounters::switches_to_hi, "LO -> HI mode switches")
      .def_readonly("switches_to_lo", &MacCounters::switches_to_lo, "HI -> LO mode switches")
      .def("as_dict",
           [](const py::object& self) {
             py::dict values;
             for (const char* field : {"payload_frames_sent", "retransmissions", "noop_frames_sent", "messages_confirmed",
                                       "messages_expired", "messages_flushed", "messages_refused", "ticks_in_hi",
                                       "switches_to_hi", "switches_to_lo"}) {
               values[field] = self.attr(field);
             }
             return values;
           },
           "The counters as a dict.")
      .def("__repr__", [](const py::object& self) {
        return "MacCounters(" + py::str(self.attr("as_dict")()).cast<std::string>() + ")";
      });

  py::class_<PolicyContext>(module, "CohesionContext",
                            "What a cohesion policy is told at a decision (a copy: the policy may keep it).")
      .def_readonly("robot", &PolicyContext::robot, "the deciding robot's id")
      .def_readonly("tick", &PolicyContext::tick, "the tick of the decision (10 ms each; the first is 1)")
      .def_readonly("criticality", &PolicyContext::criticality, "the robot's MAC after this tick's act: mcswarm.LO or mcswarm.HI")
      .def_readonly("last_hi", &PolicyContext::last_hi, "the last tick the robot saw its MAC in HI, None if never")
      .def_readonly("counters", &PolicyContext::counters, "the robot's MacCounters")
      .def_property_readonly(
          "pose", [](const PolicyContext& c) { return py::make_tuple(c.pose.position.x, c.pose.position.y, c.pose.yaw); },
          "(x, y, yaw) in m and rad")
      .def_property_readonly(
          "known",
          [](const PolicyContext& c) {
            py::list robots;
            for (const KnownRobot& r : c.known.entries()) {
              robots.append(py::make_tuple(r.id.value(), py::make_tuple(r.current.cx, r.current.cy),
                                           py::make_tuple(r.target.cx, r.target.cy)));
            }
            return robots;
          },
          "what the robot knows of the others: [(id, (cx, cy) current cell, (cx, cy) target cell)], by id");

  module.def(
      "random_uniforms",
      [](std::uint64_t seed, std::int64_t tick, std::size_t count, std::uint64_t stream) {
        py::array_t<double> values(static_cast<py::ssize_t>(count));
        auto out = values.mutable_unchecked<1>();
        for (std::size_t i = 0; i < count; ++i) {
          out(static_cast<py::ssize_t>(i)) =
              counter_uniform(stream_key(seed, StreamKind::kController, i, static_cast<std::uint64_t>(tick), stream));
        }
        return values;
      },
      py::arg("seed"), py::arg("tick"), py::arg("count"), py::arg("stream") = 0,
      R"doc(Uniform draws in [0, 1) for randomised controllers, one per robot 0..count-1.

Each draw is keyed by (seed, the controller stream kind, robot, tick, stream) as the library keys
its own (core/random.hpp): the same arguments give the same numbers on every machine, in any order.)doc");
}

}  // namespace mcswarm::python
