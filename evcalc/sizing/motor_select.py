"""Motor and gear selection: which catalogue motors can serve the demand, through which
gear ratios, and which one (with which ratio) the objective prefers.

A motor is feasible through a ratio i when, per motor (``count`` sharing the load, each
through the drivetrain efficiency eta):

- the top speed fits its maximum speed: i <= w_max / w_top;
- every usable (traction-capped) operating point lies within its peak envelope: at motor
  speed w = i w_p the envelope power T(w) w must reach the point's P / (eta n); at standstill
  the envelope's zero-speed torque times i must reach T_wheel / (eta n);
- the sustained points (top speed, grade) lie within its continuous envelope, likewise;
- the spec's fixed pack voltage, if any, lies in the motor's accepted range;
- the real 0-to-v time under its envelope (and the traction cap) meets the requirement.

The ratios that pass form the interval [gear_min, gear_max] reported per motor.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from evcalc.catalogue.loader import Catalogue
from evcalc.catalogue.models import CellEntry, MotorEntry
from evcalc.findings import Finding
from evcalc.physics import drivetrain, roadload
from evcalc.physics._array import Array
from evcalc.sizing.demand import (
    SUSTAINED,
    Demand,
    OperatingPoint,
    envelope,
    resistance,
    with_powertrain,
)
from evcalc.spec import Spec
from evcalc.units import KMH

if TYPE_CHECKING:
    from evcalc.cycles import Cycle
    from evcalc.sizing.pack import CycleDemand, Pack

_SPEED_GRID = 513  # envelope samples over each motor's speed range
_RATIO_GRID = 25  # candidate ratios inside each feasible interval
# datasheet speeds and torques carry 3-4 digits: a fixed ratio this close to a limit passes
_RATIO_TOLERANCE = 1e-3


class Candidate(NamedTuple):
    """One catalogue motor judged against the demand."""

    motor: MotorEntry
    motor_count: int
    feasible: bool
    gear_min: float | None
    gear_max: float | None
    reason: str
    ratio: float | None = None
    score: float | None = None
    ratios: tuple[float, ...] = ()
    """The ratios that pass every check (after the 0-to-v time), where the cycle ranks."""
    cycle: CycleDemand | None = None
    """What the drive cycle asks of the pack at the chosen ratio."""
    pack: Pack | None = None
    """The pack sized for this motor (objectives mass and cost)."""

    @classmethod
    def rejected(
        cls,
        motor: MotorEntry,
        count: int,
        reason: str,
        gear_min: float | None = None,
        gear_max: float | None = None,
    ) -> Candidate:
        """An infeasible candidate with the reason (and the ratio interval, if one was found)."""
        return cls(motor, count, False, gear_min, gear_max, reason)


class MotorChoice(NamedTuple):
    """The chosen motor and ratio (None when no candidate is feasible), and every candidate."""

    motor: MotorEntry | None
    motor_count: int
    ratio: float | None
    gear_min: float | None
    gear_max: float | None
    objective: str
    score: float | None
    candidates: list[Candidate]
    ties: int = 0
    """How many other feasible candidates tie with the chosen one on the objective."""
    cycle: CycleDemand | None = None


def _power_window(w: Array, p: Array, power: float) -> tuple[float, float] | None:
    """The motor speeds [w_lo, w_hi] where the envelope power ``p`` (sampled at the speeds
    ``w``) reaches ``power``. [rad/s]"""
    ok = p >= power
    if not ok.any():
        return None
    first, last = int(np.argmax(ok)), len(ok) - 1 - int(np.argmax(ok[::-1]))
    lo = w[first]
    if first > 0:  # interpolate the crossing between the grid points
        p0, p1 = p[first - 1], p[first]
        lo = w[first - 1] + (power - p0) / (p1 - p0) * (w[first] - w[first - 1])
    return float(lo), float(w[last])


def _interval_for_point(
    p: OperatingPoint, envelope: tuple[Array, Array, Array], share: float
) -> tuple[float, float] | str:
    """Ratios at which one motor's envelope covers ``share`` of a point's wheel demand.

    ``envelope`` is the envelope sampled once per motor: speeds, torques and powers."""
    w, torque, shaft_power = envelope
    if p.wheel_speed <= 0.0:
        need = p.wheel_torque * share
        if need <= 0.0:
            return (0.0, math.inf)
        t0 = float(torque[0])  # the grid starts at standstill
        if t0 <= 0.0:
            return "gives no torque at standstill"
        return (need / t0, math.inf)
    power = p.wheel_power * share
    window = _power_window(w, shaft_power, power)
    if window is None:
        best = float(np.max(shaft_power))
        return f"gives at most {best / 1000:.3g} kW but needs {power / 1000:.3g} kW"
    lo, hi = window
    return (lo / p.wheel_speed, hi / p.wheel_speed)


POINT_WORDS = {
    "top_speed": "top speed",
    "grade": "the grade",
    "acceleration": "acceleration",
    "hill_start": "the hill start",
}


def ratio_interval(
    motor: MotorEntry, count: int, demand: Demand, spec: Spec
) -> tuple[float, float] | str:
    """The gear-ratio interval through which a motor covers the demand, or why none does."""
    share = 1.0 / (spec.powertrain.drivetrain_efficiency * count)
    lo, hi = 0.0, math.inf
    top = demand.usable["top_speed"]
    hi = motor.max_speed / top.wheel_speed
    limits: list[tuple[float, float, str]] = [(0.0, hi, "top speed within its max speed")]
    # A "0 to v in t" point assumes a generic envelope (base speed a third of the target);
    # a real motor is judged on its own envelope by the time it takes (see ``judge``).
    acc = spec.requirements.acceleration
    timed = acc is not None and acc.to is not None
    checks: list[tuple[str, OperatingPoint, str]] = [
        (name, p, "peak")
        for name, p in demand.usable.items()
        if not (timed and name == "acceleration")
    ]
    checks += [(name, p, "continuous") for name, p in demand.usable.items() if name in SUSTAINED]
    w = np.linspace(0.0, motor.max_speed, _SPEED_GRID)
    envelopes: dict[str, tuple[Array, Array, Array]] = {}
    for name, p, kind in checks:
        if kind not in envelopes:  # each envelope sampled once for all the points
            torque = (motor.peak_torque_at if kind == "peak" else motor.continuous_torque_at)(w)
            envelopes[kind] = (w, torque, torque * w)
        window = _interval_for_point(p, envelopes[kind], share)
        if isinstance(window, str):
            return f"{kind} envelope {window} for {POINT_WORDS[name]}"
        limits.append((window[0], window[1], f"{POINT_WORDS[name]} ({kind})"))
    lo_limit = max(limits, key=lambda item: item[0])
    hi_limit = min(limits, key=lambda item: item[1])
    lo, hi = lo_limit[0], hi_limit[1]
    if lo > hi:
        return (
            f"no ratio fits: {lo_limit[2]} needs i >= {lo:.3g} but "
            f"{hi_limit[2]} allows i <= {hi:.3g}"
        )
    return (lo, hi)


def wheel_force(
    motor: MotorEntry,
    count: int,
    ratios: Array,
    speed: Array,
    spec: Spec,
    traction_force: float,
    continuous: bool = False,
) -> Array:
    """Peak (or, ``continuous``, sustained) force at the wheels over speeds (columns) for each
    ratio (rows), never above the traction cap: n motors' envelope torque through the ratio
    and the drivetrain. [N]"""
    r = spec.vehicle.wheel_radius
    i = ratios[:, None]
    torque_at = motor.continuous_torque_at if continuous else motor.peak_torque_at
    torque = torque_at(i * speed[None, :] / r)
    force = drivetrain.wheel_force(torque, i, spec.powertrain.drivetrain_efficiency, r, count)
    return np.minimum(force, traction_force)


def acceleration_times(
    motor: MotorEntry,
    count: int,
    ratios: Array,
    spec: Spec,
    demand: Demand,
    traction_force: float,
    target: float,
) -> Array:
    """0-to-``target`` time on the flat for each ratio, with the motor's peak envelope. [s]

    Integrates dt = m_eff dv / (F(v) - R(v)) with F the wheel force of ``count`` motors
    through the drivetrain, never above the traction cap (vectorised over ratios).
    """
    v = np.linspace(0.0, target, 300)
    force = wheel_force(motor, count, ratios, v, spec, traction_force)
    resist = np.asarray(resistance(spec, demand.mass, v), dtype=float)
    rotors = roadload.rotor_equivalent_mass(
        motor.rotor_inertia or 0.0, ratios, spec.vehicle.wheel_radius, count
    )
    mass = (demand.mass.effective + rotors)[:, None]
    return roadload.acceleration_time(v, force, resist[None, :], mass)


def _continuous_energy_score(
    motor: MotorEntry, count: int, ratios: Array, spec: Spec, demand: Demand
) -> Array:
    """Electrical power summed over the sustained points, for each ratio: what "energy"
    minimises until the cycle check exists. [W]"""
    eta = spec.powertrain.drivetrain_efficiency
    total = np.zeros_like(ratios)
    for name in SUSTAINED:
        p = demand.usable.get(name)
        if p is None:
            continue
        w = p.wheel_speed * ratios
        torque = p.wheel_torque / (ratios * eta * count)
        fixed = spec.powertrain.motor_efficiency
        efficiency = (
            np.full_like(ratios, float(fixed))
            if fixed != "catalogue"
            else np.maximum(motor.efficiency_at(w, torque), 1e-9)
        )
        total = total + count * w * torque / efficiency
    return total


def _objective(motor: MotorEntry, count: int, ratios: Array, spec: Spec, demand: Demand) -> Array:
    """The objective's value for each candidate ratio (lower is better)."""
    objective = spec.powertrain.objective
    if objective == "mass":
        return np.full_like(ratios, motor.mass * count)
    if objective == "cost":
        price = math.inf if motor.price_usd is None else motor.price_usd * count
        return np.full_like(ratios, price)
    return _continuous_energy_score(motor, count, ratios, spec, demand)


def _too_small(motor: MotorEntry, count: int, demand: Demand, spec: Spec) -> str | None:
    """Why a motor cannot serve the demand at any ratio, when its rated figures alone show it:
    no envelope gives more power than the peak (or, sustained, the rated) power. A quick
    necessary test, so that the envelopes of motors far too small are not searched."""
    share = 1.0 / (spec.powertrain.drivetrain_efficiency * count)
    acc = spec.requirements.acceleration
    timed = acc is not None and acc.to is not None
    for name, p in demand.usable.items():
        if p.wheel_speed <= 0.0 or (timed and name == "acceleration"):
            continue
        need = p.wheel_power * share
        if motor.peak_power < need * (1 - 1e-9):
            return (
                f"peak envelope gives at most {motor.peak_power / 1000:.3g} kW but needs "
                f"{need / 1000:.3g} kW for {POINT_WORDS[name]}"
            )
        if name in SUSTAINED and motor.rated_power < need * (1 - 1e-9):
            return (
                f"continuous envelope gives at most {motor.rated_power / 1000:.3g} kW but "
                f"needs {need / 1000:.3g} kW for {POINT_WORDS[name]}"
            )
    return None


def judge(
    motor: MotorEntry, count: int, spec: Spec, demand: Demand, traction_force: float
) -> Candidate:
    """Whether a motor can serve the demand, through which ratios, and its best ratio."""
    voltage = spec.battery.voltage
    if voltage != "auto":
        low, high = motor.voltage_range
        if not low <= voltage <= high:
            return Candidate.rejected(
                motor, count, f"accepts {low:.4g}-{high:.4g} V, not the pack's {voltage:.4g} V"
            )
    short = _too_small(motor, count, demand, spec)
    if short is not None:
        return Candidate.rejected(motor, count, short)
    window = ratio_interval(motor, count, demand, spec)
    if isinstance(window, str):
        return Candidate.rejected(motor, count, window)
    lo, hi = window
    fixed = spec.powertrain.gear_ratio
    if fixed != "auto":
        if not lo * (1 - _RATIO_TOLERANCE) <= fixed <= hi * (1 + _RATIO_TOLERANCE):
            return Candidate.rejected(
                motor,
                count,
                f"the spec's gear ratio {fixed:.4g} is outside [{lo:.4g}, {hi:.4g}]",
                lo,
                hi,
            )
        ratios = np.array([float(fixed)])
    else:
        ratios = np.geomspace(max(lo, 1e-3), hi, _RATIO_GRID) if hi > lo else np.array([lo])
    acc = spec.requirements.acceleration
    if acc is not None and acc.to is not None and acc.time is not None:
        times = acceleration_times(motor, count, ratios, spec, demand, traction_force, acc.to)
        ok = times <= acc.time
        if not ok.any():
            best = float(np.min(times))
            reach = (
                f"reaches {acc.to / KMH:.0f} km/h in {best:.3g} s at best"
                if math.isfinite(best)
                else f"never reaches {acc.to / KMH:.0f} km/h: the road load outgrows its force"
            )
            return Candidate.rejected(motor, count, f"{reach} (needs {acc.time:g} s)", lo, hi)
        ratios = ratios[ok]
        if fixed == "auto":
            lo, hi = float(ratios.min()), float(ratios.max())
    # the objective, ties broken toward the geometric middle of the interval (equal torque
    # and speed margins)
    middle = math.sqrt(lo * hi) if lo > 0 else hi
    scores = _objective(motor, count, ratios, spec, demand)
    best_score = float(np.min(scores))
    tied = ratios[(scores <= best_score * (1 + 1e-6)) | (scores == best_score)]
    ratio = float(tied[np.argmin(np.abs(np.log(tied / middle)))])
    return Candidate(
        motor, count, True, lo, hi, "", ratio, best_score, tuple(float(r) for r in ratios)
    )


def candidate_motors(spec: Spec, catalogue: Catalogue, spec_file: str) -> dict[str, MotorEntry]:
    """The motors to judge: the whole catalogue, or the spec's id or list of ids (an unknown
    id is an input error with the closest ids)."""
    wanted = spec.powertrain.motor
    if wanted == "auto":
        return dict(sorted(catalogue.motors.items()))
    ids = [wanted] if isinstance(wanted, str) else list(wanted)
    return {i: catalogue.motor(i, file=spec_file, key="powertrain.motor") for i in ids}


def choose_motor(
    spec: Spec,
    demand: Demand,
    motors: dict[str, MotorEntry],
    traction_force: float,
    cycle: Cycle | None = None,
    cells: dict[str, CellEntry] | None = None,
) -> MotorChoice:
    """Judge the candidate motors and pick the best feasible one by the spec's objective.

    With a drive cycle every feasible motor is driven over it at a few of its ratios, all in
    one batch: a motor that cannot follow the cycle at any ratio is rejected, and each keeps
    the ratio the objective prefers. The objective is then, with the pack sized for each
    candidate (``cells``), the whole design's: ``energy`` the energy at the pack terminals on
    the cycle (the pack's own losses are second order and follow from the chosen pack),
    ``mass`` motors plus pack, ``cost`` motor plus pack prices (entries without a price rank
    last). Ties (within a part per million) go to the least peak power, then the lightest.
    """
    count = spec.powertrain.motor_count
    candidates = [judge(m, count, spec, demand, traction_force) for m in motors.values()]
    if cycle is not None:
        candidates = _on_the_cycle(spec, demand, candidates, cycle)
    if cells is not None and spec.powertrain.objective in ("mass", "cost"):
        candidates = [_with_pack(spec, demand, c, cells) if c.feasible else c for c in candidates]
    feasible = [c for c in candidates if c.feasible]
    # feasible ones best first; rejected ones nearest in size first (peak power against the
    # peak the demand passes on), so the report shows the near misses, not the alphabet
    need = max(demand.peak.motor_power / count, 1e-9)

    def order(c: Candidate) -> tuple[bool, float, float]:
        if c.feasible:
            return (False, c.score if c.score is not None else math.inf, c.motor.peak_power)
        return (True, abs(math.log(c.motor.peak_power / need)), 0.0)

    candidates.sort(key=order)
    if not feasible:
        return MotorChoice(
            None, count, None, None, None, spec.powertrain.objective, None, candidates
        )
    lowest = min(c.score if c.score is not None else math.inf for c in feasible)

    def tied(c: Candidate) -> bool:
        score = c.score if c.score is not None else math.inf
        return score == lowest or score <= lowest + 1e-6 * abs(lowest)

    def rank(c: Candidate) -> tuple[bool, float, float]:
        return (not tied(c), c.motor.peak_power if tied(c) else (c.score or 0.0), c.motor.mass)

    best = min(feasible, key=rank)
    # the chosen one first among its ties, so the tables show it where the rule put it
    candidates.sort(key=lambda c: (c is not best, *order(c)))
    return MotorChoice(
        best.motor,
        count,
        best.ratio,
        best.gear_min,
        best.gear_max,
        spec.powertrain.objective,
        best.score,
        candidates,
        ties=sum(1 for c in feasible if tied(c)) - 1,
        cycle=best.cycle,
    )


_CYCLE_RATIOS = 5  # ratios per motor driven over the cycle


def _on_the_cycle(
    spec: Spec, demand: Demand, candidates: list[Candidate], cycle: Cycle
) -> list[Candidate]:
    """Drive every feasible candidate over the cycle at a few ratios (one batch); keep the
    ratio with the least energy at the pack terminals among those that follow the cycle."""
    from evcalc.sizing.cycle_check import cycle_demands

    pairs: list[tuple[int, float]] = []
    for index, c in enumerate(candidates):
        if not c.feasible:
            continue
        ratios = np.asarray(c.ratios or (c.ratio,), dtype=float)
        if ratios.size > _CYCLE_RATIOS:
            # evenly spread picks; not np.unique, which imports numpy.ma (8 ms of start-up)
            picks = dict.fromkeys(np.linspace(0, ratios.size - 1, _CYCLE_RATIOS).round())
            ratios = ratios[np.array(list(picks), dtype=int)]
        pairs += [(index, float(r)) for r in ratios]
    if not pairs:
        return candidates
    count = spec.powertrain.motor_count
    demands, bad = cycle_demands(
        spec,
        cycle,
        demand.mass,
        [candidates[i].motor for i, _ in pairs],
        [r for _, r in pairs],
        count,
    )
    out = list(candidates)
    # When no candidate follows the cycle (or the spec names the motor), none is rejected for
    # it: each keeps its ratio with the fewest violating steps, and the cycle step reports
    # where the chosen design falls short, with the times.
    reject = spec.powertrain.motor == "auto" and bool((bad == 0).any())
    for index, c in enumerate(candidates):
        mine = [k for k, (i, _) in enumerate(pairs) if i == index]
        if not mine:
            continue
        clean = [k for k in mine if bad[k] == 0]
        if not clean and not reject:
            fewest = min(int(bad[k]) for k in mine)
            clean = [k for k in mine if bad[k] == fewest]
        if not clean:
            worst = min(int(bad[k]) for k in mine)
            out[index] = Candidate.rejected(
                c.motor,
                count,
                f"cannot follow {cycle.name} at any ratio it allows: {worst} steps beyond its "
                "peak envelope, maximum speed or continuous rating at best",
                c.gear_min,
                c.gear_max,
            )
            continue
        energies = np.array([demands[k].terminal_per_m for k in clean])
        ratios = np.array([pairs[k][1] for k in clean])
        best = float(np.min(energies))
        near = (energies <= best + 1e-6 * abs(best)) | (energies == best)
        middle = math.sqrt(ratios.min() * ratios.max())
        pick = int(np.flatnonzero(near)[np.argmin(np.abs(np.log(ratios[near] / middle)))])
        k = clean[pick]
        score = demands[k].terminal_per_m if spec.powertrain.objective == "energy" else c.score
        out[index] = c._replace(ratio=pairs[k][1], cycle=demands[k], score=score)
    return out


def _with_pack(spec: Spec, demand: Demand, c: Candidate, cells: dict[str, CellEntry]) -> Candidate:
    """The candidate with a pack sized for it and the whole design's mass or cost."""
    from evcalc.sizing.pack import choose_pack

    assert c.ratio is not None
    own = with_motor(spec, demand, c.motor, c.motor_count, c.ratio)
    pack, _ = choose_pack(spec, own, cells, c.motor, c.ratio, c.cycle)
    if pack is None:
        return Candidate.rejected(
            c.motor, c.motor_count, "no cell gives a feasible pack for it", c.gear_min, c.gear_max
        )
    if spec.powertrain.objective == "mass":
        score = c.motor.mass * c.motor_count + pack.mass
    else:
        price = None if c.motor.price_usd is None else c.motor.price_usd * c.motor_count
        score = math.inf if price is None or pack.cost_usd is None else price + pack.cost_usd
    return c._replace(score=score, pack=pack)


def flat_top_speed(
    motor: MotorEntry,
    count: int,
    ratio: float,
    spec: Spec,
    demand: Demand,
    slope: float,
    traction_force: float,
    continuous: bool = False,
) -> float:
    """The highest steady speed on a slope with this motor and ratio, on its peak envelope
    (a burst) or, ``continuous``, its continuous one (sustained). [m/s]"""
    v = np.linspace(0.0, motor.max_speed * spec.vehicle.wheel_radius / ratio, 2001)
    force = wheel_force(motor, count, np.array([ratio]), v, spec, traction_force, continuous)[0]
    ok = force >= np.asarray(resistance(spec, demand.mass, v, slope), dtype=float)
    if not ok[0]:
        return 0.0
    if ok.all():
        return float(v[-1])
    return float(v[int(np.argmin(ok)) - 1])


class Performance(NamedTuple):
    """What the chosen motor and ratio really give, against the requirements. [SI]"""

    top_speed: float
    top_speed_needed: float
    grade_speed: float | None
    grade_speed_needed: float | None
    accel_time: float | None
    accel_time_needed: float | None
    sustained_top_speed: float | None = None
    """The top speed on the flat on the continuous envelope, which the requirement (a
    sustained point) is judged on; ``top_speed`` is the burst on the peak envelope. [m/s]"""


def performance(
    choice: MotorChoice, spec: Spec, demand: Demand, traction_force: Callable[[float], float]
) -> Performance:
    """The real top speed (flat and on the grade) and 0-to-v time of the chosen motor."""
    assert choice.motor is not None and choice.ratio is not None
    m, n, i = choice.motor, choice.motor_count, choice.ratio
    req = spec.requirements
    top = flat_top_speed(m, n, i, spec, demand, 0.0, traction_force(0.0))
    sustained = flat_top_speed(m, n, i, spec, demand, 0.0, traction_force(0.0), continuous=True)
    grade_speed = None
    if req.grade is not None:
        # the grade is a sustained requirement: its speed on the continuous envelope
        grade_speed = flat_top_speed(
            m, n, i, spec, demand, req.grade.slope, traction_force(req.grade.slope), True
        )
    time = needed = None
    acc = req.acceleration
    if acc is not None and acc.to is not None and acc.time is not None:
        ratios = np.array([i])
        time = float(acceleration_times(m, n, ratios, spec, demand, traction_force(0.0), acc.to)[0])
        needed = acc.time
    return Performance(
        top,
        req.top_speed,
        grade_speed,
        None if req.grade is None else req.grade.speed,
        time,
        needed,
        sustained,
    )


def with_motor(spec: Spec, demand: Demand, motor: MotorEntry, count: int, ratio: float) -> Demand:
    """The demand with motor-side and battery-side figures for the chosen motor and ratio."""
    fixed = spec.powertrain.motor_efficiency

    def fill(p: OperatingPoint) -> OperatingPoint:
        p = with_powertrain(spec, p, ratio, None, count)
        assert p.motor_speed is not None and p.motor_torque is not None
        if fixed != "catalogue":
            efficiency = float(fixed)
        else:
            efficiency = float(motor.efficiency_at(p.motor_speed, p.motor_torque))
        return with_powertrain(spec, p, None, efficiency, count)

    points = {name: fill(p) for name, p in demand.points.items()}
    usable = {name: fill(p) for name, p in demand.usable.items()}
    return demand._replace(
        points=points,
        usable=usable,
        peak=envelope(list(usable.values())),
        continuous=envelope([p for name, p in usable.items() if name in SUSTAINED]),
        gear_ratio=ratio,
        motor_efficiency=None if fixed == "catalogue" else float(fixed),
    )


def shortfalls(perf: Performance) -> list[Finding]:
    """What the chosen motor really gives that falls short of a requirement (0.1 % slack for
    the integration grids)."""
    out = []
    # the top speed is a sustained requirement: judged on the continuous envelope when known
    top = perf.top_speed if perf.sustained_top_speed is None else perf.sustained_top_speed
    if top < perf.top_speed_needed * 0.999:
        out.append(Finding("motor.top-speed", top, perf.top_speed_needed))
    if perf.grade_speed is not None and perf.grade_speed_needed is not None:
        if perf.grade_speed < perf.grade_speed_needed * 0.999:
            out.append(Finding("motor.grade-speed", perf.grade_speed, perf.grade_speed_needed))
    if perf.accel_time is not None and perf.accel_time_needed is not None:
        if perf.accel_time > perf.accel_time_needed * 1.001:
            out.append(Finding("motor.acceleration-time", perf.accel_time, perf.accel_time_needed))
    return out


def no_motor(choice: MotorChoice) -> Finding:
    """Why no motor was chosen, naming the closest candidates."""
    closest = tuple((c.motor.id, c.reason) for c in choice.candidates[:3])
    return Finding(
        "motor.none-feasible", facts={"judged": len(choice.candidates), "closest": closest}
    )
