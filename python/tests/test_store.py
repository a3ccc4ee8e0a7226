"""mcswarm.sweep runs a study into a result store (resumably, interruptible with Ctrl-C) and
mcswarm.load reads it back: the stored series are exactly those of mcswarm.run."""

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import pytest

import mcswarm


def small_study(duration_s, policies=("none", "mixed"), ks=(0.25, 1.0), seeds=2):
    text = mcswarm.Config.paper().text
    text = text[:text.index("[[sweep.axes]]")]
    text += textwrap.dedent(f"""
        [[sweep.axes]]
        key = "explorer.cohesion"
        values = [{", ".join(f'"{p}"' for p in policies)}]

        [[sweep.axes]]
        key = "radio.link.k"
        values = [{", ".join(str(k) for k in ks)}]

        [[sweep.axes]]
        key = "experiment.seed"
        range = [1, {seeds}]
        """)
    return mcswarm.Config.from_text(text, "small-study.toml").set("experiment.duration_s", duration_s)


def test_load_round_trips_a_small_sweep(tmp_path):
    db = tmp_path / "study.sqlite"
    outcome = mcswarm.sweep(small_study(20), db=db, jobs=2, progress=False)
    assert outcome == {"total": 8, "already_done": 0, "finished": 8, "cancelled": False,
                       "wall_seconds": outcome["wall_seconds"], "worker_times": outcome["worker_times"]}
    times = outcome["worker_times"]
    assert set(times) == {"running", "storing", "handing_out", "waiting"}
    assert times["running"] > 0 and times["storing"] > 0
    assert times["handing_out"] >= 0 and times["waiting"] >= 0
    runs, series = mcswarm.load(db)
    assert len(runs) == 8
    assert {"run_id", "policy", "k", "seed"} <= set(runs.columns)
    assert sorted(zip(runs.policy, runs.k, runs.seed)) == sorted(
        (p, k, s) for p in ("none", "mixed") for k in (0.25, 1.0) for s in (1, 2))
    assert list(series.columns[1:]) == list(mcswarm.run(duration=1).columns)
    assert len(series) == 8 * 20
    for run in runs.itertuples():
        stored = series[series.run_id == run.run_id].drop(columns="run_id").reset_index(drop=True)
        expected = mcswarm.run(policy=run.policy, k=run.k, seed=int(run.seed), duration=20)
        assert stored.equals(expected), f"run {run.run_id} ({run.policy}, k {run.k}, seed {run.seed})"
    # A second sweep finds everything done.
    again = mcswarm.sweep(small_study(20), db=db, jobs=1, progress=False)
    assert (again["total"], again["already_done"], again["finished"]) == (8, 8, 0)


def test_arenas_replace_the_seed_axis_and_progress_goes_to_stderr(tmp_path, capsys):
    db = tmp_path / "study.sqlite"
    outcome = mcswarm.sweep(small_study(5, policies=("constant",), ks=(0.5,)), db=db, jobs=1, arenas=3)
    assert (outcome["total"], outcome["finished"]) == (3, 3)
    assert "3/3 runs" in capsys.readouterr().err
    runs, _ = mcswarm.load(db)
    assert sorted(runs.seed) == [1, 2, 3]


def test_load_refuses_what_is_not_a_result_store(tmp_path):
    with pytest.raises(mcswarm.ConfigError, match="does not exist"):
        mcswarm.load(tmp_path / "missing.sqlite")
    other = tmp_path / "other.sqlite"
    sqlite3.connect(other).execute("CREATE TABLE runs (x)").connection.commit()
    with pytest.raises(mcswarm.ConfigError, match="has no series table"):
        mcswarm.load(other)
    text = tmp_path / "text.sqlite"
    text.write_text("not a database at all, just some text that is long enough to have a header" * 20)
    with pytest.raises(mcswarm.ConfigError, match="is not a result store"):
        mcswarm.load(text)


def test_a_sweep_for_another_config_is_refused(tmp_path):
    db = tmp_path / "study.sqlite"
    mcswarm.sweep(small_study(5, policies=("none",), ks=(0.5,), seeds=1), db=db, progress=False)
    with pytest.raises(mcswarm.Error):
        mcswarm.sweep(small_study(5, policies=("none",), ks=(0.5,), seeds=1).set("explorer.unexplored_bonus", 3.0),
                      db=db, progress=False)


CHILD = """
import sys
import mcswarm
sys.path.insert(0, {tests!r})
from test_store import small_study
try:
    mcswarm.sweep(small_study(200, seeds=10), db={db!r}, jobs=1, progress=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def stored_runs(db):
    try:
        with sqlite3.connect(f"file:{db}?mode=ro", uri=True) as connection:
            return connection.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    except sqlite3.Error:
        return 0


def test_ctrl_c_stops_a_sweep_keeping_what_finished_and_the_same_call_resumes(tmp_path):
    db = tmp_path / "study.sqlite"
    child = subprocess.Popen([sys.executable, "-c", CHILD.format(tests=os.path.dirname(__file__), db=str(db))],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while stored_runs(db) < 2 and child.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    assert child.returncode == 3 and out.strip() == "interrupted", err
    stored = stored_runs(db)
    assert 2 <= stored < 40
    outcome = mcswarm.sweep(small_study(200, seeds=10), db=db, jobs=2, progress=False)
    assert outcome["already_done"] == stored
    assert outcome["finished"] == 40 - stored and outcome["total"] == 40
