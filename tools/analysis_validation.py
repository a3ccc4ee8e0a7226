#!/usr/bin/python3
"""The timing analysis of `mcswarm analyse` against the simulated protocol, over the validation grid.

Run it with Debian's Python (python3-matplotlib, python3-numpy) after building the program:

    /usr/bin/python3 tools/analysis_validation.py [--mcswarm build/release/apps/mcswarm/mcswarm]
        [--out docs/analysis] [--cache build/analysis_validation] [--runs 5] [--duration 1200]
        [--calibrate 200] [--jobs 2] [--update-doc docs/analysis.md]

For the static line and grid topologies of 10 nodes, k in {1/8, 1/4, 1/2, 1} and spacings 0.25 to
1.5 m, it runs `mcswarm analyse --simulate DURATION --runs RUNS --calibrate CALIBRATE --json` (the
analysis, then RUNS independent runs of the radio experiment on the same network, seeds 1..RUNS,
60 s warm-up, then CALIBRATE replicates of the same runs with the Monte Carlo of the analysed rules,
which give the sampling distribution of every compared figure under this design: docs/analysis.md,
section 8) and keeps each JSON document in CACHE; JOBS points at a time. For the deterministic bounds it runs `mcswarm analyse`
with --faults-lo/--faults-hi F for F = 0..9 and windows of 60, 100 and 150 slots, which includes
the worst-case fault injector on the real MAC. Documents already in CACHE are reused if they were
made with the same arguments by the same program (SHA-256 of the executable; delete them to
recompute). It writes to OUT:

  fig_cdf_<topology>_<buffer>.png  analytic (line) and simulated (steps) latency CDFs of the
                                   confirmed messages of the nodes with a steady state, one panel
                                   per k (rows) and spacing (columns)
  fig_hi_fraction.png              fraction of node-time in HI against spacing, per k: analysis
                                   (lines), simulation (points, +- 2 standard deviations of the
                                   replicates of the design)
  fig_miss.png                     the same for the position messages' 80-tick miss probability
  fig_bounds.png                   worst-case response bound against the injector's worst case
  validation_table.md              one row per grid point (see docs/analysis.md)

and prints the summary figures (worst KS distance, largest HI-fraction error). With --update-doc
FILE it replaces the text between the lines "<!-- validation-table:begin -->" and
"<!-- validation-table:end -->" of FILE by the table and the summary.
"""

import argparse
import concurrent.futures
import hashlib
import json
import math
import os
import subprocess
import sys

PROG = "analysis_validation.py"
TOPOLOGIES = ["line", "grid"]
KS = [0.125, 0.25, 0.5, 1.0]
K_LABELS = {0.125: "1/8", 0.25: "1/4", 0.5: "1/2", 1.0: "1"}
SPACINGS = [0.25, 0.5, 0.75, 1.0, 1.25, 1.5]
BUFFERS = ["position", "coverage"]
BOUND_WINDOWS = [60, 100, 150]
BOUND_FAULTS = list(range(10))
COLOURS = {0.125: "#1f77b4", 0.25: "#2ca02c", 0.5: "#ff7f0e", 1.0: "#d62728"}


def program_hash(mcswarm):
    with open(mcswarm, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def run_json(mcswarm, args, path):
    """`mcswarm analyse ARGS --json`, cached in PATH."""
    program = program_hash(mcswarm)
    if os.path.exists(path):
        with open(path) as f:
            cached = json.load(f)
        if cached.get("arguments") == args and cached.get("program") == program:
            return cached
    result = subprocess.run([mcswarm, "analyse", *args, "--json"], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"{PROG}: mcswarm analyse {' '.join(args)} failed: {result.stderr.strip()}")
    document = json.loads(result.stdout)
    document["arguments"] = args
    document["program"] = program
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(document, f)
    os.replace(tmp, path)
    return document


def point_name(topology, k, spacing):
    return f"{topology}_k{k:g}_s{spacing:g}"


def cdf(weights):
    total = sum(weights)
    out, c = [], 0.0
    for w in weights:
        c += w
        out.append(c / total if total > 0 else 0.0)
    return out


def summarise_point(document):
    """The figures of one grid point for the table."""
    analysis, simulation = document["analysis"], document["simulation"]
    methods = [n["method"] for n in analysis["nodes"]]
    rules_hi = simulation["rules_hi_fraction"]
    row = {
        "exact": methods.count("exact"),
        "backlogged": methods.count("exact-backlogged"),
        "approximation": methods.count("approximation"),
        "hi_predicted": simulation["predicted_hi_fraction"],
        "hi_observed": simulation["observed_hi_fraction"]["mean"],
        "hi_se": simulation["observed_hi_fraction"]["standard_error"],
        "hi_rules": rules_hi["mean"],
        "hi_rules_sd": rules_hi["standard_deviation"],
    }
    for b in simulation["buffers"]:
        row[b["name"]] = {
            "messages": b["messages"],
            "ks": b["ks_distance"] if b["messages"] > 0 else None,
            "tolerance": b["ks_tolerance"],
            "rules_tolerance": b["rules_ks_tolerance"],
            "p": b["rules_ks_p_value"],
            "effective": b["rules_effective_messages"],
            "miss_predicted": b["predicted_miss"],
            "miss_observed": b["observed_miss"]["mean"],
            "miss_se": b["observed_miss"]["standard_error"],
            "miss_rules": b["rules_miss"]["mean"],
            "miss_rules_sd": b["rules_miss"]["standard_deviation"],
        }
    return row


def table(points):
    lines = [
        "| topology | k | spacing (m) | nodes exact / backlogged / approx. | KS position (tol. independent / rules; p) "
        "| KS coverage (tol. independent / rules; p) | P(miss 80) position: analysis / rules / simulation "
        "| HI fraction: analysis / rules / simulation |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (topology, k, spacing), row in points:
        def ks_text(name):
            b = row[name]
            if b["ks"] is None:
                return "-"
            return f"{b['ks']:.4f} ({b['tolerance']:.4f} / {b['rules_tolerance']:.4f}; {b['p']:.2f})"
        p = row["position"]
        lines.append(
            f"| {topology} | {K_LABELS[k]} | {spacing:g} | {row['exact']} / {row['backlogged']} / {row['approximation']} "
            f"| {ks_text('position')} | {ks_text('coverage')} "
            f"| {p['miss_predicted']:.4g} / {p['miss_rules']:.4g} +- {p['miss_rules_sd']:.2g} / {p['miss_observed']:.4g} "
            f"| {row['hi_predicted']:.4f} / {row['hi_rules']:.4f} +- {row['hi_rules_sd']:.4f} / {row['hi_observed']:.4f} |")
    return "\n".join(lines)


MIN_MESSAGES = 1000  # a KS distance on fewer messages says little (tolerance above 0.06)
MIN_ERROR = 1e-3     # HI-fraction errors below this are not counted in standard errors


def summary(points, bounds, replicates):
    """The summary lines under the table: worst cases over the grid."""
    worst_ks, worst_ratio, worst_rules, smallest_p, worst_hi, worst_hi_sd, worst_miss_sd = (None,) * 7
    beyond, beyond_rules, compared_pairs = [], [], 0
    for key, row in points:
        for name in BUFFERS:
            b = row[name]
            if b["ks"] is None or b["messages"] < MIN_MESSAGES:
                continue
            compared_pairs += 1
            if worst_ks is None or b["ks"] > worst_ks[0]:
                worst_ks = (b["ks"], key, name, b["tolerance"], b["messages"], b["rules_tolerance"], b["p"], b["effective"])
            ratio = b["ks"] / b["tolerance"]
            if worst_ratio is None or ratio > worst_ratio[0]:
                worst_ratio = (ratio, key, name)
            if ratio > 1.0:
                beyond.append((key, name, ratio))
            rules_ratio = b["ks"] / b["rules_tolerance"] if b["rules_tolerance"] > 0 else math.inf
            if worst_rules is None or rules_ratio > worst_rules[0]:
                worst_rules = (rules_ratio, key, name, b["p"])
            if rules_ratio > 1.0:
                beyond_rules.append((key, name, rules_ratio, b["p"]))
            if smallest_p is None or b["p"] < smallest_p[0]:
                smallest_p = (b["p"], key, name)
        error = abs(row["hi_predicted"] - row["hi_observed"])
        if worst_hi is None or error > worst_hi[0]:
            worst_hi = (error, key, row["hi_predicted"], row["hi_observed"], row["hi_rules"], row["hi_rules_sd"])
        if row["hi_rules_sd"] > 0:
            z = abs(row["hi_observed"] - row["hi_rules"]) / row["hi_rules_sd"]
            if worst_hi_sd is None or z > worst_hi_sd[0]:
                worst_hi_sd = (z, key)
        p = row["position"]
        if p["miss_rules_sd"] > 0:
            z = abs(p["miss_observed"] - p["miss_rules"]) / p["miss_rules_sd"]
            if worst_miss_sd is None or z > worst_miss_sd[0]:
                worst_miss_sd = (z, key)
    name = lambda key: f"{key[0]}, k = {K_LABELS[key[1]]}, {key[2]:g} m"
    effective = "-" if worst_ks[7] is None else f"{worst_ks[7]:.0f}"
    text = [
        f"- Worst KS distance (buffers with at least {MIN_MESSAGES} compared messages): {worst_ks[0]:.4f} ({worst_ks[2]}, "
        f"{name(worst_ks[1])}, {worst_ks[4]} messages, worth {effective} independent ones; tolerance for independent "
        f"messages {worst_ks[3]:.4f}, calibrated by the rules {worst_ks[5]:.4f}, p = {worst_ks[6]:.2f}).",
        f"- KS beyond the independent-message tolerance: {len(beyond)} of {compared_pairs} compared (point, buffer) pairs"
        + (" (" + "; ".join(f"{n} at {name(k)}: {r:.2f} x" for k, n, r in beyond) + ")" if beyond else "")
        + f"; largest KS / that tolerance {worst_ratio[0]:.2f} ({worst_ratio[2]}, {name(worst_ratio[1])}).",
        f"- KS beyond the calibrated tolerance (the largest of {replicates} replicates of the design under the analysed "
        f"rules): {len(beyond_rules)} of {compared_pairs}"
        + (" (" + "; ".join(f"{n} at {name(k)}: {r:.2f} x, p = {pv:.3f}" for k, n, r, pv in beyond_rules) + ")"
           if beyond_rules else "")
        + f"; largest KS / calibrated tolerance {worst_rules[0]:.2f} ({worst_rules[2]}, {name(worst_rules[1])}); smallest "
        f"p {smallest_p[0]:.3f} ({smallest_p[2]}, {name(smallest_p[1])}).",
        f"- Largest HI-fraction error (simulation against the analysis's steady state): {worst_hi[0]:.4f} "
        f"({name(worst_hi[1])}: analysis {worst_hi[2]:.4f}, simulation {worst_hi[3]:.4f}, replicates under the rules "
        f"{worst_hi[4]:.4f} +- {worst_hi[5]:.4f}); largest distance of the simulation from the replicates' mean: "
        f"{worst_hi_sd[0]:.2f} of their standard deviations ({name(worst_hi_sd[1])}).",
        f"- Largest position miss-ratio distance from the replicates' mean: {worst_miss_sd[0]:.2f} of their standard "
        f"deviations ({name(worst_miss_sd[1])}).",
    ]
    compared = [b for b in bounds if b["injector_ticks"] is not None]
    equal = sum(1 for b in compared if b["injector_ticks"] == b["response_ticks"])
    above = sum(1 for b in compared if b["injector_ticks"] > b["response_ticks"])
    text.append(f"- Deterministic bounds: {len(compared)} (buffer, level, F, W) cases with a bounded response; the "
                f"injector's worst case equals the bound in {equal}, exceeds it in {above}.")
    methods = [(key, row) for key, row in points if row["approximation"] > 0]
    text.append(f"- Points with a node solved by an approximation: {len(methods)} of {len(points)}"
                + (": " + ", ".join(name(k) for k, _ in methods) if methods else "") + ".")
    return "\n".join(text)


def main():
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    parser.add_argument("--mcswarm", default="build/release/apps/mcswarm/mcswarm")
    parser.add_argument("--out", default="docs/analysis")
    parser.add_argument("--cache", default="build/analysis_validation")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--duration", type=float, default=1200.0)
    parser.add_argument("--calibrate", type=int, default=200, help="replicates of the design under the analysed rules")
    parser.add_argument("--jobs", type=int, default=1, help="grid points analysed at a time")
    parser.add_argument("--update-doc", default=None)
    args = parser.parse_args()

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs_dir = args.cache
    os.makedirs(runs_dir, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)
    keys = [(topology, k, spacing) for topology in TOPOLOGIES for k in KS for spacing in SPACINGS]

    def analyse_point(key):
        topology, k, spacing = key
        cli = ["--layout", topology, "--k", f"{k:g}", "--spacing", f"{spacing:g}", "--simulate", f"{args.duration:g}",
               "--runs", str(args.runs), "--calibrate", str(args.calibrate)]
        path = os.path.join(runs_dir, point_name(topology, k, spacing) + ".json")
        document = run_json(args.mcswarm, cli, path)
        print(f"{PROG}: {topology} k={k:g} spacing={spacing:g} done", file=sys.stderr, flush=True)
        return document

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        documents = dict(zip(keys, pool.map(analyse_point, keys)))
    points = [(key, summarise_point(documents[key])) for key in keys]

    bounds = []
    for window in BOUND_WINDOWS:
        for faults in BOUND_FAULTS:
            # The bounds do not depend on the links; a light network keeps the analysis quick.
            cli = ["--k", "0.125", "--spacing", "0.25", "--faults-lo", str(faults), "--faults-hi", str(faults),
                   "--window", str(window)]
            document = run_json(args.mcswarm, cli, os.path.join(runs_dir, f"bounds_f{faults}_w{window}.json"))
            bounds.extend(document["bounds"]["rows"])

    # Latency CDFs.
    for topology in TOPOLOGIES:
        for buffer_index, buffer in enumerate(BUFFERS):
            fig, axes = plt.subplots(len(KS), len(SPACINGS), figsize=(3.0 * len(SPACINGS), 2.3 * len(KS)), squeeze=False)
            for i, k in enumerate(KS):
                for j, spacing in enumerate(SPACINGS):
                    ax = axes[i][j]
                    b = documents[(topology, k, spacing)]["simulation"]["buffers"][buffer_index]
                    if b["messages"] == 0:
                        ax.text(0.5, 0.5, "no steady state\nat any node", ha="center", va="center", transform=ax.transAxes)
                    else:
                        a, o = cdf(b["predicted_latency"]), cdf(b["observed_latency_counts"])
                        ax.plot(range(len(a)), a, color="black", linewidth=1.0, label="analysis")
                        ax.step(range(len(o)), o, where="post", color=COLOURS[k], linewidth=0.8, label="simulation")
                        ax.set_xlim(0, min(max(len(a), len(o)), 400))
                        ax.text(0.97, 0.05, f"KS {b['ks_distance']:.3f}\nn {b['messages']}", ha="right", va="bottom",
                                transform=ax.transAxes, fontsize=7)
                    ax.set_title(f"k = {K_LABELS[k]}, {spacing:g} m", fontsize=8)
                    ax.tick_params(labelsize=7)
                    if i == len(KS) - 1:
                        ax.set_xlabel("latency (ticks)", fontsize=8)
                    if j == 0:
                        ax.set_ylabel("CDF", fontsize=8)
            axes[0][0].legend(fontsize=7, loc="lower right")
            fig.suptitle(f"{topology}, 10 nodes: latency of {buffer} messages (confirmed, nodes with a steady state)")
            fig.tight_layout()
            fig.savefig(os.path.join(args.out, f"fig_cdf_{topology}_{buffer}.png"), dpi=110)
            plt.close(fig)

    # HI fraction and miss probability against spacing.
    for name, ylabel, get_a, get_o, log in [
        ("fig_hi_fraction", "fraction of node-time in HI",
         lambda d: d["simulation"]["predicted_hi_fraction"],
         lambda d: (d["simulation"]["observed_hi_fraction"]["mean"], d["simulation"]["rules_hi_fraction"]["standard_deviation"]), False),
        ("fig_miss", "P(position not confirmed within 80 ticks)",
         lambda d: d["simulation"]["buffers"][0]["predicted_miss"],
         lambda d: (d["simulation"]["buffers"][0]["observed_miss"]["mean"], d["simulation"]["buffers"][0]["rules_miss"]["standard_deviation"]), True),
    ]:
        fig, axes = plt.subplots(1, len(TOPOLOGIES), figsize=(11, 4), squeeze=False)
        for t, topology in enumerate(TOPOLOGIES):
            ax = axes[0][t]
            for k in KS:
                ds = [documents[(topology, k, s)] for s in SPACINGS]
                ax.plot(SPACINGS, [get_a(d) for d in ds], color=COLOURS[k], label=f"k = {K_LABELS[k]} analysis")
                obs = [get_o(d) for d in ds]
                ax.errorbar(SPACINGS, [m for m, _ in obs], yerr=[2 * e for _, e in obs], fmt="o", color=COLOURS[k],
                            markersize=4, capsize=2, label=f"k = {K_LABELS[k]} simulation")
            ax.set_title(f"{topology}, 10 nodes")
            ax.set_xlabel("spacing (m)")
            ax.set_ylabel(ylabel)
            if log:
                ax.set_yscale("log")
            ax.grid(alpha=0.3)
        axes[0][0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, f"{name}.png"), dpi=110)
        plt.close(fig)

    # Bounds against the injector.
    fig, ax = plt.subplots(figsize=(5, 5))
    compared = [b for b in bounds if b["injector_ticks"] is not None]
    for level, marker in [("LO", "o"), ("HI", "s")]:
        for buffer, colour in [("position", "#1f77b4"), ("coverage", "#d62728")]:
            xs = [b["response_ticks"] for b in compared if b["level"] == level and b["buffer"] == buffer]
            ys = [b["injector_ticks"] for b in compared if b["level"] == level and b["buffer"] == buffer]
            ax.scatter(xs, ys, marker=marker, facecolors="none", edgecolors=colour, label=f"{buffer} {level}")
    top = max([b["response_ticks"] for b in compared] + [1])
    ax.plot([0, top], [0, top], color="grey", linewidth=0.8)
    ax.set_xlabel("worst-case response bound (ticks)")
    ax.set_ylabel("worst response with the fault injector (ticks)")
    ax.set_title("bound vs injector, F = 0..9, W = 60/100/150")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "fig_bounds.png"), dpi=110)
    plt.close(fig)

    text = table(points) + "\n\n" + summary(points, bounds, args.calibrate) + "\n"
    with open(os.path.join(args.out, "validation_table.md"), "w") as f:
        f.write(text)
    print(summary(points, bounds, args.calibrate))
    if args.update_doc:
        with open(args.update_doc) as f:
            doc = f.read()
        begin, end = "<!-- validation-table:begin -->", "<!-- validation-table:end -->"
        if begin not in doc or end not in doc:
            sys.exit(f"{PROG}: {args.update_doc} has no {begin} ... {end} section")
        head, rest = doc.split(begin, 1)
        _, tail = rest.split(end, 1)
        with open(args.update_doc, "w") as f:
            f.write(head + begin + "\n" + text + end + tail)


if __name__ == "__main__":
    main()
