#!/usr/bin/python3
"""Do the paper's four findings hold under other radios and protocols? (issue 14, part 4)

Run it with Debian's Python (python3-numpy, python3-scipy), from the repository root:

    /usr/bin/python3 tools/radio_study.py --out DIR [--arenas 100] [--arenas-of VARIANT=N ...]
        [--duration 1200] [--jobs 2] [--mcswarm build/release/apps/mcswarm/mcswarm] [--variants paper,shadowing,...]

Each variant is the paper's study (4 cohesion policies x 4 radio ranges x arenas 1..N, by default
the paper's 100 arenas and 1200 s) with one thing changed, run by `mcswarm sweep` into its own
result store (DIR/<variant>.sqlite; a rerun resumes it, and a rerun with more arenas grows it).
The radio range is the paper's k in {1/8, 1/4, 1/2, 1} wherever the link model has the paper's
law. The log-distance models have no k; their range is set by the transmit power instead, matched
to each k by the distance at which the PDR falls to half the paper's pdr_max (0.475):
d = 0.5 + 1/k = 8.5, 4.5, 2.5 and 1.5 m. Without shadowing the log-distance model's PDR is 0.475
at an SNR of -1.582 dB (32-byte frames), so P_tx = -1.582 - (-95) + 40.05 + 40 log10(d) dBm:
-19.4, -30.4, -40.6 and -49.5 dBm. Each level is then labelled with its k (run_k), and the
findings are checked exactly as tools/compare_studies.py checks them (its check_findings: medians
at 300 and 600 s; "a > b" at both times, "a ~ b" closer to each other than to any other policy,
"a >> b" at least 10 points apart).

Variants (DESCRIPTIONS; the config tables in VARIANTS):
  paper             the paper's radio and MAC (the reference)
  shadowing         log-distance path loss with 4 dB log-normal shadowing (correlated over 1 m and
                    5 s) and the 802.15.4 O-QPSK curve
  obstacle          the same plus 6 dB per obstacle on the line of sight (the arena's walls
                    enclose the robots and so are never crossed)
  gilbert-elliott   the paper's law with bursts: a two-state channel per pair, mean 19 s good and
                    1 s bad (nothing arrives in a burst; the burst outlasts a position's 0.8 s TTL),
                    with pdr_max 1.0 in the good state: the long-run PDR is then
                    1.0 * (1 - 1/20) / (1 + (k (d - d0))^2), exactly the paper's at every distance
                    and k (gilbert_elliott_link.hpp), so only the losses' timing differs
  airtight          the paper's radio, AirTight's unicast MAC (one copy to every peer)
  flooding          the paper's radio, Glossy/LWB-style flooding (no acks: never in HI, so mixed
                    criticality never applies cohesion)

Writes <out>/findings.md (the table of findings per variant, and the medians behind them) and
prints it. Exit status 0 when every sweep ran (whatever the findings say), 1 when a sweep failed,
2 for bad arguments.
"""

import argparse
import os
import sqlite3
import subprocess
import sys
import time
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import compare_studies  # noqa: E402  (the findings, stated once)

PAPER_KS = [0.125, 0.25, 0.5, 1.0]
K_LABELS = {0.125: "1/8", 0.25: "1/4", 0.5: "1/2", 1.0: "1"}
# P_tx matched to each k (module docstring), in the order of PAPER_KS.
MATCHED_TX_POWER_DBM = [-19.4, -30.4, -40.6, -49.5]
POLICIES = compare_studies.POLICIES

POLICY_AXIS = '[[sweep.axes]]\nkey = "explorer.cohesion"\nvalues = ["none", "constant", "half", "mixed"]\n'


def k_axis():
    return '[[sweep.axes]]\nkey = "radio.link.k"\nvalues = [0.125, 0.25, 0.5, 1.0]\n'


def tx_power_axis():
    values = ", ".join(f"{p}" for p in MATCHED_TX_POWER_DBM)
    return f'[[sweep.axes]]\nkey = "radio.link.tx_power_dbm"\nvalues = [{values}]\n'


def seed_axis(arenas):
    return f'[[sweep.axes]]\nkey = "experiment.seed"\nrange = [1, {arenas}]\n'


# name -> (the config's tables, the range axis, the key of the range axis)
VARIANTS = {
    "paper": ("", k_axis, "radio.link.k"),
    "shadowing": ('[radio.link]\nmodel = "log-distance"\nshadowing_sigma_db = 4.0\n', tx_power_axis,
                  "radio.link.tx_power_dbm"),
    "obstacle": ('[radio.link]\nmodel = "obstacle"\nshadowing_sigma_db = 4.0\nobstacle_loss_db = 6.0\n',
                 tx_power_axis, "radio.link.tx_power_dbm"),
    "gilbert-elliott": ('[radio.link]\nmodel = "gilbert-elliott"\npdr_max = 1.0\nmean_good_s = 19.0\n'
                        'mean_bad_s = 1.0\nbad_pdr_factor = 0.0\n', k_axis, "radio.link.k"),
    "airtight": ('[radio.mac]\nprotocol = "airtight"\n', k_axis, "radio.link.k"),
    "flooding": ('[radio.mac]\nprotocol = "flooding"\n', k_axis, "radio.link.k"),
}


DESCRIPTIONS = {
    "paper": "the paper's radio and protocol",
    "shadowing": "log-distance path loss, 4 dB correlated shadowing, O-QPSK; P_tx matched to each k",
    "obstacle": "as shadowing, plus 6 dB per obstacle on the line of sight",
    "gilbert-elliott": "the paper's mean PDR in bursts: 19 s good, 1 s bad (nothing arrives)",
    "airtight": "the paper's radio, AirTight's unicast MAC",
    "flooding": "the paper's radio, Glossy/LWB-style flooding",
}


def config_text(variant, arenas, duration):
    tables, range_axis, _ = VARIANTS[variant]
    return (f"# {variant}: written by tools/radio_study.py\n[experiment]\nduration_s = {duration}\n\n{tables}\n"
            f"{POLICY_AXIS}\n{range_axis()}\n{seed_axis(arenas)}")


def run_sweep(mcswarm, out, variant, arenas, duration, jobs):
    config = os.path.join(out, f"{variant}.toml")
    with open(config, "w", encoding="utf-8") as f:
        f.write(config_text(variant, arenas, duration))
    db = os.path.join(out, f"{variant}.sqlite")
    print(f"{variant}: mcswarm sweep --config {config} --db {db} --jobs {jobs}", flush=True)
    start = time.monotonic()
    ok = subprocess.run([mcswarm, "sweep", "--config", config, "--db", db, "--jobs", str(jobs)],
                        check=False).returncode == 0
    print(f"{variant}: sweep took {time.monotonic() - start:.0f} s of wall time", flush=True)
    return ok


def config_value(config, dotted_key):
    """The value at `dotted_key` (e.g. "radio.link.k") of a parsed TOML config."""
    value = config
    for part in dotted_key.split("."):
        value = value[part]
    return value


def run_k(db, range_key):
    """{run_id: the paper's k of that run}: the run's range axis value (read from the config the store keeps
    for every run) mapped to the k it stands for. The store's own k column holds the paper law's k only,
    and 0 for a link model without one (log-distance, obstacle, gilbert-elliott)."""
    levels = PAPER_KS if range_key == "radio.link.k" else MATCHED_TX_POWER_DBM
    to_k = {round(float(level), 9): k for level, k in zip(levels, PAPER_KS)}
    connection = sqlite3.connect(db)
    try:
        rows = connection.execute("SELECT run_id, config FROM runs").fetchall()
    finally:
        connection.close()
    return {run_id: to_k[round(float(config_value(tomllib.loads(config), range_key)), 9)] for run_id, config in rows}


def read_samples(db, range_key, arenas, np):
    """{(policy, k, time_s): coverage array} of the runs of arenas 1..`arenas`, at the times compare_studies reads."""
    k_of = run_k(db, range_key)
    connection = sqlite3.connect(db)
    try:
        placeholders = ", ".join("?" for _ in compare_studies.TIMES_S)
        rows = connection.execute(
            "SELECT r.run_id, r.policy, s.time_s, s.coverage FROM runs AS r JOIN series AS s ON s.run_id = r.run_id"
            f" WHERE r.seed BETWEEN 1 AND ? AND s.time_s IN ({placeholders})", [arenas] + compare_studies.TIMES_S).fetchall()
    finally:
        connection.close()
    samples = {}
    for run_id, policy, time_s, coverage in rows:
        samples.setdefault((policy, compare_studies.k_key(k_of[run_id]), int(round(time_s))), []).append(float(coverage))
    return {cell: np.array(values) for cell, values in samples.items()}


def ranking(study, k):
    """The policies best first by their mean of the two findings' medians, each with "m300 / m600"."""
    times = compare_studies.FINDING_TIMES_S
    medians = {p: [study.median(p, k, t) for t in times] for p in POLICIES}
    order = sorted(POLICIES, key=lambda p: -sum(medians[p]))
    return ", ".join(f"{p} {' / '.join(f'{m:.3f}' for m in medians[p])}" for p in order)


def hi_fractions(db, range_key, arenas, np):
    """{k: median over the mixed-criticality runs of arenas 1..`arenas` of each run's fraction of robot-time in HI
    (the mean of its per-second hi_fraction samples, as tools/plot_results.py's time-in-HI figure)}."""
    k_of = run_k(db, range_key)
    connection = sqlite3.connect(db)
    try:
        rows = connection.execute(
            "SELECT r.run_id, avg(s.hi_fraction) FROM runs AS r JOIN series AS s ON s.run_id = r.run_id"
            " WHERE r.policy = 'mixed' AND r.seed BETWEEN 1 AND ? GROUP BY r.run_id", (arenas,)).fetchall()
    finally:
        connection.close()
    per_k = {}
    for run_id, fraction in rows:
        per_k.setdefault(k_of[run_id], []).append(fraction)
    return {k: float(np.median(values)) for k, values in per_k.items()}


def run_costs(db, arenas):
    """(runs, mean and total wall seconds of one run) of the runs of arenas 1..`arenas` (the store's wall_seconds)."""
    connection = sqlite3.connect(db)
    try:
        count, total = connection.execute("SELECT count(*), sum(wall_seconds) FROM runs WHERE seed BETWEEN 1 AND ?",
                                           (arenas,)).fetchone()
    finally:
        connection.close()
    return count, total / count, total


def findings_report(results, hi, costs):
    """Markdown: the verdict table, then per variant and k the verdict, the ranking and every failed condition,
    then the medians, mixed criticality's time in HI and the cost of the runs."""
    checks = {variant: compare_studies.check_findings(study) for variant, study in results.items()}
    first = next(iter(checks.values()))
    lines = ["| k | the paper's finding | " + " | ".join(results) + " |", "|---|---|" + "---|" * len(results)]
    for i, (k, words, _) in enumerate(first):
        cells = ["holds" if not checks[v][i][2] else f"fails ({len(checks[v][i][2])})" for v in results]
        lines.append(f"| {K_LABELS[k]} | {words} | " + " | ".join(cells) + " |")
    lines += ["", "(n): the number of the finding's conditions that fail.", ""]
    times = " / ".join(f"{t} s" for t in compare_studies.FINDING_TIMES_S)
    for variant, study in results.items():
        lines += [f"### {variant}", "", f"| k | verdict | median coverage at {times}, best first (by their mean) | failed conditions |",
                  "|---|---|---|---|"]
        for k, _, failures in checks[variant]:
            verdict = "holds" if not failures else "fails"
            lines.append(f"| {K_LABELS[k]} | {verdict} | {ranking(study, k)} | {'; '.join(failures) or '-'} |")
        lines.append("")
    lines += [f"Median coverage at {times}:", "",
              "| variant | k | " + " | ".join(POLICIES) + " |", "|---|---|" + "---|" * len(POLICIES)]
    for variant, study in results.items():
        for k in PAPER_KS:
            values = [" / ".join(f"{study.median(p, k, t):.3f}" for t in compare_studies.FINDING_TIMES_S)
                      for p in POLICIES]
            lines.append(f"| {variant} | {K_LABELS[k]} | " + " | ".join(values) + " |")
    lines += ["", "Mixed criticality: median fraction of robot-time in HI:", "",
              "| variant | " + " | ".join(f"k = {K_LABELS[k]}" for k in PAPER_KS) + " |", "|---|" + "---|" * len(PAPER_KS)]
    for variant, per_k in hi.items():
        lines.append(f"| {variant} | " + " | ".join(f"{per_k[k]:.3f}" for k in PAPER_KS) + " |")
    lines += ["", "| variant | runs | wall seconds per run (mean, the store's wall_seconds) | in all |", "|---|---|---|---|"]
    for variant, (count, mean, total) in costs.items():
        lines.append(f"| {variant} | {count} | {mean:.3f} | {total:.0f} |")
    return "\n".join(lines) + "\n"


def add_arena_options(parser):
    parser.add_argument("--arenas", type=int, default=100, help="arenas (seeds) 1..N per cell (default 100)")
    parser.add_argument("--arenas-of", action="append", default=[], metavar="VARIANT=N",
                        help="arenas 1..N for one variant instead of --arenas (repeatable), e.g. for the costlier models")


def arenas_per_variant(args, variants, parser):
    """{variant: N} from --arenas and --arenas-of (add_arena_options); a bad value is a usage error."""
    if args.arenas < 1:
        parser.error("need --arenas >= 1")
    arenas = {variant: args.arenas for variant in variants}
    for assignment in args.arenas_of:
        variant, _, count = assignment.partition("=")
        if variant not in VARIANTS or not count.isdigit() or int(count) < 1:
            parser.error(f"--arenas-of {assignment}: expected VARIANT=N with a variant of {', '.join(VARIANTS)} and N >= 1")
        arenas[variant] = int(count)
    return arenas


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="directory for the configs, stores and findings.md")
    add_arena_options(parser)
    parser.add_argument("--duration", type=int, default=1200, help="simulated seconds per run (>= 600; default 1200)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--mcswarm", default="build/release/apps/mcswarm/mcswarm")
    parser.add_argument("--variants", default=",".join(VARIANTS), help="comma-separated, of: " + ", ".join(VARIANTS))
    args = parser.parse_args(argv)
    variants = [v for v in args.variants.split(",") if v]
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown or not variants or args.duration < 600:
        parser.error(f"unknown variants {unknown}" if unknown else "need variants and --duration >= 600")
    arenas = arenas_per_variant(args, variants, parser)
    np, _ = compare_studies.import_packages()
    os.makedirs(args.out, exist_ok=True)
    results, hi, costs = {}, {}, {}
    for variant in variants:
        if not run_sweep(args.mcswarm, args.out, variant, arenas[variant], args.duration, args.jobs):
            print(f"{variant}: the sweep failed", file=sys.stderr)
            return 1
        db = os.path.join(args.out, f"{variant}.sqlite")
        results[variant] = compare_studies.Study(variant, read_samples(db, VARIANTS[variant][2], arenas[variant], np), np)
        hi[variant] = hi_fractions(db, VARIANTS[variant][2], arenas[variant], np)
        costs[variant] = run_costs(db, arenas[variant])
    report = findings_report(results, hi, costs)
    with open(os.path.join(args.out, "findings.md"), "w", encoding="utf-8") as f:
        f.write(report)
    print(report)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
