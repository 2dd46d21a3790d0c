"""The length-versus-risk sweep from Python, thinly (docs/risk.md; `ezlift risk`).

    import ezlift, ezlift.risk as risk
    risk.run("sweep", ezlift.default_scenario(), scales=[0.8, 1, 1.2], program="build/bin/ezlift")
    front = risk.load("sweep")        # the dict of DIR/pareto.json: .["levels"], ["pareto_front"], ...
"""

import json as _json
import os as _os

from . import _ezlift


def run(dir, scenario, scales=None, max_risks=None, program=None, planner="connect-rrtstar", checker="analytic",
        max_error=1e-3, time=1.0, runs=1, jobs=1, seed=1):
    """Runs (or resumes) a sweep into `dir` as `ezlift risk` does: give exactly one of scales
    (range scales > 0) and max_risks (engagement probability bounds in (0, 1)). Each run is
    `ezlift plan` in a process of its own, so `program` must be the path of the `ezlift` binary.
    Returns {"levels", "resumed_levels", "pareto_front"}; the results are in load(dir)."""
    if (scales is None) == (max_risks is None):
        raise _ezlift.InputError("<argument>", "scales", "give exactly one of scales and max_risks")
    if program is None:
        raise _ezlift.InputError("<argument>", "program", "the path of the ezlift binary is needed (each run is `ezlift plan`)")
    kind, levels = ("scales", scales) if scales is not None else ("max_risks", max_risks)
    return _ezlift._run_risk_sweep(scenario, kind, [float(v) for v in levels], planner, checker, float(max_error),
                                   float(time), int(runs), int(jobs), int(seed), dir, program)


def load(dir):
    """DIR/pareto.json of a finished sweep, as a dict."""
    with open(_os.path.join(_os.fspath(dir), "pareto.json")) as f:
        return _json.load(f)
