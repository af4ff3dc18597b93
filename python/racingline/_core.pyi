"""Type stubs of the compiled core (crates/racingline-py). Use the wrappers in racingline.tspn."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, TypedDict, Union

import numpy as np

__version__: str
ALGORITHM_NAMES: List[str]
DEFAULT_ALGORITHM: str
FEASIBILITY_RTOL: float

class RacinglineError(Exception): ...
class InvalidInputError(RacinglineError): ...
class InfeasibleError(RacinglineError): ...

_Regions = Union[str, Sequence[Any]]
_Path = Union[str, PathLike[str]]

class _Counts(TypedDict):
    constrictions: int
    rba_sweeps: int
    candidates: int
    improvements: int

class _Solution(TypedDict):
    order: List[int]
    points: np.ndarray  # shape (n, dim), float64
    length: float
    seconds: float
    status: str  # "converged" | "time_limit" | "interrupted"
    counts: _Counts
    algorithm: str
    dim: int

class _Instance(TypedDict):
    name: str
    regions: List[Dict[str, Any]]
    depot: Optional[int]
    dim: int
    format: str  # "gentilini" | "mennell" | "json" | "yaml"
    reference: Optional[float]

def solve_tspn(
    regions: _Regions,
    algorithm: str = "cih+c3opt",
    eps: Optional[float] = None,
    mu: Optional[float] = None,
    seed: int = 0,
    time_limit: Optional[float] = None,
    random_pick: Optional[bool] = None,
    trial_eps: Optional[float] = None,
) -> _Solution: ...
def verify_tour(
    regions: _Regions, order: Sequence[int], points: Sequence[Sequence[float]], length: float
) -> Optional[str]: ...
def algorithm_name(name: str) -> str: ...
def read_instance(path: _Path) -> _Instance: ...
def read_gentilini_optima(path: _Path) -> Dict[str, float]: ...
def read_mennell_best_known(path: _Path) -> Dict[str, Dict[str, Any]]: ...

# Placement for a fixed order (crates/racingline-py/src/tpp.rs).
class _Placement(TypedDict):
    points: np.ndarray  # shape (n, dim), float64; points[i] lies in region order[i]
    length: float

class _SocpPlacement(_Placement):
    status: str  # "solved" | "almost_solved" | "failed"
    iterations: int
    seconds: float

def socp_placement(regions: _Regions, order: Sequence[int]) -> Optional[_SocpPlacement]: ...
def rba_placement(regions: _Regions, order: Sequence[int]) -> _Placement: ...
def region_centres(regions: _Regions) -> np.ndarray: ...
