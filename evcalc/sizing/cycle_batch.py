r"""The drive-cycle check: designs driven over a speed trace, every limit checked at every step.

Vectorised over arrays of shape (designs, steps): designs with different motors, ratios,
masses and packs run together in one call (:func:`check_batch`), in chunks of designs so
that memory stays bounded (:mod:`evcalc.sizing.batch_run`). Per step (FASTSim / ADVISOR step
arithmetic, see :mod:`evcalc.physics.cycle`):

1. road load split into inertia, grade, rolling and drag (:mod:`evcalc.physics.roadload`;
   linear in mass, so per-design masses are outer products with the trace); a stopped
   vehicle (both ends of the step at rest) needs no force: its brakes hold it;
2. wheel torque and speed; motor torque and speed through the ratio and the drivetrain
   (:mod:`evcalc.physics.drivetrain`), against the motor's peak envelope and maximum speed;
3. braking: the share ``regen`` of the braking force goes through the motors (none for a
   motor that cannot regenerate), within their peak envelope and the pack's charge-current
   limit; the friction brakes take the rest;
4. motor losses from the catalogue's efficiency model, driving and generating; auxiliary
   power; the pack's terminal power and current from :math:`P = V_{oc} I - R I^2`
   (:func:`evcalc.physics.battery.pack_current`) with :math:`V_{oc}` read from the cell's
   open-circuit-voltage curve at the state of charge;
5. the state of charge from the charge drawn, starting full. The current depends on the
   state of charge through :math:`V_{oc}`: the check takes :math:`V_{oc}` at the cycle's
   mean state of charge for the whole cycle (over one cycle it moves by a few per cent around
   that mean, so the energy and charge drawn differ from an exact step-by-step integration
   in the second order of that: parts per million on a standard cycle);
6. the pack's current and voltage limits are judged at the lowest state of charge the range
   uses (where the usable energy runs out): there the open-circuit voltage is lowest, so the
   current for a given power is highest and the terminal voltage lowest. A design that meets
   them there meets them at every higher state of charge.

Energies add up: battery = drag + rolling + grade + inertia + friction brakes + drivetrain
losses + motor losses + pack losses + auxiliary, step by step.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from evcalc.catalogue.arrays import OCV_GRID, POWER_GRID, TORQUE_GRID, CellArrays, MotorArrays
from evcalc.physics._array import Array
from evcalc.physics.cycle import Steps, run_time, uniform_bilinear, uniform_interp
from evcalc.sizing.batch_run import chunked

__all__ = [
    "KINDS",
    "SPEED_TOLERANCE",
    "BatchResult",
    "DesignBatch",
    "PackBatch",
    "Traces",
    "check_batch",
]

KINDS = (
    "motor_torque",
    "motor_speed",
    "rms_torque",
    "cell_current",
    "terminal_voltage",
    "soc",
)
"""Kinds of violation the check finds (the JSON `cycle.violations[].kind`), in report order."""

SPEED_TOLERANCE = 1e-3
"""A motor speed this far above the maximum passes: datasheet speeds carry 3-4 digits (the
same slack motor selection gives a fixed gear ratio)."""


class DesignBatch(NamedTuple):
    """Per-design vehicle and powertrain parameters, each of shape (designs,). [SI]"""

    mass: Array
    """Total mass (weight, rolling, grade). [kg]"""
    effective_mass: Array
    """Mass for the inertia force without the motors' rotors (added from the catalogue). [kg]"""
    rolling_resistance: Array
    """f0. [-]"""
    rolling_reference_speed: Array
    """v_ref of f = f0 (1 + (v / v_ref)^2); infinity for a constant f. [m/s]"""
    drag_area: Array
    """1/2 rho Cd A. [kg/m]"""
    wind_speed: Array
    """Head wind. [m/s]"""
    gravity: Array
    """[m/s^2]"""
    wheel_radius: Array
    """[m]"""
    gear_ratio: Array
    """Motor speed over wheel speed. [-]"""
    drivetrain_efficiency: Array
    """[-]"""
    motor_count: Array
    """Identical motors sharing the load. [-]"""
    motor: NDArray[np.intp]
    """Row of each design's motor in the :class:`MotorArrays`."""
    regen: Array
    """Share of the braking force routed through the motors. [-]"""
    auxiliary_power: Array
    """Drawn at the pack terminals all the time. [W]"""
    motor_efficiency: Array
    """A fixed motor efficiency, or NaN to use the catalogue model. [-]"""


class PackBatch(NamedTuple):
    """Per-design pack parameters, each of shape (designs,). [SI]"""

    cell: NDArray[np.intp]
    """Row of each design's cell in the :class:`CellArrays`."""
    series: Array
    parallel: Array
    voltage_limit: Array
    """Lowest terminal voltage allowed: the controller's minimum or the cells' cut-off. [V]"""
    soc_start: Array
    """State of charge at the start of the cycle. [-]"""
    soc_low: Array
    """The lowest state of charge the range uses (where the usable energy runs out). [-]"""


class Traces(NamedTuple):
    """Step-by-step values, each of shape (designs, steps). [SI]"""

    time: Array
    speed: Array
    acceleration: Array
    force: Array
    wheel_torque: Array
    wheel_speed: Array
    motor_speed: Array
    motor_torque: Array
    """What each motor delivers, never beyond its envelope. [N m]"""
    demanded_torque: Array
    """What the cycle asks of each motor when driving (0 braking). [N m]"""
    peak_torque: Array
    continuous_torque: Array
    motor_efficiency: Array
    electrical_power: Array
    terminal_power: Array
    friction_power: Array
    pack_current: Array
    terminal_voltage: Array
    soc: Array
    low_current: Array
    low_cell_current: Array
    low_terminal_voltage: Array
    cell_current_limit: Array
    violations: dict[str, NDArray[np.bool_]]


class BatchResult(NamedTuple):
    """What the check found for each design; arrays of shape (designs,). [SI, energies in J]"""

    duration: float
    distance: float
    tractive_positive: Array
    tractive_negative: Array
    drag: Array
    rolling: Array
    grade: Array
    inertia: Array
    friction_brake: Array
    drivetrain_loss: Array
    undelivered: Array
    """What the cycle asks at the wheels beyond what the motors' envelope delivers (0 when
    the design follows the cycle); the energies balance as battery = drag + rolling + grade
    + inertia + friction_brake - undelivered + losses + auxiliary."""
    motor_loss: Array
    motor_input: Array
    regen: Array
    auxiliary: Array
    electrical: Array
    pack_loss: Array
    battery: Array
    soc_end: Array
    rms_torque: Array
    rated_torque: Array
    peak_terminal: Array
    """Largest power drawn at the pack terminals. [W]"""
    peak_charge: Array
    """Largest power fed back at the pack terminals (positive; 0 when none). [W]"""
    violation_steps: dict[str, NDArray[np.intp]]
    worst: dict[str, Array]
    traces: Traces | None = None

    @property
    def feasible(self) -> NDArray[np.bool_]:
        """Designs with no violation of any kind."""
        total = sum(self.violation_steps.values(), np.zeros_like(self.rms_torque, dtype=np.intp))
        return np.asarray(total == 0)


def check_batch(
    steps: Steps,
    designs: DesignBatch,
    motors: MotorArrays,
    packs: PackBatch | None = None,
    cells: CellArrays | None = None,
    *,
    traces: bool = False,
    chunk: int | None = None,
    workers: int | None = None,
) -> BatchResult:
    """Drive every design over the steps; the energies, the violations and (optionally) traces.

    Parameters
    ----------
    steps
        The cycle's steps (:func:`evcalc.physics.cycle.steps`).
    designs
        Vehicles and powertrains, one entry per design.
    motors
        The motors the designs index into.
    packs, cells
        Packs and the cells they index into; without them the check stops at the pack
        terminals (electrical energy; no pack current, voltage or state of charge).
    traces
        Keep the step-by-step values (memory grows with designs x steps).
    chunk
        Designs per chunk (default: about 16,000 design-steps, so the chunk's arrays stay in
        the core's caches).
    workers
        Processes that check shares of the designs side by side (default: one per core for
        batches of more than about two million design-steps, else none; 1 for none). numpy's
        small-array work holds the interpreter lock, so threads would not help.
    """
    return chunked(
        _check_rows,
        (steps, motors, cells),
        (designs, packs),
        designs=len(designs.mass),
        steps=len(steps.dt),
        keep=traces,
        chunk=chunk,
        workers=workers,
    )


def _check_rows(
    shared: tuple[Steps, MotorArrays, CellArrays | None],
    rows: tuple[DesignBatch, PackBatch | None],
    keep: bool,
) -> BatchResult:
    """One chunk of designs, as :func:`evcalc.sizing.batch_run.chunked` calls it."""
    st, motors, cells = shared
    designs, packs = rows
    return _check_chunk(st, designs, motors, packs, cells, keep)


def _per(x: Array) -> Array | float:
    """A per-design figure as a column (designs, 1), or a plain float when every design
    shares it, so that what depends on it alone stays one trace long."""
    if len(x) == 1:
        return float(x[0])
    first = float(x[0])
    if not (x != first).any():
        return first
    return np.asarray(x, dtype=np.float64)[:, None]


def _flat(x: Array | float, designs: int) -> Array:
    """A per-design result (a float, a column or a vector) as a vector of ``designs``."""
    if isinstance(x, np.ndarray) and x.size == designs:
        return x.reshape(designs)
    return np.full(designs, float(x))


def _check_chunk(
    st: Steps,
    d: DesignBatch,
    motors: MotorArrays,
    packs: PackBatch | None,
    cells: CellArrays | None,
    keep: bool,
) -> BatchResult:
    dt, v, a = st.dt, st.speed, st.acceleration
    n_d = len(d.mass)
    shape = (n_d, len(dt))
    duration = st.duration
    k = d.motor
    vdt = st.vdt

    # 1. road load: each part a per-design figure (a float when shared) times a trace term,
    #    so a shared vehicle's force is computed once; a stopped vehicle needs no force (its
    #    brakes hold it) and its energies are zero (v = 0)
    inertia = motors.rotor_inertia[k]
    if inertia.any():
        rotors = d.motor_count * inertia * d.gear_ratio**2 / d.wheel_radius**2
        inertia_mass = _per(d.effective_mass + rotors)
    else:
        inertia_mass = _per(d.effective_mass)
    weight = _per(d.mass * d.gravity)
    rolling_weight = weight * _per(d.rolling_resistance)
    drag_area = _per(d.drag_area)
    sin_term = st.sin
    v_ref = _per(d.rolling_reference_speed)
    rolling_term = st.cos if v_ref == math.inf else st.cos * (1.0 + (v / v_ref) ** 2)
    wind = _per(d.wind_speed)
    if isinstance(wind, float) and wind == 0.0:
        drag_term = st.still_air
    else:
        air = v + wind
        drag_term = air * np.abs(air)
    force = np.where(
        v > 0.0,
        inertia_mass * a
        + weight * sin_term
        + rolling_weight * rolling_term
        + drag_area * drag_term,
        0.0,
    )
    wheel_power = force * v
    driving = force > 0.0

    # 2. motors: the position on the envelope's uniform speed grid, and the envelope there
    top = TORQUE_GRID - 1
    max_speed = motors.max_speed[k]
    pos = v * (d.gear_ratio / (d.wheel_radius * max_speed) * top)[:, None]
    speed_over = pos > top * (1.0 + SPEED_TOLERANCE)
    j = np.minimum(pos.astype(np.intp), top)
    index = j + (k * TORQUE_GRID)[:, None]
    available = motors.peak_flat.take(index) + (pos - j) * motors.peak_slope.take(index)
    if speed_over.any():
        available[speed_over] = 0.0

    # 3. torque: driving through the drivetrain; braking through the motors (their share, within
    #    the envelope), the friction brakes taking the rest
    per_torque = d.wheel_radius / (d.gear_ratio * d.motor_count)
    torque_drive = force * _per(per_torque / d.drivetrain_efficiency)
    regen_share = d.regen * motors.regenerative[k]
    torque_regen = np.minimum(
        np.maximum(force * _per(-per_torque * d.drivetrain_efficiency * regen_share), 0.0),
        available,
    )
    # what the motors deliver: never more than their envelope (where the cycle asks more, the
    # step is a violation and the energy is what the envelope gives)
    torque = np.clip(torque_drive, 0.0, available) - torque_regen
    # all motors' shaft power: torque x speed, speed = pos x max_speed / top
    shaft_scale = (d.motor_count * max_speed / top)[:, None]
    torque_pos = torque * pos
    shaft = torque_pos * shaft_scale

    # 4. motor losses from the catalogue model
    efficiency = _efficiency(motors, k, pos, torque, torque_pos)
    fixed = d.motor_efficiency
    if not np.isnan(fixed).all():
        efficiency = np.where(np.isnan(fixed)[:, None], efficiency, fixed[:, None])
    electrical = np.where(driving, shaft / efficiency, shaft * efficiency)
    aux = _per(d.auxiliary_power)

    if packs is not None and cells is not None:
        c = packs.cell
        series = packs.series[:, None]
        resistance = (cells.resistance[c] * packs.series / packs.parallel)[:, None]
        v_start = series * _ocv(cells, c, packs.soc_start)[:, None]
        # the pack's charge limit caps regeneration: the friction brakes take the rest
        i_charge = (packs.parallel * cells.max_charge_current[c])[:, None]
        charge_limit = v_start * i_charge + resistance * i_charge**2 + aux
        over = -electrical > charge_limit
        if over.any():
            scale = np.where(over, charge_limit / np.where(over, -electrical, 1.0), 1.0)
            electrical = electrical * scale
            shaft = shaft * scale
            torque = torque * scale
    terminal = electrical + aux

    violations: dict[str, NDArray[np.bool_]] = {
        "motor_torque": torque_drive > available * (1.0 + 1e-9),
        "motor_speed": speed_over,
    }
    rms = np.sqrt(((torque * torque) @ dt) / duration) if duration > 0 else np.zeros(n_d)
    rated = motors.rated_torque[k]
    rms_over = rms > rated * (1.0 + 1e-9)
    worst: dict[str, Array] = {"rms_torque": np.where(rms_over, rms, 0.0)}
    motor_speed = pos * (max_speed / top)[:, None]
    worst["motor_torque"] = _extreme(violations["motor_torque"], torque_drive, largest=True)
    worst["motor_speed"] = _extreme(speed_over, motor_speed, largest=True)

    pack_loss = np.zeros(n_d)
    battery: Array | float = terminal @ dt
    soc_end = np.full(n_d, np.nan)
    traced: dict[str, Array] = {}
    if packs is not None and cells is not None:
        twice = 2.0 * terminal
        four_rp = (4.0 * resistance) * terminal
        inverse_capacity = (1.0 / (packs.parallel * cells.capacity[c]))[:, None]
        soc_start = packs.soc_start[:, None]
        # 5. state of charge: the current at the open-circuit voltage of the cycle's mean state
        #    of charge (the charge the cycle's energy takes at the starting voltage, halved):
        #    over one cycle the voltage moves by a few per cent around that mean, and the
        #    energy and charge drawn differ from a step-by-step integration in the second
        #    order of that (parts per million on a standard cycle, a test keeps it so)
        used = (terminal @ dt) / v_start[:, 0] * inverse_capacity[:, 0]
        soc_mid = np.clip(packs.soc_start - 0.5 * used, 0.0, 1.0)
        v_oc = series * _ocv(cells, c, soc_mid)[:, None]
        current = _current(twice, four_rp, v_oc, resistance)
        drawn = np.cumsum(current * dt, axis=1)
        soc_end = soc_start[:, 0] - drawn[:, -1] * inverse_capacity[:, 0]
        pack_loss = resistance[:, 0] * ((current * current) @ dt)
        battery = v_oc[:, 0] * (current @ dt)
        low = packs.soc_low[:, None]
        lowest = soc_start[:, 0] - np.max(drawn, axis=1) * inverse_capacity[:, 0]
        soc: Array | None = None
        if keep or (lowest < low[:, 0] - 1e-9).any():
            soc = soc_start - drawn * inverse_capacity
            violations["soc"] = soc < low - 1e-9
            worst["soc"] = _extreme(violations["soc"], soc, largest=False)

        # 6. limits at the lowest state of charge the range uses: the current a power needs
        #    rises with the power (up to the most the pack gives), so each current limit is a
        #    limit on the terminal power, and no square root is taken where nothing breaks
        v_low = series * _ocv(cells, c, packs.soc_low)[:, None]
        n_par = packs.parallel[:, None]
        continuous = cells.max_discharge_current[c][:, None]
        pulse = cells.pulse_discharge_current[c][:, None]
        v_room = (v_low - packs.voltage_limit[:, None] * (1.0 - 1e-9)) / resistance
        above = terminal > _power_at(continuous * n_par * (1.0 + 1e-9), v_low, resistance)
        current_over = terminal > _power_at(pulse * n_par * (1.0 + 1e-9), v_low, resistance)
        voltage_under = terminal > _power_at(v_room, v_low, resistance, beyond=True)
        too_long = np.zeros(shape, dtype=bool)
        rows_above = np.flatnonzero(above.any(axis=1)) if above.any() else ()
        if len(rows_above):
            held = run_time(above[rows_above], dt)
            too_long[rows_above] = held > cells.pulse_duration[c[rows_above]][:, None] + 1e-9
            current_over = current_over | too_long
        violations["cell_current"] = current_over
        violations["terminal_voltage"] = voltage_under
        if keep or current_over.any() or voltage_under.any():
            i_low = _current(twice, four_rp, v_low, resistance)
            cell_low = i_low / n_par
            v_terminal_low = v_low - resistance * i_low
            worst["cell_current"] = _extreme(current_over, cell_low, largest=True)
            worst["terminal_voltage"] = _extreme(voltage_under, v_terminal_low, largest=False)
            if keep:
                assert soc is not None
                traced = {
                    "pack_current": current,
                    "terminal_voltage": v_oc - resistance * current,
                    "soc": soc,
                    "low_current": i_low,
                    "low_cell_current": cell_low,
                    "low_terminal_voltage": v_terminal_low,
                    "cell_current_limit": np.where(too_long, continuous, pulse),
                }
    none = np.zeros(n_d, dtype=np.intp)
    counts = {
        kind: mask.sum(axis=1, dtype=np.intp) if mask.any() else none
        for kind, mask in violations.items()
    }
    counts["rms_torque"] = np.where(rms_over, len(dt), 0)
    for kind in KINDS:
        counts.setdefault(kind, np.zeros(n_d, dtype=np.intp))
        worst.setdefault(kind, np.zeros(n_d))

    # energies from a few sums: the braking split and the losses follow from the signs
    positive = np.maximum(wheel_power, 0.0) @ dt
    tractive_positive = _flat(positive, n_d)
    tractive_negative = _flat(wheel_power @ dt, n_d) - tractive_positive
    shaft_total = shaft @ dt
    shaft_positive = np.maximum(shaft, 0.0) @ dt
    shaft_negative = shaft_total - shaft_positive
    regen_wheel = -shaft_negative / d.drivetrain_efficiency
    # where the cycle asks more than the envelope, the wheels get what the motors deliver
    # through the drivetrain: the rest is not delivered, not a negative loss
    shortfall = tractive_positive - d.drivetrain_efficiency * shaft_positive
    undelivered = np.where(shortfall > 1e-9 * np.maximum(tractive_positive, 1.0), shortfall, 0.0)
    electrical_total = electrical @ dt
    motor_input = np.maximum(electrical, 0.0) @ dt

    trace_data = None
    if keep:
        empty = np.full(shape, np.nan)

        def full(x: Array | float) -> Array:
            return np.broadcast_to(x, shape).astype(float)

        regen_wheel_power = np.where(driving, 0.0, -shaft / d.drivetrain_efficiency[:, None])
        trace_data = Traces(
            time=full(st.end),
            speed=full(v),
            acceleration=full(a),
            force=full(force),
            wheel_torque=full(force * _per(d.wheel_radius)),
            wheel_speed=full(v / _per(d.wheel_radius)),
            motor_speed=motor_speed,
            motor_torque=torque,
            demanded_torque=np.maximum(torque_drive, 0.0) * np.ones(shape),
            peak_torque=available,
            continuous_torque=uniform_interp(motors.continuous_curve, k, pos / top),
            motor_efficiency=full(efficiency),
            electrical_power=electrical,
            terminal_power=full(terminal),
            friction_power=full(np.where(driving, 0.0, -wheel_power - regen_wheel_power)),
            pack_current=traced.get("pack_current", empty),
            terminal_voltage=traced.get("terminal_voltage", empty),
            soc=traced.get("soc", empty),
            low_current=traced.get("low_current", empty),
            low_cell_current=traced.get("low_cell_current", empty),
            low_terminal_voltage=traced.get("low_terminal_voltage", empty),
            cell_current_limit=full(traced.get("cell_current_limit", empty)),
            violations={
                kind: np.broadcast_to(mask, shape).copy() for kind, mask in violations.items()
            }
            | {"rms_torque": np.broadcast_to(rms_over[:, None], shape).copy()},
        )
    return BatchResult(
        duration=duration,
        distance=st.distance,
        tractive_positive=tractive_positive,
        tractive_negative=tractive_negative,
        drag=_flat(drag_area * (drag_term @ vdt), n_d),
        rolling=_flat(rolling_weight * (rolling_term @ vdt), n_d),
        grade=_flat(weight * (sin_term @ vdt), n_d),
        inertia=_flat(inertia_mass * (a @ vdt), n_d),
        friction_brake=-tractive_negative - regen_wheel,
        drivetrain_loss=(shaft_positive - tractive_positive + undelivered)
        + (regen_wheel + shaft_negative),
        undelivered=np.asarray(undelivered, dtype=np.float64),
        motor_loss=electrical_total - shaft_total,
        motor_input=motor_input,
        regen=motor_input - electrical_total,
        auxiliary=np.asarray(d.auxiliary_power * duration, dtype=np.float64),
        electrical=_flat(terminal @ dt, n_d),
        pack_loss=np.asarray(pack_loss, dtype=np.float64),
        battery=_flat(battery, n_d),
        soc_end=soc_end,
        rms_torque=np.asarray(rms, dtype=np.float64),
        rated_torque=rated,
        peak_terminal=np.max(terminal, axis=1)
        if np.ndim(terminal) == 2
        else np.full(n_d, np.max(terminal)),
        peak_charge=np.maximum(
            -(
                np.min(terminal, axis=1)
                if np.ndim(terminal) == 2
                else np.full(n_d, np.min(terminal))
            ),
            0.0,
        ),
        violation_steps=counts,
        worst=worst,
        traces=trace_data,
    )


def _extreme(mask: NDArray[np.bool_], values: Array, *, largest: bool) -> Array:
    """The largest (or smallest) value where ``mask`` holds, per design; 0 where it never
    does."""
    if not mask.any():
        return np.zeros(mask.shape[0])
    if largest:
        return np.asarray(np.max(np.where(mask, values, -np.inf), axis=1), dtype=np.float64)
    found = np.min(np.where(mask, values, np.inf), axis=1)
    return np.asarray(np.where(np.isfinite(found), found, 0.0), dtype=np.float64)


def _efficiency(
    motors: MotorArrays,
    k: NDArray[np.intp],
    pos: Array,
    torque: Array,
    torque_pos: Array,
) -> Array:
    """Each design's motor efficiency at its operating points: on the power-fraction grid when
    every motor of the chunk has a power-only model, else on the (speed, torque) grid.

    ``pos`` is the position on the envelope's speed grid; ``torque_pos`` torque times it."""
    if not motors.has_map[k].any():
        # |P| / P_peak on the power grid, P = T w = T pos max_speed / top
        top = POWER_GRID - 1
        scale = motors.max_speed[k] / (TORQUE_GRID - 1) * top / motors.peak_power[k]
        power_pos = np.minimum(np.abs(torque_pos) * scale[:, None], top)
        j = power_pos.astype(np.intp)
        index = j + (k * POWER_GRID)[:, None]
        return motors.power_flat.take(index) + (power_pos - j) * motors.power_slope.take(index)
    return uniform_bilinear(
        motors.efficiency,
        k,
        pos / (TORQUE_GRID - 1),
        np.abs(torque) / motors.peak_torque[k][:, None],
    )


def _ocv(cells: CellArrays, c: NDArray[np.intp], soc: Array) -> Array:
    """Cell open-circuit voltage at states of charge (per design, or per design and step):
    the nearest point of the fine uniform grid (half a step is 0.05 % of state of charge)."""
    soc = np.asarray(soc, dtype=np.float64)
    top = OCV_GRID - 1
    pos = np.minimum(np.maximum(soc, 0.0), 1.0) * top + 0.5
    if soc.ndim == 1:
        return np.asarray(cells.ocv[c, pos.astype(np.intp)], dtype=np.float64)
    index = pos.astype(np.intp) + (c * OCV_GRID)[:, None]
    return np.asarray(cells.ocv.ravel().take(index), dtype=np.float64)


def _power_at(
    current: Array, open_circuit: Array, resistance: Array, *, beyond: bool = False
) -> Array:
    """The terminal power at which the pack current reaches ``current`` (per design), from
    P = V_oc I - R I^2; beyond the most the pack gives (I >= V_oc / 2R) no power reaches it:
    infinity, or with ``beyond`` the most the pack gives (a power above it cannot be
    delivered at all). [W]"""
    peak = open_circuit * open_circuit / (4.0 * resistance)
    power = open_circuit * current - resistance * current * current
    reachable = current < open_circuit / (2.0 * resistance)
    return np.where(reachable, power, peak if beyond else np.inf)


def _current(twice_power: Array, four_rp: Array, open_circuit: Array, resistance: Array) -> Array:
    """Pack current for a terminal power, from P = V_oc I - R I^2
    (:func:`evcalc.physics.battery.pack_current`, its cancellation-free root); where no
    current delivers the power, the matched-load current V_oc / (2 R), the most the pack
    gives. [A]

    ``twice_power`` is 2 P and ``four_rp`` 4 R P, shared by the caller's three calls. Where
    4 R P > V_oc^2 the root is taken as 0, and 2 P / V_oc then exceeds V_oc / (2 R): the
    minimum is the matched-load current (no ``errstate`` needed, a few microseconds a call).
    """
    root = np.sqrt(np.maximum(open_circuit * open_circuit - four_rp, 0.0))
    return np.minimum(twice_power / (open_circuit + root), open_circuit / (2.0 * resistance))
