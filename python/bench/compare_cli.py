"""Median CPU time of whole runs of two (or more) mcswarm programs, measured alternately.

For builds that should not differ in speed (README, "Python": the position-independent library);
the instruction counts, which do not depend on the machine's load, come from
`valgrind --tool=callgrind PROGRAM run --duration 300 -q` for each program.

    /usr/bin/python3 python/bench/compare_cli.py OLD/mcswarm NEW/mcswarm [--repeats 7]
"""

import argparse
import resource
import statistics
import subprocess


def cpu_of_run(program):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([program, "run", "--policy", "mixed", "--k", "0.25", "--seed", "1", "-q"], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("programs", nargs="+")
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    times = {program: [] for program in args.programs}
    for _ in range(args.repeats):
        for program in args.programs:
            times[program].append(cpu_of_run(program))
    for program, values in times.items():
        print(f"{program}: median {statistics.median(values):.3f} s CPU ({' '.join(f'{v:.3f}' for v in values)})")


if __name__ == "__main__":
    main()
