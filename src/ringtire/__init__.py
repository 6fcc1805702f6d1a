"""ringtire: fast semi-analytical mechanics of tires and rings on elastic foundations.

The model of C. Wang, *A laminated ring on elastic foundation model with application to analysis of
tire-road contact*, PhD diss., Clemson Univ., 2015: an orthotropic, extensible Timoshenko ring on a
two-parameter (radial + tangential) elastic foundation that is linear, collapsible, tensionless or
bilinear, solved by Fourier harmonics.
"""

from .exceptions import (
    ConvergenceError,
    EquilibriumError,
    ModelValidityWarning,
    NoContactError,
    ParameterError,
    RingtireError,
)
from .excitations import Forcing
from .io import Case, load_result, read_case, save_result
from .loads import DistributedLoad, GaussianLoad, PointLoad
from .params import Foundation, Ring, Tire
from .solvers.dynamic import solve_dynamic
from .solvers.modal import chirp_response, frequency_response, natural_frequencies
from .solvers.results import DynamicResult, StaticResult
from .solvers.static import solve_static
from .version import __version__

__all__ = [
    "__version__",
    "Ring",
    "Foundation",
    "Tire",
    "GaussianLoad",
    "PointLoad",
    "DistributedLoad",
    "solve_static",
    "StaticResult",
    "Forcing",
    "solve_dynamic",
    "DynamicResult",
    "natural_frequencies",
    "frequency_response",
    "chirp_response",
    "RingtireError",
    "NoContactError",
    "ParameterError",
    "ConvergenceError",
    "EquilibriumError",
    "ModelValidityWarning",
    "Case",
    "read_case",
    "save_result",
    "load_result",
]
