"""Parameters from measurements: fit a tire's parameters to test data, with uncertainty (docs/model.md §21).

:func:`fit` fits dotted case keys (``foundation.k_r``, ``ring.E_theta``, ``tread.modulus``, ...) of a base
case to data sets (:data:`DATA_KINDS`: a flat-plate stiffness curve, natural frequencies, contact lengths)
by multi-start trust-region least squares, and reports each fitted value with its standard error and 95 %
interval, their correlations, each data set's residual, and the parameter combinations the data do not
determine. :func:`read_fit` reads a fit file (TOML) and :func:`run_fit` fits it.

Modules: :mod:`~ringtire.fit.data` (data sets, CSV files), :mod:`~ringtire.fit.model` (the parameters and
the predictions), :mod:`~ringtire.fit.problem` (the scaled residuals), :mod:`~ringtire.fit.solve` (the
least squares), :mod:`~ringtire.fit.uncertainty` (intervals, identifiability), :mod:`~ringtire.fit.result`,
:mod:`~ringtire.fit.spec` (the fit file), :mod:`~ringtire.fit.writing` (the fitted case as TOML).
"""

from .data import DATA_KINDS, DataSet, data_set, read_table
from .model import Parameter
from .result import Estimate, FitResult, Misfit
from .solve import fit

__all__ = ["fit", "DataSet", "data_set", "read_table", "DATA_KINDS", "FitResult", "Estimate", "Misfit", "Parameter"]
