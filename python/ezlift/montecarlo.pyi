from os import PathLike
from typing import Any, Dict, List, NamedTuple, Optional, Sequence, Union

class Study(NamedTuple):
    protocol: Dict[str, Any]
    shard: str
    trials: List[Dict[str, Any]]
    filters: List[Dict[str, Any]]
    summary_table: str
    summary_csv: str

def protocol(zones: Sequence[int], budgets: Sequence[Union[str, float, int]], planners: Sequence[str] = ("rrtstar",),
             checkers: Sequence[str] = ("analytic",), scenarios: int = 50, iterations: bool = False, seed: int = 1,
             filter_budget: Optional[Union[str, float, int]] = None, filter_planner: str = "connect-rrtstar",
             max_error: float = 1e-3, feasibility: str = "any_solved",
             threads: Sequence[int] = (1,)) -> Dict[str, Any]: ...
def run(dir: Union[str, PathLike], protocol: Union[str, Dict[str, Any]], jobs: int = 1, shard: str = "0/1",
        program: Optional[Union[str, PathLike]] = None) -> Dict[str, Any]: ...
def load(dir: Union[str, PathLike]) -> Study: ...
