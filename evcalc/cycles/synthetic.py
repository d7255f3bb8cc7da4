"""Synthetic cycles for small vehicles (robots, scooters, carts): accelerate, cruise, brake,
idle; repeated."""

from __future__ import annotations

import math

import numpy as np

from evcalc.cycles.model import Cycle, FloatArray, make_cycle
from evcalc.errors import InputError
from evcalc.units import KMH

__all__ = ["MAX_POINTS", "trapezoid_cycle"]

MAX_POINTS = 10_000_000
"""The most points a synthetic cycle may have (about 240 MB of arrays)."""

_MERGE = 1e-6  # grid points closer than this share of a step to a breakpoint are dropped


def _checked(name: str, value: float, *, zero_ok: bool = False) -> float:
    """A parameter as a float, finite and positive (or not negative)."""
    number = float(value)
    ok = math.isfinite(number) and (number >= 0 if zero_ok else number > 0)
    if isinstance(value, bool) or not ok:
        bound = "not negative" if zero_ok else "positive"
        raise InputError(f"expected a finite number, {bound}", key=f"trapezoid.{name}", given=value)
    return number


def trapezoid_cycle(
    *,
    speed: float,
    acceleration: float,
    deceleration: float,
    cruise_distance: float | None = None,
    cruise_time: float | None = None,
    idle: float = 0.0,
    repeat: int = 1,
    step: float = 1.0,
) -> Cycle:
    """A trapezoidal speed trace: from rest at a constant ``acceleration`` to ``speed``, a
    cruise, a stop at a constant ``deceleration``, then ``idle`` at rest; ``repeat`` times.

    Parameters
    ----------
    speed
        Cruising speed. [m/s]
    acceleration
        Acceleration from rest to ``speed``. [m/s^2]
    deceleration
        Deceleration from ``speed`` to rest, a positive magnitude. [m/s^2]
    cruise_distance, cruise_time
        Length of the cruise, as a distance [m] or a time [s]; at most one. Neither: no
        cruise (the trace turns from acceleration straight to braking at ``speed``).
    idle
        Time at rest after each stop. [s]
    repeat
        How many times the pattern is driven.
    step
        Sampling interval. [s] The breakpoints (end of acceleration, of cruise, of braking, of
        idle) are added to the grid exactly, so steps near them are shorter (a grid point
        within a millionth of a step of a breakpoint is left out); the trace is linear between
        points and its trapezoid distance is exact.

    Returns
    -------
    Cycle
        Named ``"trapezoid"``, flat (zero grade). Each repetition lasts
        :math:`v/a + t_c + v/b + t_{idle}` and covers
        :math:`v^2 / (2a) + d_c + v^2 / (2b)` with :math:`d_c = v t_c`.

    Raises
    ------
    InputError
        For a parameter that is not finite and positive (``idle`` and the cruise: not
        negative; ``repeat``: a whole number from 1), both cruise forms, or a cycle of more
        than :data:`MAX_POINTS` points. The key names the parameter (``trapezoid.speed``).
    """
    v = _checked("speed", speed)
    a = _checked("acceleration", acceleration)
    b = _checked("deceleration", deceleration)
    dt = _checked("step", step)
    rest = _checked("idle", idle, zero_ok=True)
    if isinstance(repeat, bool) or not isinstance(repeat, int) or repeat < 1:
        raise InputError(
            "expected a whole number, at least 1", key="trapezoid.repeat", given=repeat
        )
    if cruise_distance is not None and cruise_time is not None:
        raise InputError(
            "expected cruise_distance or cruise_time, not both", key="trapezoid.cruise_time"
        )
    if cruise_time is not None:
        cruise = _checked("cruise_time", cruise_time, zero_ok=True)
    elif cruise_distance is not None:
        cruise = _checked("cruise_distance", cruise_distance, zero_ok=True) / v
    else:
        cruise = 0.0
    # one repetition's breakpoints (time s, speed m/s); zero-length segments left out
    t_bp = [0.0, v / a]
    v_bp = [0.0, v]
    for length, end_speed in ((cruise, v), (v / b, 0.0), (rest, 0.0)):
        if length > 0:
            t_bp.append(t_bp[-1] + length)
            v_bp.append(end_speed)
    period = t_bp[-1]
    total = period * repeat
    points = total / dt + len(t_bp) * repeat + 1
    if not points <= MAX_POINTS:
        raise InputError(
            f"the cycle would last {total:.4g} s, about {points:.3g} points at a step of "
            f"{dt:g} s; at most {MAX_POINTS:,} (a longer step, a shorter cycle or fewer "
            "repeats)",
            key="trapezoid",
        )
    offsets = period * np.arange(repeat)
    breaks_t = np.append((offsets[:, None] + np.array(t_bp[:-1])[None, :]).ravel(), total)
    breaks_v = np.append(np.tile(v_bp[:-1], repeat), v_bp[-1])
    time = _with_breakpoints(np.arange(0.0, total, dt), breaks_t, dt)
    trace = np.interp(time, breaks_t, breaks_v)
    cruise_text = f"cruise {v * cruise:.4g} m" if cruise > 0 else "no cruise"
    return make_cycle(
        "trapezoid",
        time,
        trace,
        description=(
            f"trapezoid: 0 to {v / KMH:.4g} km/h at {a:.4g} m/s^2, {cruise_text}, brake at "
            f"{b:.4g} m/s^2, idle {rest:.4g} s" + ("" if repeat == 1 else f"; {repeat} times")
        ),
        source="synthetic (accelerate, cruise, brake, idle)",
    )


def _with_breakpoints(grid: FloatArray, breaks: FloatArray, step: float) -> FloatArray:
    """The sampling grid with the breakpoints added; grid points that nearly coincide with a
    breakpoint are dropped (no needlessly tiny steps)."""
    at = np.clip(np.searchsorted(breaks, grid), 1, breaks.size - 1)
    nearest = np.minimum(np.abs(grid - breaks[at - 1]), np.abs(breaks[at] - grid))
    return np.union1d(grid[nearest > _MERGE * step], breaks)
