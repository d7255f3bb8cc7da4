r"""Planar vehicle kinematics: the unicycle, the differential drive and the kinematic bicycle.

Pure functions over arrays, the vehicle models that open the "Vehicle Modeling" part of the
lecture "Introduction to Autonomous Electric Vehicles" [1]_: what a path asks of each wheel,
before any force.

- **Unicycle**: a pose (x, y, theta) moved by a forward speed v and a yaw rate omega,
  x' = v cos theta, y' = v sin theta, theta' = omega [1]_.
- **Differential drive**: two driven wheels of radius r on one axle, a track L apart, each
  rolling without slip (v = r w), the body turning about the instantaneous centre of
  curvature: v_r = omega (R + L/2), v_l = omega (R - L/2), so v = r (w_r + w_l) / 2,
  omega = r (w_r - w_l) / L and R = (L/2) (v_r + v_l) / (v_r - v_l) [1]_.
- **Kinematic bicycle**: the axles lumped into one front wheel (steered by delta) and one
  rear wheel, l_f and l_r from the centre of gravity; at the centre of gravity the velocity
  makes the slip angle beta with the heading psi, tan beta = l_r tan delta / (l_f + l_r), and
  x' = v cos(psi + beta), y' = v sin(psi + beta), psi' = v cos beta tan delta / (l_f + l_r)
  ([1]_; [2]_, chapter 2).

The lecture's slides write the wheel speeds w_r = v_r r and w_l = v_l r, and the radius of
curvature R = (v_r + v_l) / (v_r - v_l): rolling without slip, v = r w, gives w = v / r, and
adding and subtracting v_r = omega (R + L/2) and v_l = omega (R - L/2) gives R = (L/2) (v_r +
v_l) / (v_r - v_l) (a length, where the slide's is a pure number). The functions here use the
derived forms; ``tests/physics/test_kinematics.py`` says where the slides depart.

The poses are integrated step by step with the speeds held over each step, as a drive cycle's
steps are (:mod:`evcalc.physics.cycle`). Over a step of constant v and omega the unicycle
follows an arc, which is integrated exactly: the chord of length
v dt sinc(omega dt / 2) along the mean heading theta + omega dt / 2. As dt -> 0 it is the
lecture's first-order step x' - x = v cos theta dt.

References
----------
.. [1] "Introduction to Autonomous Electric Vehicles" (lecture), "Vehicle Modeling":
   unicycle model, differential-drive model, bicycle model.
.. [2] R. Rajamani, "Vehicle Dynamics and Control", 2nd ed., Springer, 2012, chapter 2
   (the kinematic model of lateral vehicle motion).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from evcalc.physics._array import Array, f64

__all__ = [
    "Pose",
    "bicycle_path",
    "bicycle_rates",
    "body_point_acceleration",
    "body_velocity",
    "slip_angle",
    "turn_radius",
    "unicycle_path",
    "unicycle_rates",
    "wheel_speeds",
]


class Pose(NamedTuple):
    """Planar positions and headings, arrays of one shape. [m, m, rad]"""

    x: Array
    y: Array
    heading: Array


def unicycle_rates(speed: ArrayLike, heading: ArrayLike, yaw_rate: ArrayLike) -> Pose:
    """The unicycle's pose rates, x' = v cos theta, y' = v sin theta, theta' = omega [1]_.
    [m/s, m/s, rad/s]

    Parameters
    ----------
    speed : array_like
        Forward speed v. [m/s]
    heading : array_like
        Heading theta, from the x axis, anticlockwise. [rad]
    yaw_rate : array_like
        omega, anticlockwise positive. [rad/s]
    """
    v, theta, w = np.broadcast_arrays(f64(speed), f64(heading), f64(yaw_rate))
    return Pose(f64(v * np.cos(theta)), f64(v * np.sin(theta)), f64(w))


def unicycle_path(
    time: ArrayLike,
    speed: ArrayLike,
    yaw_rate: ArrayLike,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> Pose:
    """The unicycle's pose at each time, from ``start``, each step driven at its end point's
    speed and yaw rate (a drive cycle's convention) and integrated exactly along its arc.
    [m, m, rad]

    Parameters
    ----------
    time : array_like
        Times, increasing, shape (n,). [s]
    speed, yaw_rate : array_like
        v and omega at each time, shape (n,); step i runs from time i - 1 to i at the values
        of point i. [m/s, rad/s]
    start : tuple of float
        (x, y, theta) at the first time. [m, m, rad]

    Returns
    -------
    Pose
        Arrays of shape (n,): theta_i = theta_(i-1) + omega_i dt, and the position moved by the
        chord v_i dt sinc(omega_i dt / 2) along theta_(i-1) + omega_i dt / 2.
    """
    t = f64(time)
    v = f64(np.broadcast_to(speed, t.shape))
    return _arcs(t, v, f64(np.broadcast_to(yaw_rate, t.shape)), np.zeros(t.size - 1), start)


def _arcs(
    time: Array, speed: Array, yaw_rate: Array, offset: Array, start: tuple[float, float, float]
) -> Pose:
    """Poses along arcs: over step i (time i - 1 to i) the heading turns at yaw_rate[i] and
    the point moves at speed[i] in the direction heading + offset[i - 1]; the chord of the
    arc, v dt sinc(omega dt / 2), lies along the mean direction."""
    dt = np.diff(time)
    turn = yaw_rate[1:] * dt
    heading = start[2] + np.concatenate([[0.0], np.cumsum(turn)])
    # np.sinc(x) = sin(pi x) / (pi x): the chord of an arc over its length, 1 on a straight
    chord = speed[1:] * dt * np.sinc(turn / (2.0 * np.pi))
    mean = heading[:-1] + offset + 0.5 * turn
    x = start[0] + np.concatenate([[0.0], np.cumsum(chord * np.cos(mean))])
    y = start[1] + np.concatenate([[0.0], np.cumsum(chord * np.sin(mean))])
    return Pose(f64(x), f64(y), f64(heading))


def wheel_speeds(
    speed: ArrayLike, yaw_rate: ArrayLike, wheel_radius: ArrayLike, track: ArrayLike
) -> tuple[Array, Array]:
    """A differential drive's right and left wheel speeds for a body speed and yaw rate,
    w_r = (v + omega L / 2) / r, w_l = (v - omega L / 2) / r (rolling without slip, v = r w,
    with v_r = omega (R + L/2) and v_l = omega (R - L/2) [1]_). [rad/s]

    Parameters
    ----------
    speed : array_like
        Forward speed of the axle's midpoint. [m/s]
    yaw_rate : array_like
        omega, anticlockwise (a left turn) positive. [rad/s]
    wheel_radius : array_like
        r. [m]
    track : array_like
        L, between the wheels' contact points. [m]
    """
    v, half = f64(speed), 0.5 * f64(yaw_rate) * f64(track)
    r = f64(wheel_radius)
    return f64((v + half) / r), f64((v - half) / r)


def body_velocity(
    right: ArrayLike, left: ArrayLike, wheel_radius: ArrayLike, track: ArrayLike
) -> tuple[Array, Array]:
    """A differential drive's forward speed and yaw rate from its wheel speeds,
    v = r (w_r + w_l) / 2, omega = r (w_r - w_l) / L [1]_. [m/s, rad/s]

    Parameters
    ----------
    right, left : array_like
        The wheels' angular speeds w_r and w_l. [rad/s]
    wheel_radius : array_like
        r. [m]
    track : array_like
        L. [m]
    """
    r = f64(wheel_radius)
    w_r, w_l = f64(right), f64(left)
    return f64(0.5 * r * (w_r + w_l)), f64(r * (w_r - w_l) / f64(track))


def body_point_acceleration(
    acceleration: ArrayLike,
    speed: ArrayLike,
    yaw_rate: ArrayLike,
    yaw_acceleration: ArrayLike,
    offset: ArrayLike,
) -> tuple[Array, Array]:
    r"""The acceleration, along the body and across it, of a point ``offset`` ahead of a
    unicycle's reference point (a differential drive's axle midpoint), in the body's frame.
    [m/s^2, m/s^2]

    Parameters
    ----------
    acceleration : array_like
        The reference point's forward acceleration v'. [m/s^2]
    speed : array_like
        Its forward speed v (it has no sideways speed: the wheels do not slide). [m/s]
    yaw_rate : array_like
        omega, anticlockwise positive. [rad/s]
    yaw_acceleration : array_like
        omega'. [rad/s^2]
    offset : array_like
        x, the point's distance ahead of the reference point on the body's axis (behind
        negative). [m]

    Returns
    -------
    tuple of numpy.ndarray
        a_x = v' - omega^2 x (forward positive) and a_y = v omega + omega' x (to the left
        positive).

    Notes
    -----
    The reference point's velocity v along the heading, which turns at omega, has the
    acceleration (v', v omega) in the body's frame; a point of the rigid body at r = (x, 0)
    from it adds the tangential omega' x r-hat-perpendicular and the centripetal -omega^2 r
    (the relative-acceleration equation a_P = a_O + alpha x r - omega^2 r: J. L. Meriam and
    L. G. Kraige, "Engineering Mechanics: Dynamics", chapter 5, "Relative acceleration").
    Turning in place (v = 0) a point ahead of the axle is pulled back towards it by
    omega^2 x and pushed sideways by omega' x.
    """
    dv, v, w, dw, x = (f64(a) for a in (acceleration, speed, yaw_rate, yaw_acceleration, offset))
    return f64(dv - w * w * x), f64(v * w + dw * x)


def turn_radius(right_speed: ArrayLike, left_speed: ArrayLike, track: ArrayLike) -> Array:
    """The radius from the instantaneous centre of curvature to the axle's midpoint,
    R = (L/2) (v_r + v_l) / (v_r - v_l) [1]_; positive for a left turn, infinite on a
    straight (v_r = v_l), 0 turning in place (v_r = -v_l). [m]

    Parameters
    ----------
    right_speed, left_speed : array_like
        The wheels' ground speeds v_r = r w_r and v_l = r w_l. [m/s]
    track : array_like
        L. [m]
    """
    v_r, v_l = f64(right_speed), f64(left_speed)
    total, difference = v_r + v_l, v_r - v_l
    with np.errstate(divide="ignore", invalid="ignore"):
        radius = 0.5 * f64(track) * total / difference
    straight = difference == 0.0
    return f64(np.where(straight, np.copysign(np.inf, np.where(total == 0.0, 1.0, total)), radius))


def slip_angle(steer: ArrayLike, front: ArrayLike, rear: ArrayLike) -> Array:
    """The kinematic bicycle's slip angle at the centre of gravity,
    beta = atan(l_r tan delta / (l_f + l_r)) ([1]_; [2]_, chapter 2). [rad]

    Parameters
    ----------
    steer : array_like
        The front wheel's steering angle delta. [rad]
    front, rear : array_like
        l_f and l_r, the centre of gravity to the front and rear axles. [m]
    """
    l_f, l_r = f64(front), f64(rear)
    return f64(np.arctan(l_r * np.tan(f64(steer)) / (l_f + l_r)))


def bicycle_rates(
    speed: ArrayLike, heading: ArrayLike, steer: ArrayLike, front: ArrayLike, rear: ArrayLike
) -> Pose:
    """The kinematic bicycle's pose rates at its centre of gravity, x' = v cos(psi + beta),
    y' = v sin(psi + beta), psi' = v cos beta tan delta / (l_f + l_r) ([1]_; [2]_, chapter 2).
    [m/s, m/s, rad/s]

    Parameters
    ----------
    speed : array_like
        Speed of the centre of gravity v. [m/s]
    heading : array_like
        The body's heading psi. [rad]
    steer : array_like
        delta. [rad]
    front, rear : array_like
        l_f and l_r. [m]
    """
    v, psi, delta = f64(speed), f64(heading), f64(steer)
    beta = slip_angle(delta, front, rear)
    yaw = v * np.cos(beta) * np.tan(delta) / (f64(front) + f64(rear))
    return Pose(f64(v * np.cos(psi + beta)), f64(v * np.sin(psi + beta)), f64(yaw))


def bicycle_path(
    time: ArrayLike,
    speed: ArrayLike,
    steer: ArrayLike,
    front: float,
    rear: float,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> Pose:
    """The kinematic bicycle's centre of gravity and heading at each time, from ``start``,
    each step at its end point's speed and steering angle. Over a step both hold, so beta and
    psi' hold: the centre of gravity runs an arc whose direction is psi + beta, integrated
    exactly as :func:`unicycle_path` integrates its own. [m, m, rad]

    Parameters
    ----------
    time : array_like
        Times, increasing, shape (n,). [s]
    speed, steer : array_like
        v and delta at each time, shape (n,). [m/s, rad]
    front, rear : float
        l_f and l_r. [m]
    start : tuple of float
        (x, y, psi) at the first time. [m, m, rad]
    """
    t = f64(time)
    delta = f64(np.broadcast_to(steer, t.shape))
    v = f64(np.broadcast_to(speed, t.shape))
    yaw = bicycle_rates(v, 0.0, delta, front, rear).heading
    return _arcs(t, v, yaw, slip_angle(delta, front, rear)[1:], start)
