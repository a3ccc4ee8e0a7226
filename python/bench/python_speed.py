"""The Python module's speed figures (README, "Python"): medians of 5 whole 1200 s runs, CPU time.

  1. mcswarm.run with a built-in policy against the CLI's `mcswarm run` (same policy, k and seed);
  2. mcswarm.run with a cohesion policy written in Python (the paper's mixed, rewritten) against
     the built-in mixed policy;
  3. mcswarm.run with a batched Python controller (examples/python/random_walk.py) against the C++
     explorer (the paper's controller, mixed policy).

CPU time (user + system; for the CLI the child's), not wall time: the machine is shared, and CPU
time is what the runs cost. The measurements of each pair alternate, so that a change in the
machine's load affects both sides alike.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/python_speed.py \
        --cli build/release/apps/mcswarm/mcswarm [--repeats 5]
"""

import argparse
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import time

import mcswarm

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "python"))
from random_walk import RandomWalk  # noqa: E402

POLICY, K, SEED = "mixed", 0.25, 1


class PythonMixed(mcswarm.CohesionPolicy):
    """The paper's mixed policy in Python (gives the built-in's series exactly: python/tests/test_policies.py)."""

    name = "python-mixed"

    def weight(self, ctx):
        if ctx.last_hi is not None and ctx.tick - ctx.last_hi < 300:
            return 8.0
        return None


def cpu_of(call):
    start = time.process_time()
    call()
    return time.process_time() - start


def cli_cpu(cli):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([cli, "run", "--policy", POLICY, "--k", str(K), "--seed", str(SEED), "-q"], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def pair(repeats, first, second):
    a, b = [], []
    for _ in range(repeats):
        a.append(first())
        b.append(second())
    return statistics.median(a), statistics.median(b)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cli", required=True, help="the mcswarm program of the same build")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    mcswarm.run(duration=10)  # imports pandas and warms up before anything is timed
    rows = [
        ("mcswarm.run, built-in mixed policy", "the CLI, mcswarm run",
         *pair(args.repeats, lambda: cpu_of(lambda: mcswarm.run(policy=POLICY, k=K, seed=SEED)),
               lambda: cli_cpu(os.fspath(args.cli)))),
        ("mcswarm.run, the mixed policy in Python", "mcswarm.run, built-in mixed",
         *pair(args.repeats, lambda: cpu_of(lambda: mcswarm.run(policy=PythonMixed, k=K, seed=SEED)),
               lambda: cpu_of(lambda: mcswarm.run(policy=POLICY, k=K, seed=SEED)))),
        ("mcswarm.run, batched Python controller (random walk)", "mcswarm.run, C++ explorer",
         *pair(args.repeats, lambda: cpu_of(lambda: mcswarm.run(controller=RandomWalk, k=K, seed=SEED)),
               lambda: cpu_of(lambda: mcswarm.run(policy=POLICY, k=K, seed=SEED)))),
    ]
    print(f"one 1200 s run, 10 robots, k = {K}, seed {SEED}: median CPU time of {args.repeats}")
    print(f"| what | s | against | s | ratio |\n|---|---|---|---|---|")
    for what, against, time_what, time_against in rows:
        print(f"| {what} | {time_what:.3f} | {against} | {time_against:.3f} | {time_what / time_against:.2f} |")


if __name__ == "__main__":
    main()
