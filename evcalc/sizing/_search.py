"""Bracketing where a continuous function falls through zero, numpy-free (scipy stays off
start-up): the Illinois variant of regula falsi, after doubling to find a bracket."""

from __future__ import annotations

import math
from collections.abc import Callable


def crossing(
    f: Callable[[float], float],
    low: float,
    high: float,
    f_low: float,
    f_high: float,
    rel: float = 1e-9,
    steps: int = 100,
) -> tuple[float, float]:
    """Narrow ``(low, high)`` around where a continuous ``f`` turns from ``f_low >= 0`` at
    ``low`` to ``f_high < 0`` at ``high``, until the bracket is ``rel`` of ``high`` wide.

    The Illinois variant of regula falsi: the secant's crossing, with the value kept at an end
    that stays halved, so that both ends close in (superlinearly, a handful of evaluations
    where bisection takes some thirty). Returns the last value found with ``f >= 0`` and the
    first with ``f < 0``.
    """
    kept = 0  # +1: the last two steps moved the low end; -1: the high end
    for _ in range(steps):
        if high - low <= rel * abs(high):
            break
        x = (low * f_high - high * f_low) / (f_high - f_low)
        if not low < x < high:  # rounding at a flat end: halve instead
            x = 0.5 * (low + high)
        fx = f(x)
        if fx < 0.0:
            high, f_high = x, fx
            if kept == -1:
                f_low *= 0.5
            kept = -1
        else:
            low, f_low = x, fx
            if kept == 1:
                f_high *= 0.5
            kept = 1
    return low, high


def threshold(
    f: Callable[[float], float],
    low: float,
    high: float,
    ceiling: float = math.inf,
    rel: float = 1e-9,
) -> tuple[float, float]:
    """Bracket the threshold of a continuous ``f``, non-negative at ``low``, that falls below
    zero from the threshold up: ``high`` doubles until ``f(high) < 0`` (``(low, inf)`` past
    ``ceiling``), then :func:`crossing` narrows the bracket. Returns the last value found
    with ``f >= 0`` and the first with ``f < 0``."""
    f_low, f_high = f(low), f(high)
    while f_high >= 0.0:
        low, f_low, high = high, f_high, high * 2.0
        if high > ceiling:
            return low, math.inf
        f_high = f(high)
    return crossing(f, low, high, f_low, f_high, rel)
