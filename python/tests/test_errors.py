"""Bad input and broken Python callbacks are Python exceptions with clear messages, never a crash:
each test goes on to run the simulator again in the same interpreter."""

import math

import numpy as np
import pytest

import mcswarm


def still_works():
    assert len(mcswarm.run(seed=1, duration=3)) == 3


# ---- configs ------------------------------------------------------------------------------------

def test_an_unknown_key_is_a_config_error_naming_it():
    config = mcswarm.Config.paper()
    with pytest.raises(mcswarm.ConfigError, match="radio.link.kk"):
        config.set("radio.link.kk", 0.5)
    with pytest.raises(mcswarm.ConfigError, match="nosuchtable"):
        config.set("nosuchtable.key", 1)
    assert config.overrides == []  # a failed set leaves the config as it was
    still_works()


def test_a_bad_value_is_a_config_error_naming_the_key():
    config = mcswarm.Config.paper()
    with pytest.raises(mcswarm.ConfigError, match="radio.link.k"):
        config.set("radio.link.k", -1.0)
    with pytest.raises(mcswarm.ConfigError, match="experiment.duration_s"):
        config.set("experiment.duration_s", "long")
    with pytest.raises(mcswarm.ConfigError, match="explorer.cohesion"):
        config.set("explorer.cohesion", "sometimes")
    with pytest.raises(TypeError, match="radio.link.k.*bool, int, float or str"):
        config.set("radio.link.k", [0.5])
    # The error quotes the call that set the key.
    with pytest.raises(mcswarm.ConfigError, match=r"^Config.set\('radio.link.k', -1.0\): radio.link.k: -1 is out of range"):
        config.set("radio.link.k", -1.0)
    config.set("radio.link.k", np.float64(0.5)).set("experiment.seed", np.int64(4))
    assert config.overrides == [("radio.link.k", 0.5), ("experiment.seed", 4)]
    still_works()


def test_config_errors_are_mcswarm_errors_and_value_errors():
    assert issubclass(mcswarm.ConfigError, mcswarm.Error)
    assert issubclass(mcswarm.ConfigError, ValueError)
    with pytest.raises(ValueError):
        mcswarm.run(k=0)


def test_bad_run_arguments_and_files_are_config_errors(tmp_path):
    with pytest.raises(mcswarm.ConfigError, match="^policy='sometimes': explorer.cohesion: 'sometimes' is not one of: .*mixed"):
        mcswarm.run(policy="sometimes")
    # A keyword argument's error is blamed on the argument as written, not on the key it sets.
    with pytest.raises(mcswarm.ConfigError, match=r"^k=-1: radio.link.k: -1 is out of range: must be > 0$"):
        mcswarm.run(k=-1, duration=1)
    with pytest.raises(mcswarm.ConfigError, match=r"^seed=-3: experiment.seed: -3 is out of range"):
        mcswarm.Simulation(seed=-3)
    with pytest.raises(mcswarm.ConfigError, match=r"^duration=0: experiment.duration_s"):
        mcswarm.run(duration=0)
    with pytest.raises(mcswarm.ConfigError, match="nowhere.toml"):
        mcswarm.Config.load(tmp_path / "nowhere.toml")
    broken = tmp_path / "broken.toml"
    broken.write_text("[experiment\nduration_s = 3\n")
    with pytest.raises(mcswarm.ConfigError, match="broken.toml"):
        mcswarm.run(broken)
    with pytest.raises(mcswarm.ConfigError, match="duration_s"):
        mcswarm.Config.from_text("[experiment]\nduration_s = 0\n")
    with pytest.raises(TypeError, match="config must be"):
        mcswarm.run(42)
    with pytest.raises(ValueError, match="at least 0"):
        mcswarm.Simulation(duration=1).step(-1)
    still_works()


# ---- cohesion policies --------------------------------------------------------------------------

def test_a_policy_returning_the_wrong_type_is_a_type_error_naming_policy_robot_and_tick():
    def wordy(ctx):
        return "eight"

    with pytest.raises(TypeError, match=r"cohesion policy 'wordy' returned 'eight' \(str\) for node\d+ at tick \d+"):
        mcswarm.run(policy=wordy, duration=5)
    with pytest.raises(TypeError, match="returned True"):
        mcswarm.run(policy=lambda ctx: True, duration=5)
    with pytest.raises(TypeError, match=r"returned \[8.0\]"):
        mcswarm.run(policy=lambda ctx: [8.0], duration=5)
    still_works()


def test_a_policy_returning_a_value_that_is_not_finite_is_a_config_error():
    with pytest.raises(mcswarm.ConfigError, match="cohesion policy 'infinite' returned the coefficient nan"):
        class Infinite(mcswarm.CohesionPolicy):
            name = "infinite"

            def weight(self, ctx):
                return math.nan

        mcswarm.run(policy=Infinite, duration=5)
    still_works()


def test_an_exception_inside_a_policy_reaches_the_caller_with_a_note_saying_where():
    class Broken(mcswarm.CohesionPolicy):
        def weight(self, ctx):
            if ctx.tick > 150:
                return 1 / 0
            return 8.0

    with pytest.raises(ZeroDivisionError) as raised:
        mcswarm.run(policy=Broken, duration=10)
    assert any("raised by cohesion policy 'Broken' for node" in note for note in raised.value.__notes__)
    still_works()


def test_something_that_is_not_a_policy_is_refused_at_once():
    with pytest.raises(TypeError, match="weight\\(ctx\\) method or be callable"):
        mcswarm.run(policy=3.0)


# ---- controllers --------------------------------------------------------------------------------

class Still:
    """Stands still; at tick 5 does what `fault` says."""

    def __init__(self, ctx, fault):
        self.n = ctx.robot_count
        self.fault = fault

    def step(self, obs):
        wheels = np.zeros((self.n, 2))
        if obs.tick != 5:
            return wheels, []
        return self.fault(self.n, wheels)


def run_with(fault, duration=1):
    simulation = mcswarm.Simulation(duration=duration, controller=lambda ctx: Still(ctx, fault))
    simulation.run()
    return simulation


@pytest.mark.parametrize("fault, error, message", [
    (lambda n, w: w, TypeError, r"controller '<lambda>' at tick 5: step\(obs\) must return \(wheels, messages\), not ndarray"),
    (lambda n, w: (np.zeros((n, 3)), []), ValueError, r"at tick 5: wheels have shape \(10, 3\), expected \(10, 2\)"),
    (lambda n, w: (np.zeros(2 * n), []), ValueError, r"wheels have shape \(20\)"),
    (lambda n, w: ("fast", []), TypeError, "wheels \\(str\\) are not an array of numbers"),
    (lambda n, w: (w, [(3, "position")]), TypeError, r"a message must be \(robot, buffer, bytes\)"),
    (lambda n, w: (w, [(12, 0, b"x")]), ValueError, r"a message for robot 12, but the robots are 0..9"),
    (lambda n, w: (w, [(1, "telemetry", b"x")]), ValueError, r"no MAC buffer is called 'telemetry' \(buffers: 0 = 'position', 1 = 'coverage'\)"),
    (lambda n, w: (w, [(1, 5, b"x")]), ValueError, "no MAC buffer 5"),
    (lambda n, w: (w, [(1, 0, "text")]), TypeError, "node1's payload is a str"),
    (lambda n, w: (w, [(1, 0, 7)]), TypeError, "node1's payload \\(int\\) is not bytes-like"),
    (lambda n, w: (w, [(1, 0, bytes(17))]), ValueError, "node1's payload has 17 bytes; a radio frame carries at most 16"),
    (lambda n, w: (w, [(1, 0, b"")]), mcswarm.ConfigError, "node1 at tick 5: an empty payload cannot be queued"),
    (lambda n, w: (np.full((n, 2), 0.5), []), mcswarm.ConfigError, r"node0 at tick 5: wheel speeds \(0.5, 0.5\) m/s"),
    (lambda n, w: (np.full((n, 2), np.nan), []), mcswarm.ConfigError, "are not finite numbers"),
    (lambda n, w: (w, [(2, 0, b"x")] * 17), mcswarm.ConfigError, "queued more than 16 messages"),
])
def test_a_controller_output_that_cannot_be_carried_out_is_a_clear_exception(fault, error, message):
    with pytest.raises(error, match=message):
        run_with(fault)
    still_works()


def test_an_exception_inside_a_controller_reaches_the_caller_and_the_run_stops():
    def explode(n, wheels):
        raise RuntimeError("sensor fusion diverged")

    simulation = mcswarm.Simulation(duration=1, controller=lambda ctx: Still(ctx, explode))
    with pytest.raises(RuntimeError, match="sensor fusion diverged") as raised:
        simulation.run()
    assert "raised by controller '<lambda>' at tick 5" in raised.value.__notes__
    assert simulation.tick == 5
    with pytest.raises(mcswarm.Error, match="stopped at tick 5 with an error.*sensor fusion diverged"):
        simulation.step()
    assert simulation.poses.shape == (10, 3)  # still readable
    still_works()


def test_a_controller_factory_that_fails_or_returns_no_controller_is_a_clear_exception():
    def failing(ctx):
        raise KeyError("no such robot")

    with pytest.raises(KeyError) as raised:
        mcswarm.run(duration=1, controller=failing)
    assert "raised while making controller 'failing' for a run" in raised.value.__notes__
    with pytest.raises(TypeError, match="controller 'nothing': the controller object \\(NoneType\\) has no step"):
        mcswarm.run(duration=1, controller=nothing)
    with pytest.raises(TypeError, match="controller must be a class or a callable"):
        mcswarm.run(duration=1, controller=5)
    still_works()


def nothing(ctx):
    return None


def test_an_exception_inside_an_observer_reaches_the_caller():
    def observer(sim):
        raise LookupError("missing metric")

    with pytest.raises(LookupError) as raised:
        mcswarm.run(duration=3, observers=[observer])
    assert "raised by an observer at tick 100" in raised.value.__notes__
    with pytest.raises(TypeError, match="observer must be callable"):
        mcswarm.Simulation(duration=1).add_observer(3)
    with pytest.raises(ValueError, match="at least 1 tick"):
        mcswarm.Simulation(duration=1).add_observer(print, every=0)
    still_works()


def test_a_simulation_index_out_of_range_is_an_index_error():
    simulation = mcswarm.Simulation(duration=1)
    for call in (simulation.map, simulation.mac_counters, simulation.last_hi):
        with pytest.raises(IndexError, match="robot -1 does not exist: the robots are 0..9"):
            call(-1)
