"""A controller written in Python: a random walk that shares positions, for a whole 1200 s run.

Every robot drives straight, turns on the spot for a random while now and then (and whenever a
front rangefinder sees something close), and once a second broadcasts its position over the
mixed-criticality MAC. Each robot remembers the last position it heard from every other one. An
observer measures, once a simulated second, how far off those beliefs are: a custom metric.

The controller is the batched form: one call per tick for the whole swarm with numpy arrays
(docs/python.md). Its random draws are keyed by the run's seed, robot and tick
(mcswarm.random_uniforms), so a run is the same on every machine and a copied Simulation has the
same future.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/random_walk.py [--seed 1]
"""

import argparse
import struct

import numpy as np

import mcswarm

FORWARD = 0.08        # m/s on both wheels
TURN = 0.05           # m/s, opposite signs: turning on the spot
NEAR = 0.05           # m: a front rangefinder reading below this means turn away
SHARE_EVERY = 100     # ticks between a robot's position broadcasts (1 s)
POSITION = struct.Struct("<ff")  # x, y as float32: 8 of a frame's 16 bytes


class RandomWalk(mcswarm.SwarmController):
    """The whole swarm's random walk (the factory is the class: mcswarm calls RandomWalk(ctx)).

    Each robot alternates between driving straight for 0.5 to 3.5 s and turning on the spot for
    0.2 to 1.2 s, either way; a robot whose front rangefinders see something closer than 5 cm
    turns away from the nearer side until they are clear. Per-tick work is kept to what changed
    (a Python call per tick for the swarm is cheap; a numpy operation per robot is not).
    """

    name = "random-walk"

    def __init__(self, ctx):
        super().__init__(ctx)
        n = ctx.robot_count
        self.turning = [False] * n   # in a random turn
        self.turn_left = [False] * n
        self.blocked = [False] * n   # turning away from an obstacle
        self.change_at = [1] * n     # tick of each robot's next change between straight and turning
        self.next_change = 1         # min(change_at)
        self.wheels = np.zeros((n, 2))
        # beliefs[i][j] = (x, y) robot i last heard from robot j; None until it hears from j.
        self.beliefs = [[None] * n for _ in range(n)]
        self.position_buffer = ctx.buffers.index("position")

    def step(self, obs):
        tick, n = obs.tick, len(self.turning)
        changed = False
        if tick >= self.next_change:
            # Keyed draws: the same for this seed, tick and robot on every machine.
            duration = mcswarm.random_uniforms(self.ctx.seed, tick, n, stream=0)
            side = mcswarm.random_uniforms(self.ctx.seed, tick, n, stream=1)
            for robot in range(n):
                if self.change_at[robot] == tick:
                    self.turning[robot] = not self.turning[robot]
                    self.turn_left[robot] = bool(side[robot] < 0.5)
                    span = 20 + 100 * duration[robot] if self.turning[robot] else 50 + 300 * duration[robot]
                    self.change_at[robot] = tick + int(span)
            self.next_change = min(self.change_at)
            changed = True
        ranges = obs.ranges
        if ranges.min() < NEAR or any(self.blocked):
            right, left = ranges[:, 0:2].min(axis=1), ranges[:, 6:8].min(axis=1)
            for robot in range(n):
                blocked = bool(min(right[robot], left[robot]) < NEAR)
                if blocked:
                    self.turn_left[robot] = bool(right[robot] < left[robot])
                changed |= blocked != self.blocked[robot]
                self.blocked[robot] = blocked
        if changed:
            for robot in range(n):
                if self.turning[robot] or self.blocked[robot]:
                    spin = TURN if self.turn_left[robot] else -TURN
                    self.wheels[robot] = (-spin, spin)
                else:
                    self.wheels[robot] = (FORWARD, FORWARD)

        for robot, sender, _buffer, _queued, payload in obs.received:
            self.beliefs[robot][sender] = POSITION.unpack(payload)
        messages = []
        if tick % 10 == 0:  # staggered: robot i shares at the ticks with tick = -10 i (mod 100)
            robot = (-(tick // 10)) % (SHARE_EVERY // 10)
            if robot < n:
                x, y, _ = obs.poses[robot]
                messages.append((robot, self.position_buffer, POSITION.pack(x, y)))
        return self.wheels, messages


class BeliefError:
    """The custom metric: mean distance between where robots believe the others are and where they are."""

    def __init__(self, beliefs_of):
        self.beliefs_of = beliefs_of  # simulation -> the controller's beliefs array
        self.seconds, self.errors, self.known = [], [], []

    def __call__(self, simulation):
        beliefs = np.array([[(np.nan, np.nan) if b is None else b for b in row] for row in self.beliefs_of(simulation)])
        truth = simulation.poses[:, :2]
        error = np.linalg.norm(beliefs - truth[np.newaxis, :, :], axis=2)
        known = ~np.isnan(error)
        self.seconds.append(simulation.time_s)
        self.errors.append(float(error[known].mean()) if known.any() else float("nan"))
        self.known.append(float(known.sum() / (len(truth) * (len(truth) - 1))))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--duration", type=int, default=1200, help="simulated seconds")
    args = parser.parse_args()

    controllers = []

    def make(ctx):  # keeps a handle on the run's controller for the observer
        controller = RandomWalk(ctx)
        controllers.append(controller)
        return controller

    metric = BeliefError(lambda simulation: controllers[-1].beliefs)
    simulation = mcswarm.Simulation(seed=args.seed, duration=args.duration, controller=make)
    simulation.add_observer(metric)
    simulation.run()
    series = simulation.series()
    last = series.iloc[-1]
    print(f"random walk, seed {args.seed}: {simulation.time_s:.0f} s simulated")
    print(f"messages: {last.messages_sent:.0f} payload frames sent, {last.messages_confirmed:.0f} confirmed, "
          f"{last.messages_expired:.0f} expired; time in HI {series.hi_fraction.mean():.1%}")
    print(f"beliefs: {metric.known[-1]:.0%} of the robot pairs heard of each other; mean position error "
          f"{np.nanmean(metric.errors):.3f} m over the run, {metric.errors[-1]:.3f} m at the end")


if __name__ == "__main__":
    main()
