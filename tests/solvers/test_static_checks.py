"""The checks of static designs over a stack (ringtire.solvers.static_checks): every design of a stack gets the error
its check alone gives (the stack's arrays against one design's Python numbers), message for message, for designs that
break each rule and designs that pass."""

from __future__ import annotations

import numpy as np
import pytest

import ringtire as rt
from ringtire.engine import statics
from ringtire.exceptions import ParameterError
from ringtire.loads import fourier_sum
from ringtire.solvers import static_checks as checks
from ringtire.solvers.results import edge_lever

N = 12
LOADS = (rt.GaussianLoad(radial=-1000.0, sigma=0.05),)
TWISTING = (rt.GaussianLoad(radial=-1000.0, tangential=300.0, sigma=0.05),)


def _tire(
    k_r: float = 1e5, k_theta: float = 0.0, G: float = 7.7e8, E: float = 2e9, kind: str = "collapsible"
) -> rt.Tire:
    ring = rt.Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=E, G=G)
    return rt.Tire(ring=ring, foundation=rt.Foundation(k_r=k_r, k_theta=k_theta, kind=kind))


def _texts(errors: list) -> list:
    return [None if e is None else (type(e), str(e)) for e in errors]


def _alone(check, *columns) -> list:
    """Each design's error from the check of a stack of one."""
    return [check(*(c[i : i + 1] for c in columns))[0] for i in range(len(columns[0]))]


def test_resolvable_stack_is_each_design_alone():
    tires = [
        _tire(),  # passes
        _tire(G=1e-3),  # G / E_θ below the shear ratio
        _tire(G=1e18),  # above it
        _tire(k_r=1e-3),  # k_r + k_theta below the least restraint
        _tire(k_r=1e5, k_theta=1e-4),  # k_theta below it
        _tire(k_r=1e30),  # bending below round-off
        _tire(k_r=0.0),  # a free ring passes this check
    ]
    stacked = _texts(checks.resolvable_errors(tires))
    assert stacked == _texts(_alone(checks.resolvable_errors, tires))
    assert stacked[0] is None and stacked[-1] is None and all(e is not None for e in stacked[1:-1])
    with pytest.raises(ParameterError, match="G / E_θ"):
        checks.check_resolvable(tires[1])


def test_load_stack_is_each_design_alone():
    tires = [_tire(), _tire(k_theta=1e4), _tire(), _tire(k_r=0.0), _tire(k_r=0.0), _tire()]
    q = np.stack([fourier_sum(LOADS, N, edge_lever(tires[0])), fourier_sum(TWISTING, N, edge_lever(tires[0]))])
    which = [0, 1, 1, 0, 0, 0]
    size = [float(np.abs(q[w][:, :2]).max()) for w in which]
    size[4] = 0.0  # a free ring whose loads are nothing next to its projection: refused as a net force
    size[5] = np.inf  # not finite
    stacked = _texts(checks.load_errors(tires, q, which, size))
    alone = [checks.load_errors([t], q[w : w + 1], [0], [s])[0] for t, w, s in zip(tires, which, size, strict=True)]
    assert stacked == _texts(alone)
    assert [e is None for e in stacked] == [True, True, False, False, False, False]
    assert "net torque" in stacked[2][1] and "net force" in stacked[3][1] and "not finite" in stacked[5][1]


def test_design_stack_is_each_design_alone():
    tires = [_tire(), _tire(), _tire(), _tire(), _tire(kind="linear"), _tire()]
    numbers = np.zeros((len(tires), statics.LOAD_Z + 1))
    numbers[:, statics.FINITE] = 1.0
    numbers[:, statics.GROSS] = 1e3
    numbers[:, statics.WORST] = numbers[:, statics.LARGEST_R] = 1e-3
    numbers[1, statics.FINITE] = 0.0  # not finite
    numbers[2, statics.WORST] = 1e5  # far beyond the ring's radius
    numbers[3, statics.HUB_Z] = 1.0  # out of balance by 1e-3 of the gross forces
    numbers[4, statics.HUB_Z] = 1.0  # so, but linear at rest: not checked
    numbers[5, statics.OFF_LAW], numbers[5, statics.OFF_LAW_WORST] = 2.0, 1e-6  # springs off their law
    q = [fourier_sum(LOADS, N, edge_lever(t)) for t in tires]
    histories = [[1e-3, 1e-12]] * len(tires)
    methods = ["active-set"] * 4 + ["linear", "compensation"]
    rotating = [False] * len(tires)
    stacked = _texts(checks.design_errors(tires, q, numbers, histories, methods, rotating, 1e-10))
    alone = [
        checks.design_error(*args, 1e-10) for args in zip(tires, q, numbers, histories, methods, rotating, strict=True)
    ]
    assert stacked == _texts(alone)
    assert [e is None for e in stacked] == [True, False, False, False, True, False]
    assert "out of equilibrium" in stacked[3][1] and "off their law" in stacked[5][1]
