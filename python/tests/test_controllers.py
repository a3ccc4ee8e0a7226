"""Controllers written in Python: the batched form, the per-robot form, messages through the MAC,
copies, and the example random walk for a whole 1200 s run."""

import struct

import numpy as np

import mcswarm

SPIN = 0.04


class SpinBatched:
    """Robot i turns on the spot at a speed of its own and, each second, tells the others its id."""

    def __init__(self, ctx):
        self.ctx = ctx
        self.heard = []
        speeds = SPIN * (1 + np.arange(ctx.robot_count) / ctx.robot_count)
        self.wheels = np.column_stack([-speeds, speeds])

    def step(self, obs):
        self.heard.extend(obs.received)
        messages = [(robot, "coverage", struct.pack("<HI", robot, obs.tick))
                    for robot in range(self.ctx.robot_count) if obs.tick % 100 == 10 * robot]
        return self.wheels, messages


class SpinRobot(mcswarm.RobotController):
    """The same, one robot at a time."""

    def step(self, p):
        speed = SPIN * (1 + self.robot / self.ctx.robot_count)
        messages = [("coverage", struct.pack("<HI", self.robot, p.tick))] if p.tick % 100 == 10 * self.robot else []
        return (-speed, speed), messages


def test_a_batched_controller_drives_every_robot_and_its_messages_arrive():
    controllers = []

    def make(ctx):
        assert ctx.robot_count == 10 and ctx.seed == 4 and ctx.max_wheel_speed == 0.1
        assert ctx.buffers == ["position", "coverage"]
        assert ctx.start_poses.shape == (10, 3) and ctx.payload_capacity == 16 and ctx.message_capacity == 16
        controllers.append(SpinBatched(ctx))
        return controllers[-1]

    simulation = mcswarm.Simulation(seed=4, duration=20, controller=make)
    start = simulation.poses.copy()
    simulation.run()
    assert np.allclose(simulation.poses[:, :2], start[:, :2], atol=1e-6)  # turning on the spot
    assert not np.allclose(simulation.poses[:, 2], start[:, 2])
    heard = controllers[0].heard
    assert len(heard) > 100
    for robot, sender, buffer, queued, payload in heard:
        assert robot != sender and buffer == 1
        assert struct.unpack("<HI", payload) == (sender, queued)  # what the sender queued, when it queued it
    assert {sender for _, sender, *_ in heard} == set(range(10))
    series = simulation.series()
    assert series.coverage.max() == 0.0  # a controller without maps covers nothing
    assert simulation.mac_counters(3).payload_frames_sent > 0
    assert simulation.policy == "mixed"


def test_the_per_robot_form_equals_the_batched_form():
    batched = mcswarm.Simulation(seed=2, duration=30, controller=SpinBatched)
    per_robot = mcswarm.Simulation(seed=2, duration=30, controller=mcswarm.PerRobot(SpinRobot))
    batched.run()
    per_robot.run()
    assert np.array_equal(batched.poses, per_robot.poses)
    assert batched.series().equals(per_robot.series())


def test_a_copy_deep_copies_the_controller_and_both_have_the_same_future(examples):
    from random_walk import RandomWalk

    original = mcswarm.Simulation(seed=5, duration=120, controller=RandomWalk)
    original.step(4000)
    branch = original.copy()
    original.run()
    branch.run()
    assert np.array_equal(original.poses, branch.poses)
    assert original.series().equals(branch.series())


def test_the_example_random_walk_runs_a_whole_1200_s_run_and_is_deterministic(examples):
    from random_walk import RandomWalk

    controllers = []

    def make(ctx):
        controllers.append(RandomWalk(ctx))
        return controllers[-1]

    simulation = mcswarm.Simulation(seed=1, controller=make)
    simulation.run()
    series = simulation.series()
    assert simulation.tick == 120000 and len(series) == 1200
    assert series.messages_confirmed.iloc[-1] > 1000
    beliefs = controllers[0].beliefs
    assert all(beliefs[i][j] is not None for i in range(10) for j in range(10) if i != j)
    # The robots went places, and stayed inside the arena.
    assert np.all(np.abs(simulation.poses[:, :2]) < 3.0)
    start = controllers[0].ctx.start_poses
    assert np.linalg.norm(simulation.poses[:, :2] - start[:, :2], axis=1).mean() > 0.3
    assert mcswarm.run(seed=1, controller=RandomWalk).equals(series)
