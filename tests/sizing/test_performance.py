"""Sustained requirements are judged on the continuous envelope (issue: the grade speed was
read on the peak envelope, 80.5 km/h printed against 43.1 km/h sustained for the city car)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from evcalc.pipeline import SIZE_STEPS, run
from evcalc.sizing.demand import resistance
from evcalc.sizing.motor_fit import flat_top_speed, shortfalls
from evcalc.spec import load_spec

SPECS = Path(__file__).resolve().parents[2] / "specs"


@pytest.mark.parametrize("name", ["city-car.toml", "van.toml", "delivery-trike.toml"])
def test_sustained_speeds_come_from_the_continuous_envelope(name: str) -> None:
    spec = load_spec(SPECS / name)
    design = run(spec, str(SPECS / name), SIZE_STEPS)
    perf, choice = design.performance, design.motor
    assert perf is not None and choice is not None and choice.motor is not None
    assert perf.sustained_top_speed is not None and perf.grade_speed is not None
    # the continuous envelope never gives more than the peak one
    assert perf.sustained_top_speed <= perf.top_speed * (1 + 1e-9)
    slope = spec.requirements.grade.slope  # type: ignore[union-attr]
    mass = design.demand.mass.total
    burst = flat_top_speed(
        choice.motor,
        choice.motor_count,
        choice.ratio,  # type: ignore[arg-type]
        spec,
        design.demand,
        slope,
        design.stability.traction_force(mass, slope),
    )
    assert perf.grade_speed <= burst * (1 + 1e-9)
    # at the sustained grade speed the continuous wheel force carries the road load, by hand:
    # n T_c(i v / r) i eta / r >= grade + rolling + drag
    v = perf.grade_speed
    r, i = spec.vehicle.wheel_radius, choice.ratio
    torque = float(choice.motor.continuous_torque_at(i * v / r))  # type: ignore[operator]
    force = choice.motor_count * torque * i * spec.powertrain.drivetrain_efficiency / r  # type: ignore[operator]
    load = float(np.asarray(resistance(spec, design.demand.mass, v, slope)))
    assert force >= load * (1 - 1e-9)


def test_a_top_speed_only_reached_in_a_burst_is_a_shortfall() -> None:
    from evcalc.sizing.motor_fit import Performance

    burst_only = Performance(34.0, 33.3, None, None, None, None, sustained_top_speed=30.0)
    (found,) = shortfalls(burst_only)
    assert found.code == "motor.top-speed" and found.value == pytest.approx(30.0)
    fine = burst_only._replace(sustained_top_speed=33.4)
    assert shortfalls(fine) == []
