#!/usr/bin/python3
"""Figures and tables of an mcswarm result database (the paper's Figures 1, 3, 4 and 5).

Run it with Debian's Python, which has python3-matplotlib and python3-numpy:

    /usr/bin/python3 tools/plot_results.py --db results.sqlite --out figures/ [--maps maps/]

It reads the database written by `mcswarm sweep` (tables runs, series and meta; see
src/mcswarm/experiment/result_store.hpp) with the standard library's sqlite3 module and writes to
--out, each figure as PNG and PDF:

  fig4_coverage_k_1-8_1-4   coverage over time for k = 1/8 and 1/4, one panel per k: for each
                            policy the median over runs (line) and the 25-75th percentiles (band)
  fig5_coverage_k_1-2_1     the same for k = 1/2 and 1
  fig_coverage_all_k        the same with one panel for every k in the database
  fig3_pdr                  the link model PDR(d) = pdr_max / (1 + (k max(0, d - d0))^2) for every k
                            in the database, d from 0 to 8.5 m (the arena's diagonal)
  fig_hi_fraction           per policy and k, each run's fraction of robot-time in HI (the mean of
                            its hi_fraction samples): bar at the median over runs, whiskers at the
                            25th and 75th percentiles
  coverage_table.md / .csv  median, 25th and 75th percentile of coverage at 95, 300, 600 and 1200 s
                            per policy and k (a time a run did not reach is left out for that run)
  fig1_maps                 only with --maps DIR: the map snapshots DIR/map_<label>.csv side by side
                            (in label order), with the true obstacles of DIR/arena.json outlined

Percentiles are numpy's default (linear interpolation). A panel whose k has no runs says so
instead of being left out, so the files always exist. Output is reproducible: the PDFs carry no
creation date.
"""

import argparse
import csv
import json
import math
import os
import sqlite3
import sys
import urllib.parse

PROG = "plot_results.py"

# The paper's policies, in its order, with its labels and fixed colours.
POLICIES = ["none", "constant", "half", "mixed"]
POLICY_LABELS = {
    "none": "No cohesion",
    "constant": "Constant cohesion",
    "half": "Half cohesion",
    "mixed": "Mixed criticality",
}
POLICY_COLOURS = {"none": "#1f77b4", "constant": "#d62728", "half": "#2ca02c", "mixed": "#9467bd"}
EXTRA_COLOURS = ["#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"]

FIGURE_PANELS = {
    "fig4_coverage_k_1-8_1-4": [1 / 8, 1 / 4],
    "fig5_coverage_k_1-2_1": [1 / 2, 1.0],
}
TABLE_TIMES_S = [95, 300, 600, 1200]

# Defaults of the link model when the database does not record them: the paper's values.
DEFAULT_PDR_MAX = 0.95
DEFAULT_D0_M = 0.5
ARENA_DIAGONAL_M = 8.5

# Maps: 61 x 61 cells of 0.1 m; cell (cx, cy) is centred on ((cx - 30) / 10, (cy - 30) / 10) m.
MAP_CELLS = 61
MAP_CENTRE = 30
CELL_M = 0.1
ARENA_HALF_EXTENT_M = 3.0
MAP_COLOURS = {  # RGB in [0, 1]
    "Unknown": (0.13, 0.55, 0.13),  # green
    "Frontier": (0.84, 0.15, 0.16),  # red
    "Free": (0.85, 0.85, 0.85),  # light grey
    "Occupied": (0.0, 0.0, 0.0),  # black
}
OBSTACLE_OUTLINE = "#00bfff"


class PlotError(Exception):
    """Bad input: printed as one line, exit status 1."""


def import_numpy():
    try:
        import numpy
    except ImportError as error:
        raise PlotError(missing_packages(error)) from error
    return numpy


def import_matplotlib():
    """matplotlib with the Agg backend (no display needed): pyplot and patches."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as pyplot
        from matplotlib import patches
    except ImportError as error:
        raise PlotError(missing_packages(error)) from error
    pyplot.rcParams.update({"figure.dpi": 100, "savefig.dpi": 150, "font.size": 10})
    return pyplot, patches


def missing_packages(error):
    return (f"cannot import matplotlib/numpy with {sys.executable} ({error}); install Debian's "
            "python3-matplotlib and python3-numpy (apt-get install python3-matplotlib python3-numpy) "
            "and run this script with /usr/bin/python3")


# ---------------------------------------------------------------------------------------------
# Reading the database


class Run:
    __slots__ = ("run_id", "policy", "k", "seed", "times", "coverage", "hi_fraction")


SCHEMA_VERSION = "2"


def connect(path):
    """A connection to the store at `path` that writes nothing, also on read-only media.

    As mcswarm does (ResultStore::open_existing): a WAL store needs a writable -shm file beside it,
    so a store whose file or folder is not writable is opened immutable, which reads the file as it
    is; that is complete unless a non-empty -wal file is beside it (then copy both elsewhere)."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.access(path, os.W_OK) and os.access(folder, os.W_OK):
        return sqlite3.connect(path)
    wal = path + "-wal"
    if os.path.isfile(wal) and os.path.getsize(wal) > 0:
        raise PlotError(f"{path} is on read-only storage with a write-ahead log ({wal}) that was never "
                        "checkpointed: copy both files to writable storage and read them there")
    uri = "file:" + urllib.parse.quote(os.path.abspath(path)) + "?immutable=1"
    return sqlite3.connect(uri, uri=True)


def read_database(path, np):
    """The runs (with their series as numpy arrays) and the meta table of the database at `path`."""
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such result database")
    try:
        connection = connect(path)
        tables = {row[0] for row in connection.execute("SELECT name FROM sqlite_schema WHERE type = 'table'")}
        if not {"meta", "runs", "series"} <= tables:
            raise PlotError(f"{path} is not an mcswarm result database (tables: {', '.join(sorted(tables)) or 'none'})")
        meta = dict(connection.execute("SELECT key, value FROM meta"))
        if meta.get("schema_version") != SCHEMA_VERSION:
            raise PlotError(f"{path} has result schema version {meta.get('schema_version', '(none)')}, this script "
                            f"reads version {SCHEMA_VERSION}: run the sweep into a new --db with this mcswarm")
        versions = [row[0] for row in connection.execute("SELECT DISTINCT behaviour_version FROM runs ORDER BY 1")]
        if len(versions) > 1:
            print(f"{PROG}: warning: {path} holds runs of behaviour versions {', '.join(map(str, versions))}; the "
                  "figures pool them (select one with `mcswarm export --where behaviour_version=N`)", file=sys.stderr)
        runs = []
        for run_id, policy, k, seed in connection.execute(
                "SELECT run_id, policy, k, seed FROM runs ORDER BY policy, k, seed, run_id"):
            run = Run()
            run.run_id, run.policy, run.k, run.seed = run_id, policy, float(k), seed
            rows = connection.execute(
                "SELECT time_s, coverage, hi_fraction FROM series WHERE run_id = ? ORDER BY time_s", (run_id,)
            ).fetchall()
            series = np.array(rows, dtype=float).reshape(-1, 3)
            run.times, run.coverage, run.hi_fraction = series[:, 0], series[:, 1], series[:, 2]
            runs.append(run)
        connection.close()
    except sqlite3.Error as error:
        raise PlotError(f"{path}: SQLite error: {error}") from error
    if not runs:
        raise PlotError(f"{path} has no finished runs; run `mcswarm sweep` first")
    if all(len(run.times) == 0 for run in runs):
        raise PlotError(f"{path}: the runs have no per-second samples")
    return runs, meta


def policy_order(runs):
    """The paper's policies first, in its order, then any others alphabetically."""
    present = {run.policy for run in runs}
    return [p for p in POLICIES if p in present] + sorted(present - set(POLICIES))


def policy_label(policy):
    return POLICY_LABELS.get(policy, policy)


def policy_colour(policy, order):
    if policy in POLICY_COLOURS:
        return POLICY_COLOURS[policy]
    extras = [p for p in order if p not in POLICY_COLOURS]
    return EXTRA_COLOURS[extras.index(policy) % len(EXTRA_COLOURS)]


def k_values(runs):
    return sorted({run.k for run in runs})


def same_k(a, b):
    return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)


def k_label(k):
    """'1/8' for reciprocals of whole numbers (the paper's notation), else the decimal."""
    if k > 0:
        n = round(1 / k)
        if n >= 1 and same_k(1 / n, k):
            return "1" if n == 1 else f"1/{n}"
    return f"{k:g}"


def runs_of(runs, policy, k):
    return [run for run in runs if run.policy == policy and same_k(run.k, k)]


def time_matrix(group, values_of, np):
    """(times, matrix): the union of the group's sample times, and one row per run (NaN where a
    run has no sample at that time)."""
    times = np.unique(np.concatenate([run.times for run in group]))
    matrix = np.full((len(group), len(times)), np.nan)
    for row, run in enumerate(group):
        matrix[row, np.searchsorted(times, run.times)] = values_of(run)
    return times, matrix


def quartiles(values, np, axis=None):
    """25th, 50th and 75th percentile (numpy's linear interpolation), ignoring NaN."""
    q25, median, q75 = np.nanpercentile(values, [25, 50, 75], axis=axis)
    return q25, median, q75


# ---------------------------------------------------------------------------------------------
# Figures


def save(figure, out_dir, name, pyplot, written):
    for extension in ("png", "pdf"):
        path = os.path.join(out_dir, f"{name}.{extension}")
        # No creation date in the PDF, so the same database gives the same bytes.
        metadata = {"CreationDate": None} if extension == "pdf" else {}
        figure.savefig(path, metadata=metadata, bbox_inches="tight")
        written.append(path)
    pyplot.close(figure)


def coverage_panel(ax, runs, k, order, np):
    """Median and interquartile band of coverage over time per policy, for one k."""
    groups = [(policy, runs_of(runs, policy, k)) for policy in order]
    groups = [(policy, group) for policy, group in groups if group]
    ax.set_title(f"k = {k_label(k)}")
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Coverage")
    if not groups:
        ax.text(0.5, 0.5, f"no runs with k = {k_label(k)}", ha="center", va="center", transform=ax.transAxes)
        return
    for policy, group in groups:
        times, matrix = time_matrix(group, lambda run: run.coverage, np)
        q25, median, q75 = quartiles(matrix, np, axis=0)
        colour = policy_colour(policy, order)
        ax.fill_between(times, q25, q75, color=colour, alpha=0.25, linewidth=0)
        ax.plot(times, median, color=colour, linewidth=1.5, label=f"{policy_label(policy)} ({len(group)} runs)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)


def coverage_figure(runs, ks, order, out_dir, name, np, pyplot, written):
    columns = min(len(ks), 4)
    rows = math.ceil(len(ks) / columns)
    figure, axes = pyplot.subplots(rows, columns, figsize=(5 * columns, 3.8 * rows), sharey=True, squeeze=False)
    for index, ax in enumerate(axes.flat):
        if index < len(ks):
            coverage_panel(ax, runs, ks[index], order, np)
        else:
            ax.set_visible(False)
    figure.tight_layout()
    save(figure, out_dir, name, pyplot, written)


def link_parameter(meta, key, default, what):
    if key not in meta:
        print(f"{PROG}: note: the database's meta table has no '{key}'; drawing Figure 3 with the paper's "
              f"{what} {default}", file=sys.stderr)
        return default
    try:
        return float(meta[key])
    except ValueError as error:
        raise PlotError(f"meta entry '{key}' = '{meta[key]}' is not a number") from error


def pdr_figure(runs, meta, out_dir, np, pyplot, written):
    pdr_max = link_parameter(meta, "link.pdr_max", DEFAULT_PDR_MAX, "maximum PDR")
    d0 = link_parameter(meta, "link.d0", DEFAULT_D0_M, "drop-off start (m)")
    distance = np.linspace(0.0, ARENA_DIAGONAL_M, 851)
    figure, ax = pyplot.subplots(figsize=(5.5, 3.8))
    for k in k_values(runs):
        pdr = pdr_max / (1.0 + (k * np.maximum(0.0, distance - d0)) ** 2)
        ax.plot(distance, pdr, linewidth=1.5, label=f"k = {k_label(k)}")
    ax.set_xlabel("Distance (m)")
    ax.set_ylabel("Packet delivery rate")
    ax.set_xlim(0.0, ARENA_DIAGONAL_M)
    ax.set_ylim(0.0, 1.0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    figure.tight_layout()
    save(figure, out_dir, "fig3_pdr", pyplot, written)


def hi_fraction_figure(runs, order, out_dir, np, pyplot, written):
    ks = k_values(runs)
    figure, ax = pyplot.subplots(figsize=(max(5.5, 1.6 * len(ks) + 2), 3.8))
    width = 0.8 / len(order)
    for p, policy in enumerate(order):
        positions, medians, lower, upper = [], [], [], []
        for i, k in enumerate(ks):
            group = runs_of(runs, policy, k)
            if not group:
                continue
            per_run = np.array([run.hi_fraction.mean() for run in group if len(run.hi_fraction) > 0])
            if len(per_run) == 0:
                continue
            q25, median, q75 = quartiles(per_run, np)
            positions.append(i - 0.4 + width * (p + 0.5))
            medians.append(median)
            lower.append(median - q25)
            upper.append(q75 - median)
        if positions:
            ax.bar(positions, medians, width=width, color=policy_colour(policy, order), label=policy_label(policy),
                   yerr=[lower, upper], capsize=3, error_kw={"linewidth": 1})
    ax.set_xticks(range(len(ks)))
    ax.set_xticklabels([f"k = {k_label(k)}" for k in ks])
    ax.set_ylabel("Fraction of robot-time in HI\n(median and IQR over runs)")
    ax.set_ylim(0.0, 1.0)
    ax.grid(True, axis="y", alpha=0.3)
    # Above the axes: bars of any height stay visible.
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=len(order), fontsize=8, frameon=False)
    figure.tight_layout()
    save(figure, out_dir, "fig_hi_fraction", pyplot, written)


# ---------------------------------------------------------------------------------------------
# The coverage table


def coverage_table(runs, order, out_dir, np, written):
    rows = []  # (policy, k, time, runs, q25, median, q75)
    for policy in order:
        for k in k_values(runs):
            group = runs_of(runs, policy, k)
            for time_s in TABLE_TIMES_S:
                values = [run.coverage[run.times == time_s] for run in group]
                values = np.array([v[0] for v in values if len(v) > 0])
                if len(values) == 0:
                    continue
                q25, median, q75 = quartiles(values, np)
                rows.append((policy, k, time_s, len(values), float(q25), float(median), float(q75)))

    csv_path = os.path.join(out_dir, "coverage_table.csv")
    with open(csv_path, "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["policy", "k", "time_s", "runs", "median", "q25", "q75"])
        for policy, k, time_s, count, q25, median, q75 in rows:
            writer.writerow([policy, repr(k), time_s, count, repr(median), repr(q25), repr(q75)])
    written.append(csv_path)

    md_path = os.path.join(out_dir, "coverage_table.md")
    cells = {(policy, k, time_s): (count, q25, median, q75) for policy, k, time_s, count, q25, median, q75 in rows}
    with open(md_path, "w") as out:
        out.write("# Coverage at fixed times\n\n")
        out.write("Median [25th, 75th percentile] of coverage over the runs of each policy and k.\n\n")
        out.write("| Policy | k | runs | " + " | ".join(f"t = {t} s" for t in TABLE_TIMES_S) + " |\n")
        out.write("|---|---|---|" + "---|" * len(TABLE_TIMES_S) + "\n")
        for policy in order:
            for k in k_values(runs):
                group = runs_of(runs, policy, k)
                if not group:
                    continue
                entries = []
                for time_s in TABLE_TIMES_S:
                    cell = cells.get((policy, k, time_s))
                    entries.append("–" if cell is None else f"{cell[2]:.3f} [{cell[1]:.3f}, {cell[3]:.3f}]")
                out.write(f"| {policy_label(policy)} | {k_label(k)} | {len(group)} | " + " | ".join(entries) + " |\n")
    written.append(md_path)


# ---------------------------------------------------------------------------------------------
# Figure 1: map snapshots


def read_map(path, np):
    """A 61 x 61 x 3 RGB image of the map snapshot CSV at `path` (cells not listed are Unknown)."""
    image = np.empty((MAP_CELLS, MAP_CELLS, 3))
    image[:, :] = MAP_COLOURS["Unknown"]
    with open(path, newline="") as source:
        reader = csv.reader(source)
        header = next(reader, None)
        if header != ["cx", "cy", "status"]:
            raise PlotError(f"{path}:1: expected the header 'cx,cy,status', found {','.join(header or [])!r}")
        for line, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != 3:
                raise PlotError(f"{path}:{line}: expected 3 fields, found {len(row)}")
            try:
                cx, cy = int(row[0]), int(row[1])
            except ValueError as error:
                raise PlotError(f"{path}:{line}: cell indices must be integers") from error
            if not (0 <= cx < MAP_CELLS and 0 <= cy < MAP_CELLS):
                raise PlotError(f"{path}:{line}: cell ({cx}, {cy}) is outside 0..{MAP_CELLS - 1}")
            if row[2] not in MAP_COLOURS:
                raise PlotError(f"{path}:{line}: unknown status {row[2]!r} (expected {', '.join(MAP_COLOURS)})")
            image[cy, cx] = MAP_COLOURS[row[2]]
    return image


def read_arena(path):
    try:
        with open(path) as source:
            arena = json.load(source)
        return arena["obstacles"]
    except (OSError, ValueError, KeyError, TypeError) as error:
        raise PlotError(f"{path}: not an arena description with an 'obstacles' list ({error})") from error


def draw_obstacles(ax, obstacles, patches, path):
    ax.add_patch(patches.Rectangle((-ARENA_HALF_EXTENT_M, -ARENA_HALF_EXTENT_M), 2 * ARENA_HALF_EXTENT_M,
                                   2 * ARENA_HALF_EXTENT_M, fill=False, edgecolor=OBSTACLE_OUTLINE, linewidth=1.2))
    for obstacle in obstacles:
        try:
            shape, x, y = obstacle["shape"], float(obstacle["x"]), float(obstacle["y"])
            if shape == "cylinder":
                ax.add_patch(patches.Circle((x, y), float(obstacle["radius"]), fill=False,
                                            edgecolor=OBSTACLE_OUTLINE, linewidth=1.2))
            elif shape == "box":
                half_x, half_y = float(obstacle["size_x"]) / 2, float(obstacle["size_y"]) / 2
                yaw = math.radians(float(obstacle["yaw_deg"]))
                c, s = math.cos(yaw), math.sin(yaw)
                corners = [(x + c * dx - s * dy, y + s * dx + c * dy)
                           for dx, dy in ((-half_x, -half_y), (half_x, -half_y), (half_x, half_y), (-half_x, half_y))]
                ax.add_patch(patches.Polygon(corners, closed=True, fill=False, edgecolor=OBSTACLE_OUTLINE,
                                             linewidth=1.2))
            else:
                raise PlotError(f"{path}: obstacle {obstacle.get('id', '?')} has unknown shape {shape!r}")
        except (KeyError, TypeError, ValueError) as error:
            raise PlotError(f"{path}: obstacle {obstacle!r} lacks a field or has a bad value ({error})") from error


def read_maps(maps_dir, np):
    """[(label, image)] of the snapshots in `maps_dir` in label order, and the obstacles (or None)."""
    if not os.path.isdir(maps_dir):
        raise PlotError(f"{maps_dir}: no such directory of map snapshots")
    names = sorted(name for name in os.listdir(maps_dir) if name.startswith("map_") and name.endswith(".csv"))
    if not names:
        raise PlotError(f"{maps_dir} has no map_<label>.csv files")
    maps = [(name[len("map_"):-len(".csv")], read_map(os.path.join(maps_dir, name), np)) for name in names]
    arena_path = os.path.join(maps_dir, "arena.json")
    obstacles = read_arena(arena_path) if os.path.isfile(arena_path) else None
    return maps, obstacles, arena_path


def maps_figure(maps, obstacles, arena_path, out_dir, pyplot, patches, written):
    half = (MAP_CELLS * CELL_M) / 2  # the outer cells straddle the walls: 3.05 m
    figure, axes = pyplot.subplots(1, len(maps), figsize=(4.2 * len(maps), 4.4), squeeze=False)
    for ax, (label, image) in zip(axes[0], maps):
        ax.imshow(image, origin="lower", extent=(-half, half, -half, half), interpolation="nearest")
        if obstacles is not None:
            draw_obstacles(ax, obstacles, patches, arena_path)
        ax.set_title(policy_label(label))
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    figure.tight_layout()
    save(figure, out_dir, "fig1_maps", pyplot, written)


# ---------------------------------------------------------------------------------------------


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("--db", required=True, help="result database written by `mcswarm sweep`")
    parser.add_argument("--out", required=True, help="directory for the figures and tables (created)")
    parser.add_argument("--maps", help="directory with map_<label>.csv snapshots and optionally arena.json")
    args = parser.parse_args(argv)
    try:
        # All input is read and checked before matplotlib loads (the slow part), so bad input fails fast.
        np = import_numpy()
        runs, meta = read_database(args.db, np)
        maps = read_maps(args.maps, np) if args.maps is not None else None
        pyplot, patches = import_matplotlib()
        os.makedirs(args.out, exist_ok=True)
        order = policy_order(runs)
        written = []
        for name, ks in FIGURE_PANELS.items():
            coverage_figure(runs, ks, order, args.out, name, np, pyplot, written)
        coverage_figure(runs, k_values(runs), order, args.out, "fig_coverage_all_k", np, pyplot, written)
        pdr_figure(runs, meta, args.out, np, pyplot, written)
        hi_fraction_figure(runs, order, args.out, np, pyplot, written)
        coverage_table(runs, order, args.out, np, written)
        if maps is not None:
            maps_figure(*maps, args.out, pyplot, patches, written)
    except PlotError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 1
    print(f"{PROG}: {len(runs)} runs; wrote {len(written)} files:")
    for path in written:
        print(f"  {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
