"""The lecture's vehicle models (unicycle, differential drive, kinematic bicycle): hand
calculations, and properties any planar rigid-body motion has.

Where the lecture's slides depart: they write the wheel speeds w_r = v_r r and w_l = v_l r,
and the radius of curvature R = (v_r + v_l) / (v_r - v_l). Rolling without slip, the slide
before them, is v = r w, so w = v / r; and adding and subtracting the slide's own
v_r = omega (R + L/2) and v_l = omega (R - L/2) gives v = omega R and v_r - v_l = omega L, so
R = v / omega = (L/2) (v_r + v_l) / (v_r - v_l). The tests below use the derived forms and
show the slides' figures beside them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from evcalc.physics import kinematics
from evcalc.physics.kinematics import (
    bicycle_path,
    bicycle_rates,
    body_velocity,
    slip_angle,
    turn_radius,
    unicycle_path,
    unicycle_rates,
    wheel_speeds,
)

speeds = st.floats(-5.0, 5.0, allow_nan=False)
rates = st.floats(-3.0, 3.0, allow_nan=False)
radii = st.floats(0.05, 0.5)
tracks = st.floats(0.2, 2.0)


def test_a_robot_turning_in_place_by_hand() -> None:
    # omega = 1 rad/s, no forward speed, wheels 0.1 m in radius 0.5 m apart: each wheel's
    # ground speed is omega L / 2 = 0.25 m/s, forward on the right, backward on the left,
    # so w = 0.25 / 0.1 = +-2.5 rad/s (the slide's w = v r would give 0.025 rad/s)
    right, left = wheel_speeds(0.0, 1.0, 0.1, 0.5)
    assert float(right) == pytest.approx(2.5, rel=1e-12)
    assert float(left) == pytest.approx(-2.5, rel=1e-12)
    # in place: the centre of curvature is the axle's midpoint
    assert float(turn_radius(0.25, -0.25, 0.5)) == pytest.approx(0.0, abs=1e-15)


def test_an_arc_by_hand() -> None:
    # v_r = 1.2 m/s, v_l = 0.8 m/s, L = 0.5 m: v = 1.0 m/s, omega = 0.4 / 0.5 = 0.8 rad/s,
    # R = v / omega = 1.25 m = (0.5 / 2) x 2.0 / 0.4 (the slide's (v_r + v_l) / (v_r - v_l)
    # is 5, a pure number, four times too large here)
    v, omega = body_velocity(1.2 / 0.1, 0.8 / 0.1, 0.1, 0.5)
    assert float(v) == pytest.approx(1.0, rel=1e-12)
    assert float(omega) == pytest.approx(0.8, rel=1e-12)
    assert float(turn_radius(1.2, 0.8, 0.5)) == pytest.approx(1.25, rel=1e-12)
    # a right turn is a negative radius; a straight an infinite one
    assert float(turn_radius(0.8, 1.2, 0.5)) == pytest.approx(-1.25, rel=1e-12)
    assert math.isinf(float(turn_radius(1.0, 1.0, 0.5)))


@given(speeds, rates, radii, tracks)
def test_wheel_speeds_and_body_velocity_invert_each_other(
    v: float, omega: float, r: float, track: float
) -> None:
    right, left = wheel_speeds(v, omega, r, track)
    back_v, back_omega = body_velocity(right, left, r, track)
    assert float(back_v) == pytest.approx(v, abs=1e-9)
    assert float(back_omega) == pytest.approx(omega, abs=1e-9)


@given(speeds, rates, radii, tracks)
def test_a_mirrored_motion_swaps_the_wheels(v: float, omega: float, r: float, track: float) -> None:
    right, left = wheel_speeds(v, omega, r, track)
    mirrored_right, mirrored_left = wheel_speeds(v, -omega, r, track)
    assert float(mirrored_right) == pytest.approx(float(left), abs=1e-12)
    assert float(mirrored_left) == pytest.approx(float(right), abs=1e-12)


@given(speeds, radii, tracks)
def test_a_straight_run_turns_both_wheels_alike(v: float, r: float, track: float) -> None:
    right, left = wheel_speeds(v, 0.0, r, track)
    assert float(right) == pytest.approx(float(left), abs=1e-15)
    assert float(right) == pytest.approx(v / r, rel=1e-12)


@given(
    st.floats(0.1, 5.0),
    st.floats(0.05, 2.0),
    st.integers(1, 200),
)
def test_a_constant_turn_is_a_circle_of_radius_v_over_omega(
    v: float, omega: float, steps: int
) -> None:
    # held v and omega: every pose lies on the circle about (0, v / omega) through the start,
    # whatever the step (the arcs are integrated exactly), and the heading is omega t
    t = np.linspace(0.0, 10.0, steps + 1)
    pose = unicycle_path(t, np.full_like(t, v), np.full_like(t, omega))
    radius = v / omega
    distance = np.hypot(pose.x, pose.y - radius)
    np.testing.assert_allclose(distance, radius, rtol=1e-9)
    np.testing.assert_allclose(pose.heading, omega * t, rtol=1e-12, atol=1e-12)


def test_the_lecture_s_first_order_step_converges_to_the_exact_arc() -> None:
    # x' - x = v cos(theta) dt, y' - y = v sin(theta) dt, theta' - theta = omega dt: its error
    # over a quarter circle falls as dt (first order), towards the exact arc's end point
    v, omega = 2.0, 0.5
    end = np.pi / 2 / omega
    exact = unicycle_path(np.array([0.0, end]), np.full(2, v), np.full(2, omega))
    assert float(exact.x[-1]) == pytest.approx(v / omega, rel=1e-12)
    assert float(exact.y[-1]) == pytest.approx(v / omega, rel=1e-12)
    errors = []
    for n in (100, 1000):
        dt = end / n
        x = y = theta = 0.0
        for _ in range(n):
            rates = unicycle_rates(v, theta, omega)
            x, y, theta = x + float(rates.x) * dt, y + float(rates.y) * dt, theta + omega * dt
        errors.append(math.hypot(x - float(exact.x[-1]), y - float(exact.y[-1])))
    assert errors[1] < errors[0] / 8


@given(st.floats(-0.6, 0.6), st.floats(0.5, 2.0), st.floats(0.5, 2.0))
def test_the_slip_angle_is_the_rear_share_of_the_steer(
    delta: float, front: float, rear: float
) -> None:
    beta = float(slip_angle(delta, front, rear))
    assert math.tan(beta) == pytest.approx(rear / (front + rear) * math.tan(delta), abs=1e-12)
    # the centre of gravity moves between the rear wheel's direction (0) and the front's
    assert abs(beta) <= abs(delta) + 1e-15
    # mirrored steer, mirrored slip; no steer, no slip
    assert float(slip_angle(-delta, front, rear)) == pytest.approx(-beta, abs=1e-15)


def test_the_bicycle_by_hand() -> None:
    # delta = 0.1 rad, l_f = 1.2 m, l_r = 1.6 m, v = 10 m/s, heading 0:
    # tan beta = 1.6 / 2.8 x 0.1003347 = 0.0573341, beta = 0.0572714 rad;
    # psi' = 10 x 0.9983604 x 0.1003347 / 2.8 = 0.357751 rad/s
    tan_beta = 1.6 / 2.8 * math.tan(0.1)
    beta = math.atan(tan_beta)
    assert tan_beta == pytest.approx(0.0573341, rel=1e-6)
    assert beta == pytest.approx(0.0572714, rel=1e-6)
    rates = bicycle_rates(10.0, 0.0, 0.1, 1.2, 1.6)
    assert float(rates.x) == pytest.approx(10.0 * math.cos(beta), rel=1e-12)
    assert float(rates.y) == pytest.approx(10.0 * math.sin(beta), rel=1e-12)
    assert float(rates.heading) == pytest.approx(0.357751, rel=1e-5)
    # held, the centre of gravity runs a circle of radius v / psi' = 27.952 m about a centre
    # at right angles to its velocity
    t = np.linspace(0.0, 20.0, 41)
    pose = bicycle_path(t, np.full_like(t, 10.0), np.full_like(t, 0.1), 1.2, 1.6)
    radius = 10.0 / float(rates.heading)
    centre = (-radius * math.sin(beta), radius * math.cos(beta))
    np.testing.assert_allclose(np.hypot(pose.x - centre[0], pose.y - centre[1]), radius, rtol=1e-9)


def test_the_bicycle_without_steer_runs_straight() -> None:
    t = np.linspace(0.0, 5.0, 11)
    pose = bicycle_path(t, np.full_like(t, 3.0), np.zeros_like(t), 1.0, 1.5, (1.0, 2.0, 0.3))
    np.testing.assert_allclose(pose.heading, 0.3, atol=1e-15)
    np.testing.assert_allclose(pose.x, 1.0 + 3.0 * t * math.cos(0.3), rtol=1e-12)
    np.testing.assert_allclose(pose.y, 2.0 + 3.0 * t * math.sin(0.3), rtol=1e-12)


def test_a_point_ahead_of_the_axle_by_hand() -> None:
    # turning in place at 1 rad/s while the yaw rate rises at 2 rad/s^2, a point 0.3 m ahead
    # of the axle: pulled back by omega^2 x = 0.3 m/s^2, pushed left by omega' x = 0.6 m/s^2
    a_x, a_y = kinematics.body_point_acceleration(0.0, 0.0, 1.0, 2.0, 0.3)
    assert a_x == pytest.approx(-0.3, rel=1e-12)
    assert a_y == pytest.approx(0.6, rel=1e-12)
    # driving at 2 m/s on an arc of 4 m radius (0.5 rad/s) and braking at 1 m/s^2: the axle's
    # own centripetal v omega = 1 m/s^2, and at 0.3 m ahead -1 - 0.25 x 0.3
    a_x, a_y = kinematics.body_point_acceleration(-1.0, 2.0, 0.5, 0.0, 0.3)
    assert a_x == pytest.approx(-1.075, rel=1e-12)
    assert a_y == pytest.approx(1.0, rel=1e-12)


@given(
    v=st.floats(min_value=0.0, max_value=5.0),
    omega=st.floats(min_value=-3.0, max_value=3.0),
    dv=st.floats(min_value=-3.0, max_value=3.0),
    domega=st.floats(min_value=-5.0, max_value=5.0),
    x=st.floats(min_value=-1.0, max_value=1.0),
)
def test_a_point_s_acceleration_is_the_derivative_of_its_velocity(
    v: float, omega: float, dv: float, domega: float, x: float
) -> None:
    # the point's world velocity u(t) = v e_x + omega x e_y (body axes turning at omega):
    # differentiate numerically over a short time and turn back into the body's frame
    def velocity(t: float) -> np.ndarray:
        heading = omega * t + 0.5 * domega * t * t
        speed, rate = v + dv * t, omega + domega * t
        e_x = np.array([math.cos(heading), math.sin(heading)])
        e_y = np.array([-math.sin(heading), math.cos(heading)])
        return speed * e_x + rate * x * e_y

    step = 1e-6
    world = (velocity(step) - velocity(-step)) / (2 * step)
    a_x, a_y = kinematics.body_point_acceleration(dv, v, omega, domega, x)
    assert float(a_x) == pytest.approx(world[0], abs=1e-5)
    assert float(a_y) == pytest.approx(world[1], abs=1e-5)
