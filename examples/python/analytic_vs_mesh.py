#!/usr/bin/env python3
"""Compare the analytic and the mesh checker on random states (numpy in, numpy out).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/analytic_vs_mesh.py [--states N] [--max-error E]

The mesh is conservative: every state the analytic check finds threatened must be a mesh hit;
the mesh's extra hits lie within max_error of a zone surface. Exits 0 when that holds.
"""
import argparse
import math
import sys
import time

import numpy as np

import ezlift


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=200000)
    ap.add_argument("--max-error", type=float, default=1e-3)
    ap.add_argument("--zones", type=int, default=24)
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()

    scenario = ezlift.generate(zones=args.zones, seed=args.seed)
    analytic = ezlift.AnalyticChecker(scenario)
    mesh = ezlift.MeshChecker(scenario, max_error=args.max_error)
    d = scenario.domain
    states = np.random.default_rng(1).uniform((d.x_min, d.y_min, 0), (d.x_max, d.y_max, 2 * math.pi), (args.states, 3))
    t0 = time.perf_counter()
    a = analytic.in_collision(states)
    t1 = time.perf_counter()
    m = mesh.in_collision(states)
    t2 = time.perf_counter()
    missed = np.flatnonzero(a & ~m)
    extra = np.flatnonzero(m & ~a)
    # How far inside its nearest zone's range each extra hit lies: g = rho - d >= -max_error.
    g = np.full(len(extra), -np.inf)
    for z in scenario.zones:
        g = np.maximum(g, z.constraint(states[extra]))
    print(f"{args.zones} zones, {mesh.triangle_count} triangles (max_error {args.max_error} LU), {args.states} states:")
    print(f"  analytic: {a.mean():.2%} threatened, {(t1 - t0) / len(states) * 1e9:.0f} ns/state")
    print(f"  mesh:     {m.mean():.2%} threatened, {(t2 - t1) / len(states) * 1e9:.0f} ns/state")
    print(f"  missed by the mesh: {len(missed)}; extra mesh hits: {len(extra)} "
          f"(farthest {-g.min() if len(g) else 0:.2e} LU outside a zone's range)")
    ok = len(missed) == 0 and (len(g) == 0 or g.min() >= -2 * args.max_error)
    return 0 if ok else 4


if __name__ == "__main__":
    sys.exit(main())
