"""racingline: robot trajectory optimisation for relaxed effective tasks.

Component1 of the dissertation (Alatartsev 2015): the Traveling Salesman Problem with Neighbourhoods, solved by
the Constricting Insertion Heuristic, Constricting 3-Opt and the Rubber-Band Algorithm, in Rust.

>>> import racingline
>>> from racingline.geometry import Disk
>>> result = racingline.solve([Disk((0, 0), 1), Disk((5, 0), 1), Disk((0, 5), 1)])
>>> result.status
'converged'

Logging goes to the ``"racingline"`` logger (a NullHandler is installed; configure logging to see it).
Plots are in :mod:`racingline.plot` (needs matplotlib: ``pip install 'racingline[plot]'``).
"""

import logging as _logging

from ._core import FEASIBILITY_RTOL, InfeasibleError, InvalidInputError, RacinglineError
from ._core import __version__ as __version__
from .robot import Robot
from .smooth import SmoothResult, smooth
from .geometry import Box, Contour, Disk, Ellipse, Ellipsoid, Planar, Point, Polygon, Region, Sphere
from .tspn import (
    ALGORITHM_NAMES,
    DEFAULT_ALGORITHM,
    Instance,
    TspnResult,
    read_instance,
    solve,
    verify_tour,
)

from .plan import Plan, plan
from .verify import VerifyResult, verify
from .sequence import SCENARIO_NAMES, STRATEGY_NAMES, Scenario, SequenceResult, Task, sequence, verify_sequence

_logging.getLogger("racingline").addHandler(_logging.NullHandler())

__all__ = [
    "__version__",
    "ALGORITHM_NAMES",
    "DEFAULT_ALGORITHM",
    "FEASIBILITY_RTOL",
    "Box",
    "Contour",
    "Disk",
    "Ellipse",
    "Ellipsoid",
    "Planar",
    "Point",
    "Polygon",
    "Region",
    "Plan",
    "Robot",
    "Sphere",
    "Instance",
    "TspnResult",
    "RacinglineError",
    "InvalidInputError",
    "InfeasibleError",
    "read_instance",
    "plan",
    "smooth",
    "SmoothResult",
    "solve",
    "verify_tour",
    "verify",
    "VerifyResult",
    "SCENARIO_NAMES",
    "STRATEGY_NAMES",
    "Scenario",
    "SequenceResult",
    "Task",
    "sequence",
    "verify_sequence",
]
