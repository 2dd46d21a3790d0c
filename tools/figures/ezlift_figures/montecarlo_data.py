"""Reading and summarising `ezlift montecarlo`'s DIR/trials.jsonl (plain Python, no matplotlib).

Each line is one JSON object with at least: zones (N), planner, checker, feasible (bool),
budgets ({budget string as given on the command line: {"solved": bool, "length": number|null}}).
Success rates are over the feasible trials; mean lengths over the solved feasible trials.
"""

import json
import math
import os
import sys
from collections import OrderedDict

from .errors import FigureInputError

#: (budget s, low %, high %): the success ranges reported in the paper's text (Wolek et al. 2024,
#: Sec. 4, RRT*, N in {4, 8, 20, 24}); the text gives no per-N values.
PAPER_SUCCESS_RANGES = ((5.0, 85.4, 99.0), (120.0, 96.8, 99.6), (160.0, 100.0, 100.0))


def budget_unit(trials):
    """"seconds" or "iterations": protocol.budget_unit of DIR/protocol.json beside the trials
    file (written by `ezlift montecarlo`); "seconds" when there is none."""
    directory = trials if os.path.isdir(trials) else os.path.dirname(os.path.abspath(trials))
    proto = os.path.join(directory, "protocol.json")
    if not os.path.exists(proto):
        return "seconds"
    try:
        with open(proto, encoding="utf-8") as f:
            unit = json.load(f)["protocol"]["budget_unit"]
    except (OSError, ValueError, KeyError, TypeError):
        raise FigureInputError(proto, "protocol.budget_unit", "cannot read the study's budget unit") from None
    if unit not in ("seconds", "iterations"):
        raise FigureInputError(proto, "protocol.budget_unit", 'must be "seconds" or "iterations"')
    return unit


def load_trials(trials):
    """Trials from a trials.jsonl file (or a directory holding one). A truncated or corrupt
    *last* line (a trial in flight when a run was killed) is skipped with a note on stderr; any
    other bad line is an error."""
    src = os.path.join(trials, "trials.jsonl") if os.path.isdir(trials) else trials
    try:
        with open(src, "r", encoding="utf-8") as f:
            lines = f.read().split("\n")
    except FileNotFoundError:
        raise FigureInputError(src, "(file)", "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise FigureInputError(src, "(file)", f"cannot read: {getattr(e, 'strerror', None) or e}") from None
    numbered = [(i + 1, l) for i, l in enumerate(lines) if l.strip()]
    out = []
    for pos, (lineno, line) in enumerate(numbered):
        try:
            t = json.loads(line)
            out.append(_check_trial(src, lineno, t))
        except (json.JSONDecodeError, FigureInputError) as e:
            if pos == len(numbered) - 1 and isinstance(e, json.JSONDecodeError):
                print(f"ezlift figures: {src}: line {lineno}: incomplete last trial skipped", file=sys.stderr)
                continue
            if isinstance(e, FigureInputError):
                raise
            raise FigureInputError(src, f"line {lineno}", f"not a JSON object ({e.msg})") from None
    if not out:
        raise FigureInputError(src, "(file)", "no trials")
    return out


def _check_trial(src, lineno, t):
    where = f"line {lineno}"
    if not isinstance(t, dict):
        raise FigureInputError(src, where, "not a JSON object")
    for key in ("zones", "planner", "checker", "feasible", "budgets"):
        if key not in t:
            raise FigureInputError(src, f"{where}: {key}", "missing")
    if isinstance(t["zones"], bool) or not isinstance(t["zones"], int) or t["zones"] < 0:
        raise FigureInputError(src, f"{where}: zones", "must be a non-negative integer")
    if not isinstance(t["feasible"], bool):
        raise FigureInputError(src, f"{where}: feasible", "must be true or false")
    if not isinstance(t["budgets"], dict):
        raise FigureInputError(src, f"{where}: budgets", "must be an object")
    threads = t.get("threads", 2)  # absent: 1 (ezlift montecarlo --threads); written only when K != 1
    if isinstance(threads, bool) or not isinstance(threads, int) or not 2 <= threads <= 256:
        raise FigureInputError(src, f"{where}: threads", "must be an integer in [2, 256] (absent: 1)")
    for b, r in t["budgets"].items():
        try:
            bv = float(b)
        except ValueError:
            bv = float("nan")
        if not (math.isfinite(bv) and bv > 0):
            raise FigureInputError(src, f"{where}: budgets", f"key {json.dumps(b)} is not a budget in seconds")
        if not isinstance(r, dict) or not isinstance(r.get("solved"), bool):
            raise FigureInputError(src, f"{where}: budgets.{b}.solved", "must be true or false")
        length = r.get("length")
        if r["solved"] and (isinstance(length, bool) or not isinstance(length, (int, float))
                            or not math.isfinite(length)):
            raise FigureInputError(src, f"{where}: budgets.{b}.length", "a solved budget needs a finite length")
    return t


def summarize(trials):
    """{(planner or planner:tK, checker, N): {"budgets": [s...], "success": [%...], "mean_length": [LU or nan],
    "feasible": count}}: success over feasible trials, mean length over the solved ones."""
    groups = OrderedDict()
    # A thread count K != 1 is a configuration of its own, "PLANNER:tK" (as in `ezlift montecarlo summary`).
    label = lambda t: str(t["planner"]) + (f":t{t['threads']}" if t.get("threads", 1) != 1 else "")  # noqa: E731
    for t in sorted(trials, key=lambda t: (label(t), str(t["checker"]), t["zones"])):
        groups.setdefault((label(t), str(t["checker"]), t["zones"]), []).append(t)
    out = OrderedDict()
    for key, ts in groups.items():
        feasible = [t for t in ts if t["feasible"]]
        budgets = sorted({b for t in ts for b in t["budgets"]}, key=float)
        succ, mean = [], []
        for b in budgets:
            rows = [t["budgets"].get(b, {"solved": False, "length": None}) for t in feasible]
            solved = [r for r in rows if r["solved"]]
            succ.append(100.0 * len(solved) / len(feasible) if feasible else float("nan"))
            mean.append(sum(r["length"] for r in solved) / len(solved) if solved else float("nan"))
        out[key] = {"budgets": [float(b) for b in budgets], "success": succ, "mean_length": mean,
                    "feasible": len(feasible), "trials": len(ts)}
    return out
