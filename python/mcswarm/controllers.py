"""Controllers written in Python: the application of every robot, instead of the paper's explorer.

The batched form (one call per tick for the whole swarm) is what mcswarm calls. A controller
*factory* (usually the class itself) is called once per run with a context namespace:

    ctx.robot_count      N
    ctx.seed             the run's seed (key random draws by it: mcswarm.random_uniforms)
    ctx.max_wheel_speed  m/s; each wheel within +-this
    ctx.buffers          the MAC buffers' names, by index (the paper's: ["position", "coverage"])
    ctx.start_poses      N x 3 (x, y, yaw)
    ctx.payload_capacity bytes per message (16); ctx.message_capacity messages per robot and tick (16)

and returns an object whose ``step(obs)`` is called every tick with

    obs.tick         the tick (10 ms each; the first is 1)
    obs.poses        N x 3 float64: x, y (m), yaw (rad)
    obs.ranges       N x 8 float64: the rangefinders (m; 0.1 = nothing in range)
    obs.criticality  N uint8: each robot's MAC level, mcswarm.LO (0) or mcswarm.HI (1)
    obs.received     [(robot, sender, buffer, queue_tick, payload bytes)]: this tick's deliveries

(read-only arrays, reused every tick: copy what you keep) and returns ``(wheels, messages)``:
wheels an N x 2 array-like of (left, right) wheel speeds in m/s, applied in the next tick;
messages an iterable of ``(robot, buffer, payload)`` to queue into the robots' MACs (buffer by
index or name, payload 1 to 16 bytes), or None. Simulation.copy() deep-copies the controller.

:class:`PerRobot` turns a per-robot controller (one object per robot, ``step(p)`` per robot and
tick) into this form.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np


class SwarmController:
    """Base class of batched controllers (optional: any object with ``step(obs)`` will do)."""

    def __init__(self, ctx):
        self.ctx = ctx

    def step(self, obs):
        """Returns (wheels N x 2, messages) for this tick."""
        raise NotImplementedError(f"{type(self).__name__} must define step(obs)")


class RobotController:
    """Base class of per-robot controllers for :class:`PerRobot`.

    ``step(p)`` gets ``p.robot``, ``p.tick``, ``p.pose`` (x, y, yaw), ``p.ranges`` (8 values),
    ``p.criticality`` and ``p.received`` ((sender, buffer, queue_tick, payload) or None) and
    returns ``((left, right), messages)`` with messages an iterable of (buffer, payload) or None.
    """

    def __init__(self, robot: int, ctx):
        self.robot = robot
        self.ctx = ctx

    def step(self, p):
        raise NotImplementedError(f"{type(self).__name__} must define step(p)")


class PerRobot:
    """A controller factory from a per-robot one: ``PerRobot(make)`` calls ``make(robot, ctx)`` for
    every robot of a run (a :class:`RobotController` subclass will do) and steps them one by one.

    This costs one Python call per robot and tick (1.2 million in a 1200 s run of 10 robots); the
    batched form is faster.
    """

    def __init__(self, make_robot):
        self.make_robot = make_robot
        self.name = getattr(make_robot, "__name__", type(make_robot).__name__)

    def __call__(self, ctx):
        return _PerRobotSwarm([self.make_robot(robot, ctx) for robot in range(ctx.robot_count)])


class _PerRobotSwarm:
    def __init__(self, robots):
        self.robots = robots
        self.wheels = np.zeros((len(robots), 2))

    def step(self, obs):
        received = {message[0]: message[1:] for message in obs.received}
        messages = []
        for robot, controller in enumerate(self.robots):
            p = SimpleNamespace(robot=robot, tick=obs.tick, pose=tuple(obs.poses[robot]),
                                ranges=tuple(obs.ranges[robot]), criticality=int(obs.criticality[robot]),
                                received=received.get(robot))
            result = controller.step(p)
            if not isinstance(result, tuple) or len(result) != 2:
                raise TypeError(f"robot controller {type(controller).__name__} of robot {robot} at tick {obs.tick}: "
                                f"step(p) must return ((left, right), messages), not {type(result).__name__}")
            wheels, robot_messages = result
            self.wheels[robot] = wheels
            if robot_messages is not None:
                messages.extend((robot, buffer, payload) for buffer, payload in robot_messages)
        return self.wheels, messages
