"""One batch of designs → their outputs and status: the task a worker runs.

:func:`evaluate_batch` reads every design's case (the base case with the varied keys set), computes the
outputs the study asks for (:mod:`ringtire.study.outputs`: the load outputs and the critical speed per
design, the frequencies and the mass vectorised over the batch) and records per design its status: ``"ok"``,
``"warning: ..."`` (the values stand; the model warned, e.g. a deflection beyond the small-displacement
range) or ``"error: ..."`` (a design that is invalid or did not converge: its values are NaN, the message
kept). It runs on one BLAS thread and depends only on its arguments, so a batch gives the same numbers
wherever it runs.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..engine.threads import single_threaded
from ..exceptions import ModelValidityWarning, RingtireError
from .outputs import (
    LOAD_OUTPUTS,
    OUTPUTS,
    batch_frequencies,
    critical_road_speed,
    load_outputs,
    ring_mass,
    static_load_outputs,
)
from .spec import Study

__all__ = ["Batch", "evaluate_batch", "output_shape", "warm", "FAILURES"]

#: What a design may raise and still be a failed design rather than a failed study: the library's own errors
#: and the numerical ones of numpy and scipy (a singular matrix, a root search that finds no bracket).
FAILURES = (RingtireError, ValueError, ArithmeticError, np.linalg.LinAlgError, RuntimeError)


@dataclass(frozen=True)
class Batch:
    """The outputs of designs ``index`` (a sorted int array): ``values[name]`` of shape (designs,) or, for a
    modal output, (designs, modes + 1); ``status`` one text per design."""

    index: np.ndarray
    values: dict[str, np.ndarray]
    status: tuple[str, ...]


def output_shape(study: Study, name: str) -> tuple[int, ...]:
    """The per-design shape of output ``name``: () or (modes + 1,)."""
    return (study.modes + 1,) if OUTPUTS[name].modal else ()


def _message(err: BaseException) -> str:
    return f"error: {type(err).__name__}: {' '.join(str(err).split())}"


@single_threaded
def evaluate_batch(study: Study, designs: dict[str, np.ndarray], index: np.ndarray) -> Batch:
    """The outputs of the designs whose varied values are ``designs`` (arrays of len(index))."""
    size = len(index)
    values = {k: np.full((size, *output_shape(study, k)), math.nan) for k in study.outputs}
    status = ["ok"] * size
    cases: list[Any] = [None] * size
    make = study.case_maker(designs)  # study.case of each design, what they share done once
    per_design = "critical_speed" in study.outputs or (study.contact and any(k in LOAD_OUTPUTS for k in study.outputs))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ModelValidityWarning)
        for i in range(size):
            start = len(caught)
            try:
                cases[i] = make(i)
                if per_design:
                    _per_design(study, cases[i], values, i)
            except FAILURES as err:
                status[i] = _message(err)
                for v in values.values():
                    v[i] = math.nan
            if status[i] == "ok" and len(caught) > start:
                status[i] = "warning: " + " ".join(str(caught[start].message).split())
    good = [i for i in range(size) if cases[i] is not None and not status[i].startswith("error")]
    if not study.contact and good and any(k in LOAD_OUTPUTS for k in study.outputs):
        _static_outputs(study, cases, good, values, status)
        good = [i for i in good if not status[i].startswith("error")]
    if "frequencies" in study.outputs and good:
        _frequencies(study, cases, good, values, status)
    if "mass" in study.outputs and good:
        values["mass"][good] = [ring_mass(cases[i].tire) for i in good]
    return Batch(index=np.asarray(index), values=values, status=tuple(status))


def warm(study: Study) -> None:
    """Evaluate the study's :func:`~ringtire.study.sampling.probe_designs` and drop them: this process then has
    the kernels and the modules its batches use loaded (a worker process does it as it starts). Best effort:
    their warnings are not shown, and an error that a batch would raise is left to that batch to raise."""
    from .sampling import probe_designs

    designs = probe_designs(study)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            evaluate_batch(study, designs, np.arange(len(next(iter(designs.values())))))
        except Exception:  # the batches that meet it report it
            pass


def _per_design(study: Study, case: Any, values: dict[str, np.ndarray], i: int) -> None:
    """The outputs computed design by design: the contact's load outputs and the critical speed."""
    wanted = [k for k in study.outputs if k in LOAD_OUTPUTS]
    if wanted and study.contact:
        got = load_outputs(case, study.load, study.contact, study.load_scale)
        for k in wanted:
            values[k][i] = got[k]
    if "critical_speed" in study.outputs:
        values["critical_speed"][i] = critical_road_speed(case)


def _each_static(study: Study, cases: list[Any]) -> tuple[dict[str, np.ndarray], list[Exception | None]]:
    """:func:`~ringtire.study.outputs.static_load_outputs` design by design (a numerical error of one design stopped
    the stack): each design's error its own."""
    got = {k: np.full(len(cases), math.nan) for k in LOAD_OUTPUTS}
    errors: list[Exception | None] = [None] * len(cases)
    for i, case in enumerate(cases):
        try:
            for k, v in load_outputs(case, study.load, False, study.load_scale).items():
                got[k][i] = v
        except FAILURES as err:
            errors[i] = err
    return got, errors


def _static_outputs(
    study: Study, cases: list[Any], good: list[int], values: dict[str, np.ndarray], status: list[str]
) -> None:
    """The load outputs of the static designs (no tread): their solves at once per set of solver options
    (:func:`~ringtire.study.outputs.static_load_outputs`); a failed design's values are NaN, its message kept."""
    groups: dict[tuple[Any, ...], list[int]] = {}
    options: dict[int, tuple[Any, ...]] = {}  # by solver object: the designs that do not vary it share the base's
    for i in good:
        solver = cases[i].solver
        key = options.get(id(solver))
        if key is None:
            key = options[id(solver)] = tuple(sorted(solver.kwargs().items()))
        groups.setdefault(key, []).append(i)
    wanted = [k for k in study.outputs if k in LOAD_OUTPUTS]
    for members in groups.values():
        try:
            got, errors = static_load_outputs([cases[i] for i in members], study.load, study.load_scale)
        except FAILURES:  # a numerical error of one design stops the stack: each design on its own, its error its own
            got, errors = _each_static(study, [cases[i] for i in members])
        for k in wanted:
            values[k][members] = got[k]
        for i, err in zip(members, errors, strict=True):
            if err is not None:
                status[i] = _message(err)
                for v in values.values():
                    v[i] = math.nan


def _frequencies(
    study: Study, cases: list[Any], good: list[int], values: dict[str, np.ndarray], status: list[str]
) -> None:
    """The frequencies of the batch's valid designs at once; a stack that fails is redone design by design
    so that the failure is the one design's."""
    try:
        values["frequencies"][good] = batch_frequencies([cases[i].tire for i in good], study.modes)
        return
    except FAILURES:
        pass
    for i in good:
        try:
            values["frequencies"][i] = batch_frequencies([cases[i].tire], study.modes)[0]
        except FAILURES as err:
            status[i] = _message(err)
            for v in values.values():
                v[i] = math.nan
