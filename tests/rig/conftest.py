"""Tires of the rig tests: a near-rigid belt on a linear foundation (closed forms apply) and the example cases."""

from __future__ import annotations

import pytest

from ringtire.params import Foundation, Ring, Tire, Tread

#: Moduli of the near-rigid belt [Pa]: its bending deflection under 4 kN is ~1e-6 m against a translation
#: of ~1e-2 m on the foundation, so rigid-body closed forms hold to ~1e-4.
RIGID_MODULUS = 1e13


@pytest.fixture(scope="session")
def rigid_tire() -> Tire:
    """A near-rigid ring (R = 0.3 m) on a linear, damped foundation, with a 10 mm tread of 10 MPa."""
    ring = Ring(radius=0.30, thickness=0.02, width=0.10, E_theta=RIGID_MODULUS, G=RIGID_MODULUS, density=1100.0)
    foundation = Foundation(k_r=1.0e5, k_theta=5.0e4, c_r=30.0, c_theta=10.0)
    return Tire(ring=ring, foundation=foundation, tread=Tread(thickness=0.01, modulus=1.0e7))
