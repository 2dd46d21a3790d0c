from os import PathLike
from typing import Any, Dict, Optional, Sequence, Union

from ._ezlift import Scenario

_Path = Union[str, "PathLike[str]"]

def run(dir: _Path, scenario: Scenario, scales: Optional[Sequence[float]] = None,
        max_risks: Optional[Sequence[float]] = None, program: Optional[_Path] = None,
        planner: str = "connect-rrtstar", checker: str = "analytic", max_error: float = 1e-3,
        time: float = 1.0, runs: int = 1, jobs: int = 1, seed: int = 1) -> Dict[str, Any]: ...
def load(dir: _Path) -> Dict[str, Any]: ...
