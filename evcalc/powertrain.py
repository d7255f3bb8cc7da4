"""The powertrain record the steps take: the motor, how many share the driven axles, and
the gear ratio."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from evcalc.catalogue.models import MotorEntry

__all__ = ["Powertrain"]


@dataclass(frozen=True)
class Powertrain:
    """``count`` identical motors through one gear ratio (motor speed / wheel speed)."""

    motor: MotorEntry
    count: int
    ratio: float
