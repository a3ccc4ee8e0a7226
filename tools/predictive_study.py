#!/usr/bin/python3
"""The predictive cohesion policy against the paper's four, from one result store.

Run it with Debian's Python (python3-matplotlib, python3-numpy) on the store of the study in
tools/predictive_study.toml:

    mcswarm sweep --config tools/predictive_study.toml --db build/predictive_study/results.sqlite --jobs 2
    /usr/bin/python3 tools/predictive_study.py --db build/predictive_study/results.sqlite \
        [--out docs/results/predictive] [--update-doc docs/results.md]

It writes to OUT (PNG):

  fig_coverage_all_k   coverage over time, one panel per k: median over the arenas (line) and the
                       interquartile range (band) of every policy (tools/plot_results.py's figure)
  fig_hi_fraction      per policy and k, each run's fraction of robot-time in HI: median and IQR
  fig_paired_300s      per k, the per-arena difference of coverage at 300 s, predictive minus
                       mixed (the same arenas and seeds), as a box plot
  predictive_table.md  the tables below

and with --update-doc FILE replaces the text between "<!-- predictive-study:begin -->" and
"<!-- predictive-study:end -->" in FILE by the tables:

  - coverage median [25th, 75th percentile] at 95, 300, 600 and 1200 s and the median [IQR] of the
    per-run HI fraction, every policy and k;
  - predictive against mixed per k: the medians at 300 s side by side, and per arena the paired
    difference (median and IQR) and how many arenas predictive is ahead at each time.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_results as pr  # noqa: E402  (the store reader, quartiles and figures are shared)

PROG = "predictive_study.py"
POLICIES = ["none", "constant", "half", "mixed", "predictive"]
BEGIN, END = "<!-- predictive-study:begin -->", "<!-- predictive-study:end -->"


def coverage_at(run, time_s):
    values = run.coverage[run.times == time_s]
    return float(values[0]) if len(values) else None


def by_seed(group):
    return {run.seed: run for run in group}


def tables(runs, np):
    ks = pr.k_values(runs)
    present = [p for p in POLICIES if any(run.policy == p for run in runs)]
    lines = ["| Policy | k | runs | " + " | ".join(f"t = {t} s" for t in pr.TABLE_TIMES_S) + " | HI fraction |",
             "|---|---|---|" + "---|" * len(pr.TABLE_TIMES_S) + "---|"]
    for k in ks:
        for policy in present:
            group = pr.runs_of(runs, policy, k)
            if not group:
                continue
            cells = []
            for t in pr.TABLE_TIMES_S:
                values = np.array([v for v in (coverage_at(run, t) for run in group) if v is not None])
                if len(values) == 0:  # no run reached t
                    cells.append("–")
                    continue
                q25, median, q75 = pr.quartiles(values, np)
                cells.append(f"{median:.3f} [{q25:.3f}, {q75:.3f}]")
            hi = np.array([run.hi_fraction.mean() for run in group])
            q25, median, q75 = pr.quartiles(hi, np)
            name = f"**{policy}**" if policy == "predictive" else policy
            lines.append(f"| {name} | {pr.k_label(k)} | {len(group)} | " + " | ".join(cells) +
                         f" | {median:.3f} [{q25:.3f}, {q75:.3f}] |")
    full = "\n".join(lines)

    paired = ["| k | coverage at 300 s: predictive / mixed (medians) | predictive - mixed per arena at 300 s: median [IQR] "
              "| arenas where predictive is ahead at 95 / 300 / 600 / 1200 s | HI fraction: predictive / mixed (medians) |",
              "|---|---|---|---|---|"]
    differences_300 = {}
    for k in ks:
        predictive, mixed = by_seed(pr.runs_of(runs, "predictive", k)), by_seed(pr.runs_of(runs, "mixed", k))
        seeds = sorted(set(predictive) & set(mixed))
        if not seeds:
            continue
        ahead = []
        for t in pr.TABLE_TIMES_S:
            pairs = [(coverage_at(predictive[s], t), coverage_at(mixed[s], t)) for s in seeds]
            pairs = [(a, b) for a, b in pairs if a is not None and b is not None]
            ahead.append(f"{sum(1 for a, b in pairs if a > b)}/{len(pairs)}")
        d = np.array([coverage_at(predictive[s], 300) - coverage_at(mixed[s], 300) for s in seeds])
        differences_300[k] = d
        q25, median, q75 = pr.quartiles(d, np)
        m_p = float(np.median([coverage_at(predictive[s], 300) for s in seeds]))
        m_m = float(np.median([coverage_at(mixed[s], 300) for s in seeds]))
        hi_p = float(np.median([predictive[s].hi_fraction.mean() for s in seeds]))
        hi_m = float(np.median([mixed[s].hi_fraction.mean() for s in seeds]))
        paired.append(f"| {pr.k_label(k)} | {m_p:.3f} / {m_m:.3f} | {median:+.3f} [{q25:+.3f}, {q75:+.3f}] | "
                      f"{' / '.join(ahead)} | {hi_p:.3f} / {hi_m:.3f} |")
    return full, "\n".join(paired), differences_300


def paired_figure(differences, out_dir, pyplot, written):
    ks = sorted(differences)
    figure, ax = pyplot.subplots(figsize=(5.5, 3.8))
    ax.boxplot([differences[k] for k in ks], labels=[f"k = {pr.k_label(k)}" for k in ks])
    ax.axhline(0.0, color="grey", linewidth=0.8)
    ax.set_ylabel("coverage at 300 s, predictive - mixed\n(per arena, same seeds)")
    ax.grid(True, axis="y", alpha=0.3)
    figure.tight_layout()
    path = os.path.join(out_dir, "fig_paired_300s.png")
    figure.savefig(path, bbox_inches="tight")
    pyplot.close(figure)
    written.append(path)


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("--db", required=True)
    parser.add_argument("--out", default="docs/results/predictive")
    parser.add_argument("--update-doc", default=None)
    args = parser.parse_args(argv)
    np = pr.import_numpy()
    pyplot, _ = pr.import_matplotlib()
    runs, _ = pr.read_database(args.db, np)
    if not any(run.policy == "predictive" for run in runs):
        raise pr.PlotError(f"{args.db} has no runs of the predictive policy")
    os.makedirs(args.out, exist_ok=True)
    order = pr.policy_order(runs)
    written = []
    pr.coverage_figure(runs, pr.k_values(runs), order, args.out, "fig_coverage_all_k", np, pyplot, written)
    pr.hi_fraction_figure(runs, order, args.out, np, pyplot, written)
    full, paired, differences = tables(runs, np)
    paired_figure(differences, args.out, pyplot, written)
    # The shared figure functions also write PDFs; the docs embed the PNGs only.
    for path in [p for p in written if p.endswith(".pdf")]:
        os.remove(path)
    text = ("Coverage: median [25th, 75th percentile] over the arenas; HI fraction: median [IQR] of each run's mean "
            "fraction of robot-time in HI.\n\n" + full + "\n\nPredictive against mixed, arena by arena (the same "
            "seeds, hence the same arenas and start poses):\n\n" + paired + "\n")
    with open(os.path.join(args.out, "predictive_table.md"), "w") as out:
        out.write(text)
    print(paired)
    if args.update_doc:
        with open(args.update_doc) as f:
            doc = f.read()
        if BEGIN not in doc or END not in doc:
            raise pr.PlotError(f"{args.update_doc} has no {BEGIN} ... {END} section")
        head, rest = doc.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        with open(args.update_doc, "w") as f:
            f.write(head + BEGIN + "\n" + text + END + tail)


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except pr.PlotError as error:
        sys.exit(f"{PROG}: {error}")
