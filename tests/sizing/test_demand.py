"""Demand: operating points, the 0-to-v power search, peak and continuous envelopes."""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from evcalc.catalogue.loader import load_catalogue
from evcalc.sizing.demand import compute_demand, mass_breakdown, power_for_acceleration_time
from evcalc.sizing.motor_fit import with_motor
from evcalc.spec import Spec, load_spec, parse_spec
from tests.conftest import ROOT


def _spec(**sections: Any) -> Spec:
    data: dict[str, Any] = {
        "vehicle": {
            "layout": "four-wheeler",
            "curb_mass": 1000.0,
            "wheelbase": 2.5,
            "cg_to_front_axle": 1.2,
            "cg_height": 0.5,
            "track": 1.5,
            "wheel_radius": 0.3,
            "frontal_area": 2.0,
            "drag_coefficient": 0.3,
            "rolling_resistance": 0.01,
        },
        "environment": {"gravity": 9.81},
        "requirements": {"top_speed": 30.0},
    }
    for name, values in sections.items():
        data.setdefault(name, {}).update(values)
    if data["vehicle"]["layout"] == "two-wheeler":
        del data["vehicle"]["track"]  # its wheels run in line: a track is refused
    return parse_spec(data)


def test_lecture_power_example_as_operating_points() -> None:
    # The lecture "Power requirements", as a spec: 1000 kg, 10 % grade at 1 m/s,
    # mu_r 0.015, g 9.81, no aero (Cd ~ 0), start at 0.5 m/s^2. Recomputed (see
    # tests/physics/test_roadload.py): 1122.56 N / 1.123 kW moving; at the hill start the
    # force is 1622.56 N with no rotating mass (the lecture's 1015 N and 1.515 kW are slips).
    # The spec gives no rotating mass, so the default estimate m_eff = 1.03 m applies:
    # inertia 1.03 x 1000 x 0.5 = 515 N, force 1122.56 + 515 = 1637.56 N (recomputed by hand).
    spec = _spec(
        vehicle={"rolling_resistance": 0.015, "drag_coefficient": 1e-9},
        requirements={
            "top_speed": 1.0,
            "grade": {"slope": "10 %", "speed": "1 m/s"},
            "hill_start": {"slope": "10 %", "acceleration": "0.5 m/s^2"},
        },
    )
    d = compute_demand(spec)
    assert d.points["grade"].force == pytest.approx(1122.56, rel=1e-4)
    assert d.points["grade"].wheel_power == pytest.approx(1122.56, rel=1e-4)
    assert d.points["hill_start"].force == pytest.approx(1637.56, rel=1e-4)
    assert d.points["hill_start"].inertia == pytest.approx(515.0)
    assert d.mass.rotating_mass_estimated
    assert d.peak.binding["force"] == "hill_start"
    assert d.continuous.binding["force"] == "grade"


def test_zero_to_v_power_matches_the_closed_form_without_resistance() -> None:
    # No rolling or aero: below v_b the force is P / v_b (t1 = m v_b^2 / P), above it
    # P = m v dv/dt (t2 = m (v^2 - v_b^2) / (2 P)); so P = m (v^2 + v_b^2) / (2 t).
    # 1000 kg, 0 to 30 m/s in 10 s, v_b = 10 m/s: P = 1000 (900 + 100) / 20 = 50 kW; with the
    # default rotating-mass estimate m_eff = 1030 kg (no rotating mass in the spec), recomputed
    # by hand: P = 1030 (900 + 100) / 20 = 51.5 kW.
    spec = _spec(vehicle={"rolling_resistance": 0.0, "drag_coefficient": 1e-9})
    mass = mass_breakdown(spec)
    assert mass.effective == pytest.approx(1030.0, rel=1e-12)
    power = power_for_acceleration_time(spec, mass, 30.0, 10.0, 10.0)
    assert power == pytest.approx(51.5e3, rel=1e-4)


def test_rotating_mass_default_estimate_and_spec_values() -> None:
    # No rotating_mass_factor and no wheel_inertia: the default estimate m_eff = 1.03 m,
    # flagged as an estimate. Either key given: the spec's figures as given (1.0 included).
    estimated = mass_breakdown(_spec())
    assert estimated.effective == pytest.approx(1030.0, rel=1e-12)
    assert estimated.rotating_mass_estimated
    given = mass_breakdown(_spec(vehicle={"rotating_mass_factor": 1.0}))
    assert given.effective == pytest.approx(1000.0, rel=1e-12)
    assert not given.rotating_mass_estimated
    # four wheels of 0.9 kg m^2 at r = 0.3 m: 1000 + 4 x 0.9 / 0.09 = 1040 kg
    wheels = mass_breakdown(_spec(vehicle={"wheel_inertia": "0.9 kg m^2"}))
    assert wheels.effective == pytest.approx(1040.0, rel=1e-12)
    assert not wheels.rotating_mass_estimated


def test_zero_to_v_needs_more_power_than_a_constant_acceleration_guess() -> None:
    # The envelope delivers less than the peak power below the base speed, so the power
    # that meets "0 to v in t" is above the average m v^2 / (2 t).
    spec = _spec(requirements={"acceleration": {"to": "100 km/h", "time": "10 s"}})
    d = compute_demand(spec)
    v = 100 / 3.6
    assert d.points["acceleration"].wheel_power > 1000 * v**2 / (2 * 10)
    assert d.peak.binding["wheel_power"] == "acceleration"
    # the acceleration point sits at the base speed, a third of the target by default
    assert d.points["acceleration"].speed == pytest.approx(v / 3)


def test_impossible_acceleration_is_infinite_power() -> None:
    spec = _spec(requirements={"acceleration": {"to": "100 km/h", "time": "0.00001 s"}})
    # needs about 43 GW: beyond the 1 GW ceiling of the search, reported as impossible
    d = compute_demand(spec)
    assert math.isinf(d.points["acceleration"].wheel_power)


def test_motor_and_battery_side_follow_ratio_and_efficiencies() -> None:
    # 1 motor, ratio 8, drivetrain 0.9, motor 0.9 at its rated point, 100 W auxiliary.
    spec = _spec(
        powertrain={
            "gear_ratio": 8.0,
            "drivetrain_efficiency": 0.9,
            "motor_efficiency": 0.9,
            "auxiliary_power": "100 W",
        }
    )
    demand = compute_demand(spec)
    p = demand.points["top_speed"]
    assert p.motor_torque == pytest.approx(p.wheel_torque / (8 * 0.9))
    assert p.motor_speed == pytest.approx(p.wheel_speed * 8)
    assert p.motor_power == pytest.approx(p.wheel_power / 0.9)
    # the battery side needs the motor's losses at the point: unknown before a motor
    assert p.battery_power is None
    # with one, its loss law at 0.9 rated (the same as the entry with efficiency 0.9)
    motor = load_catalogue().motor("nissan-leaf-em57-110kw")
    q = with_motor(spec, demand, motor, 1, 8.0).points["top_speed"]
    assert q.motor_torque is not None and q.motor_speed is not None
    loss = float(motor.with_efficiency(0.9).loss_at(q.motor_speed, q.motor_torque))
    assert q.battery_power == pytest.approx(p.wheel_power / 0.9 + loss + 100, rel=1e-12)
    assert with_motor(spec, demand, motor, 1, 8.0).motor_efficiency == 0.9
    # wheel torque and speed are consistent with the wheel power
    assert p.wheel_torque * p.wheel_speed == pytest.approx(p.wheel_power)


def test_two_motors_share_the_torque() -> None:
    one = compute_demand(_spec(powertrain={"gear_ratio": 5.0}))
    two = compute_demand(_spec(powertrain={"gear_ratio": 5.0, "motor_count": 2}))
    t1, t2 = one.points["top_speed"].motor_torque, two.points["top_speed"].motor_torque
    assert t1 is not None and t2 is not None
    assert t2 == pytest.approx(t1 / 2)


def test_city_car_top_speed_point() -> None:
    # specs/city-car.toml is the NEDC paper's car: 1959 kg, f = 0.018 (1 + v^2/1500)
    # (v_ref written as 38.73 m/s), g 9.8, Table I aero (rho 1.18, Cd 0.4): rolling 601.6 N,
    # aero 681.8 N at 120 km/h; wheel power 1283.4 N x 33.33 m/s = 42.78 kW.
    d = compute_demand(load_spec(ROOT / "specs" / "city-car.toml"))
    p = d.points["top_speed"]
    assert d.mass.total == pytest.approx(1959.0)
    assert p.rolling == pytest.approx(601.6, rel=2e-4)
    assert p.aero == pytest.approx(681.78, rel=1e-4)
    assert p.wheel_power == pytest.approx((601.6 + 681.78) * 120 / 3.6, rel=2e-4)
    assert p.wheel_speed * 60 / (2 * math.pi) == pytest.approx(1061.0, rel=1e-3)


@settings(max_examples=30, deadline=None)
@given(
    m=st.floats(200.0, 3000.0),
    dm=st.floats(1.0, 500.0),
    t=st.floats(4.0, 30.0),
)
def test_acceleration_power_never_falls_as_mass_rises(m: float, dm: float, t: float) -> None:
    light = _spec(vehicle={"curb_mass": m}, requirements={"acceleration": {"to": 20.0, "time": t}})
    heavy = _spec(
        vehicle={"curb_mass": m + dm}, requirements={"acceleration": {"to": 20.0, "time": t}}
    )
    p_light = compute_demand(light).points["acceleration"].wheel_power
    p_heavy = compute_demand(heavy).points["acceleration"].wheel_power
    assert p_heavy >= p_light * (1 - 1e-6)


@pytest.mark.parametrize(
    ("layout", "axle", "wheels", "share"),
    [
        ("four-wheeler", "front", None, 0.5),
        ("four-wheeler", "all", None, 1.0),
        ("two-wheeler", "rear", None, 0.5),
        ("three-wheeler-delta", "rear", None, 2 / 3),  # two rear wheels of three
        ("three-wheeler-tadpole", "rear", None, 1 / 3),  # one rear wheel of three
        ("four-wheeler", "rear", 6, 0.5),  # six wheels: no word on the axles, half
    ],
)
def test_driveline_share_of_the_rotating_mass(
    layout: str, axle: str, wheels: int | None, share: float
) -> None:
    # The estimated rotating mass is 3 % of 1000 kg; the driven wheels take their share.
    vehicle: dict[str, Any] = {"layout": layout, "driven_axle": axle}
    if wheels is not None:
        vehicle["wheels"] = wheels
    mass = mass_breakdown(_spec(vehicle=vehicle))
    assert mass.effective == pytest.approx(1030.0)
    assert mass.driveline == pytest.approx(30.0 * share, rel=1e-12)
