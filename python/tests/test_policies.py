"""Cohesion policies written in Python: the paper's constant and mixed rewritten in Python give the
built-in policies' series exactly, and a policy sees what the C++ context holds."""

import pytest

import mcswarm


class PythonConstant(mcswarm.CohesionPolicy):
    """The paper's `constant` (cc): cost 8 d^3 at every decision."""

    def weight(self, ctx):
        return 8.0


class PythonMixed(mcswarm.CohesionPolicy):
    """The paper's `mixed` (mc): 8 d^3 while the MAC was in HI within the last 300 ticks."""

    name = "python-mixed"

    def weight(self, ctx):
        if ctx.last_hi is not None and ctx.tick - ctx.last_hi < 300:
            return 8.0
        return None


@pytest.mark.parametrize("seed", [1, 4])
def test_a_python_constant_policy_reproduces_the_built_in_constant_exactly(seed):
    built_in = mcswarm.run(policy="constant", seed=seed, k=0.25)
    python = mcswarm.run(policy=PythonConstant(), seed=seed, k=0.25)
    assert python.attrs["policy"] == "PythonConstant"
    assert python.equals(built_in)


def test_a_python_mixed_policy_reproduces_the_built_in_mixed_exactly():
    built_in = mcswarm.run(policy="mixed", seed=2, k=0.125)
    python = mcswarm.run(policy=PythonMixed, seed=2, k=0.125)  # a class: one instance per run
    assert python.attrs["policy"] == "python-mixed"
    assert python.equals(built_in)
    assert built_in["hi_fraction"].max() > 0  # the policy's condition was exercised


def test_a_plain_function_is_a_policy_and_none_means_no_cohesion_term():
    def nothing(ctx):
        return None

    assert mcswarm.run(policy=nothing, seed=5, duration=200).equals(mcswarm.run(policy="none", seed=5, duration=200))


def test_the_policy_sees_the_robot_tick_mac_state_pose_and_known_robots():
    seen = []

    def record(ctx):
        seen.append(ctx)  # the context is a copy: keeping it is allowed
        return 8.0

    simulation = mcswarm.Simulation(seed=1, duration=120, policy=record)
    simulation.run()
    assert len(seen) > 1000
    robots = {ctx.robot for ctx in seen}
    assert robots == set(range(simulation.robot_count))
    ticks = [ctx.tick for ctx in seen]
    assert ticks == sorted(ticks) and 1 <= ticks[0] and ticks[-1] <= 12000
    assert all(ctx.criticality in (mcswarm.LO, mcswarm.HI) for ctx in seen)
    assert all(ctx.last_hi is None or ctx.last_hi <= ctx.tick for ctx in seen)
    last = seen[-1]
    assert last.counters.payload_frames_sent > 0
    assert last.counters.as_dict()["payload_frames_sent"] == last.counters.payload_frames_sent
    x, y, yaw = last.pose
    assert -3 < x < 3 and -3 < y < 3
    assert len(last.known) == simulation.robot_count - 1  # everyone has heard of everyone by 120 s
    ident, current, target = last.known[0]
    assert ident != last.robot and len(current) == 2 and len(target) == 2
    # The counters of the last decision are at most the robot's counters at the end.
    assert last.counters.payload_frames_sent <= simulation.mac_counters(last.robot).payload_frames_sent
