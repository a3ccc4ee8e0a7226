"""mcswarm: a deterministic simulator of Pi-Puck swarms on a mixed-criticality TDMA radio.

The simulation is C++ (the same library as the ``mcswarm`` command-line tool); this package runs it
from Python and lets Python code plug into a run::

    import mcswarm
    series = mcswarm.run(policy="mixed", k=0.25, seed=1)        # a pandas DataFrame, one row a second
    sim = mcswarm.Simulation(seed=1); sim.step(100); sim.poses  # step by step, numpy views
    mcswarm.sweep(mcswarm.Config.paper(), db="results.sqlite")  # a whole study into a result store
    runs, series = mcswarm.load("results.sqlite")

Cohesion policies and controllers written in Python: see :class:`CohesionPolicy`,
:class:`SwarmController` and :class:`PerRobot`; docs/python.md has the whole API.
"""

from __future__ import annotations

import os
import sqlite3
from typing import Callable, Iterable, Optional, Tuple, Union
from urllib.parse import quote

from ._mcswarm import (  # noqa: F401  (re-exported)
    HI,
    LO,
    CohesionContext,
    Config,
    ConfigError,
    Error,
    MacCounters,
    Simulation,
    random_uniforms,
)
from . import _mcswarm
from .controllers import PerRobot, RobotController, SwarmController  # noqa: F401
from .policies import CohesionPolicy  # noqa: F401

__all__ = [
    "HI", "LO", "CohesionContext", "CohesionPolicy", "Config", "ConfigError", "Error", "MacCounters", "PerRobot",
    "RobotController", "Simulation", "SwarmController", "load", "random_uniforms", "run", "sweep",
]

Observer = Union[Callable[[Simulation], None], Tuple[Callable[[Simulation], None], int]]


def run(config: Union[Config, str, os.PathLike, None] = None, *, policy=None, k: Optional[float] = None,
        seed: Optional[int] = None, duration: Optional[int] = None, controller=None, link=None,
        observers: Iterable[Observer] = ()):
    """One whole run; its per-second series as a pandas DataFrame.

    ``config``: a :class:`Config`, a path to a TOML config, or None for the paper's. ``policy``: a
    built-in cohesion policy by name ("none", "constant", "half", "mixed" or nc/cc/hc/mc), or a
    Python policy (an object with ``weight(ctx)``, a callable, or a class, instantiated for this run).
    ``k`` (1/m), ``seed`` and ``duration`` (simulated seconds) override radio.link.k,
    experiment.seed and experiment.duration_s. ``controller``: a Python controller factory (see
    :class:`SwarmController`) instead of the paper's explorer. ``link``: a Python link-model factory
    (docs/python.md) instead of the config's link model. ``observers``: callables called with
    the :class:`Simulation` once a simulated second, or (callable, every_ticks) pairs.

    The columns are those of ``mcswarm run --out`` (time_s, coverage, coverage_union, hi_fraction,
    messages_sent, messages_confirmed, messages_expired, false_occupied) with the same numbers;
    ``frame.attrs`` holds the run's policy, k and seed. Bad keys or values raise ConfigError.
    """
    observers = list(observers)
    if controller is None and link is None and not observers and (policy is None or isinstance(policy, str)):
        result = _mcswarm._run_builtin(config, policy, k, seed, duration)
        frame = result["series"]
        frame.attrs.update(policy=result["policy"], k=result["k"], seed=result["seed"])
        return frame
    simulation = Simulation(config, seed=seed, k=k, duration=duration, policy=policy, controller=controller, link=link)
    for observer in observers:
        if isinstance(observer, tuple):
            callback, every = observer
            simulation.add_observer(callback, every)
        else:
            simulation.add_observer(observer)
    simulation.run()
    frame = simulation.series()
    frame.attrs.update(policy=simulation.policy, k=simulation.k, seed=simulation.seed)
    return frame


def sweep(config: Union[Config, str, os.PathLike, None] = None, *, db: Union[str, os.PathLike],
          jobs: int = 0, arenas: Optional[int] = None, progress: bool = True) -> dict:
    """Runs the config's sweep (its ``[[sweep.axes]]``) into the result store ``db``, like ``mcswarm sweep``.

    ``jobs``: worker threads (0: one per core). ``arenas``: replaces the experiment.seed axis by
    seeds 1..arenas. ``progress``: a bar on sys.stderr (redrawn in place on a terminal, plain lines
    otherwise). Returns when every run is stored, as a dict (total, already_done, finished,
    cancelled, wall_seconds, worker_times: the seconds the worker threads spent running, storing,
    handing_out runs and waiting for each other). Ctrl-C stops handing out runs, lets the runs in progress be stored and
    raises KeyboardInterrupt; calling sweep again does only the runs that are missing.
    """
    if not isinstance(config, Config):
        config = Config.paper() if config is None else Config.load(config)
    if jobs < 0:
        raise ValueError(f"jobs must be at least 0 (0: one per core), not {jobs}")
    return _mcswarm._sweep(config, db, jobs, arenas, progress)


def load(db: Union[str, os.PathLike]):
    """Reads a result store into two DataFrames, ``(runs, series)``.

    ``runs``: one row per stored run, every column of the store's ``runs`` table (run_id, policy,
    k, seed, ...). ``series``: one row per run and second, run_id plus the metric columns. Both
    sorted by run_id (and time_s). The store is opened read-only and read with SQL, whatever else
    its schema holds. A missing file or a database without those tables raises ConfigError.
    """
    import pandas

    path = os.fspath(db)
    if not os.path.isfile(path):
        raise ConfigError(f"result store '{path}' does not exist")
    try:
        connection = sqlite3.connect(f"file:{quote(os.path.abspath(path))}?mode=ro", uri=True)
    except sqlite3.Error as error:
        raise ConfigError(f"result store '{path}' cannot be opened: {error}") from error
    try:
        try:
            tables = {row[0] for row in connection.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        except sqlite3.DatabaseError as error:
            raise ConfigError(f"'{path}' is not a result store: {error}") from error
        missing = sorted({"runs", "series"} - tables)
        if missing:
            raise ConfigError(f"'{path}' is not an mcswarm result store: it has no {' or '.join(missing)} table")
        runs = pandas.read_sql_query("SELECT * FROM runs ORDER BY run_id", connection)
        series = pandas.read_sql_query("SELECT * FROM series ORDER BY run_id, time_s", connection)
    finally:
        connection.close()
    return runs, series
