"""Simulation step by step: the same series as a whole run, copies with identical futures, read-only
views that stay valid, the GIL released while C++ steps, observers."""

import csv
import gc
import subprocess
import threading

import numpy as np
import pytest

import mcswarm


def test_stepping_for_1200_s_equals_a_whole_run():
    simulation = mcswarm.Simulation(seed=7, k=0.25, policy="mixed")
    assert simulation.tick == 0 and simulation.duration == 120000
    for ticks in (1, 99, 12345, 555, 100000):  # uneven chunks, crossing second boundaries
        simulation.step(ticks)
    simulation.step(120000 - simulation.tick)
    assert simulation.tick == 120000 and simulation.time_s == 1200.0
    assert simulation.series().equals(mcswarm.run(seed=7, k=0.25, policy="mixed"))


def test_a_copy_and_the_original_have_identical_futures():
    original = mcswarm.Simulation(seed=3, duration=600)
    original.step(30000)
    branch = original.copy()
    assert branch.tick == original.tick
    assert np.array_equal(branch.poses, original.poses)
    original.run()
    branch.run()
    assert branch.series().equals(original.series())
    assert np.array_equal(branch.poses, original.poses)
    for robot in range(original.robot_count):
        assert np.array_equal(branch.map(robot), original.map(robot))
        assert branch.mac_counters(robot).as_dict() == original.mac_counters(robot).as_dict()


def test_a_copy_does_not_share_state_with_the_original():
    original = mcswarm.Simulation(seed=3, duration=60)
    original.step(500)
    branch = original.copy()
    poses_before = original.poses.copy()
    branch.step(500)
    assert original.tick == 500 and branch.tick == 1000
    assert np.array_equal(original.poses, poses_before)
    assert not np.array_equal(branch.poses, poses_before)


def test_poses_are_a_read_only_view_without_a_copy_that_follows_the_state():
    simulation = mcswarm.Simulation(seed=2, duration=60)
    poses = simulation.poses
    assert poses.shape == (10, 3) and poses.dtype == np.float64
    assert not poses.flags.writeable and not poses.flags.owndata
    with pytest.raises(ValueError):
        poses[0, 0] = 1.0
    start = poses.copy()
    simulation.step(300)
    assert not np.array_equal(poses, start)  # the same view shows the state after the steps
    assert np.array_equal(poses, simulation.poses)
    assert np.all(np.abs(poses[:, :2]) < 3.0) and np.all(np.abs(poses[:, 2]) <= np.pi)


def test_views_keep_their_simulation_alive():
    simulation = mcswarm.Simulation(seed=2, duration=60)
    simulation.step(250)
    poses, cells = simulation.poses, simulation.map(4)
    expected_poses, expected_cells = poses.copy(), cells.copy()
    del simulation
    gc.collect()
    assert np.array_equal(poses, expected_poses)
    assert np.array_equal(cells, expected_cells)
    assert poses.base is not None and cells.base is not None


def test_map_is_a_read_only_61_by_61_view_of_the_robots_cells():
    simulation = mcswarm.Simulation(seed=1, duration=60)
    cells = simulation.map(0)
    assert cells.shape == (61, 61) and cells.dtype == np.uint8
    assert not cells.flags.writeable and not cells.flags.owndata
    with pytest.raises(ValueError):
        cells[30, 30] = 2
    assert not cells.any()  # every cell Unknown at t = 0
    # At a whole second the coverage sample is taken before control, so it counts the maps as they
    # were after the step before: the maps of tick 2999 give the coverage sampled at tick 3000.
    simulation.step(2999)
    known = [np.count_nonzero(simulation.map(robot) >= 2) for robot in range(simulation.robot_count)]
    simulation.step(1)
    assert simulation.metrics()["coverage"] == pytest.approx(np.mean(known) / 61 ** 2, rel=1e-12)
    assert set(np.unique(simulation.map(0))) <= {0, 1, 2, 3}
    with pytest.raises(IndexError, match="robot 10 does not exist"):
        simulation.map(10)


def test_map_holds_what_the_cli_writes_as_the_robots_map(cli, tmp_path):
    out = tmp_path / "map.csv"
    subprocess.run([str(cli), "run", "--seed", "6", "--duration", "60", "--snapshot", "45", "--map-csv", str(out),
                    "--robot", "3", "-q"], check=True)
    status = {"unknown": 0, "frontier": 1, "free": 2, "occupied": 3}
    expected = np.zeros((61, 61), dtype=np.uint8)
    with open(out, newline="") as file:
        for row in csv.DictReader(file):
            expected[int(row["cx"]), int(row["cy"])] = status[row["status"].lower()]
    simulation = mcswarm.Simulation(seed=6, duration=60)
    simulation.step(4500)
    assert np.count_nonzero(expected) > 100
    assert np.array_equal(simulation.map(3), expected)


def test_criticality_metrics_and_mac_counters_agree_with_the_series():
    simulation = mcswarm.Simulation(seed=1, k=1.0, duration=300)
    assert simulation.metrics() is None
    simulation.step(20000)
    sample = simulation.metrics()
    assert sample == simulation.series().iloc[-1].to_dict() and sample["time_s"] == 200.0
    criticality = simulation.criticality
    assert criticality.shape == (10,) and set(np.unique(criticality)) <= {mcswarm.LO, mcswarm.HI}
    # The sample is taken after the MACs acted in its tick, before control: its counters are theirs.
    assert sample["messages_sent"] == sum(simulation.mac_counters(r).payload_frames_sent for r in range(10))
    assert sample["hi_fraction"] == np.count_nonzero(criticality == mcswarm.HI) / 10
    assert all(simulation.last_hi(r) is None or simulation.last_hi(r) <= 20000 for r in range(10))


def test_the_gil_is_released_while_cpp_steps():
    running = threading.Event()
    stop = threading.Event()
    counter = [0]

    def count():
        running.set()
        while not stop.is_set():
            counter[0] += 1

    simulation = mcswarm.Simulation(seed=1)
    thread = threading.Thread(target=count)
    thread.start()
    running.wait()
    before = counter[0]
    simulation.step(60000)  # one call, ~0.1 s of C++: another thread can run only if the GIL is released
    during = counter[0] - before
    stop.set()
    thread.join()
    assert during > 0


def test_observers_see_every_nth_tick_read_only():
    simulation = mcswarm.Simulation(seed=1, duration=10)
    seen = []
    spread = []

    def observe(sim):
        seen.append(sim.tick)
        spread.append(np.linalg.norm(sim.poses[:, :2] - sim.poses[:, :2].mean(axis=0), axis=1).mean())

    simulation.add_observer(observe, every=250)
    simulation.add_observer(lambda sim: None)  # every simulated second
    simulation.run()
    assert seen == [250, 500, 750, 1000]
    assert all(s > 0 for s in spread)

    def steps_inside(sim):
        sim.step()

    inner = mcswarm.Simulation(seed=1, duration=10)
    inner.add_observer(steps_inside)
    with pytest.raises(ValueError, match="may read the simulation but not change it"):
        inner.run()


def test_run_with_observers_passes_them_the_simulation():
    ticks = []
    frame = mcswarm.run(seed=1, duration=5, observers=[lambda sim: ticks.append(sim.tick), (lambda sim: None, 7)])
    assert ticks == [100, 200, 300, 400, 500]
    assert frame.equals(mcswarm.run(seed=1, duration=5))


def test_ctrl_c_stops_a_long_step_at_a_whole_tick_and_the_run_can_go_on():
    import _thread

    simulation = mcswarm.Simulation(seed=8, duration=1200)
    simulation.step(100)
    timer = threading.Timer(0.05, _thread.interrupt_main)  # what Ctrl-C does: SIGINT's handler runs
    with pytest.raises(KeyboardInterrupt):
        timer.start()
        simulation.step(120000 - 100)
    timer.join()
    assert 100 <= simulation.tick < 120000 and simulation.tick % 100 == 0
    simulation.run()  # not an error: the state is at a whole tick
    assert simulation.series().equals(mcswarm.run(seed=8))
