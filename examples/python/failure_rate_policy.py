"""A cohesion policy written in Python, compared with the paper's mixed criticality over 20 arenas.

The paper's `mixed` policy pulls a robot towards the others for 3 s after its MAC was last in HI
criticality: an on/off signal. This policy instead makes cohesion proportional to how badly the
radio is doing right now: the MAC's recent failure rate, the fraction of its payload frames in the
last 3 s that were retransmissions (a frame is retransmitted until every peer acknowledged it, so
this is the fraction of sends that failed to reach everyone). The coefficient grows linearly from
0 at a failure rate of 50 % to the paper's 8 points per m^3 at 90 % and above.

It keeps a short history per robot, so it is passed to mcswarm.run as a class: each run makes its
own instance. The figure shows coverage over time (median and interquartile range over the
arenas) of both policies, one panel per k.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/failure_rate_policy.py \
        [--arenas 20] [--k 0.25 1] [--out failure_rate_vs_mixed.png]
"""

import argparse
import collections

import numpy as np

import mcswarm

WINDOW = 300        # ticks (3 s), the same window as the paper's mixed policy
LOW, HIGH = 0.5, 0.9  # failure rates at which the coefficient is 0 and the full 8
COEFFICIENT = 8.0   # points per m^3, the paper's


class FailureRateCohesion(mcswarm.CohesionPolicy):
    """Cohesion proportional to the recent failure rate of the robot's MAC."""

    name = "failure-rate"

    def __init__(self):
        # Per robot: (tick, payload frames sent, retransmissions) at its decisions in the window.
        self.history = collections.defaultdict(collections.deque)

    def weight(self, ctx):
        history = self.history[ctx.robot]
        sent, retransmitted = ctx.counters.payload_frames_sent, ctx.counters.retransmissions
        history.append((ctx.tick, sent, retransmitted))
        while history[0][0] < ctx.tick - WINDOW:
            history.popleft()
        _, sent_before, retransmitted_before = history[0]
        if sent == sent_before:
            return None  # nothing sent in the window: no evidence of a bad radio
        failure_rate = (retransmitted - retransmitted_before) / (sent - sent_before)
        share = min(1.0, max(0.0, (failure_rate - LOW) / (HIGH - LOW)))
        return COEFFICIENT * share if share > 0 else None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--arenas", type=int, default=20)
    parser.add_argument("--k", type=float, nargs="+", default=[0.25, 1.0])
    parser.add_argument("--out", default="failure_rate_vs_mixed.png")
    args = parser.parse_args()

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    policies = {"mixed": "mixed", "failure-rate": FailureRateCohesion}
    figure, axes = plt.subplots(1, len(args.k), figsize=(5 * len(args.k), 4), sharey=True, squeeze=False)
    print(f"median coverage [25th, 75th percentile] over {args.arenas} arenas")
    for axis, k in zip(axes[0], args.k):
        for label, policy in policies.items():
            coverage = np.array([mcswarm.run(policy=policy, k=k, seed=seed).coverage.to_numpy()
                                 for seed in range(1, args.arenas + 1)])
            q25, median, q75 = np.percentile(coverage, [25, 50, 75], axis=0)
            seconds = np.arange(1, coverage.shape[1] + 1)
            axis.plot(seconds, median, label=label)
            axis.fill_between(seconds, q25, q75, alpha=0.25)
            cells = "  ".join(f"{t} s {median[t - 1]:.3f} [{q25[t - 1]:.3f}, {q75[t - 1]:.3f}]" for t in (300, 600, 1200))
            print(f"k = {k:<5} {label:<13} {cells}")
        axis.set_title(f"k = {k} /m")
        axis.set_xlabel("time (s)")
        axis.grid(alpha=0.3)
    axes[0][0].set_ylabel("coverage")
    axes[0][0].legend(loc="lower right")
    figure.suptitle(f"Cohesion by MAC failure rate vs mixed criticality ({args.arenas} arenas)")
    figure.tight_layout()
    figure.savefig(args.out, dpi=120)
    print(f"figure: {args.out}")


if __name__ == "__main__":
    main()
