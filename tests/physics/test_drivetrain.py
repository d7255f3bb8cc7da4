"""Tests of evcalc.physics.drivetrain: the wheel force from motor torque, and the way back."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from evcalc.physics.drivetrain import (
    motor_power,
    motor_speed,
    motor_torque,
    wheel_force,
    wheel_power,
    wheel_speed,
    wheel_torque,
)


def test_wheel_force_by_hand() -> None:
    # two motors of 100 N m through 8:1 at 95 %, 0.3 m wheels: 2 x 100 x 8 x 0.95 / 0.3 N
    assert float(wheel_force(100.0, 8.0, 0.95, 0.3, 2)) == pytest.approx(5066.667, rel=1e-6)
    # braking through the motors: the drivetrain loses on the way back, F = T i / (eta r)
    assert float(wheel_force(-100.0, 8.0, 0.95, 0.3)) == pytest.approx(-2807.018, rel=1e-6)
    # no torque, no force (limiting case)
    assert float(wheel_force(0.0, 8.0, 0.95, 0.3)) == 0.0


def test_wheel_force_scalars_and_arrays_agree() -> None:
    torques = np.array([-50.0, 0.0, 50.0, 200.0])
    ratios = np.array([[4.0], [9.0]])
    forces = wheel_force(torques, ratios, 0.9, 0.31, 3)
    assert forces.shape == (2, 4)
    for row, i in enumerate(ratios[:, 0]):
        for col, t in enumerate(torques):
            assert forces[row, col] == pytest.approx(
                float(wheel_force(t, i, 0.9, 0.31, 3)), rel=1e-15
            )


@given(
    torque=st.floats(-500.0, 500.0),
    ratio=st.floats(0.5, 20.0),
    eta=st.floats(0.5, 1.0),
    radius=st.floats(0.1, 0.5),
    count=st.integers(1, 4),
)
def test_wheel_force_inverts_motor_torque(
    torque: float, ratio: float, eta: float, radius: float, count: int
) -> None:
    force = float(wheel_force(torque, ratio, eta, radius, count))
    back = float(motor_torque(force * radius, ratio, eta, count))
    assert back == pytest.approx(torque, rel=1e-12, abs=1e-12)


def test_motor_torque_by_hand_each_way() -> None:
    # 3000 N on 0.3 m wheels, 8:1 at 95 %, two motors: 900 N m at the wheels;
    # driving each motor gives 900 / (8 x 0.95 x 2), braking it takes 900 x 0.95 / (8 x 2)
    t_w = float(wheel_torque(3000.0, 0.3))
    assert t_w == pytest.approx(900.0, rel=1e-12)
    assert float(motor_torque(t_w, 8.0, 0.95, 2)) == pytest.approx(59.210526, rel=1e-7)
    assert float(motor_torque(-t_w, 8.0, 0.95, 2)) == pytest.approx(-53.4375, rel=1e-12)


def test_motor_torque_with_the_direction_given_equals_the_sign_rule() -> None:
    # a caller that splits the two directions gets, on its own side of zero, what the sign
    # rule gives; and each direction applies its loss to every element it is given
    torques = np.array([-400.0, -10.0, 0.0, 10.0, 400.0])
    ratios = np.array([[4.0], [9.5]])
    by_sign = motor_torque(torques, ratios, 0.93, 2)
    ahead = motor_torque(torques, ratios, 0.93, 2, driving=True)
    back = motor_torque(torques, ratios, 0.93, 2, driving=False)
    np.testing.assert_allclose(np.where(torques >= 0, ahead, back), by_sign, rtol=1e-15)
    np.testing.assert_allclose(ahead, torques / (ratios * 0.93 * 2), rtol=1e-15)
    np.testing.assert_allclose(back, torques * 0.93 / (ratios * 2), rtol=1e-15)


def test_motor_speed_from_vehicle_speed_by_hand() -> None:
    # 30 m/s on 0.3 m wheels: 100 rad/s at the wheels, 819 rad/s behind 8.19:1
    assert float(motor_speed(wheel_speed(30.0, 0.3), 8.19)) == pytest.approx(819.0, rel=1e-12)


@given(power=st.floats(-1e5, 1e5), eta=st.floats(0.5, 1.0))
def test_wheel_power_inverts_motor_power(power: float, eta: float) -> None:
    back = float(wheel_power(motor_power(power, eta), eta))
    assert back == pytest.approx(power, rel=1e-12, abs=1e-9)
    # the loss is the drivetrain's either way: driving the wheels get less than the shafts
    # give, braking they give up more than the shafts receive (P_w <= P_m both ways)
    assert float(wheel_power(power, eta)) <= power + 1e-12 * abs(power)
    # with the direction given, the same on its own side of zero
    ahead, back = wheel_power(power, eta, driving=True), wheel_power(power, eta, driving=False)
    assert float(ahead if power >= 0 else back) == pytest.approx(float(wheel_power(power, eta)))
