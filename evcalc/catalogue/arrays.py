"""The catalogue as arrays, for checking many designs in one batch.

Every motor is resampled onto one shared, uniform, normalised grid, so that a batch of designs
with different motors indexes its motor by number and reads its envelope and efficiency with
a gather instead of a per-motor function call:

- peak and continuous torque at speeds ``x * max_speed``, ``x`` uniform on [0, 1];
- efficiency at (``x * max_speed``, ``y * peak_torque``), ``x`` and ``y`` uniform on [0, 1],
  from the entry's own model (constant with its part-load losses, power-fraction table, or
  map), so the batch and the single-motor methods of :class:`MotorEntry` agree to the
  resolution of the grid.

Cells likewise: their figures as vectors, and each cell's open-circuit voltage on a uniform
state-of-charge grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from evcalc.catalogue.models import CellEntry, EfficiencyMap, MotorEntry
from evcalc.physics._array import Array
from evcalc.physics.cycle import uniform_slopes

__all__ = [
    "EFFICIENCY_GRID",
    "OCV_GRID",
    "POWER_GRID",
    "TORQUE_GRID",
    "CellArrays",
    "MotorArrays",
    "cell_arrays",
    "motor_arrays",
]

TORQUE_GRID = 257
"""Points of the normalised speed grid of the torque envelopes (including both ends)."""
POWER_GRID = 257
"""Points of the power-fraction grid of the efficiency of motors whose model depends on the
power alone (a constant with its part-load losses, or a power-fraction table)."""
EFFICIENCY_GRID = 65
"""Points per axis of the normalised (speed, torque) efficiency grid (maps)."""
OCV_GRID = 1001
"""Points of the uniform state-of-charge grid of the open-circuit voltage."""
_MIN_EFFICIENCY = 0.01  # a map corner at zero speed or torque may read 0: no power flows there


class MotorArrays(NamedTuple):
    """Motors stacked on shared normalised grids; row k is ``ids[k]``. [SI]"""

    ids: tuple[str, ...]
    max_speed: Array
    peak_torque: Array
    rated_torque: Array
    peak_power: Array
    rated_power: Array
    rotor_inertia: Array
    regenerative: Array
    voltage_low: Array
    voltage_high: Array
    peak_curve: Array
    """Peak torque at speeds ``x * max_speed``, ``x`` on the uniform grid, every motor. [N m]"""
    continuous_curve: Array
    """Continuous torque on the same grid. [N m]"""
    efficiency: Array
    """Efficiency on the (speed / max_speed, torque / peak_torque) grid, every motor."""
    power_efficiency: Array
    """Efficiency on the |power| / peak_power grid (exact for power-only models)."""
    has_map: Array
    """1 where the efficiency depends on speed and torque apart (a map), else 0."""
    peak_slope: Array
    """The rise of ``peak_curve`` over each grid interval, 0 at the last point
    (:func:`evcalc.physics.cycle.uniform_slopes`)."""
    continuous_slope: Array
    """The rise of ``continuous_curve`` likewise."""
    power_slope: Array
    """The rise of ``power_efficiency`` likewise."""

    def row_of(self, motor_id: str) -> int:
        """The row of a motor id."""
        return self.ids.index(motor_id)


class CellArrays(NamedTuple):
    """Cells as vectors; row k is ``ids[k]``. [SI; capacity in C]"""

    ids: tuple[str, ...]
    capacity: Array
    resistance: Array
    voltage_min: Array
    voltage_max: Array
    voltage_nominal: Array
    max_discharge_current: Array
    pulse_discharge_current: Array
    pulse_duration: Array
    max_charge_current: Array
    mass: Array
    ocv: Array

    def row_of(self, cell_id: str) -> int:
        """The row of a cell id."""
        return self.ids.index(cell_id)


def motor_arrays(motors: Sequence[MotorEntry]) -> MotorArrays:
    """Resample motors onto the shared grids.

    Parameters
    ----------
    motors
        Catalogue entries, in the order their rows should have.
    """
    x = np.linspace(0.0, 1.0, TORQUE_GRID)
    xe = np.linspace(0.0, 1.0, EFFICIENCY_GRID)
    k = len(motors)
    peak_curve = np.empty((k, TORQUE_GRID))
    continuous_curve = np.empty((k, TORQUE_GRID))
    efficiency = np.empty((k, EFFICIENCY_GRID, EFFICIENCY_GRID))
    power_efficiency = np.empty((k, POWER_GRID))
    xp = np.linspace(0.0, 1.0, POWER_GRID)
    for row, m in enumerate(motors):
        w = x * m.max_speed
        peak_curve[row] = m.peak_torque_at(w)
        continuous_curve[row] = m.continuous_torque_at(w)
        # the grid's last point is max_speed itself, where the envelope still holds
        we = (xe * m.max_speed)[:, None]
        te = (xe * m.peak_torque)[None, :]
        efficiency[row] = np.maximum(m.efficiency_at(we, te), _MIN_EFFICIENCY)
        # a power-only model read at the base speed (any split of the power would do)
        power_efficiency[row] = np.maximum(
            m.efficiency_at(m.base_speed, xp * m.peak_power / m.base_speed), _MIN_EFFICIENCY
        )

    return MotorArrays(
        ids=tuple(m.id for m in motors),
        max_speed=_vector([m.max_speed for m in motors]),
        peak_torque=_vector([m.peak_torque for m in motors]),
        rated_torque=_vector([m.rated_torque for m in motors]),
        peak_power=_vector([m.peak_power for m in motors]),
        rated_power=_vector([m.rated_power for m in motors]),
        rotor_inertia=_vector([m.rotor_inertia or 0.0 for m in motors]),
        regenerative=_vector([1.0 if getattr(m, "regenerative", True) else 0.0 for m in motors]),
        voltage_low=_vector([m.voltage_range[0] for m in motors]),
        voltage_high=_vector([m.voltage_range[1] for m in motors]),
        peak_curve=peak_curve,
        continuous_curve=continuous_curve,
        efficiency=efficiency,
        power_efficiency=power_efficiency,
        has_map=_vector([1.0 if isinstance(m.efficiency, EfficiencyMap) else 0.0 for m in motors]),
        peak_slope=uniform_slopes(peak_curve),
        continuous_slope=uniform_slopes(continuous_curve),
        power_slope=uniform_slopes(power_efficiency),
    )


def _vector(values: Sequence[float]) -> Array:
    return np.asarray(values, dtype=np.float64)


def cell_arrays(cells: Sequence[CellEntry]) -> CellArrays:
    """Cells as vectors, with each cell's open-circuit voltage on the uniform SOC grid."""
    soc = np.linspace(0.0, 1.0, OCV_GRID)
    ocv = np.empty((len(cells), OCV_GRID))
    for row, c in enumerate(cells):
        grid, volts = c.ocv_curve()
        ocv[row] = np.interp(soc, grid, volts)

    return CellArrays(
        ids=tuple(c.id for c in cells),
        capacity=_vector([c.capacity for c in cells]),
        resistance=_vector([c.dc_resistance for c in cells]),
        voltage_min=_vector([c.voltage_min for c in cells]),
        voltage_max=_vector([c.voltage_max for c in cells]),
        voltage_nominal=_vector([c.voltage_nominal for c in cells]),
        max_discharge_current=_vector([c.max_discharge_current for c in cells]),
        pulse_discharge_current=_vector(
            [c.pulse_discharge_current or c.max_discharge_current for c in cells]
        ),
        pulse_duration=_vector([c.pulse_duration or 0.0 for c in cells]),
        max_charge_current=_vector([c.max_charge_current for c in cells]),
        mass=_vector([c.mass for c in cells]),
        ocv=ocv,
    )
