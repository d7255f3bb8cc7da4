"""Road load: the force the wheels must deliver to move the vehicle.

All functions are SI and broadcast over numpy arrays.

The inertia force uses an effective mass that adds the rotating parts to the translating mass
(:func:`effective_mass`). When a vehicle's wheel inertia is not known, its rotating mass is
estimated by :data:`DEFAULT_ROTATING_MASS_FACTOR`.

References
----------
.. [1] "Introduction to Autonomous Electric Vehicles", lecture 1, section "Power
   requirements": F = m a + m g sin(theta) + mu_r m g cos(theta).
.. [2] "Build a Model and Survey the Dynamics of Electric Vehicles according to the Testing
   Cycle", eqs. 2-3 and section III.B: f = f0 (1 + v^2 / 1500), Z_d = 1/2 C_d rho F u^2.
.. [3] T. D. Gillespie, "Fundamentals of Vehicle Dynamics", SAE International (1992),
   chapter 2, "Acceleration performance": the mass factor of the rotating parts.
.. [4] US EPA, 40 CFR 1066.210, "Dynamometers": the road load a chassis dynamometer applies,
   F = A + B v + C v^2 + M_e a + M g sin(atan(G)), with the target coefficients A [lbf or N],
   B [lbf/mph or N s/m] and C [lbf/mph^2 or N s^2/m^2] found by coastdown (40 CFR 1066 subpart
   D; SAE J2263) and published in EPA's "Data on Cars used for Testing Fuel Economy" (the
   Test Car List).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from evcalc.physics._array import Array, f64, figure
from evcalc.units import STANDARD_GRAVITY

DEFAULT_ROTATING_MASS_FACTOR = 1.03
"""Estimated m_eff / m for the wheels (tyres, rims, hubs, brake discs) and the final drive,
used when a vehicle gives neither its rotating-mass factor nor its wheel inertia. [-]

Gillespie (module reference [3]) puts the rotating parts of a car in top gear, wheels and
driveline, at about 4-5 % of its mass, and the wheels alone at about 2-3 %. An electric
drive has no gearbox, clutch or flywheel, and its motor rotor, the largest inertia seen
through a reduction, is added separately once the motor and the ratio are known
(:func:`rotor_equivalent_mass`); so the estimate is the wheels' upper figure, 3 %. It is an
estimate and is reported as one; a spec's ``rotating_mass_factor`` or ``wheel_inertia``
replaces it.
"""


def slope_angle(slope: ArrayLike) -> Array:
    """Road angle from a grade given as rise over run.

    Parameters
    ----------
    slope : array_like
        Grade, rise over run (0.1 for a 10 % grade). [-]

    Returns
    -------
    ndarray
        theta = atan(slope). [rad]
    """
    return f64(np.arctan(f64(slope)))


def _constant_rolling(reference_speed: ArrayLike) -> bool:
    """Whether a reference speed means a constant rolling coefficient (infinity)."""
    if isinstance(reference_speed, float | int):
        return math.isinf(reference_speed)
    return np.ndim(reference_speed) == 0 and math.isinf(float(f64(reference_speed)))


def rolling_speed_factor(speed: ArrayLike, reference_speed: ArrayLike | None) -> Array:
    """How the rolling-resistance coefficient grows with speed, f(v) / f0.

    Parameters
    ----------
    speed : array_like
        Vehicle speed. [m/s]
    reference_speed : array_like or None
        v_ref of the speed-dependent model; None or infinity for a constant coefficient. [m/s]

    Returns
    -------
    numpy.ndarray
        1 + (v / v_ref)^2, or 1 (shaped like ``speed``). [-]

    Notes
    -----
    The paper [2] uses f = f0 (1 + v^2 / 1500) with v in m/s, i.e. v_ref = sqrt(1500 m^2/s^2)
    = 38.73 m/s.
    """
    v = f64(speed)
    if reference_speed is None or _constant_rolling(reference_speed):
        return f64(np.ones_like(v))
    return f64(1.0 + (v / f64(reference_speed)) ** 2)


def rolling_coefficient(
    speed: ArrayLike, f0: ArrayLike, reference_speed: ArrayLike | None
) -> Array:
    """Rolling-resistance coefficient, constant or speed-dependent.

    Parameters
    ----------
    speed : array_like
        Vehicle speed. [m/s]
    f0 : array_like
        Rolling-resistance coefficient at low speed. [-]
    reference_speed : array_like or None
        v_ref of the speed-dependent model; None or infinity for a constant coefficient. [m/s]

    Returns
    -------
    ndarray
        f = f0 (1 + (v / v_ref)^2), or f0, broadcast over ``speed`` and ``f0``. [-]

    Notes
    -----
    See :func:`rolling_speed_factor` (paper [2], section III.B).
    """
    return f64(f64(f0) * rolling_speed_factor(speed, reference_speed))


def rolling_force(
    mass: ArrayLike,
    speed: ArrayLike,
    f0: ArrayLike,
    *,
    angle: ArrayLike = 0.0,
    cos_angle: ArrayLike | None = None,
    reference_speed: ArrayLike | None = None,
    gravity: ArrayLike = STANDARD_GRAVITY,
) -> Array:
    """Rolling resistance, f(v) m g cos(theta).

    Parameters
    ----------
    mass : array_like
        Vehicle mass carried by the wheels. [kg]
    speed : array_like
        Vehicle speed. [m/s]
    f0 : array_like
        Rolling-resistance coefficient. [-]
    angle : array_like
        Road angle, uphill positive. [rad]
    cos_angle : array_like, optional
        cos(theta), in place of ``angle`` when the caller has it already (the steps of a drive
        cycle carry it, :class:`evcalc.physics.cycle.Steps`). [-]
    reference_speed : array_like or None
        Speed of the speed-dependent model, see :func:`rolling_speed_factor`. [m/s]
    gravity : array_like
        Gravitational acceleration. [m/s^2]

    Returns
    -------
    ndarray
        Rolling-resistance force, opposing forward motion. [N]

    Notes
    -----
    F_r = f0 (1 + (v / v_ref)^2) m g cos(theta) (lecture [1]; paper [2] eq. 2). Computed as
    (m g f0) x (cos(theta) (1 + (v / v_ref)^2)): per-vehicle figures times per-step ones, so
    a batch of vehicles (a column) over a speed trace (a row) costs one product of the two.
    """
    cos = np.cos(f64(angle)) if cos_angle is None else f64(cos_angle)
    weight = figure(mass) * figure(gravity) * figure(f0)
    if reference_speed is None or _constant_rolling(reference_speed):
        return f64(weight * cos)
    return f64(weight * (cos * rolling_speed_factor(speed, reference_speed)))


def linear_force(speed: ArrayLike, coefficient: ArrayLike) -> Array:
    """The road load that grows in proportion to the speed, B v.

    Parameters
    ----------
    speed : array_like
        Vehicle speed over ground. [m/s]
    coefficient : array_like
        B, the coastdown's linear coefficient. [N s/m]

    Returns
    -------
    ndarray
        Force, opposing forward motion. [N]

    Notes
    -----
    The B v term of a coastdown's F = A + B v + C v^2 (reference [4]): the tyres' and the
    coasting driveline's losses that grow with speed. It follows the speed over ground, as
    the tyres do, not the air speed.
    """
    return f64(f64(coefficient) * f64(speed))


def grade_force(
    mass: ArrayLike,
    angle: ArrayLike = 0.0,
    gravity: ArrayLike = STANDARD_GRAVITY,
    *,
    sin_angle: ArrayLike | None = None,
) -> Array:
    """Component of weight along the road, m g sin(theta).

    Parameters
    ----------
    mass : array_like
        Vehicle mass. [kg]
    angle : array_like
        Road angle, uphill positive. [rad]
    gravity : array_like
        Gravitational acceleration. [m/s^2]
    sin_angle : array_like, optional
        sin(theta), in place of ``angle`` when the caller has it already (the steps of a drive
        cycle carry it, :class:`evcalc.physics.cycle.Steps`). [-]

    Returns
    -------
    ndarray
        Grade force, positive when it resists forward motion (uphill). [N]

    Notes
    -----
    F_g = m g sin(theta) (lecture [1], "Power requirements"; paper [2] eq. 2).
    """
    sin = np.sin(f64(angle)) if sin_angle is None else f64(sin_angle)
    return f64(figure(mass) * figure(gravity) * sin)


def inertia_force(effective_mass: ArrayLike, acceleration: ArrayLike) -> Array:
    """Force that accelerates the vehicle with its rotating parts, m_eff a.

    Parameters
    ----------
    effective_mass : array_like
        Mass as the inertia force sees it, see :func:`effective_mass`. [kg]
    acceleration : array_like
        Vehicle acceleration, negative when slowing. [m/s^2]

    Returns
    -------
    ndarray
        Inertia force, positive when accelerating. [N]

    Notes
    -----
    F_i = m_eff a (lecture [1], "Power requirements"; Gillespie [3], chapter 2, for the
    rotating parts in m_eff).
    """
    return f64(f64(effective_mass) * f64(acceleration))


def drag_force(speed: ArrayLike, drag_constant: ArrayLike, wind_speed: ArrayLike = 0.0) -> Array:
    """Aerodynamic drag from the lumped constant k = 1/2 rho Cd A, k (v + v_wind) |v + v_wind|.

    Parameters
    ----------
    speed : array_like
        Vehicle speed over ground. [m/s]
    drag_constant : array_like
        k = 1/2 rho Cd A. [kg/m]
    wind_speed : array_like
        Head wind positive, tail wind negative. [m/s]

    Returns
    -------
    ndarray
        Drag force, positive when it resists forward motion. [N]

    Notes
    -----
    Paper [2] eq. 3, Z_d = 1/2 C_d rho F u^2 with u the air speed; the sign follows the air
    speed, so a tail wind faster than the vehicle pushes it (the paper writes sign(u_w)).
    Computed as k x ((v + v_w) |v + v_w|), per-vehicle figure times per-step one.
    """
    air = f64(speed)
    if not (isinstance(wind_speed, float | int) and wind_speed == 0):  # still air: v |v|
        air = air + f64(wind_speed)
    return f64(f64(drag_constant) * (air * np.abs(air)))


def aero_force(
    speed: ArrayLike,
    air_density: ArrayLike,
    drag_coefficient: ArrayLike,
    frontal_area: ArrayLike,
    wind_speed: ArrayLike = 0.0,
) -> Array:
    """Aerodynamic drag, 1/2 rho Cd A (v + v_wind) |v + v_wind|.

    Parameters
    ----------
    speed : array_like
        Vehicle speed over ground. [m/s]
    air_density : array_like
        Air density. [kg/m^3]
    drag_coefficient : array_like
        Drag coefficient Cd. [-]
    frontal_area : array_like
        Frontal area A. [m^2]
    wind_speed : array_like
        Head wind positive, tail wind negative. [m/s]

    Returns
    -------
    ndarray
        Drag force, positive when it resists forward motion. [N]

    Notes
    -----
    :func:`drag_force` with k = 1/2 rho Cd A (paper [2] eq. 3).
    """
    k = 0.5 * f64(air_density) * f64(drag_coefficient) * f64(frontal_area)
    return drag_force(speed, k, wind_speed)


def tractive_power(force: ArrayLike, speed: ArrayLike) -> Array:
    """Power of the tractive force at the wheels, P = F v.

    Parameters
    ----------
    force : array_like
        Tractive force at the tyre contacts, positive when driving. [N]
    speed : array_like
        Vehicle speed. [m/s]

    Returns
    -------
    ndarray
        Power the wheels deliver to the road, negative when braking. [W]

    Notes
    -----
    P = F v, the power of the road load (lecture [1], "Power requirements").
    """
    return f64(f64(force) * f64(speed))


def rotor_equivalent_mass(
    inertia: ArrayLike, gear_ratio: ArrayLike, wheel_radius: ArrayLike, count: ArrayLike = 1
) -> Array:
    """Translating mass equivalent to the motor rotors' inertia, seen at the wheels. [kg]

    Parameters
    ----------
    inertia : array_like
        Moment of inertia of one rotor about its axis. [kg m^2]
    gear_ratio : array_like
        Motor speed over wheel speed. [-]
    wheel_radius : array_like
        Rolling radius. [m]
    count : array_like
        Number of motors with that rotor. [-]

    Returns
    -------
    numpy.ndarray
        m_rot = n J i^2 / r^2. [kg]

    Notes
    -----
    A rotor spins at w_m = i v / r, so its kinetic energy 1/2 J w_m^2 equals that of a mass
    J i^2 / r^2 moving at v (the rotating-mass term of the road load's inertia force).
    """
    return f64(f64(count) * f64(inertia) * f64(gear_ratio) ** 2 / f64(wheel_radius) ** 2)


def slip_limited_wheel_force(
    tyre_force: ArrayLike,
    resistive_force: ArrayLike,
    effective_mass: ArrayLike,
    driveline_mass: ArrayLike,
) -> Array:
    """Wheel force (drive torque over rolling radius) at which the driven tyres reach their
    grip while the vehicle accelerates. [N]

    Parameters
    ----------
    tyre_force : array_like
        Largest force the driven tyres put on the road (their slip limit). [N]
    resistive_force : array_like
        Road load without inertia (grade, rolling, drag). [N]
    effective_mass : array_like
        Mass the inertia force sees, rotating parts included (:func:`effective_mass`). [kg]
    driveline_mass : array_like
        The part of it spun up by the drive torque itself, not through the driven tyres'
        contact: the motor rotors, shafts and driven wheels, as translating masses. [kg]

    Returns
    -------
    numpy.ndarray
        F_w = F_t + m_d (F_t - R) / (m_eff - m_d); F_t where the tyres cannot move the vehicle
        (F_t <= R). [N]

    Notes
    -----
    A driven wheel of inertia J takes torque T and gives the road F_t = T / r - J a / r^2:
    the torque that spins up the driveline never passes through the tyre's contact. With m_d
    the driveline's rotating parts as translating masses, the vehicle (with the non-driven
    wheels, which the road spins up) accelerates at a = (F_t - R) / (m_eff - m_d), and the
    drive gives F_w = T / r = F_t + m_d a. At the slip limit F_t, the wheel force is therefore
    higher than the tyre force by m_d a; a launch held at the limit accelerates at
    (F_t - R) / (m_eff - m_d), not (F_t - R) / m_eff. The torque balance of a driven wheel as
    in Gillespie (module reference [3]), chapter 2, "Acceleration performance".
    """
    t = f64(tyre_force)
    surplus = np.maximum(t - f64(resistive_force), 0.0)
    m_d = f64(driveline_mass)
    return f64(t + m_d * surplus / (f64(effective_mass) - m_d))


def effective_mass(
    mass: ArrayLike,
    *,
    rotating_mass_factor: ArrayLike = 1.0,
    wheels: int = 0,
    wheel_inertia: ArrayLike = 0.0,
    wheel_radius: ArrayLike = 1.0,
    rotor_inertia: ArrayLike = 0.0,
    gear_ratio: ArrayLike = 0.0,
    motor_count: ArrayLike = 0,
) -> Array:
    """Mass as the inertia force sees it, translating plus rotating parts.

    Parameters
    ----------
    mass : array_like
        Vehicle mass. [kg]
    rotating_mass_factor : array_like
        Lumped factor (>= 1) on the mass. [-]
    wheels : int
        Number of wheels with inertia ``wheel_inertia``. [-]
    wheel_inertia : array_like
        Moment of inertia of one wheel about its axle. [kg m^2]
    wheel_radius : array_like
        Rolling radius. [m]
    rotor_inertia : array_like
        Moment of inertia of one motor's rotor. [kg m^2]
    gear_ratio : array_like
        Motor speed over wheel speed. [-]
    motor_count : array_like
        Number of motors with ``rotor_inertia``. [-]

    Returns
    -------
    ndarray
        m_eff = m k + n_w J_w / r^2 + n_m J_r i^2 / r^2. [kg]
    """
    r2 = f64(wheel_radius) ** 2
    return f64(
        f64(mass) * f64(rotating_mass_factor)
        + wheels * f64(wheel_inertia) / r2
        + rotor_equivalent_mass(rotor_inertia, gear_ratio, wheel_radius, motor_count)
    )


class RoadLoadTerms(NamedTuple):
    """A vehicle's road-load model as :func:`road_load` takes it (arrays over designs, or
    floats). [SI]

    F = f(v) m g cos(theta) + B v + k (v + v_w) |v + v_w| on top of grade and inertia, with
    f(v) = f0 (1 + (v / v_ref)^2): :func:`resistance_terms` from a rolling coefficient and a
    drag area, :func:`coastdown_terms` from a coastdown's A, B and C.
    """

    f0: Array | float
    """Rolling-resistance coefficient. [-]"""
    reference_speed: Array | float | None
    """v_ref of the speed-dependent rolling model; None (or infinity) for none. [m/s]"""
    linear: Array | float
    """B of the term in proportion to the speed. [N s/m]"""
    drag_constant: Array | float
    """k = 1/2 rho Cd A, or a coastdown's C. [kg/m]"""

    def coefficients(
        self, mass: ArrayLike, gravity: ArrayLike = STANDARD_GRAVITY
    ) -> tuple[Array, Array, Array]:
        """The road load on the flat in still air at ``mass`` as A + B v + C v^2 (a
        coastdown's form, for comparing with published figures). [N], [N s/m], [N s^2/m^2]

        A = f0 m g, B = the linear term, C = k + f0 m g / v_ref^2.
        """
        weight = f64(self.f0) * f64(mass) * f64(gravity)
        v_ref = self.reference_speed
        if v_ref is None or _constant_rolling(v_ref):
            rolling_c = f64(np.zeros_like(weight))
        else:
            rolling_c = f64(weight / f64(v_ref) ** 2)
        return weight, f64(self.linear), f64(f64(self.drag_constant) + rolling_c)


def resistance_terms(
    f0: ArrayLike,
    reference_speed: ArrayLike | None,
    air_density: ArrayLike,
    drag_coefficient: ArrayLike,
    frontal_area: ArrayLike,
) -> RoadLoadTerms:
    """The road-load model of a rolling coefficient and a drag area (papers [1], [2]).

    Parameters
    ----------
    f0 : array_like
        Rolling-resistance coefficient. [-]
    reference_speed : array_like or None
        v_ref of f = f0 (1 + (v / v_ref)^2); None for a constant coefficient. [m/s]
    air_density, drag_coefficient, frontal_area : array_like
        rho, Cd and A of the drag. [kg/m^3], [-], [m^2]

    Returns
    -------
    RoadLoadTerms
        f0, v_ref, no linear term, k = 1/2 rho Cd A.
    """
    k = 0.5 * f64(air_density) * f64(drag_coefficient) * f64(frontal_area)
    v_ref = None if reference_speed is None else f64(reference_speed)
    return RoadLoadTerms(f64(f0), v_ref, 0.0, k)


def coastdown_terms(
    a: ArrayLike,
    b: ArrayLike,
    c: ArrayLike,
    test_mass: ArrayLike,
    gravity: ArrayLike = STANDARD_GRAVITY,
) -> RoadLoadTerms:
    """The road-load model of a coastdown's target coefficients, F = A + B v + C v^2.

    Parameters
    ----------
    a : array_like
        A, the constant term, at the test mass. [N]
    b : array_like
        B, the term in proportion to the speed. [N s/m]
    c : array_like
        C, the term in proportion to the speed squared (the drag in still air). [N s^2/m^2]
    test_mass : array_like
        The mass the coastdown was run (or the coefficients were derived) at. [kg]
    gravity : array_like
        Gravitational acceleration. [m/s^2]

    Returns
    -------
    RoadLoadTerms
        f0 = A / (m_t g), no speed-dependent rolling, the linear term B, k = C.

    Notes
    -----
    A is mostly the tyres' rolling resistance, which is in proportion to the load on them: as
    f0 = A / (m_t g) it becomes f0 m g cos(theta) at another mass m and on a slope, A itself
    at the test mass on the flat. B v (:func:`linear_force`) and C v^2 keep their figures at
    any mass; C v^2 follows the air speed, C (v + v_w) |v + v_w|, like the drag it is. On a
    slope reference [4] applies A unchanged and adds M g sin(theta); cos(theta) here differs
    from it by 2 % of A on a 20 % grade. Coastdown coefficients include what the coasting
    driveline drags (reference [4]; SAE J2263).
    """
    f0 = f64(a) / (f64(test_mass) * f64(gravity))
    return RoadLoadTerms(f0, None, f64(b), f64(c))


class RoadLoad(NamedTuple):
    """Road-load force and its parts. [N]

    Each part has the shape of its own arguments broadcast together (a vehicle's figure given
    as a float times a speed trace stays one trace long), the total the shape of them all."""

    total: Array
    inertia: Array
    grade: Array
    rolling: Array
    aero: Array


def road_load(
    *,
    mass: ArrayLike,
    effective_mass: ArrayLike,
    speed: ArrayLike,
    acceleration: ArrayLike = 0.0,
    angle: ArrayLike = 0.0,
    f0: ArrayLike,
    reference_speed: ArrayLike | None = None,
    air_density: ArrayLike | None = None,
    drag_coefficient: ArrayLike | None = None,
    frontal_area: ArrayLike | None = None,
    wind_speed: ArrayLike = 0.0,
    gravity: ArrayLike = STANDARD_GRAVITY,
    sin_angle: ArrayLike | None = None,
    cos_angle: ArrayLike | None = None,
    drag_constant: ArrayLike | None = None,
    linear: ArrayLike = 0.0,
) -> RoadLoad:
    """Tractive force at the wheels for a speed, acceleration and road angle.

    Parameters
    ----------
    mass : array_like
        Vehicle mass (weight, rolling, grade). [kg]
    effective_mass : array_like
        Mass for the inertia force, see :func:`effective_mass`. [kg]
    speed : array_like
        Vehicle speed. [m/s]
    acceleration : array_like
        Vehicle acceleration. [m/s^2]
    angle : array_like
        Road angle, uphill positive. [rad]
    f0 : array_like
        Rolling-resistance coefficient. [-]
    reference_speed : array_like or None
        Speed of the speed-dependent rolling model; None or infinity for none. [m/s]
    air_density, drag_coefficient, frontal_area, wind_speed : array_like
        See :func:`aero_force`. [kg/m^3], [-], [m^2], [m/s]
    gravity : array_like
        Gravitational acceleration. [m/s^2]
    sin_angle, cos_angle : array_like, optional
        sin(theta) and cos(theta), both, in place of ``angle`` when the caller has them (the
        steps of a drive cycle carry them). [-]
    drag_constant : array_like, optional
        1/2 rho Cd A, in place of ``air_density``, ``drag_coefficient`` and
        ``frontal_area``. [kg/m]
    linear : array_like
        B of a coastdown's term in proportion to the speed, counted with the rolling
        resistance (:func:`linear_force`). [N s/m]

    Returns
    -------
    RoadLoad
        total = inertia + grade + rolling + aero. [N]

    Raises
    ------
    TypeError
        When only one of ``sin_angle`` and ``cos_angle`` is given, or neither the drag
        constant nor all three of its factors.

    Notes
    -----
    F = m_eff a + m g sin(theta) + f(v) m g cos(theta) + B v + 1/2 rho Cd A (v + v_wind)^2
    (lecture [1] "Power requirements"; paper [2] eqs. 2-3; B v of a coastdown, reference [4]):
    :func:`inertia_force`, :func:`grade_force`, :func:`rolling_force` (with
    :func:`linear_force`) and :func:`drag_force`. :class:`RoadLoadTerms` holds f0, v_ref, B
    and the drag constant of either road-load model.
    """
    if (sin_angle is None) != (cos_angle is None):
        raise TypeError("road_load takes sin_angle and cos_angle together, or angle")
    if drag_constant is None:
        if air_density is None or drag_coefficient is None or frontal_area is None:
            raise TypeError(
                "road_load needs drag_constant, or air_density, drag_coefficient and frontal_area"
            )
        drag_constant = 0.5 * f64(air_density) * f64(drag_coefficient) * f64(frontal_area)
    inertia = inertia_force(effective_mass, acceleration)
    grade = grade_force(mass, angle, gravity, sin_angle=sin_angle)
    rolling = rolling_force(
        mass,
        speed,
        f0,
        angle=angle,
        cos_angle=cos_angle,
        reference_speed=reference_speed,
        gravity=gravity,
    )
    if not (isinstance(linear, float | int) and linear == 0):
        rolling = f64(rolling + linear_force(speed, linear))
    aero = drag_force(speed, drag_constant, wind_speed)
    return RoadLoad(f64(inertia + grade + rolling + aero), inertia, grade, rolling, aero)


def acceleration_time(
    speed: ArrayLike,
    tractive_force: ArrayLike,
    resistive_force: ArrayLike,
    effective_mass: ArrayLike,
    rollout: float = 0.0,
) -> Array:
    """Time to accelerate through a speed grid, integrating the equation of motion, timed
    from the moment the vehicle has travelled ``rollout``.

    Parameters
    ----------
    speed : array_like
        Increasing speed grid from the start speed to the target speed (last axis). [m/s]
    tractive_force : array_like
        Force available at the wheels at each grid speed; leading axes are independent cases
        (one design or gear ratio per row). [N]
    resistive_force : array_like
        Road load without inertia (grade, rolling, aero) at each grid speed. [N]
    effective_mass : array_like
        Mass for the inertia force, per case (broadcast against the forces). [kg]
    rollout : float
        Distance travelled before the clock starts (a drag strip's 1-ft roll-out); 0: the
        time from the start of the grid. [m]

    Returns
    -------
    ndarray
        t = integral of m_eff dv / (F_available(v) - F_resist(v)) along the last axis,
        trapezoidal, less the time to cover ``rollout``; infinity where the surplus force is
        not positive somewhere on the grid; 0 where the run to the last speed is no longer
        than ``rollout`` (the target is passed before the clock starts). 0-d for one case. [s]

    Notes
    -----
    With a roll-out d, the time is t(v_t) - t(x = d), x the distance travelled. Each grid
    step is taken at constant acceleration (the trapezoid rule's dt), so it covers
    dx = (v_k + v_k+1) dt / 2, and the moment the distance d is reached inside the step k
    where it falls solves x_k + v_k tau + a_k tau^2 / 2 = d, a_k = (v_k+1 - v_k) / dt_k:
    tau = 2 (d - x_k) / (v_k + sqrt(v_k^2 + 2 a_k (d - x_k))). Exact for constant
    acceleration, where the time saved from rest is sqrt(2 d / a) (uniformly accelerated
    motion, x = a t^2 / 2). Road tests in the US quote 0-60 mph with the first foot of the
    drag strip subtracted (Motor Trend and Car and Driver: "1-ft rollout"; Edmunds prints
    both times).
    """
    v = f64(speed)
    surplus = f64(tractive_force) - f64(resistive_force)
    if v.size < 2:
        return f64(np.zeros(surplus.shape[:-1]))
    possible = np.all(surplus > 0.0, axis=-1)
    safe = np.where(surplus > 0.0, surplus, 1.0)
    times = np.trapezoid(f64(effective_mass) / safe, v, axis=-1)
    if rollout > 0.0:
        times = times - _rollout_time(v, f64(effective_mass) / safe, rollout)
    return f64(np.where(possible, np.maximum(times, 0.0), np.inf))


def _rollout_time(v: Array, slowness: Array, rollout: float) -> Array:
    """The time at which the distance ``rollout`` is reached, on the grid ``v`` with
    dt/dv = ``slowness`` (m_eff / surplus force) at each speed; the whole run's time where it
    covers less (:func:`acceleration_time`'s Notes). [s]"""
    slowness = np.broadcast_to(slowness, np.broadcast_shapes(slowness.shape, v.shape))
    dv = np.diff(v)
    dt = dv * (slowness[..., 1:] + slowness[..., :-1]) / 2.0
    dx = (v[1:] + v[:-1]) / 2.0 * dt
    t = np.concatenate([np.zeros(dt.shape[:-1] + (1,)), np.cumsum(dt, axis=-1)], axis=-1)
    x = np.concatenate([np.zeros(dx.shape[:-1] + (1,)), np.cumsum(dx, axis=-1)], axis=-1)
    # the step in which the distance is reached (the last step where it is not)
    k = np.clip(np.sum(x[..., 1:] < rollout, axis=-1, keepdims=True), 0, dt.shape[-1] - 1)
    x_k = np.take_along_axis(x, k, axis=-1)
    t_k = np.take_along_axis(t, k, axis=-1)
    v_k = np.broadcast_to(v[:-1], dt.shape)
    v_k = np.take_along_axis(v_k, k, axis=-1)
    dv_k = np.take_along_axis(np.broadcast_to(dv, dt.shape), k, axis=-1)
    dt_k = np.take_along_axis(dt, k, axis=-1)
    a_k = dv_k / np.where(dt_k > 0.0, dt_k, 1.0)
    left = np.minimum(rollout - x_k, np.take_along_axis(dx, k, axis=-1))
    # the root's stable form; from rest (v_k = 0) sqrt(2 left / a), which does not underflow
    den = v_k + np.sqrt(v_k**2 + 2.0 * a_k * left)
    moving = 2.0 * left / np.where(den > 0.0, den, 1.0)
    tau = np.where(v_k > 0.0, moving, np.sqrt(2.0 * np.maximum(left, 0.0) / a_k))
    return f64((t_k + np.where(left > 0.0, tau, 0.0))[..., 0])


def time_from_rest(time: ArrayLike, speed: ArrayLike, rollout: ArrayLike) -> Array:
    """The time from a standstill to ``speed`` at the constant acceleration that takes
    ``time`` to reach it once the vehicle has travelled ``rollout`` (a 0-to-v time quoted
    after a drag strip's roll-out, as a run from rest).

    Parameters
    ----------
    time : array_like
        The 0-to-v time after the roll-out, >= 0. [s]
    speed : array_like
        The speed reached, > 0. [m/s]
    rollout : array_like
        The distance travelled before the clock starts, >= 0; 0: ``time`` itself. [m]

    Returns
    -------
    ndarray
        T = s^2 with s = (k + sqrt(k^2 + 4 t)) / 2, k = sqrt(2 d / v). [s]

    Notes
    -----
    Uniformly accelerated motion from rest: v = a T, and the distance d is covered after
    sqrt(2 d / a) (x = a t^2 / 2), which is k sqrt(T) with a = v / T, k = sqrt(2 d / v). The
    time after the roll-out is t = T - k sqrt(T), a quadratic in s = sqrt(T), s^2 - k s - t = 0,
    whose positive root gives T. At t = 0 the run ends as the roll-out does, T = 2 d / v;
    at d = 0, T = t exactly.
    """
    t, v, d = f64(time), f64(speed), f64(rollout)
    k = np.sqrt(2.0 * d / v)
    s = (k + np.sqrt(k * k + 4.0 * t)) / 2.0
    # s^2 as t + k s (the quadratic): exactly t without a roll-out, where s * s rounds
    return f64(t + k * s)
