#!/usr/bin/env python3
"""The Python binding's overhead (docs/benchmarks.md, "Python bindings"); not run by ctest.

    PYTHONPATH=build/python /usr/bin/python3 tests/benchmarks/bench_python.py build [--rounds 3]

1. in_collision on 10^6 states at N = 24 (the C++ benchmark's scenario: generate(24, seed=7)),
   analytic and mesh, against bench_collision's AnalyticState/24 and MeshState/24 (ns per
   query); rounds interleave the C++ and the Python runs (the machine is shared). Two state sets,
   each against its C++ counterpart: 10^6 distinct uniform states (C++: AnalyticStateDistinct,
   2^20 states) and the C++ benchmark's pattern (4096 states cycled).
2. plan from Python against `ezlift plan` on the same seed and iteration budget: each in a fresh
   process, wall time of the process and the planner's own planning_s.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import ezlift


def cpp_ns(build, rounds):
    out = subprocess.run([os.path.join(build, "bin", "bench_collision"), "--benchmark_filter=^(Analytic|Mesh)State(Distinct)?/N:24/model:0$",
                          f"--benchmark_repetitions={rounds}", "--benchmark_min_time=0.3", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return {(k, w): [b["cpu_time"] for b in runs if b["name"] == k + ("Distinct" if w == "distinct" else "") + "/N:24/model:0"]
            for k in ("AnalyticState", "MeshState") for w in ("distinct", "cycled")}


def py_ns(checker, states, reps=3):
    best = math.inf
    for _ in range(reps):
        t0 = time.process_time()
        checker.in_collision(states)
        best = min(best, time.process_time() - t0)
    return best / len(states) * 1e9


def plan_wall(cmd, env=None):
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--iterations", type=int, default=3000)
    args = ap.parse_args()

    s = ezlift.generate(24, seed=7)
    checkers = {"AnalyticState": ezlift.AnalyticChecker(s), "MeshState": ezlift.MeshChecker(s)}
    rng = np.random.default_rng(1)
    distinct = rng.uniform((0, 0, 0), (1, 1, 2 * math.pi), (10**6, 3))
    cycled = np.tile(rng.uniform((0, 0, 0), (1, 1, 2 * math.pi), (4096, 3)), (245, 1))[:10**6]
    cpp = {(k, w): [] for k in checkers for w in ("distinct", "cycled")}
    py = {(k, w): [] for k in checkers for w in ("distinct", "cycled")}
    for _ in range(args.rounds):
        for k, v in cpp_ns(args.build, 3).items():
            cpp[k] += v
        for k, c in checkers.items():
            py[(k, "distinct")].append(py_ns(c, distinct))
            py[(k, "cycled")].append(py_ns(c, cycled))
    print("in_collision, N = 24, ns per state (min / median over rounds):")
    for k in checkers:
        for w in ("distinct", "cycled"):
            cmin, cmed = min(cpp[(k, w)]), statistics.median(cpp[(k, w)])
            pmin, pmed = min(py[(k, w)]), statistics.median(py[(k, w)])
            print(f"  {k:14s} {w:9s} C++ {cmin:7.1f} / {cmed:7.1f}   Python {pmin:7.1f} / {pmed:7.1f}   "
                  f"overhead {pmin / cmin - 1:+.1%} (min) {pmed / cmed - 1:+.1%} (median)")

    env = dict(os.environ)
    code = ("import sys, time, ezlift\n"
            "r = ezlift.plan(ezlift.default_scenario(), iterations=int(sys.argv[1]), seed=1)\n"
            "r.save(sys.argv[2]); print(r.planning_s)\n")
    walls = {"cli": [], "python": []}
    planning = []
    for _ in range(args.rounds):
        walls["cli"].append(plan_wall([os.path.join(args.build, "bin", "ezlift"), "plan", "--iterations", str(args.iterations),
                                       "--seed", "1", "--output", "/tmp/bench_python_cli.json", "--quiet"]))
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", code, str(args.iterations), "/tmp/bench_python_py.json"], check=True,
                             env=env, capture_output=True, text=True).stdout
        walls["python"].append(time.perf_counter() - t0)
        planning.append(float(out.strip().splitlines()[-1]))
    a, b = json.load(open("/tmp/bench_python_cli.json")), json.load(open("/tmp/bench_python_py.json"))
    same = a["segments"] == b["segments"] and a["collision_checks"] == b["collision_checks"]
    print(f"plan, default scenario, rrtstar, {args.iterations} iterations, seed 1 (process wall time, min / median):")
    print(f"  CLI    {min(walls['cli']):.3f} / {statistics.median(walls['cli']):.3f} s")
    print(f"  Python {min(walls['python']):.3f} / {statistics.median(walls['python']):.3f} s "
          f"(planning_s {min(planning):.3f} / {statistics.median(planning):.3f} s); same path: {same}, length {b['length']:.6f}")


if __name__ == "__main__":
    main()
