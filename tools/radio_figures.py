#!/usr/bin/python3
"""Figures of the radio study (tools/radio_study.py): the paper's study figures for every variant.

Run it with Debian's Python (python3-matplotlib, python3-numpy), from the repository root, after
tools/radio_study.py has filled its result stores:

    /usr/bin/python3 tools/radio_figures.py --data DIR --out docs/results/radio [--variants paper,...]
        [--arenas 100] [--arenas-of VARIANT=N ...]

DIR is radio_study.py's --out (one <variant>.sqlite per variant); give the same arena counts as
to radio_study.py, so that the figures show the runs the findings were judged on. For each variant it writes, as
PNG only (the figures live in the repository's docs):

  <variant>_coverage.png   top row: coverage over time per policy, one panel per k (median line,
                           interquartile band: tools/plot_results.py's coverage panel, the paper's
                           Figures 4 and 5); bottom row: box plots of every run's coverage at 300 s
                           and 600 s per policy and k, the samples the four findings are judged on
                           (box = quartiles, whiskers = 1.5 IQR, points beyond them drawn)
  <variant>_hi_fraction.png  tools/plot_results.py's time-in-HI figure (median and IQR over runs of
                           each run's fraction of robot-time in HI)

Runs are grouped by the paper's k they stand for (radio_study.run_k: the transmit power level of
the log-distance variants is labelled with its k), not by the store's k column, which is 0 for a
link model without the paper's k. Exit status 0, 1 for bad input (a missing store).
"""

import argparse
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_studies  # noqa: E402  (the times the findings are judged at)
import plot_results  # noqa: E402  (the paper's figures, drawn once)
import radio_study  # noqa: E402  (the variants and their k)

PROG = "radio_figures.py"
FIGURE_DPI = 100


def read_variant(data, variant, arenas, np):
    """plot_results' runs of arenas 1..`arenas` of the variant's store, each labelled with the paper's k it
    stands for."""
    db = os.path.join(data, f"{variant}.sqlite")
    if not os.path.isfile(db):
        raise plot_results.PlotError(f"{db}: no result store (run tools/radio_study.py --out {data} first)")
    runs, _ = plot_results.read_database(db, np)
    runs = [run for run in runs if 1 <= run.seed <= arenas]
    k_of = radio_study.run_k(db, radio_study.VARIANTS[variant][2])
    for run in runs:
        run.k = k_of[run.run_id]
    return runs


def coverage_at(run, time_s):
    values = run.coverage[run.times == time_s]
    return float(values[0]) if len(values) else None


def box_panel(ax, runs, k, order, np):
    """Box plots of coverage at each of the findings' times, grouped by policy."""
    times = compare_studies.FINDING_TIMES_S
    width = 0.8 / len(times)
    for p, policy in enumerate(order):
        group = plot_results.runs_of(runs, policy, k)
        for t, time_s in enumerate(times):
            values = [v for v in (coverage_at(run, time_s) for run in group) if v is not None]
            if not values:
                continue
            position = p - 0.4 + width * (t + 0.5)
            colour = plot_results.policy_colour(policy, order)
            parts = ax.boxplot([values], positions=[position], widths=width * 0.85, patch_artist=True,
                               flierprops={"markersize": 2, "markeredgecolor": colour},
                               medianprops={"color": "black", "linewidth": 1.2})
            for box in parts["boxes"]:
                box.set_facecolor(colour)
                box.set_alpha(0.35 if t == 0 else 0.75)
    ax.set_xticks(range(len(order)))
    ax.set_xticklabels([plot_results.policy_label(p).replace(" ", "\n", 1) for p in order], fontsize=8)
    ax.set_xlim(-0.6, len(order) - 0.4)
    ax.set_ylim(0.0, 1.02)
    ax.set_ylabel(f"Coverage at {' s / '.join(map(str, times))} s\n(light / dark boxes)", fontsize=9)
    ax.grid(True, axis="y", alpha=0.3)


def variant_figure(variant, runs, out, np, pyplot):
    order = plot_results.policy_order(runs)
    ks = radio_study.PAPER_KS
    figure, axes = pyplot.subplots(2, len(ks), figsize=(4.2 * len(ks), 7.2), sharey="row")
    for column, k in enumerate(ks):
        plot_results.coverage_panel(axes[0][column], runs, k, order, np)
        box_panel(axes[1][column], runs, k, order, np)
        if column > 0:  # the rows share their y axis: one label each
            axes[0][column].set_ylabel("")
            axes[1][column].set_ylabel("")
    figure.suptitle(f"{variant}: {radio_study.DESCRIPTIONS[variant]}", fontsize=11)
    figure.tight_layout()
    path = os.path.join(out, f"{variant}_coverage.png")
    figure.savefig(path, dpi=FIGURE_DPI)
    pyplot.close(figure)
    return path


def hi_fraction_png(variant, runs, out, np, pyplot):
    """plot_results' figure, drawn into a scratch folder (it writes PNG and PDF); the PNG is kept."""
    order = plot_results.policy_order(runs)
    with tempfile.TemporaryDirectory() as scratch:
        plot_results.hi_fraction_figure(runs, order, scratch, np, pyplot, [])
        path = os.path.join(out, f"{variant}_hi_fraction.png")
        shutil.copyfile(os.path.join(scratch, "fig_hi_fraction.png"), path)
    return path


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", required=True, help="tools/radio_study.py's --out folder (the result stores)")
    parser.add_argument("--out", required=True, help="folder for the PNG figures (created)")
    radio_study.add_arena_options(parser)
    parser.add_argument("--variants", default=",".join(radio_study.VARIANTS),
                        help="comma-separated, of: " + ", ".join(radio_study.VARIANTS))
    args = parser.parse_args(argv)
    variants = [v for v in args.variants.split(",") if v]
    unknown = [v for v in variants if v not in radio_study.VARIANTS]
    if unknown or not variants:
        parser.error(f"unknown variants {unknown}" if unknown else "need variants")
    arenas = radio_study.arenas_per_variant(args, variants, parser)
    try:
        np = plot_results.import_numpy()
        studies = [(variant, read_variant(args.data, variant, arenas[variant], np)) for variant in variants]
        pyplot, _ = plot_results.import_matplotlib()
        pyplot.rcParams.update({"savefig.dpi": FIGURE_DPI})
        os.makedirs(args.out, exist_ok=True)
        written = []
        for variant, runs in studies:
            written.append(variant_figure(variant, runs, args.out, np, pyplot))
            written.append(hi_fraction_png(variant, runs, args.out, np, pyplot))
    except plot_results.PlotError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 1
    print(f"{PROG}: wrote {len(written)} files:")
    for path in written:
        print(f"  {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
