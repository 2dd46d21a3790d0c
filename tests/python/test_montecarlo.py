# The Monte Carlo study from Python, thinly: run a tiny study, resume it, load its records.
import pytest

import ezlift
import ezlift.montecarlo as mc


def test_tiny_study_in_process_and_with_worker_processes(tmp_path, ezlift_binary):
    p = mc.protocol(zones=[2], scenarios=2, budgets=["200", "400"], iterations=True, filter_budget=400)
    report = mc.run(tmp_path / "a", p)
    assert report["trials_total"] == 2 and report["trials_run"] == 2 and report["failed_units"] == 0
    again = mc.run(tmp_path / "a", p)
    assert again["trials_run"] == 0 and again["trials_already_done"] == 2
    study = mc.load(tmp_path / "a")
    assert study.protocol == p and study.shard == "0/1"
    assert len(study.trials) == 2 and len(study.filters) == 2
    assert all(t["planner"] == "rrtstar" and t["checker"] == "analytic" for t in study.trials)
    assert "rrtstar" in study.summary_table and study.summary_csv.count("\n") >= 2
    # Each unit in a fresh `ezlift` process (reproducible from its seed): the same records.
    report = mc.run(tmp_path / "b", p, jobs=2, program=ezlift_binary)
    assert report["trials_run"] == 2 and report["failed_units"] == 0
    b = mc.load(tmp_path / "b")
    key = lambda t: (t["zones"], t["scenario"])  # noqa: E731
    assert [t["zones"] for t in sorted(b.trials, key=key)] == [t["zones"] for t in sorted(study.trials, key=key)]


def test_reference_runs_first_then_trials(tmp_path):
    p = mc.protocol(zones=[2], scenarios=2, budgets=["200"], iterations=True, filter_budget=400)
    first = mc.run(tmp_path / "r", p, reference_runs_only=True)
    assert first["filters_run"] == 2 and first["trials_run"] == 0 and first["trials_deferred"] == 2
    assert len(mc.load(tmp_path / "r").trials) == 0
    then = mc.run(tmp_path / "r", p)
    assert then["filters_run"] == 0 and then["trials_run"] == 2 and then["trials_deferred"] == 0


def test_study_errors(tmp_path):
    with pytest.raises(ezlift.InputError, match="zones"):
        mc.run(tmp_path / "x", mc.protocol(zones=[], budgets=["1"]))
    with pytest.raises(ezlift.InputError, match="jobs"):
        mc.run(tmp_path / "x", mc.protocol(zones=[2], budgets=["1"]), jobs=2)
    with pytest.raises(ezlift.InputError):
        mc.load(tmp_path / "missing")


def test_thread_counts_side_by_side(tmp_path):
    p = mc.protocol(zones=[2], scenarios=1, budgets=["200"], iterations=True, filter_budget=400,
                    planners=["rrtconnect"], filter_planner="rrtconnect", threads=(1, 2))
    assert p["threads"] == [1, 2] and "threads" not in mc.protocol(zones=[2], budgets=["1"])
    report = mc.run(tmp_path / "t", p)
    assert report["trials_run"] == 2 and report["failed_units"] == 0
    study = mc.load(tmp_path / "t")
    assert study.protocol == p
    assert sorted(t.get("threads", 1) for t in study.trials) == [1, 2]
    assert "rrtconnect:t2" in study.summary_table
    with pytest.raises(ezlift.InputError, match="threads"):
        mc.run(tmp_path / "x", mc.protocol(zones=[2], budgets=["1"], threads=(2,)))  # rrtstar takes 1
