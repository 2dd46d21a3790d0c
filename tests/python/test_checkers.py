# The collision checkers from Python: numpy batch queries against the zones' own definition,
# analytic vs mesh (the mesh is conservative), motion checks, input validation and threads.
import math
import threading

import numpy as np
import pytest

import ezlift

TWO_PI = 2 * math.pi


@pytest.fixture(scope="module")
def scenario():
    return ezlift.default_scenario()


@pytest.fixture(scope="module")
def analytic(scenario):
    return ezlift.AnalyticChecker(scenario)


@pytest.fixture(scope="module")
def mesh(scenario):
    return ezlift.MeshChecker(scenario, max_error=1e-3)


def random_states(n, seed, lo=(-0.05, -0.05, -1.0), hi=(1.05, 1.05, 7.0)):
    return np.random.default_rng(seed).uniform(lo, hi, (n, 3))


def test_in_collision_is_the_zones_and_the_domain(scenario, analytic):
    states = random_states(20000, 1)
    hit = analytic.in_collision(states)
    assert hit.dtype == np.bool_ and hit.shape == (20000,)
    inside_zone = np.zeros(len(states), bool)
    for z in scenario.zones:
        inside_zone |= z.contains(states)
    outside = (states[:, 0] < 0) | (states[:, 0] > 1) | (states[:, 1] < 0) | (states[:, 1] > 1)
    np.testing.assert_array_equal(hit, inside_zone | outside)
    assert 0.2 < hit.mean() < 0.9
    zone = analytic.zone_containing(states)
    assert zone.dtype == np.int32
    np.testing.assert_array_equal(zone >= 0, inside_zone)
    for i in np.flatnonzero(zone >= 0)[:200]:
        assert scenario.zones[zone[i]].contains(states[i:i + 1])[0]
    assert analytic.name == "analytic" and "16 zones" in repr(analytic)


def test_mesh_is_conservative_and_close_to_analytic(analytic, mesh):
    states = random_states(50000, 2, lo=(0, 0, 0), hi=(1, 1, TWO_PI))
    a = analytic.in_collision(states)
    m = mesh.in_collision(states)
    assert not np.any(a & ~m), "the mesh missed a state the analytic check finds in a zone"
    assert np.mean(m & ~a) < 0.01  # false hits only within max_error of a surface
    assert mesh.name == "mesh" and mesh.triangle_count > 0 and mesh.obstacle_count == 16


def test_inputs_are_validated(analytic):
    good = random_states(5, 3)
    for bad, what in [
        (good[:, :2], r"states: expected an \(n, 3\) array, got shape \(5, 2\)"),
        (good[0], r"states: expected an \(n, 3\) array, got shape \(3,\)"),
        (np.zeros((2, 3, 1)), r"got shape \(2, 3, 1\)"),
        (np.array([["a", "b", "c"]]), "expected real numbers, got dtype <U1"),
        (np.ones((2, 3), bool), "expected real numbers, got dtype bool"),
        (np.ones((2, 3), complex), "expected real numbers"),
        ([[0, 0, 0], [0.5, math.nan, 0]], r"states: row 1 is not finite \(0.5, nan, 0\)"),
        ([[0, 0, math.inf]], "row 0 is not finite"),
        ("states", "expected real numbers"),
        (None, "expected"),
    ]:
        with pytest.raises(ezlift.InputError, match=what) as e:
            analytic.in_collision(bad)
        assert isinstance(e.value, ValueError) and e.value.file == "<argument>" and e.value.field == "states"
    # Any real dtype and layout is taken: ints, float32, a transposed (non-contiguous) view, empty.
    np.testing.assert_array_equal(analytic.in_collision(good.astype(np.float32)),
                                  analytic.in_collision(good.astype(np.float32).astype(float)))
    assert analytic.in_collision([[0, 0, 0]]).tolist() == [False]
    assert analytic.in_collision(np.asfortranarray(good)).tolist() == analytic.in_collision(good).tolist()
    assert analytic.in_collision(good.T.copy().T[::2]).shape == (3,)
    assert analytic.in_collision(np.empty((0, 3))).shape == (0,)


def test_concurrent_queries_from_threads(analytic, mesh):
    states = random_states(40000, 4)
    expected = {c.name: c.in_collision(states) for c in (analytic, mesh)}
    results, errors = [], []

    def work(c):
        try:
            for _ in range(3):
                results.append((c.name, c.in_collision(states)))
        except Exception as e:  # pragma: no cover (reported below)
            errors.append(e)

    threads = [threading.Thread(target=work, args=(c,)) for c in (analytic, mesh, analytic, mesh)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 12
    for name, r in results:
        np.testing.assert_array_equal(r, expected[name])


def test_in_collision_releases_the_gil(mesh):
    from conftest import ran_during

    states = random_states(400000, 5)
    hit, concurrent = ran_during(lambda: mesh.in_collision(states))
    assert hit.shape == (400000,) and concurrent  # this thread ran while the batch was answered


def test_pieces_are_sound_against_dense_sampling(scenario, analytic, mesh):
    rng = np.random.default_rng(6)
    n = 600
    starts = rng.uniform((0.05, 0.05, 0), (0.95, 0.95, TWO_PI), (n, 3))
    turns = rng.integers(-1, 2, n)
    lengths = rng.uniform(0, 0.2, n)
    for checker in (analytic, mesh):
        hit = checker.pieces_in_collision(starts, turns, lengths)
        assert hit.shape == (n,) and 0 < hit.mean() < 1
        letters = ["L" if t == 1 else "S" if t == 0 else "R" for t in turns]
        np.testing.assert_array_equal(checker.pieces_in_collision(starts, letters, lengths), hit)
        # Every piece reported free is free at 200 exact states along it.
        for i in np.flatnonzero(~hit)[:150]:
            path = ezlift.ControlPath(starts[i], scenario.vehicle.turn_radius, [(letters[i], lengths[i])])
            samples = path.states_at(np.linspace(0, lengths[i], 200))
            assert not analytic.in_collision(samples).any()
    with pytest.raises(ezlift.InputError, match=r"turns\[0\]"):
        analytic.pieces_in_collision(starts[:1], [2], lengths[:1])
    with pytest.raises(ezlift.InputError, match=r"lengths\[0\]"):
        analytic.pieces_in_collision(starts[:1], [0], [-1.0])
    with pytest.raises(ezlift.InputError, match="lengths"):
        analytic.pieces_in_collision(starts[:2], [0, 0], [0.1])
    with pytest.raises(ezlift.InputError, match="turn_radius"):
        analytic.pieces_in_collision(starts[:1], [0], [0.1], turn_radius=0)


def test_dubins_pairs_and_paths(scenario, analytic, mesh):
    rng = np.random.default_rng(7)
    a = rng.uniform((0, 0, 0), (1, 1, TWO_PI), (300, 3))
    b = rng.uniform((0, 0, 0), (1, 1, TWO_PI), (300, 3))
    for checker in (analytic, mesh):
        hit = checker.dubins_in_collision(a, b)
        assert 0 < hit.mean() < 1
        for i in range(40):
            p = ezlift.dubins_shortest(a[i], b[i], scenario.vehicle.turn_radius).to_control_path()
            assert checker.path_in_collision(p) == hit[i]
        paths = [ezlift.dubins_shortest(a[i], b[i], scenario.vehicle.turn_radius).to_control_path() for i in range(60)]
        np.testing.assert_array_equal(checker.paths_in_collision(paths), hit[:60])
    analytic_hit = analytic.dubins_in_collision(a, b)
    assert not np.any(analytic_hit & ~mesh.dubins_in_collision(a, b))
    with pytest.raises(ezlift.InputError, match="goals"):
        analytic.dubins_in_collision(a, b[:3])


def test_checker_construction_errors():
    s = ezlift.default_scenario()
    with pytest.raises(ezlift.InputError, match="max_error"):
        ezlift.MeshChecker(s, max_error=0)
    with pytest.raises(ezlift.InputError, match="max_error"):
        ezlift.MeshChecker(s, max_error=math.nan)
    # Too small for the mesher's ring-size cap: an input error naming max_error (was ValueError).
    with pytest.raises(ezlift.InputError, match="<argument>: max_error: .*too small"):
        ezlift.MeshChecker(s, max_error=1e-300)
    with pytest.raises(ezlift.InputError, match="<argument>: max_error: .*too small"):
        ezlift.plan(s, checker="mesh", max_error=1e-300, iterations=10)
    s.domain.x_max = -1
    with pytest.raises(ezlift.InputError, match="<scenario>: domain"):
        ezlift.AnalyticChecker(s)
