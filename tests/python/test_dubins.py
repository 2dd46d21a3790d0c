# ezlift's Dubins solver and control paths from Python.
import math

import numpy as np
import pytest

import ezlift


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_shortest_path_reaches_the_goal():
    rng = np.random.default_rng(1)
    for _ in range(200):
        a, b = rng.uniform((-1, -1, -7), (1, 1, 7), (2, 3))
        p = ezlift.dubins_shortest(a, b, 0.3)
        assert p.word in {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"}
        assert p.length == pytest.approx(sum(p.lengths), abs=1e-12)
        assert min(q.length for q in ezlift.dubins_all(a, b, 0.3)) == p.length
        end = p.end
        assert math.hypot(end[0] - b[0], end[1] - b[1]) < 1e-9 and abs(wrap(end[2] - b[2])) < 1e-9
        c = p.to_control_path()
        assert c.length == pytest.approx(p.length, abs=1e-12)
        assert np.allclose(c.end[:2], b[:2], atol=1e-9)
    d = ezlift.dubins_distance(rng.uniform(-1, 1, (50, 3)), rng.uniform(-1, 1, (50, 3)), 0.3)
    assert d.shape == (50,) and np.all(d >= 0)


def test_sampling_at_times():
    p = ezlift.dubins_shortest((0, 0, 0), (1, 1, math.pi / 2), 0.2)
    s = p.sample(101, speed=2.0)
    assert s.shape == (101, 4)
    assert s[0, 0] == 0 and s[-1, 0] == pytest.approx(p.length / 2.0)
    assert np.all(np.diff(s[:, 0]) > 0)
    np.testing.assert_allclose(s[0, 1:], [0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(s[-1, 1:3], [1, 1], atol=1e-9)
    # Unit speed along the path: consecutive samples are at most the arc step apart.
    step = np.hypot(np.diff(s[:, 1]), np.diff(s[:, 2]))
    assert np.all(step <= p.length / 100 + 1e-12)
    np.testing.assert_allclose(p.states_at([0.0, p.length]), [p.start, p.end], atol=1e-12)


def test_free_heading_and_control_paths():
    p = ezlift.dubins_shortest_to_point((0, 0, 0), (0.5, 0.8), 0.1)
    assert np.allclose(p.end[:2], (0.5, 0.8), atol=1e-9)
    c = ezlift.ControlPath((0, 0, 0), 0.1, [("L", math.pi * 0.05), ("S", 0.3), (-1, 0.1)])
    assert c.segments == [("L", math.pi * 0.05), ("S", 0.3), ("R", 0.1)]
    assert c.waypoints.shape == (4, 3)
    np.testing.assert_allclose(c.waypoints[1], c.states_at([math.pi * 0.05])[0], atol=1e-15)
    np.testing.assert_allclose(c.waypoints[1], (0.1, 0.1, math.pi / 2), atol=1e-12)
    assert c.sample(5).shape == (5, 4)


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError):
        ezlift.dubins_shortest((0, 0, 0), (1, 1, 0), 0.0)
    with pytest.raises(ValueError):
        ezlift.dubins_shortest((0, 0, 0), (1, 1, 0), -1)
    with pytest.raises(ezlift.InputError, match="goal: entry 1 is not finite"):
        ezlift.dubins_shortest((0, 0, 0), (1, math.nan, 0), 0.1)
    with pytest.raises(ezlift.InputError, match="start: expected 3 numbers"):
        ezlift.dubins_shortest((0, 0), (1, 1, 0), 0.1)
    with pytest.raises(ezlift.InputError, match=r"segments\[0\]"):
        ezlift.ControlPath((0, 0, 0), 0.1, [("X", 1.0)])
    with pytest.raises(ezlift.InputError, match=r"segments\[1\]"):
        ezlift.ControlPath((0, 0, 0), 0.1, [("L", 1.0), ("S", -1.0)])
    with pytest.raises(ezlift.InputError, match="n"):
        ezlift.ControlPath((0, 0, 0), 0.1, [("S", 1.0)]).sample(0)
    with pytest.raises(ezlift.InputError, match="speed"):
        ezlift.ControlPath((0, 0, 0), 0.1, [("S", 1.0)]).sample(3, speed=0)
