# Risk from Python (docs/risk.md): the risk block of plans, range_scale, max_risk, path_risk, errors.
import json

import pytest

import ezlift

pytestmark = pytest.mark.filterwarnings("ignore:OMPL seeds its generators once per process")


def uncertain(sigma=0.1):
    d = json.loads(ezlift.default_scenario().to_json())
    for z in d["zones"]:
        z["range_sigma"] = sigma
    return ezlift.Scenario.from_json(json.dumps(d))


def test_risk_block_range_scale_and_path_risk():
    s = ezlift.default_scenario()
    r = ezlift.plan(s, iterations=1500, range_scale=1.2)
    assert r.solved
    risk = r.risk
    assert risk["margin"] >= 1.2 and risk["engagement_probability"] is None
    assert len(risk["zone_margins"]) == len(s.zones)
    assert json.loads(r.to_json())["range_scale"] == 1.2
    again = ezlift.path_risk(s, r)
    assert abs(again["margin"] - risk["margin"]) <= 1e-3 * risk["margin"]


def test_max_risk_meets_its_bound():
    s = uncertain(0.1)
    r = ezlift.plan(s, iterations=2000, max_risk=0.05)
    assert r.solved, r.message
    assert r.risk["engagement_probability"] <= 0.05
    assert json.loads(r.to_json())["max_risk"] == 0.05


def test_risk_errors():
    s = ezlift.default_scenario()
    with pytest.raises(ezlift.InputError) as e:
        ezlift.plan(s, time=0.1, range_scale=0.0)
    assert e.value.field == "range_scale"
    with pytest.raises(ezlift.InputError) as e:
        ezlift.plan(s, time=0.1, max_risk=0.05)
    assert e.value.field == "max_risk" and "range_sigma" in e.value.reason
    with pytest.raises(ezlift.InputError) as e:
        ezlift.plan(uncertain(), time=0.1, max_risk=1.5)
    assert e.value.field == "max_risk"
    d = json.loads(s.to_json())
    d["zones"][0]["range_sigma"] = -1
    with pytest.raises(ezlift.InputError, match="range_sigma"):
        ezlift.Scenario.from_json(json.dumps(d))


def test_risk_sweep_from_python(tmp_path, ezlift_binary):
    r = ezlift.risk.run(tmp_path / "sweep", ezlift.default_scenario(), scales=[1.0, 1.2], time=0.2,
                        program=ezlift_binary)
    assert r["levels"] == 2
    front = ezlift.risk.load(tmp_path / "sweep")
    assert front["kind"] == "scales" and [l["level"] for l in front["levels"]] == [1.0, 1.2]
    for l in front["levels"]:
        if l["solved"]:
            assert l["margin"] >= l["level"] * (1 - 1e-4)
    again = ezlift.risk.run(tmp_path / "sweep", ezlift.default_scenario(), scales=[1.0, 1.2], time=0.2,
                            program=ezlift_binary)
    assert again["resumed_levels"] == 2
    with pytest.raises(ezlift.InputError):
        ezlift.risk.run(tmp_path / "other", ezlift.default_scenario(), program=ezlift_binary)
