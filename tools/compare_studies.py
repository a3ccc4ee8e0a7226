#!/usr/bin/python3
"""Checks that two studies agree within noise, cell by cell, and that the paper's findings hold in both.

Run it with Debian's Python (python3-numpy, python3-scipy):

    /usr/bin/python3 tools/compare_studies.py A.sqlite B.sqlite [--markdown TABLE.md]

A and B are result stores written by `mcswarm sweep` (for instance the study before and after a
change of behaviour). The script reads their `runs` (policy, k, seed) and `series` (run_id, time_s,
coverage) tables. A cell is a policy, a k and a time t in {95, 300, 600, 1200} s; its sample is the
coverage at t of every run of that policy and k. For every cell present in A it requires:

  * a two-sample Kolmogorov-Smirnov test of A's sample against B's that does not reject at
    alpha = 0.01 / (number of cells), Bonferroni's correction for testing every cell (0.01 / 64 for
    the paper's 4 policies x 4 k x 4 times); scipy's exact p-value (scipy.stats.ks_2samp);
  * medians within 2 percentage points (|median B - median A| <= 0.02 of coverage).

And in each study separately, the paper's four findings (its Results section, one per k; how they
are stated and checked is in docs/results.md), on the median coverage m at 300 and 600 s, where
the curves are apart. "a > b" means m_a > m_b at both times; "a ~ b" (they perform similarly)
means the pair is closer to each other than either is to each of the other two policies, at both
times; "a >> b" (b is poor, breaks down) means m_a - m_b >= 0.10 at both times.

  k = 1/8  no cohesion performs best; mixed criticality is better than half and constant cohesion:
           none > each other; mixed > half; mixed > constant.
  k = 1/4  mixed criticality and half cohesion perform similarly; no cohesion starts to suffer;
           constant cohesion is still reduced: mixed ~ half; mixed > none and half > none;
           mixed > constant and half > constant.
  k = 1/2  no cohesion breaks down; half cohesion decreases with a wide spread; mixed criticality
           is the best: each other >> none; half(k = 1/2) < half(k = 1/4) and half's interquartile
           range is the widest of the four; mixed > each other.
  k = 1    mixed criticality and constant cohesion perform very similarly; half and no cohesion are
           poor: mixed ~ constant; mixed >> half, constant >> half, mixed >> none, constant >> none.

It prints the per-cell table (Markdown; --markdown also writes it to a file), the findings, and
the largest median change and smallest p-value. Exit status: 0 when everything holds, 1 when any
cell or finding fails (each failure is named), 2 for bad input (a missing or unreadable store, a
store without the paper's policies and k, a cell of A that B lacks).
"""

import argparse
import math
import os
import sqlite3
import sys

PROG = "compare_studies.py"

POLICIES = ["none", "constant", "half", "mixed"]
POLICY_LABELS = {"none": "No cohesion", "constant": "Constant cohesion", "half": "Half cohesion",
                 "mixed": "Mixed criticality"}
TIMES_S = [95, 300, 600, 1200]
FINDING_TIMES_S = [300, 600]
FAMILY_ALPHA = 0.01
MEDIAN_TOLERANCE = 0.02  # 2 percentage points of coverage
FAR_BELOW = 0.10         # "a >> b": at least 10 points apart
PAPER_KS = [1 / 8, 1 / 4, 1 / 2, 1.0]


class InputError(Exception):
    """Bad input: printed as one line, exit status 2."""


def import_packages():
    try:
        import numpy
        from scipy import stats
    except ImportError as error:
        raise InputError(f"cannot import numpy/scipy with {sys.executable} ({error}); install Debian's "
                         "python3-numpy and python3-scipy (scripts/ensure-deps.sh) and run this script "
                         "with /usr/bin/python3") from error
    return numpy, stats


def k_key(k):
    """k as a dictionary key that tolerates the last bits of a stored REAL."""
    return round(float(k), 9)


def k_label(k):
    for denominator in (1, 2, 4, 8, 16):
        if abs(k * denominator - round(k * denominator)) < 1e-9 and round(k * denominator) != 0:
            numerator = round(k * denominator)
            return str(numerator) if denominator == 1 else f"{numerator}/{denominator}"
    return f"{k:g}"


def read_study(path, np):
    """{(policy, k_key, time_s): numpy array of coverage}, one value per run that reached time_s."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such result store")
    try:
        connection = sqlite3.connect(path)  # read-write: a WAL store needs its -shm file; nothing is written
        try:
            tables = {row[0] for row in connection.execute("SELECT name FROM sqlite_schema WHERE type = 'table'")}
            if not {"runs", "series"} <= tables:
                raise InputError(f"{path} is not an mcswarm result store (tables: {', '.join(sorted(tables)) or 'none'})")
            placeholders = ", ".join("?" for _ in TIMES_S)
            rows = connection.execute(
                "SELECT r.policy, r.k, s.time_s, s.coverage FROM runs AS r JOIN series AS s ON s.run_id = r.run_id"
                f" WHERE s.time_s IN ({placeholders})", TIMES_S).fetchall()
        finally:
            connection.close()
    except sqlite3.Error as error:
        raise InputError(f"{path}: SQLite error: {error}") from error
    samples = {}
    for policy, k, time_s, coverage in rows:
        samples.setdefault((policy, k_key(k), int(round(time_s))), []).append(float(coverage))
    if not samples:
        raise InputError(f"{path} has no coverage samples at t = {', '.join(map(str, TIMES_S))} s")
    return {cell: np.array(values) for cell, values in samples.items()}


# ---------------------------------------------------------------------------------------------
# Cell by cell


def compare_cells(a, b, np, stats):
    """One row per cell of A: (cell, n_a, n_b, median_a, median_b, D, p, failures)."""
    missing = sorted(cell for cell in a if cell not in b)
    if missing:
        policy, k, time_s = missing[0]
        raise InputError(f"the second store has no runs for {len(missing)} cell(s) of the first, e.g. "
                         f"policy {policy}, k = {k_label(k)}, t = {time_s} s")
    alpha = FAMILY_ALPHA / len(a)
    rows = []
    for cell in sorted(a, key=cell_order):
        sample_a, sample_b = a[cell], b[cell]
        result = stats.ks_2samp(sample_a, sample_b, alternative="two-sided", method="auto")
        median_a, median_b = float(np.median(sample_a)), float(np.median(sample_b))
        failures = []
        if result.pvalue < alpha:
            failures.append(f"KS test rejects (p = {result.pvalue:.3g} < {alpha:.3g})")
        if abs(median_b - median_a) > MEDIAN_TOLERANCE:
            failures.append(f"median moved {100 * (median_b - median_a):+.2f} points (limit {100 * MEDIAN_TOLERANCE:.0f})")
        rows.append((cell, len(sample_a), len(sample_b), median_a, median_b, float(result.statistic),
                     float(result.pvalue), failures))
    return rows, alpha


def cell_order(cell):
    policy, k, time_s = cell
    rank = POLICIES.index(policy) if policy in POLICIES else len(POLICIES)
    return (rank, policy, k, time_s)


def markdown_table(rows, alpha):
    lines = [f"| Policy | k | t (s) | runs A / B | median A | median B | change (points) | KS D | KS p | within noise |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (policy, k, time_s), n_a, n_b, median_a, median_b, d, p, failures in rows:
        lines.append(f"| {POLICY_LABELS.get(policy, policy)} | {k_label(k)} | {time_s} | {n_a} / {n_b} | "
                     f"{median_a:.3f} | {median_b:.3f} | {100 * (median_b - median_a):+.2f} | {d:.2f} | "
                     f"{p:.3g} | {'yes' if not failures else 'NO'} |")
    lines.append("")
    lines.append(f"KS alpha per cell: 0.01 / {len(rows)} = {alpha:.3g}; median limit: "
                 f"{100 * MEDIAN_TOLERANCE:.0f} points.")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# The paper's findings


class Study:
    """Medians and interquartile ranges of one store's cells."""

    def __init__(self, name, samples, np):
        self.name = name
        self.samples = samples
        self.np = np

    def sample(self, policy, k, time_s):
        cell = (policy, k_key(k), time_s)
        if cell not in self.samples:
            raise InputError(f"{self.name} has no runs of policy {policy} at k = {k_label(k)} reaching t = {time_s} s,"
                             " which the paper's findings need")
        return self.samples[cell]

    def median(self, policy, k, time_s):
        return float(self.np.median(self.sample(policy, k, time_s)))

    def iqr(self, policy, k, time_s):
        q25, q75 = self.np.percentile(self.sample(policy, k, time_s), [25, 75])
        return float(q75 - q25)


class FindingCheck:
    """Collects the conditions of one finding with the numbers behind each."""

    def __init__(self, study, k):
        self.study, self.k = study, k
        self.failures = []
        self.checked = 0

    def m(self, policy, time_s):
        return self.study.median(policy, self.k, time_s)

    def greater(self, a, b):
        for t in FINDING_TIMES_S:
            self.require(self.m(a, t) > self.m(b, t), f"{a} > {b} at {t} s ({self.m(a, t):.3f} vs {self.m(b, t):.3f})")

    def far_above(self, a, b):
        for t in FINDING_TIMES_S:
            gap = self.m(a, t) - self.m(b, t)
            self.require(gap >= FAR_BELOW, f"{a} >> {b} at {t} s ({self.m(a, t):.3f} vs {self.m(b, t):.3f}, "
                                           f"gap {gap:.3f} < {FAR_BELOW})")

    def similar(self, a, b):
        others = [p for p in POLICIES if p not in (a, b)]
        for t in FINDING_TIMES_S:
            pair_gap = abs(self.m(a, t) - self.m(b, t))
            nearest_other = min(abs(self.m(x, t) - self.m(o, t)) for x in (a, b) for o in others)
            self.require(pair_gap < nearest_other, f"{a} ~ {b} at {t} s (apart {pair_gap:.3f}, but only "
                                                   f"{nearest_other:.3f} from another policy)")

    def require(self, condition, description):
        self.checked += 1
        if not condition:
            self.failures.append(description)


def check_findings(study):
    """[(k, the paper's words, failures)] for the four findings."""
    results = []

    c = FindingCheck(study, 1 / 8)
    for other in ("constant", "half", "mixed"):
        c.greater("none", other)
    c.greater("mixed", "half")
    c.greater("mixed", "constant")
    results.append((1 / 8, "no cohesion performs best; mixed criticality is better than half and constant cohesion",
                    c.failures))

    c = FindingCheck(study, 1 / 4)
    c.similar("mixed", "half")
    for better in ("mixed", "half"):
        c.greater(better, "none")
        c.greater(better, "constant")
    results.append((1 / 4, "mixed criticality and half cohesion perform similarly; no cohesion starts to suffer; "
                           "constant cohesion is still reduced", c.failures))

    c = FindingCheck(study, 1 / 2)
    for other in ("constant", "half", "mixed"):
        c.far_above(other, "none")
    for t in FINDING_TIMES_S:
        now, before = study.median("half", 1 / 2, t), study.median("half", 1 / 4, t)
        c.require(now < before, f"half cohesion decreases from k = 1/4 at {t} s ({before:.3f} -> {now:.3f})")
        spreads = {p: study.iqr(p, 1 / 2, t) for p in POLICIES}
        widest = max(spreads, key=spreads.get)
        c.require(widest == "half", f"half cohesion has the widest spread at {t} s (IQR {spreads['half']:.3f}, "
                                    f"but {widest} {spreads[widest]:.3f})")
    for other in ("none", "constant", "half"):
        c.greater("mixed", other)
    results.append((1 / 2, "no cohesion breaks down; half cohesion decreases with a wide spread; mixed criticality "
                           "is the best", c.failures))

    c = FindingCheck(study, 1.0)
    c.similar("mixed", "constant")
    for good in ("mixed", "constant"):
        for poor in ("half", "none"):
            c.far_above(good, poor)
    results.append((1.0, "mixed criticality and constant cohesion perform very similarly; half and no cohesion "
                         "are poor", c.failures))
    return results


# ---------------------------------------------------------------------------------------------


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("a", metavar="A.sqlite", help="the reference study (result store)")
    parser.add_argument("b", metavar="B.sqlite", help="the study to compare with it")
    parser.add_argument("--markdown", metavar="FILE", help="also write the per-cell table to FILE")
    args = parser.parse_args(argv)
    try:
        np, stats = import_packages()
        a, b = read_study(args.a, np), read_study(args.b, np)
        rows, alpha = compare_cells(a, b, np, stats)
        findings = [(name, check_findings(Study(name, samples, np))) for name, samples in ((args.a, a), (args.b, b))]
    except InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return 2

    table = markdown_table(rows, alpha)
    print(table)
    if args.markdown:
        with open(args.markdown, "w") as out:
            out.write(table)

    failed = False
    for (policy, k, time_s), *_, failures in rows:
        for failure in failures:
            failed = True
            print(f"FAIL {POLICY_LABELS.get(policy, policy)}, k = {k_label(k)}, t = {time_s} s: {failure}")
    for name, results in findings:
        for k, words, failures in results:
            verdict = "holds" if not failures else "FAILS"
            print(f"{name}: finding at k = {k_label(k)} ({words}): {verdict}")
            for failure in failures:
                failed = True
                print(f"  FAIL not {failure}")

    worst = max(rows, key=lambda row: abs(row[4] - row[3]))
    least = min(rows, key=lambda row: row[6])
    print(f"largest median change: {100 * (worst[4] - worst[3]):+.2f} points ({POLICY_LABELS.get(worst[0][0], worst[0][0])}, "
          f"k = {k_label(worst[0][1])}, t = {worst[0][2]} s)")
    print(f"smallest KS p-value: {least[6]:.3g} ({POLICY_LABELS.get(least[0][0], least[0][0])}, k = {k_label(least[0][1])}, "
          f"t = {least[0][2]} s; alpha per cell {alpha:.3g})")
    print(f"{len(rows)} cells: {'all within noise' if not any(r[7] for r in rows) else 'some NOT within noise'}; "
          f"findings: {'all hold in both studies' if not any(f for _, res in findings for *_, f in res) else 'some FAIL'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
