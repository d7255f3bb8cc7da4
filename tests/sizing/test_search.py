"""The threshold searches behind the 0-to-v power, the constant-force need and the grade
margin, held to bisection."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest
from hypothesis import given
from hypothesis import strategies as st

from evcalc.sizing._search import crossing, threshold


def bracket(
    meets: Callable[[float], bool],
    low: float,
    high: float,
    ceiling: float = math.inf,
    rel: float = 1e-9,
    steps: int = 100,
) -> tuple[float, float]:
    """Bisection, the reference the searches are held to (evcalc used it before them):
    narrow ``(low, high)`` around the value where ``meets`` turns from false to true.

    ``meets`` is false at ``low`` and, for a monotone condition, true from the threshold up.
    ``high`` doubles until it meets (``(low, inf)`` when that passes ``ceiling``), then the
    bracket halves until it is ``rel`` of ``high`` wide. Returns the last value that does not
    meet and the first that does.
    """
    while not meets(high):
        low, high = high, high * 2.0
        if high > ceiling:
            return low, math.inf
    for _ in range(steps):
        mid = 0.5 * (low + high)
        if meets(mid):
            high = mid
        else:
            low = mid
        if high - low <= rel * high:
            break
    return low, high


def test_bracket_finds_a_threshold_beyond_the_first_guess() -> None:
    # x^2 >= 2e6 first holds at x = 1414.2; the search starts below it at 1000 and doubles.
    low, high = bracket(lambda x: x * x >= 2e6, 0.0, 1000.0)
    assert low < math.sqrt(2e6) <= high
    assert high == pytest.approx(math.sqrt(2e6), rel=1e-8)


def test_bracket_gives_up_past_the_ceiling() -> None:
    assert bracket(lambda x: False, 0.0, 1.0, ceiling=1e3) == (512.0, math.inf)


@given(
    root=st.floats(0.01, 0.99),
    steep=st.floats(0.1, 1e4),
    kink=st.floats(0.0, 1.0),
    bend=st.floats(0.0, 3.0),
)
def test_crossing_agrees_with_bisection(
    root: float, steep: float, kink: float, bend: float
) -> None:
    """A falling continuous function with a kink (the lesser of two limits, as the grade's
    traction and tip-back are): the Illinois bracket holds the same crossing as bisection."""

    def f(x: float) -> float:
        return min(steep * (root - x) * (1.0 + bend * x * x), steep * (root - x) + kink)

    low, high = crossing(f, 0.0, 1.0, f(0.0), f(1.0))
    assert f(low) >= 0.0 > f(high)
    assert high - low <= 1e-9 * high
    by_halves = bracket(lambda x: f(x) < 0.0, 0.0, 1.0)[0]
    assert low == pytest.approx(by_halves, rel=2e-9, abs=1e-12)


def test_crossing_needs_a_handful_of_evaluations_where_bisection_needs_thirty() -> None:
    calls: list[float] = []

    def f(x: float) -> float:
        calls.append(x)
        return 0.3 - x - 0.5 * x**3

    crossing(f, 0.0, 1.0, f(0.0), f(1.0))
    assert len(calls) - 2 <= 10
    calls.clear()
    bracket(lambda x: f(x) < 0.0, 0.0, 1.0)
    assert len(calls) >= 29


@given(need=st.floats(1.0, 1e6), first=st.floats(0.5, 2e3))
def test_threshold_agrees_with_bracket_on_a_time_that_falls_with_the_force(
    need: float, first: float
) -> None:
    """t(F) = 1 / (F - 1) beyond F = 1 (never below it), as an acceleration time falls with the
    force: the force making t = 1 / need is 1 + need, found from 1/t - 1/t(F) as from t(F) <= t."""
    time = 1.0 / need

    def time_at(force: float) -> float:
        return 1.0 / (force - 1.0) if force > 1.0 else math.inf

    def lag(force: float) -> float:
        reached = time_at(force)
        return 1.0 / time - (1.0 / reached if reached > 0.0 else math.inf)

    found = threshold(lag, 0.0, first)[1]
    assert found == pytest.approx(1.0 + need, rel=2e-9)
    assert found == pytest.approx(bracket(lambda f: time_at(f) <= time, 0.0, first)[1], rel=2e-9)


def test_threshold_gives_up_past_the_ceiling() -> None:
    assert threshold(lambda x: 1.0, 0.0, 1.0, ceiling=1e3) == (512.0, math.inf)
