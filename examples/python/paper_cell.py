"""One cell of the paper's table in a few lines: coverage at 300 s of mixed-criticality cohesion at
k = 1/4, median and quartiles over 100 arenas (docs/results.md has 0.506 [0.454, 0.550]).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/paper_cell.py [--arenas 100]
"""

import argparse

import numpy as np

import mcswarm

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--arenas", type=int, default=100)
arenas = parser.parse_args().arenas

coverage = [mcswarm.run(policy="mixed", k=0.25, seed=seed, duration=300).coverage.iloc[-1]
            for seed in range(1, arenas + 1)]
q25, median, q75 = np.percentile(coverage, [25, 50, 75])
print(f"mixed criticality, k = 1/4, t = 300 s, {arenas} arenas: coverage {median:.3f} [{q25:.3f}, {q75:.3f}]")
