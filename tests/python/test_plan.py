# Planning and verification from Python: the same path file as `ezlift plan --output` for the
# same seed and iteration budget, results, the GIL released while planning, and error paths.
import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import ezlift

WALL_CLOCK_FIELDS = ("first_solution_s", "cost_history")
# Plans after the first of this process warn that OMPL was seeded by the first (tested below).
pytestmark = pytest.mark.filterwarnings("ignore:OMPL seeds its generators once per process")


def without_wall_clock(text):
    """The path file's text without the lines of its wall-clock fields (first_solution_s and the
    times of cost_history), which differ between any two runs; everything else is compared
    byte for byte. The cost history's lengths are kept."""
    d = json.loads(text)
    out, skip = [], False
    for line in text.splitlines():
        key = line.strip().split(":")[0].strip('"')
        if key == "first_solution_s":
            continue
        if key == "cost_history":
            skip = True
            out.append(line)
            continue
        if skip:
            if line.startswith(" ]"):
                skip = False
                out.append(line)
            continue
        out.append(line)
    return "\n".join(out), [c[1] for c in d["cost_history"]]


def run_python_plan(out, *args):
    """Plans in a fresh interpreter: OMPL seeds once per process, as the CLI does."""
    code = ("import sys, ezlift\n"
            "kw = eval(sys.argv[2])\n"
            "r = ezlift.plan(ezlift.default_scenario(), **kw)\n"
            "r.save(sys.argv[1])\n"
            "sys.exit(0 if r.solved else 3)\n")
    return subprocess.run([sys.executable, "-c", code, str(out), repr(dict(*args))], env=os.environ, check=False).returncode


@pytest.mark.parametrize("checker", ["analytic", "mesh"])
def test_same_path_file_as_the_cli(tmp_path, ezlift_binary, checker):
    """One search (threads=1): the whole file but its wall-clock fields, cost history included."""
    assert run_python_plan(tmp_path / "py.json", {"iterations": 1500, "seed": 5, "checker": checker,
                                                  "threads": 1}) == 0
    subprocess.run([ezlift_binary, "plan", "--iterations", "1500", "--seed", "5", "--checker", checker,
                    "--threads", "1", "--output", str(tmp_path / "cli.json"), "--quiet"], check=True)
    py_text = (tmp_path / "py.json").read_text()
    cli_text = (tmp_path / "cli.json").read_text()
    assert without_wall_clock(py_text) == without_wall_clock(cli_text)
    py, cli = json.loads(py_text), json.loads(cli_text)
    assert py["segments"] == cli["segments"] and py["length"] == cli["length"]
    assert py["collision_checks"] == cli["collision_checks"]
    assert ezlift.verify(ezlift.default_scenario(), tmp_path / "py.json").valid


def test_threads_same_path_file_as_the_cli(tmp_path, ezlift_binary):
    """threads=2 with iterations: the path (not the wall-clock fields) of `ezlift plan --threads 2`."""
    assert run_python_plan(tmp_path / "py.json", {"iterations": 400, "seed": 6, "threads": 2}) == 0
    subprocess.run([ezlift_binary, "plan", "--iterations", "400", "--seed", "6", "--threads", "2",
                    "--output", str(tmp_path / "cli.json"), "--quiet"], check=True)
    py, cli = (json.loads((tmp_path / f).read_text()) for f in ("py.json", "cli.json"))
    assert py["segments"] == cli["segments"] and py["length"] == cli["length"]
    assert py["collision_checks"] == cli["collision_checks"]
    assert py["threads"] == cli["threads"] == 2
    assert ezlift.verify(ezlift.default_scenario(), tmp_path / "py.json").valid


def test_plan_result():
    s = ezlift.default_scenario()
    r = ezlift.plan(s, planner="rrtstar", iterations=1500, seed=5)
    assert r.solved and bool(r) and r.message == ""
    assert r.length == pytest.approx(r.path.length, abs=1e-12) and 1.4 < r.length < 2.5
    assert r.planner == "rrtstar" and r.checker == "analytic" and r.seed == 5 and r.threads == 1
    # The default threads=0: one connect-rrtstar search per CPU this process may use.
    assert ezlift.plan(s, iterations=50).threads == min(256, len(os.sched_getaffinity(0)))
    assert r.segments == r.path.segments and r.state_checks > 0 and r.motion_checks > 0
    h = r.cost_history
    assert h.shape[1] == 3 and len(h) >= 1 and h[-1, 1] == pytest.approx(r.length)
    assert np.all(np.diff(h[:, 1]) <= 1e-12) and np.all(np.diff(h[:, 0]) >= 0)
    t = r.sample(300)
    assert t.shape == (300, 4) and t[-1, 0] == pytest.approx(r.length / s.vehicle.speed)
    np.testing.assert_allclose(t[0, 1:], s.start, atol=1e-12)
    np.testing.assert_allclose(t[-1, 1:3], s.goal.position, atol=1e-6)
    # The end is re-integrated: it may overshoot the corner goal by rounding (the verifier's 1e-9).
    assert not ezlift.AnalyticChecker(s).in_collision(t[:-1, 1:]).any()
    assert ezlift.verify(s, r).valid and ezlift.verify(s, r.path).valid and r.verification.valid
    assert json.loads(r.to_json())["status"] == "solved"
    assert "PlanResult(solved=True" in repr(r)


def test_later_plans_warn_about_the_seed():
    s = ezlift.default_scenario()
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        ezlift.plan(s, planner="rrtconnect", iterations=200, seed=11)
        ezlift.plan(s, planner="rrtconnect", iterations=200, seed=12)
    assert any(issubclass(x.category, RuntimeWarning) and "once per process" in str(x.message) for x in w)


def test_planning_releases_the_gil():
    from conftest import ran_during

    s = ezlift.default_scenario()
    result, concurrent = ran_during(lambda: ezlift.plan(s, time=0.3))
    assert result.solved and concurrent


def test_a_checker_object_and_a_free_goal_heading():
    s = ezlift.default_scenario()
    s.goal = ezlift.Goal((1.0, 1.0), heading=None)
    mesh = ezlift.MeshChecker(s, max_error=1e-2)
    r = ezlift.plan(s, planner="rrtconnect", checker=mesh, time=0.5)
    assert r.solved and r.checker == "mesh" and ezlift.verify(s, r).valid
    with pytest.raises(ezlift.InputError, match="checker: was built for another scenario"):
        ezlift.plan(ezlift.default_scenario(), checker=mesh, time=0.1)


def test_verify_path_files(tmp_path, ezlift_binary):
    s = ezlift.default_scenario()
    subprocess.run([ezlift_binary, "plan", "--iterations", "800", "--seed", "3", "--output", str(tmp_path / "p.json"),
                    "--quiet"], check=True)
    assert ezlift.verify(s, str(tmp_path / "p.json")).valid
    assert ezlift.load_path(tmp_path / "p.json").segments == [(x["turn"], x["length"]) for x in
                                                              json.loads((tmp_path / "p.json").read_text())["segments"]]
    d = json.loads((tmp_path / "p.json").read_text())
    d["segments"][0]["length"] += 0.05
    (tmp_path / "t.json").write_text(json.dumps(d))
    report = ezlift.verify(s, tmp_path / "t.json")
    assert not report.valid and report.problem_count >= 1 and report.problems
    d["status"] = "no_solution"
    (tmp_path / "n.json").write_text(json.dumps(d))
    with pytest.raises(ezlift.InputError, match=r"n\.json: status: "):
        ezlift.verify(s, tmp_path / "n.json")
    (tmp_path / "g.json").write_text("garbage")
    with pytest.raises(ezlift.InputError, match=r"g\.json: \(json\)"):
        ezlift.verify(s, tmp_path / "g.json")


def test_plan_errors():
    s = ezlift.default_scenario()
    with pytest.raises(ezlift.InputError, match="no-such-planner") as e:
        ezlift.plan(s, planner="no-such-planner", time=0.1)
    assert isinstance(e.value, ValueError) and e.value.field == "planner"
    with pytest.raises(ezlift.InputError, match="time: time and iterations are exclusive"):
        ezlift.plan(s, time=1, iterations=10)
    with pytest.raises(ezlift.InputError, match=r"time: must be a number of seconds in \(0, 1e6\]"):
        ezlift.plan(s, time=-1)
    with pytest.raises(ezlift.InputError, match="iterations"):
        ezlift.plan(s, iterations=0)
    with pytest.raises(ezlift.InputError, match="seed"):
        ezlift.plan(s, seed=-1, time=0.1)
    with pytest.raises(ezlift.InputError, match="checker"):
        ezlift.plan(s, checker="exact", time=0.1)
    for bad in (-1, 257, 10**9, 2**70):
        with pytest.raises(ezlift.InputError, match="threads: must be in") as e:
            ezlift.plan(s, threads=bad, iterations=10)
        assert e.value.field == "threads"
    with pytest.raises(ezlift.InputError, match="threads: only connect-rrtstar and rrtconnect"):
        ezlift.plan(s, planner="rrtstar", threads=2, iterations=10)
    for bad in (1.5, None, "2", True, False):  # False would have meant 0: all hardware threads
        with pytest.raises(TypeError, match="threads"):
            ezlift.plan(s, threads=bad, iterations=10)
    with pytest.raises(ezlift.InputError, match="no_such_param"):
        ezlift.plan(s, params={"no_such_param": 1}, time=0.1)
    inside = ezlift.default_scenario()
    inside.start = (*inside.zones[0].center, 0.0)
    with pytest.raises(ezlift.InputError, match="<scenario>: start"):
        ezlift.plan(inside, time=0.1)
    assert "rrtstar" in ezlift.planner_names()
