#!/usr/bin/env python3
"""Batch-query a grid of states at one heading and draw that slice of the lifted space.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/heading_slice.py [FIGURE.png] [--psi RAD] [--grid N]

An engagement zone's threat depends on the heading: on the slice psi = const each zone is a
cardioid-shaped region, not a disc. One in_collision call answers the whole N x N grid (the GIL
released while it runs). Exits 0 when every answer equals the zones' own definition.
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
    ap.add_argument("figure", nargs="?", default="heading_slice.png")
    ap.add_argument("--psi", type=float, default=math.pi / 4)
    ap.add_argument("--grid", type=int, default=400)
    args = ap.parse_args()

    scenario = ezlift.default_scenario()
    checker = ezlift.AnalyticChecker(scenario)
    d = scenario.domain
    xs = np.linspace(d.x_min, d.x_max, args.grid)
    ys = np.linspace(d.y_min, d.y_max, args.grid)
    X, Y = np.meshgrid(xs, ys)
    states = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, args.psi)])
    hit = checker.in_collision(states).reshape(X.shape)

    # The same slice from the zones' definition: d <= rho(psi - lambda).
    expected = np.zeros(X.size, bool)
    for z in scenario.zones:
        expected |= z.contains(states)
    agree = np.array_equal(hit.ravel(), expected)
    print(f"psi = {args.psi:.3f} rad: {hit.mean():.1%} of the {X.size} grid states threatened; "
          f"equal to the zones' definition: {agree}")

    fig, ax = plt.subplots(figsize=(6, 6))
    ax.imshow(hit, origin="lower", extent=(d.x_min, d.x_max, d.y_min, d.y_max), cmap="Reds", alpha=0.8)
    for z in scenario.zones:
        ax.plot(*z.center, "k.", ms=3)
    ax.arrow(0.05, 0.05, 0.08 * math.cos(args.psi), 0.08 * math.sin(args.psi), width=0.006, color="tab:blue")
    ax.set_xlabel("x (LU)")
    ax.set_ylabel("y (LU)")
    ax.set_title(f"threatened states at heading psi = {args.psi:.2f} rad")
    fig.savefig(args.figure, dpi=100)
    print("figure ->", args.figure)
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
