"""Gearing between motor and wheels, with the drivetrain's losses.

References
----------
.. [1] "Build a Model and Survey the Dynamics of Electric Vehicles according to the Testing
   Cycle", eq. 9 and section III.B: i = n_motor / n_wheel,
   n_wheel = 30 v / (pi r_w).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from evcalc.physics._array import Array, f64


def wheel_torque(force: ArrayLike, wheel_radius: ArrayLike) -> Array:
    """Torque at the wheels for a tractive force at the tyre contacts, T_w = F r. [N m]

    Parameters
    ----------
    force : array_like
        Total tractive force, positive when driving. [N]
    wheel_radius : array_like
        Rolling radius. [m]
    """
    return f64(f64(force) * f64(wheel_radius))


def wheel_speed(speed: ArrayLike, wheel_radius: ArrayLike) -> Array:
    """Wheel angular speed from vehicle speed, w = v / r (rolling without slip). [rad/s]

    Parameters
    ----------
    speed : array_like
        Vehicle speed. [m/s]
    wheel_radius : array_like
        Rolling radius. [m]
    """
    return f64(f64(speed) / f64(wheel_radius))


def motor_speed(wheel_speed: ArrayLike, gear_ratio: ArrayLike) -> Array:
    """Motor angular speed, w_m = i w_w. [rad/s]

    Parameters
    ----------
    wheel_speed : array_like
        Wheel angular speed. [rad/s]
    gear_ratio : array_like
        Motor speed over wheel speed. [-]
    """
    return f64(f64(wheel_speed) * f64(gear_ratio))


def motor_torque(
    wheel_torque: ArrayLike,
    gear_ratio: ArrayLike,
    efficiency: ArrayLike,
    motor_count: ArrayLike = 1,
    *,
    driving: bool | None = None,
) -> Array:
    """Torque of each motor for a total wheel torque, with drivetrain losses. [N m]

    Parameters
    ----------
    wheel_torque : array_like
        Total torque at the driven wheels, positive when driving. [N m]
    gear_ratio : array_like
        Motor speed over wheel speed. [-]
    efficiency : array_like
        Drivetrain (gearbox and final drive) efficiency. [-]
    motor_count : array_like
        Identical motors sharing the load. [-]
    driving : bool or None
        The direction the power flows through the drivetrain: None from the sign of each
        torque; True (motors to wheels) or False (wheels to motors) for every element, for a
        caller that splits the two directions itself.

    Notes
    -----
    Driving, the motors supply T_w / (i eta); braking through the motors (T_w < 0) the
    drivetrain loses in the other direction, so the motors take T_w eta / i. Computed as
    T_w times a per-drivetrain factor, so a batch of drivetrains (a column) over a torque
    trace (a row) costs one product.
    """
    t = f64(wheel_torque)
    eta = f64(efficiency)
    shared = f64(gear_ratio) * f64(motor_count)
    if driving is None:
        return f64(np.where(t >= 0.0, t * (1.0 / (eta * shared)), t * (eta / shared)))
    return f64(t * (1.0 / (eta * shared) if driving else eta / shared))


def wheel_force(
    motor_torque: ArrayLike,
    gear_ratio: ArrayLike,
    efficiency: ArrayLike,
    wheel_radius: ArrayLike,
    motor_count: int = 1,
) -> Array:
    """Total tractive force at the wheels from the torque of each motor. [N]

    Parameters
    ----------
    motor_torque : array_like
        Torque of each motor, positive when driving. [N m]
    gear_ratio : array_like
        Motor speed over wheel speed. [-]
    efficiency : array_like
        Drivetrain (gearbox and final drive) efficiency. [-]
    wheel_radius : array_like
        Rolling radius. [m]
    motor_count : int
        Identical motors driving together. [-]

    Returns
    -------
    numpy.ndarray
        Force at the tyre contacts, negative when the motors brake. [N]

    Notes
    -----
    The inverse of :func:`motor_torque`: driving, F = n T_m i eta / r; braking through the
    motors (T_m < 0) the drivetrain loses in the other direction, F = n T_m i / (eta r).
    """
    t = f64(motor_torque)
    i = f64(gear_ratio)
    eta = f64(efficiency)
    return f64(np.where(t >= 0.0, t * i * eta, t * i / eta) * motor_count / f64(wheel_radius))


def wheel_power(
    motor_power: ArrayLike, efficiency: ArrayLike, *, driving: bool | None = None
) -> Array:
    """Power at the wheels for a total mechanical power at the motor shafts. [W]

    Parameters
    ----------
    motor_power : array_like
        Power at the motor shafts, positive when driving; or the energy of a flow in one
        direction (the drivetrain's loss is a share of it either way). [W]
    efficiency : array_like
        Drivetrain efficiency. [-]
    driving : bool or None
        The direction the power flows: None from the sign of each power; True (motors to
        wheels) or False (wheels to motors) for every element, for a caller that has split
        the two directions.

    Notes
    -----
    The inverse of :func:`motor_power`: driving, P_w = P_m eta; braking through the motors
    (P_m < 0), P_w = P_m / eta, the wheels giving up more than the motors receive.
    """
    p = f64(motor_power)
    eta = f64(efficiency)
    if driving is None:
        return f64(np.where(p >= 0.0, p * eta, p / eta))
    return f64(p * eta if driving else p / eta)


def motor_power(wheel_power: ArrayLike, efficiency: ArrayLike) -> Array:
    """Total mechanical power at the motor shafts for a wheel power. [W]

    Parameters
    ----------
    wheel_power : array_like
        Power at the wheels, positive when driving. [W]
    efficiency : array_like
        Drivetrain efficiency. [-]
    """
    p = f64(wheel_power)
    eta = f64(efficiency)
    return f64(np.where(p >= 0.0, p / eta, p * eta))


def ratio_for_speed(
    motor_speed: ArrayLike, vehicle_speed: ArrayLike, wheel_radius: ArrayLike
) -> Array:
    """Gear ratio that puts a vehicle speed at a motor speed, i = w_m r / v. [-]

    Parameters
    ----------
    motor_speed : array_like
        Motor angular speed. [rad/s]
    vehicle_speed : array_like
        Vehicle speed. [m/s]
    wheel_radius : array_like
        Rolling radius. [m]

    Notes
    -----
    The paper [1] eq. 9 with n_wheel = 30 v / (pi r_w) [rpm]: i = n_motor / n_wheel.
    """
    return f64(f64(motor_speed) * f64(wheel_radius) / f64(vehicle_speed))


def vehicle_speed(motor_speed: ArrayLike, gear_ratio: ArrayLike, wheel_radius: ArrayLike) -> Array:
    """Vehicle speed at a motor speed through a ratio, v = w_m r / i (the inverse of
    :func:`ratio_for_speed` for the speed): at the motor's maximum speed, the fastest the
    vehicle goes through that ratio. [m/s]

    Parameters
    ----------
    motor_speed : array_like
        Motor angular speed. [rad/s]
    gear_ratio : array_like
        Reduction, motor turns per wheel turn. [-]
    wheel_radius : array_like
        Rolling radius. [m]
    """
    return f64(f64(motor_speed) * f64(wheel_radius) / f64(gear_ratio))
