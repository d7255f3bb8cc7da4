"""The trapezoid cycle for small vehicles, worked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evcalc.cycles import trapezoid_cycle
from evcalc.errors import InputError
from evcalc.units import KMH

V = 6 * KMH  # 5/3 m/s


def test_the_spec_example_by_hand() -> None:
    # 6 km/h = 5/3 m/s. Acceleration at 0.5 m/s^2: 10/3 s and v^2 / 2a = 25/9 m; cruise 200 m
    # at 5/3 m/s: 120 s; braking at 0.8 m/s^2: 25/12 s and 25/9 / 1.6 = 125/72 m; idle 10 s.
    # One pass: 10/3 + 120 + 25/12 + 10 = 135.41667 s and 25/9 + 200 + 125/72 = 204.51389 m.
    cycle = trapezoid_cycle(
        speed=V, acceleration=0.5, deceleration=0.8, cruise_distance=200.0, idle=10.0, repeat=5
    )
    assert cycle.name == "trapezoid"
    assert cycle.duration == pytest.approx(5 * (10 / 3 + 120 + 25 / 12 + 10), rel=1e-14)
    assert cycle.distance == pytest.approx(5 * (25 / 9 + 200 + 125 / 72), rel=1e-13)
    assert cycle.max_speed == pytest.approx(V, rel=1e-15)
    # the breakpoints are points of the trace
    for t, v in ((10 / 3, V), (10 / 3 + 120, V), (10 / 3 + 120 + 25 / 12, 0.0)):
        k = int(np.argmin(np.abs(cycle.time - t)))
        assert cycle.time[k] == pytest.approx(t, rel=1e-15)
        assert cycle.speed[k] == pytest.approx(v, abs=1e-15)
    # every step's acceleration is one of +a, 0, -b
    accel = np.diff(cycle.speed) / np.diff(cycle.time)
    for value in accel:
        assert min(abs(value - 0.5), abs(value), abs(value + 0.8)) < 1e-9
    assert bool(np.all(cycle.grade == 0))


def test_cruise_time_and_no_idle() -> None:
    # 10 m/s, 1 m/s^2 up (10 s, 50 m), 60 s of cruise (600 m), 2 m/s^2 down (5 s, 25 m), twice
    cycle = trapezoid_cycle(
        speed=10.0, acceleration=1.0, deceleration=2.0, cruise_time=60.0, repeat=2
    )
    assert cycle.duration == pytest.approx(150.0, rel=1e-15)
    assert cycle.distance == pytest.approx(1350.0, rel=1e-14)
    # the second pass starts at rest right where the first stops
    k = int(np.flatnonzero(np.isclose(cycle.time, 75.0))[0])
    assert cycle.speed[k] == 0.0 and cycle.speed[k + 1] > 0


def test_no_cruise_is_a_triangle() -> None:
    # to 4 m/s at 2 m/s^2 (2 s, 4 m), straight down at 1 m/s^2 (4 s, 8 m)
    cycle = trapezoid_cycle(speed=4.0, acceleration=2.0, deceleration=1.0)
    assert cycle.duration == pytest.approx(6.0, rel=1e-15)
    assert cycle.distance == pytest.approx(12.0, rel=1e-15)
    assert int(np.sum(cycle.speed == 4.0)) == 1


def test_fine_and_odd_steps_give_the_same_distance() -> None:
    coarse = trapezoid_cycle(speed=V, acceleration=0.5, deceleration=0.8, cruise_distance=200.0)
    fine = trapezoid_cycle(
        speed=V, acceleration=0.5, deceleration=0.8, cruise_distance=200.0, step=0.1
    )
    odd = trapezoid_cycle(
        speed=V, acceleration=0.5, deceleration=0.8, cruise_distance=200.0, step=7.3
    )
    assert fine.distance == pytest.approx(coarse.distance, rel=1e-13)
    assert odd.distance == pytest.approx(coarse.distance, rel=1e-13)
    assert fine.time.size > 10 * (coarse.time.size - 4)
    assert bool(np.all(np.diff(fine.time) > 1e-7))  # no sliver steps beside the breakpoints


@settings(max_examples=100, deadline=None)
@given(
    st.floats(0.5, 40.0),
    st.floats(0.1, 5.0),
    st.floats(0.1, 8.0),
    st.floats(0.0, 2000.0),
    st.floats(0.0, 60.0),
    st.integers(1, 5),
    st.floats(0.2, 3.0),
)
def test_distance_and_duration_formulas(
    v: float, a: float, b: float, d: float, idle: float, n: int, step: float
) -> None:
    cycle = trapezoid_cycle(
        speed=v, acceleration=a, deceleration=b, cruise_distance=d, idle=idle, repeat=n, step=step
    )
    assert cycle.duration == pytest.approx(n * (v / a + d / v + v / b + idle), rel=1e-12)
    assert cycle.distance == pytest.approx(n * (v**2 / (2 * a) + d + v**2 / (2 * b)), rel=1e-11)
    assert cycle.max_speed == pytest.approx(v, rel=1e-15)
    # no step is longer than asked, but for a grid point dropped within a millionth of a step
    # of a breakpoint
    assert float(np.max(np.diff(cycle.time))) <= step * (1 + 1.01e-6)


BAD = [
    ({"speed": 0.0}, "trapezoid.speed", "positive"),
    ({"speed": -1.0}, "trapezoid.speed", "positive"),
    ({"acceleration": math.nan}, "trapezoid.acceleration", "finite"),
    ({"deceleration": math.inf}, "trapezoid.deceleration", "finite"),
    ({"idle": -1.0}, "trapezoid.idle", "not negative"),
    ({"step": 0.0}, "trapezoid.step", "positive"),
    ({"cruise_distance": -5.0}, "trapezoid.cruise_distance", "not negative"),
    ({"repeat": 0}, "trapezoid.repeat", "whole number"),
    ({"repeat": True}, "trapezoid.repeat", "whole number"),
    ({"cruise_distance": 1.0, "cruise_time": 1.0}, "trapezoid.cruise_time", "not both"),
    ({"cruise_distance": 1e8, "speed": 1e-3}, "trapezoid", "at most 10,000,000"),
]


@pytest.mark.parametrize(
    ("change", "key", "words"), BAD, ids=[b[1] + str(i) for i, b in enumerate(BAD)]
)
def test_bad_parameters_name_the_key(change: dict[str, object], key: str, words: str) -> None:
    params: dict[str, object] = {"speed": 2.0, "acceleration": 0.5, "deceleration": 0.5}
    params.update(change)
    with pytest.raises(InputError) as info:
        trapezoid_cycle(**params)  # type: ignore[arg-type]
    assert info.value.key == key
    assert words in str(info.value)


def test_the_description_says_how_often_the_trip_repeats() -> None:
    once = trapezoid_cycle(speed=V, acceleration=0.5, deceleration=1.0, cruise_distance=10.0)
    ten = trapezoid_cycle(
        speed=V, acceleration=0.5, deceleration=1.0, cruise_distance=10.0, idle=5.0, repeat=10
    )
    assert once.description.endswith("idle 0 s")
    assert ten.description.endswith("idle 5 s; 10 times")
