"""Exceptions and warnings of ringtire.

Every error a user can trigger derives from :class:`RingtireError`, so that the command line can turn
it into one line of text and an exit code.
"""

from __future__ import annotations

__all__ = [
    "RingtireError",
    "ParameterError",
    "ConvergenceError",
    "EquilibriumError",
    "ModelValidityWarning",
]


class RingtireError(Exception):
    """Base class of all ringtire errors."""


class ParameterError(RingtireError, ValueError):
    """A parameter, load or option is outside what the model accepts.

    The message names the parameter, its value, its unit and the rule it breaks.
    """


class NoContactError(ParameterError):
    """The tire does not touch the road at the given deflection (before or after it deforms): no contact force.

    A load search (:func:`ringtire.contact.load.deflection_for_load`) reads it as a road force of zero.
    """


class ConvergenceError(RingtireError, RuntimeError):
    """An iterative solver did not converge.

    Attributes
    ----------
    history : list of float
        The residual after each iteration, so that the failure can be diagnosed.
    message : str
        The message without the residual history.
    """

    def __init__(self, message: str, history: list[float] | None = None) -> None:
        self.message = message
        self.history = list(history or [])
        if self.history:
            tail = ", ".join(f"{r:.2e}" for r in self.history[-6:])
            message = f"{message} (residual history, last {min(6, len(self.history))}: {tail})"
        super().__init__(message)


class EquilibriumError(ConvergenceError):
    """The supported part of the foundation cannot hold the ring: no unique equilibrium exists."""


class ModelValidityWarning(UserWarning):
    """Valid input outside the assumptions of the model (e.g. a thick ring with thin-section constants)."""
