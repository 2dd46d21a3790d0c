"""Monte Carlo studies from Python, thinly (docs/montecarlo.md; `ezlift montecarlo`).

    import ezlift.montecarlo as mc
    p = mc.protocol(zones=[4], scenarios=2, budgets=["300"], iterations=True)
    report = mc.run("study", p)            # or program="/path/to/ezlift": one process per unit
    study = mc.load("study")               # .protocol, .trials (dicts), .summary_table, ...
"""

from collections import namedtuple as _namedtuple
import json as _json

from . import _ezlift

Study = _namedtuple("Study", ["protocol", "shard", "trials", "filters", "summary_table", "summary_csv"])
Study.__doc__ = ("A study directory's checked records: protocol (dict), shard ('i/n'), trials and "
                 "filters (lists of dicts, one per line of trials.jsonl / filter.jsonl), and the "
                 "summary `ezlift montecarlo summary` prints (table text, CSV text).")


def protocol(zones, budgets, planners=("rrtstar",), checkers=("analytic",), scenarios=50, iterations=False,
             seed=1, filter_budget=None, filter_planner="connect-rrtstar", max_error=1e-3,
             feasibility="any_solved", threads=(1,)):
    """A study protocol as a dict (the "protocol" object of DIR/protocol.json), with the
    defaults of `ezlift montecarlo`: budgets are seconds, or iterations with iterations=True
    (deterministic); the feasibility reference run gets 10 s or 5000 iterations unless
    filter_budget says otherwise. Budgets are kept as written (strings): they key the results.
    feasibility="any_solved" counts a scenario solved by the reference run or by any trial
    (every trial is planned); "reference" only those the reference run solves (the paper's).
    threads: thread counts per trial (PlanOptions.threads, each >= 1; K > 1 only with
    connect-rrtstar and rrtconnect), a study dimension like planners."""
    if feasibility not in ("any_solved", "reference"):
        raise ValueError('feasibility must be "any_solved" or "reference"')
    p = {
        "zones": [int(n) for n in zones],
        "scenarios": int(scenarios),
        "budgets": [str(b) for b in budgets],
        "budget_unit": "iterations" if iterations else "seconds",
        "planners": list(planners),
        "checkers": list(checkers),
        "seed": int(seed),
        "filter_budget": str(filter_budget) if filter_budget is not None else ("5000" if iterations else "10"),
        "filter_planner": filter_planner,
        "max_error": float(max_error),
    }
    if feasibility == "any_solved":
        p["feasibility"] = "any_solved"
    if [int(k) for k in threads] != [1]:
        p["threads"] = [int(k) for k in threads]
    return p


def run(dir, protocol, jobs=1, shard="0/1", program=None, reference_runs_only=False):
    """Runs (or resumes) `protocol` (a dict as protocol() returns, or its JSON text)
    into the study directory `dir`, as `ezlift montecarlo` does. program=None runs every unit in
    this process (jobs=1; only the first plan of a process follows its seed); program = the path
    of the `ezlift` binary runs each unit in a fresh process (`jobs` at a time), reproducibly.
    reference_runs_only=True runs only the feasibility reference runs and leaves the trials
    (report["trials_deferred"]) for a later run without it, as `--reference-runs-only` does.
    Returns the run's report as a dict (trials_run, trials_already_done, failed_units, ...)."""
    text = protocol if isinstance(protocol, str) else _json.dumps(protocol)
    return _ezlift._run_study(text, dir, jobs, shard, program, bool(reference_runs_only))


def load(dir):
    """The checked records and the summary of a study directory (an ezlift.montecarlo.Study)."""
    protocol, shard, trials, filters, table, csv = _ezlift._read_study(dir)
    return Study(_json.loads(protocol), shard, [_json.loads(t) for t in trials],
                 [_json.loads(f) for f in filters], table, csv)
