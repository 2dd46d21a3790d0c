"""Type stubs of the ezlift package (see docs/python.md)."""
from os import PathLike
from typing import Iterable, List, NamedTuple, Optional, Union

import numpy as np
import numpy.typing as npt

from . import montecarlo as montecarlo
from . import risk as risk
from ._ezlift import (
    AnalyticChecker as AnalyticChecker,
    CollisionChecker as CollisionChecker,
    ControlPath as ControlPath,
    Domain as Domain,
    DubinsPath as DubinsPath,
    Goal as Goal,
    InputError as InputError,
    MeshChecker as MeshChecker,
    MeshError as MeshError,
    PlanResult as PlanResult,
    Scenario as Scenario,
    VerificationReport as VerificationReport,
    Vehicle as Vehicle,
    Zone as Zone,
    default_scenario as default_scenario,
    dubins_all as dubins_all,
    dubins_distance as dubins_distance,
    dubins_shortest as dubins_shortest,
    dubins_shortest_to_point as dubins_shortest_to_point,
    generate as generate,
    load_path as load_path,
    path_risk as path_risk,
    load_scenario as load_scenario,
    plan as plan,
    planner_names as planner_names,
    verify as verify,
)

__version__: str

class ZoneMesh(NamedTuple):
    name: str
    vertices: npt.NDArray[np.float64]
    faces: npt.NDArray[np.int32]

def mesh_zones(scenario: Optional[Scenario] = None, max_error: float = 1e-3) -> List[ZoneMesh]: ...
def export_mesh(output: Union[str, PathLike], scenario: Optional[Scenario] = None, max_error: float = 1e-3,
                obstacles: Iterable[Union[str, PathLike]] = (),
                path: Optional[Union[ControlPath, PlanResult]] = None) -> None: ...
def import_meshes(path: Union[str, PathLike]) -> List[ZoneMesh]: ...
