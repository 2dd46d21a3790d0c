#!/usr/bin/env python3
"""Plan the default scenario from Python and draw the plan view (zones, path, heading arrows).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plan_and_plot.py [FIGURE.png] [--iterations N]

Exits 0 when the path was found, passed the independent verifier and the figure was written.
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ezlift  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("figure", nargs="?", default="plan_and_plot.png")
    ap.add_argument("--iterations", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    scenario = ezlift.default_scenario()
    result = ezlift.plan(scenario, planner="rrtstar", iterations=args.iterations, seed=args.seed)
    if not result.solved:
        print("no path:", result.message, file=sys.stderr)
        return 3
    report = ezlift.verify(scenario, result)
    print(f"solved: length {result.length:.4f} LU, {len(result.segments)} segments, "
          f"{result.state_checks} state / {result.motion_checks} motion checks, verified: {report.valid}")

    fig, ax = plt.subplots(figsize=(6, 6))
    # Each zone's threat boundary for an aircraft flying straight at its centre (r_max) and away
    # from it (r_min): the range depends on the heading, rho(psi - lambda).
    t = np.linspace(0, 2 * math.pi, 200)
    for z in scenario.zones:
        cx, cy = z.center
        ax.fill(cx + z.max_range * np.cos(t), cy + z.max_range * np.sin(t), color="tab:red", alpha=0.15, lw=0)
        ax.plot(cx, cy, "x", color="tab:red", ms=4)
    txyp = result.sample(400)
    ax.plot(txyp[:, 1], txyp[:, 2], color="tab:blue", lw=2, label=f"rrtstar, {result.length:.3f} LU")
    every = txyp[::40]
    ax.quiver(every[:, 1], every[:, 2], np.cos(every[:, 3]), np.sin(every[:, 3]), color="tab:blue", scale=25, width=0.004)
    d = scenario.domain
    ax.set_xlim(d.x_min, d.x_max)
    ax.set_ylim(d.y_min, d.y_max)
    ax.set_aspect("equal")
    ax.set_xlabel("x (LU)")
    ax.set_ylabel("y (LU)")
    ax.set_title("ezlift from Python: default scenario")
    ax.legend(loc="upper left")
    fig.savefig(args.figure, dpi=100)
    print("figure ->", args.figure)
    return 0 if report.valid else 5


if __name__ == "__main__":
    sys.exit(main())
