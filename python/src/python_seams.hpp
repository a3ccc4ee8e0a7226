// Python code in a run: a cohesion policy and a swarm controller written in Python, behind the
// library's own seams (app/cohesion_policy.hpp CohesionFunction, app/controller.hpp
// ControllerFactory and SwarmController).
//
// Cohesion policy: any object with a `weight(ctx)` method, or a callable `f(ctx)`; `ctx` is a
// CohesionContext (robot, tick, criticality, last_hi, counters, pose, known), a copy the policy
// may keep. It returns the coefficient in points per m^3 (a real number) or None for "no cohesion
// term". The name runs are recorded under is the object's `name` attribute, else its class's or
// function's name.
//
// Controller: a factory (usually a class) called once per run with a ControllerContext namespace
// (robot_count, seed, max_wheel_speed, buffers, start_poses, payload_capacity, message_capacity)
// returning an object whose `step(obs)` is called once per tick for the whole swarm. `obs` has
// tick, poses (N x 3: x, y, yaw), ranges (N x 8, m), criticality (N, 0 LO / 1 HI) and received
// (a list of (robot, sender, buffer, queue_tick, payload bytes)); the arrays are read-only and
// reused from tick to tick (copy what you keep). `step` returns (wheels, messages): wheels N x 2
// (left, right, m/s), messages an iterable of (robot, buffer index or name, bytes), or None.
// Simulation.copy() deep-copies the controller object (copy.deepcopy).
//
// Link model: a factory called once per run with a namespace (seed, node_count) returning an
// object whose `delivery_probabilities(tick, sender, positions)` gives the delivery probability
// (PDR) from `sender` to every node in this tick: N values in [0, 1] (the sender's own is not
// read). `positions` is N x 2 (after this tick's motion), read-only and reused. The medium asks
// once per transmission (about once a tick) and draws each receiver against the answer with its
// own keyed uniforms, so a model equal to a built-in one gives the built-in's results exactly.
//
// A wrong return (type, shape, unknown robot or buffer, payload over 16 bytes) is a TypeError or
// ValueError naming the callback, the robot and the tick; what the simulation cannot carry out
// (wheel speed over the limit, empty payload, more than 16 messages) is a ConfigError from the
// library's own checks (check_control_output). An exception raised inside the callback reaches
// the caller unchanged, with a note naming the callback, robot and tick.
#pragma once

#include <memory>

#include "bindings.hpp"
#include "mcswarm/app/cohesion_policy.hpp"
#include "mcswarm/app/controller.hpp"
#include "mcswarm/radio/link_model.hpp"

namespace mcswarm::python {

/// The policy behind CustomCohesion for a Python policy object or callable.
std::shared_ptr<const CohesionFunction> make_python_cohesion(const py::object& policy);

/// The controller factory for a Python factory (a class or callable taking a ControllerContext).
std::shared_ptr<const ControllerFactory> make_python_controller_factory(const py::object& factory);

/// The link-model factory for a Python factory (a class or callable taking a context namespace).
std::shared_ptr<const LinkModelFactory> make_python_link_factory(const py::object& factory);

}  // namespace mcswarm::python
