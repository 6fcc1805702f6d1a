"""The energy descent's hard cases: the Hessian from one FFT, the smoothing path, the hand-overs of the set solvers.

The designs are random designs (tests/random_designs.py) that failed or took seconds before the smoothing
path and the hand-over budgets (2026-12-17); their parameters are written out to full precision.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import ringtire as rt
from ringtire.contact import solve_contact
from ringtire.engine.laws import law_named
from ringtire.engine.operator import GridOperator, static_operator
from ringtire.exceptions import ModelValidityWarning
from ringtire.params import Tread

#: Hub force against load resultant (static) or road force (contact), as in test_random_designs.
BALANCE_RTOL = 1e-6


def test_the_hessian_from_one_fft_is_the_dense_product():
    tire = rt.Tire(
        ring=rt.Ring(radius=0.3, thickness=0.02, width=0.1, E_theta=2e9, G=7.7e8),
        foundation=rt.Foundation(k_r=1e5, kind="collapsible"),
    )
    for n_max, m in ((8, 72), (37, 304), (60, 512)):
        op = static_operator(tire, n_max, m)
        basis, _ = op.basis()
        d = np.random.default_rng(n_max).standard_normal(m) * (np.arange(m) % 3 != 0)
        dense = basis.T @ (d[:, None] * basis)
        np.testing.assert_allclose(op.gram(d), dense, rtol=0, atol=1e-13 * np.abs(dense).max())
        assert op.unknowns == basis.shape[1] == 2 * n_max + 1  # the budgets' count, without the columns


def test_the_count_of_unknowns_skips_the_harmonics_the_operator_does_not_carry():
    transfer = np.zeros(33, dtype=complex)
    transfer[[0, 3, 4]] = 1e-6
    op = GridOperator(transfer=transfer, alpha=1e5, law=law_named("collapsible"), u0=0.0)
    assert op.unknowns == op.columns()[0].size == 5  # cos 0; cos, sin 3; cos, sin 4
    transfer[0] = 0.0  # no mean term (a free ring's n = 0): two columns a harmonic
    assert GridOperator(transfer=transfer, alpha=1e5, law=law_named("collapsible"), u0=0.0).unknowns == 4


#: Static designs (seed 7 #369, #702, seed 11 #503): a foundation 10^8 times the ring's bending, the ring held at
#: the threshold over most of its circumference; the last one pre-compressed with k_theta = 0 (the smoothing path
#: cannot resolve its translation and leaves the semi-smooth steps to finish).
STATIC = {
    "collapsible-89": (
        rt.Ring(radius=0.3728419544358443, thickness=0.06626033990755154, width=0.09944291820299249,
                E_theta=115805677.90530379, G=5739689.509929988, section="thin"),
        rt.Foundation(k_r=1390088335239.3977, k_theta=1574936272.1668344, kind="collapsible"),
        rt.GaussianLoad(radial=-3486946.366505583, sigma=0.016531983829448656, theta=3.001870519803589),
        dict(harmonics=89, method="active-set"),
    ),
    "bilinear-67": (
        rt.Ring(radius=0.03180257189001939, thickness=0.0033089769693247983, width=0.004746008614425173,
                E_theta=358771763.1313718, G=28616984.647211917, section="exact"),
        rt.Foundation(k_r=26030037591.718845, k_theta=81995994.08298315, kind="bilinear", k_r_compression=0.0),
        rt.GaussianLoad(radial=-1851678.307410147, sigma=0.04510188322657669, theta=2.207666461507042),
        dict(harmonics=67, method="active-set"),
    ),
    "precompressed-29": (
        rt.Ring(radius=0.11182496373443074, thickness=0.020569785460019342, width=0.012089247021535772,
                E_theta=39433742342.84022, G=43101837.919362254, section="thin"),
        rt.Foundation(k_r=35828690673001.95, k_theta=0.0, kind="collapsible", pre_deformation=-4.769057496214992e-05),
        rt.GaussianLoad(radial=-760935073.2971687, sigma=0.14262935861158785, theta=1.9964684638434287),
        dict(harmonics=29, method="compensation"),
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", list(STATIC))
def test_a_ring_held_at_the_threshold_by_a_stiff_foundation_solves_and_balances(name):
    ring, foundation, load, kwargs = STATIC[name]
    res = rt.solve_static(rt.Tire(ring=ring, foundation=foundation), load, **kwargs)
    a, b = np.linalg.norm(res.hub_force), np.linalg.norm(res.load_resultant)
    assert abs(a - b) <= BALANCE_RTOL * max(a, b)
    assert res.collapsed.any()


#: Contact designs (seed 8 #446: the joint sets swing by ~1000 points an update, 2.8 s before the hand-over;
#: seed 12 #40: a tread of 1.2e5 Pa leaves the ring's w 2e-12 m on a foundation 8e7 times its bending, where an
#: accepted smoothing point once came back 8 % off the springs' law).
CONTACT = {
    "collapsible-169": (
        rt.Ring(radius=0.21015554654654953, thickness=0.015013924423680297, width=0.043034507897652036,
                E_theta=32932981.26545006, G=326091.94300595945, section="thin"),
        rt.Foundation(k_r=20007760528.15025, k_theta=410797404.112362, kind="collapsible"),
        Tread(thickness=0.020931148398990677, modulus=7269362.765752925),
        dict(deflection=0.0042388432163206835, harmonics=169),
    ),
    "soft-tread-51": (
        rt.Ring(radius=0.04180745416418726, thickness=0.002445009531303185, width=0.005539588288960956,
                E_theta=68637825513.56123, G=23676155530.07074, section="thin"),
        rt.Foundation(k_r=514800657619.3847, k_theta=489782932407.9965, kind="tensionless"),
        Tread(thickness=0.00280247116915399, modulus=120210.5373290735),
        dict(deflection=0.0001049543409972136, harmonics=51),
    ),
}  # fmt: skip


@pytest.mark.parametrize("name", list(CONTACT))
def test_contact_on_a_stiff_unilateral_foundation_solves_and_balances(name):
    ring, foundation, tread, kwargs = CONTACT[name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        res = solve_contact(rt.Tire(ring=ring, foundation=foundation, tread=tread), **kwargs)
    a, b = res.force[1], res.hub_force[1]
    assert abs(a - b) <= BALANCE_RTOL * max(abs(a), abs(b))
