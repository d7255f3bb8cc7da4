"""The closed-form loss law of a catalogue motor known by one efficiency figure.

A mixin of :class:`evcalc.catalogue.models.MotorEntry`: the entry's type, supply voltage and
rated point (rated power at base speed) with an efficiency there give the law of
:mod:`evcalc.physics.losses`; no fields of its own.
"""

import functools
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from evcalc.physics import losses
from evcalc.physics.motor import FloatArray

__all__ = ["LossLaw"]


class _Rated(Protocol):
    """What the law reads of an entry."""

    @property
    def type(self) -> str: ...

    @property
    def voltage(self) -> float: ...

    @property
    def base_speed(self) -> float: ...

    @property
    def rated_power(self) -> float: ...

    @property
    def efficiency(self) -> object: ...

    def electrical_power(self, speed: ArrayLike, torque: ArrayLike) -> FloatArray: ...


class LossLaw:
    """The loss law of an entry (:meth:`loss_coefficients`) and its loss (:meth:`loss_at`)."""

    def loss_coefficients(
        self: _Rated, efficiency: float | None = None
    ) -> losses.LossCoefficients | None:
        """The closed-form loss law of the motor and its controller, or None for a table or map.

        Parameters
        ----------
        efficiency
            The efficiency at the rated point; default the entry's constant ``efficiency``.

        Returns
        -------
        LossCoefficients or None
            The calibrated loss shares of the motor's type
            (:data:`evcalc.physics.losses.LOSS_SHARES`) scaled so that the rated point, the
            rated power at the base speed, loses :math:`P_r (1/\\eta_r - 1)`
            (:func:`evcalc.physics.losses.rated_loss_law`; a brushed DC motor's brush drop
            first). None when the entry publishes a table or a map and no ``efficiency`` is
            given.
        """
        eta = self.efficiency if efficiency is None else efficiency
        if not isinstance(eta, float):
            return None
        return _law(self.type, self.voltage, self.base_speed, self.rated_power, eta)

    def loss_at(self: _Rated, speed: ArrayLike, torque: ArrayLike) -> FloatArray:
        """Loss of the motor and its controller at operating points. [W]

        The closed-form law of a constant-efficiency entry
        (:func:`evcalc.physics.losses.drive_loss`); from a table or map, the shaft power
        times (1/eta - 1) motoring and times (1 - eta) generating.
        """
        shaft = np.asarray(torque, dtype=np.float64) * np.asarray(speed, dtype=np.float64)
        return self.electrical_power(speed, torque) - shaft


@functools.lru_cache(maxsize=1024)
def _law(
    kind: str, voltage: float, base_speed: float, rated_power: float, efficiency: float
) -> losses.LossCoefficients:
    """The law of :meth:`LossLaw.loss_coefficients` for one rated point, worked out once per
    point: the motor step asks it at every operating point of every ratio (a pure function
    of the figures, so an entry copied with another efficiency gets its own)."""
    shares, brushed = losses.LOSS_SHARES[kind], kind == "brushed-dc"
    law = losses.rated_loss_law(shares, brushed, voltage, base_speed, rated_power, efficiency)
    return losses.LossCoefficients(*(float(c) for c in law))
