"""ezlift: collision geometry and minimum-time planning around dynamic engagement zones.

The Python face of the C++ library (docs/python.md): scenarios, the analytic and mesh collision
checkers with numpy batch queries, ezlift's Dubins solver, planning (`ezlift plan`),
verification (`ezlift verify`), zone meshes (`ezlift mesh`) and Monte Carlo studies
(ezlift.montecarlo). Lengths in LU, angles in rad, times in TU (flight) or s (computation).
Bad input raises ezlift.InputError (a ValueError) with the library's "FILE: FIELD: REASON".

    import ezlift
    s = ezlift.default_scenario()
    r = ezlift.plan(s, planner="rrtstar", iterations=3000, seed=1)
    print(r.solved, r.length)
    txyp = r.sample(200)                                 # (200, 4): t, x, y, psi
    hit = ezlift.AnalyticChecker(s).in_collision(txyp[:, 1:])  # (200,) bool
"""

from collections import namedtuple as _namedtuple
import sys as _sys

try:
    import numpy as _numpy  # noqa: F401  (the module returns and takes numpy arrays)
except ImportError as _e:  # pragma: no cover
    raise ImportError(f"ezlift needs numpy, which {_sys.executable} lacks (Debian: python3-numpy); "
                      f"the package was built for @Python3_EXECUTABLE@ (Python @Python3_VERSION@)") from _e

from ._ezlift import (  # noqa: F401  (re-exported)
    InputError,
    MeshError,
    Domain,
    Vehicle,
    Goal,
    Zone,
    Scenario,
    load_scenario,
    default_scenario,
    generate,
    ControlPath,
    DubinsPath,
    dubins_shortest,
    dubins_shortest_to_point,
    dubins_all,
    dubins_distance,
    CollisionChecker,
    AnalyticChecker,
    MeshChecker,
    PlanResult,
    VerificationReport,
    plan,
    planner_names,
    verify,
    path_risk,
    load_path,
)
from . import _ezlift
from . import montecarlo  # noqa: F401
from . import risk  # noqa: F401

__version__ = "@PROJECT_VERSION@"

ZoneMesh = _namedtuple("ZoneMesh", ["name", "vertices", "faces"])
ZoneMesh.__doc__ = ("A closed triangle mesh in the lifted frame: name ('ez_<i>' for zone i), "
                    "vertices (n, 3) float64 (x LU, y LU, psi rad), faces (m, 3) int32 (CCW from outside).")


def mesh_zones(scenario=None, max_error=1e-3):
    """Conservative meshes of every zone of `scenario` (default: ezlift.default_scenario()),
    each within `max_error` LU of its solid, as a list of ezlift.ZoneMesh (zone order)."""
    if scenario is None:
        scenario = default_scenario()
    return [ZoneMesh(*m) for m in _ezlift._mesh_zones(scenario, max_error)]


def export_mesh(output, scenario=None, max_error=1e-3, obstacles=(), path=None):
    """Writes the zone meshes (and imported `obstacles` files, and a path) to `output`, as
    `ezlift mesh --output OUTPUT` does (.obj .stl .ply .gltf .glb; atomic). `path` is an
    ezlift.ControlPath or ezlift.PlanResult drawn as a polyline, as `plan --mesh-output` does."""
    if scenario is None:
        scenario = default_scenario()
    if isinstance(path, PlanResult):
        path = path.path if path.solved else None
    _ezlift._export_mesh(output, scenario, max_error, list(obstacles), path)


def import_meshes(path):
    """Every closed triangle mesh of a mesh file (any format assimp reads) as ezlift.ZoneMesh."""
    return [ZoneMesh(*m) for m in _ezlift._import_meshes(path)]


__all__ = [
    "InputError", "MeshError", "Domain", "Vehicle", "Goal", "Zone", "Scenario", "load_scenario",
    "default_scenario", "generate", "ControlPath", "DubinsPath", "dubins_shortest",
    "dubins_shortest_to_point", "dubins_all", "dubins_distance", "CollisionChecker",
    "AnalyticChecker", "MeshChecker", "PlanResult", "VerificationReport", "plan", "planner_names",
    "verify", "path_risk", "load_path", "ZoneMesh", "mesh_zones", "export_mesh", "import_meshes", "montecarlo", "risk",
]
