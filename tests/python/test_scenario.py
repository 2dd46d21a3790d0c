# Scenarios and zones from Python: the built-in and generated scenarios, JSON round trips, the
# model-independent zone interface, and every error as ezlift.InputError "FILE: FIELD: REASON".
import copy
import json
import math
import pickle
import subprocess

import numpy as np
import pytest

import ezlift


def test_default_scenario_is_the_cli_default(data_dir):
    s = ezlift.default_scenario()
    assert len(s.zones) == 16
    assert s.start == (0.0, 0.0, 0.0)
    assert s.goal.position == (1.0, 1.0) and s.goal.heading == 0.0
    assert (s.vehicle.speed, s.vehicle.turn_radius) == (1.0, 0.1)
    assert (s.domain.x_min, s.domain.x_max, s.domain.y_min, s.domain.y_max) == (0, 1, 0, 1)
    from_file = ezlift.load_scenario(data_dir / "default_scenario.json")
    assert from_file.to_json() == s.to_json()
    assert "Scenario(zones=16" in repr(s)


def test_json_round_trip_is_bit_exact(tmp_path):
    s = ezlift.generate(zones=24, seed=7)
    text = s.to_json()
    assert ezlift.Scenario.from_json(text).to_json() == text
    s.save(tmp_path / "s.json")
    assert (tmp_path / "s.json").read_text() == text
    assert ezlift.load_scenario(str(tmp_path / "s.json")).to_json() == text
    assert copy.deepcopy(s).to_json() == text
    assert pickle.loads(pickle.dumps(s)).to_json() == text  # e.g. to multiprocessing workers
    assert pickle.loads(pickle.dumps(s.zones[3])).to_json() == s.zones[3].to_json()


def test_generate_matches_the_cli(ezlift_binary):
    out = subprocess.run([ezlift_binary, "generate", "--zones", "24", "--seed", "7"], check=True,
                         capture_output=True, text=True).stdout
    assert ezlift.generate(24, seed=7).to_json() + "\n" == out


def test_zones_through_the_model_independent_interface():
    z = ezlift.default_scenario().zones[0]
    assert z.model == "cardioid"
    assert set(z.parameters) == {"r_max", "r_min"}
    assert z.max_range == z.parameters["r_max"] and z.min_range == z.parameters["r_min"]
    alpha = np.linspace(-math.pi, math.pi, 101)
    rho = z.range(alpha)
    assert rho.shape == (101,)
    np.testing.assert_allclose(rho, z.min_range + (z.max_range - z.min_range) * (1 - np.cos(alpha)) / 2, atol=1e-15)
    assert z.range(math.pi) == pytest.approx(z.max_range)
    # A zone from its fields, and from its JSON object, through the scenario reader.
    w = ezlift.Zone((0.5, 0.25), r_max=0.2, r_min=0.05)
    assert w.center == (0.5, 0.25) and w.parameters == {"r_max": 0.2, "r_min": 0.05}
    assert ezlift.Zone.from_json(w.to_json()).to_json() == w.to_json()
    assert ezlift.Zone.from_json(json.loads(w.to_json())).parameters == w.parameters
    assert "model='cardioid'" in repr(w) and "r_max=0.2" in repr(w)
    # contains / constraint agree: threatened iff g >= 0; the centre is inside.
    states = np.random.default_rng(3).uniform([0.2, 0.0, 0.0], [0.8, 0.5, 2 * math.pi], (2000, 3))
    np.testing.assert_array_equal(w.contains(states), w.constraint(states) >= 0)
    assert w.contains([[0.5, 0.25, 1.0]])[0]


def test_editing_a_scenario():
    s = ezlift.default_scenario()
    s.zones = s.zones[:3] + [ezlift.Zone((0.5, 0.5), r_max=0.1)]
    s.start = (0.0, 0.0, 0.5)
    s.goal = ezlift.Goal((1.0, 0.9), heading=None)
    s.vehicle.turn_radius = 0.05
    s.domain.x_max = 1.5
    s.validate()
    t = ezlift.Scenario.from_json(s.to_json())
    assert len(t.zones) == 4 and t.goal.heading is None and t.vehicle.turn_radius == 0.05
    assert t.domain.x_max == 1.5 and t.start == (0.0, 0.0, 0.5)
    built = ezlift.Scenario(domain=ezlift.Domain(0, 2, 0, 1), start=(0.1, 0.1, 0), goal=ezlift.Goal((1.9, 0.9)),
                            zones=[ezlift.Zone((1, 0.5), r_max=0.2)])
    built.validate()


def test_bad_files_name_file_field_and_reason(tmp_path):
    with pytest.raises(ezlift.InputError) as e:
        ezlift.load_scenario(tmp_path / "missing.json")
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(tmp_path / "missing.json") and e.value.field == "(file)"
    assert str(e.value).startswith(str(tmp_path / "missing.json") + ": (file): ")
    bad = json.loads(ezlift.default_scenario().to_json())
    bad["zones"][3]["r_max"] = -1
    (tmp_path / "bad.json").write_text(json.dumps(bad))
    with pytest.raises(ezlift.InputError, match=r"bad\.json: zones\[3\]\.r_max: "):
        ezlift.load_scenario(tmp_path / "bad.json")
    with pytest.raises(ezlift.InputError) as e:
        ezlift.Scenario.from_json("{", source="text")
    assert e.value.file == "text" and e.value.field == "(json)"
    with pytest.raises(ezlift.InputError, match="zone.r_max"):
        ezlift.Zone((0, 0), r_max=-1)
    with pytest.raises(ezlift.InputError, match="zone.model"):
        ezlift.Zone((0, 0), model="no-such-model", r_max=0.1)
    with pytest.raises(ezlift.InputError, match="<argument>: zone: invalid JSON at byte \d+"):
        ezlift.Zone.from_json("{")
    with pytest.raises(ezlift.InputError, match="zone: expected a JSON object"):
        ezlift.Zone.from_json("[1]")
    # Valid syntax the strict reader refuses is an InputError naming the field, not nlohmann's error.
    with pytest.raises(ezlift.InputError, match=r"<argument>: zone\.r_max: number out of range of a double"):
        ezlift.Zone.from_json('{"center": [0, 0], "r_max": 1e400}')
    with pytest.raises(ezlift.InputError, match="center"):
        ezlift.Zone((0, float("nan")), r_max=0.1)
    with pytest.raises(ezlift.InputError, match="zones"):
        ezlift.generate(zones=-1)
    with pytest.raises(ezlift.InputError, match="start"):
        s = ezlift.default_scenario()
        s.start = (5, 5, 0)
        s.validate()
    with pytest.raises(ezlift.InputError, match="start"):
        ezlift.default_scenario().start = (0, 0)
    with pytest.raises(ezlift.InputError, match="path"):
        ezlift.load_scenario(42)
