"""The speed really driven where a design cannot follow the cycle (issue 18, gaps 1 and 3):
the forward step solved to convergence against the peak envelope and the tyres, and every
energy, the distance and the range those of the speed driven."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from evcalc.catalogue.loader import load_catalogue
from evcalc.cycles import builtin_cycle
from evcalc.physics import drivetrain, roadload
from evcalc.pipeline import SIZE_STEPS, run
from evcalc.powertrain import Powertrain
from evcalc.sizing.cycle_check import check_design
from evcalc.spec import load_spec
from evcalc.units import KMH, WATT_HOUR

SPECS = Path(__file__).resolve().parents[2] / "specs"
CATALOGUE = load_catalogue()


def _city_car_with(motor_id: str, cycle_name: str = "us06"):  # type: ignore[no-untyped-def]
    """The city car as sized, its motor swapped for a smaller one geared for its top speed."""
    path = SPECS / "city-car.toml"
    spec = load_spec(path)
    design = run(spec, str(path), SIZE_STEPS)
    motor = CATALOGUE.motor(motor_id)
    ratio = motor.max_speed / (spec.requirements.top_speed / spec.vehicle.wheel_radius)
    train = Powertrain(motor, 1, ratio)
    cycle = builtin_cycle(cycle_name)
    check = check_design(
        spec, cycle, design.demand.mass, train, design.pack.storage, design.traction
    )
    return spec, design, train, cycle, check


def _oracle(spec, design, train, cycle):  # type: ignore[no-untyped-def]
    """An independent forward simulation: every step from the speed reached, the trace's
    acceleration where the design gives it, else the acceleration at which what the design
    gives (the motor's own envelope function through the ratio, capped by the tyres) equals
    the road load at the step's mean speed, by scipy's Brent solver."""
    from scipy.optimize import brentq

    v_ = spec.vehicle
    r, eta = v_.wheel_radius, spec.powertrain.drivetrain_efficiency
    motor, ratio = train.motor, train.ratio
    m = design.demand.mass
    drag = 0.5 * spec.environment.air_density * v_.drag_coefficient * v_.frontal_area
    g = spec.environment.gravity

    def need(mean: float, a: float, theta: float) -> float:
        if mean <= 0:
            return 0.0
        load = roadload.road_load(
            mass=m.total,
            effective_mass=m.effective,
            speed=mean,
            acceleration=a,
            angle=theta,
            f0=v_.rolling_resistance,
            reference_speed=v_.rolling_resistance_speed,
            drag_constant=drag,
            gravity=g,
        )
        return float(load.total)

    def give(mean: float, theta: float) -> float:
        w = mean / r * ratio
        if w > motor.max_speed * (1 + 1e-3):
            return 0.0
        force = float(drivetrain.wheel_force(motor.peak_torque_at(w), ratio, eta, r, 1))
        return min(force, design.traction(math.tan(theta)))

    t, target = cycle.time, cycle.speed
    speed = np.array(target, dtype=float)
    for i in range(1, len(t)):
        dt, v = t[i] - t[i - 1], speed[i - 1]
        theta = math.atan(cycle.grade[i])

        def excess(a: float, v: float = v, dt: float = dt, theta: float = theta) -> float:
            mean = v + 0.5 * a * dt
            return need(mean, a, theta) - give(max(mean, 0.0), theta)

        a_trace = (target[i] - v) / dt
        if excess(a_trace) <= 0:
            continue
        low = -v / dt
        if excess(low) > 0:
            speed[i] = 0.0
            continue
        speed[i] = v + brentq(excess, low, a_trace, xtol=1e-12) * dt
    return speed


@pytest.mark.parametrize(
    ("motor_id", "cycle_name"),
    [("hpevs-ac-20", "us06"), ("hpevs-ac-20", "udds"), ("ato-bldc-750r3", "udds")],
)
def test_the_speed_driven_matches_an_independent_forward_simulation(
    motor_id: str, cycle_name: str
) -> None:
    # a power-limited motor (18.6 kW for a 1959 kg car) and a torque-limited toy one
    spec, design, train, cycle, check = _city_car_with(motor_id, cycle_name)
    assert check.driven is not None
    oracle = _oracle(spec, design, train, cycle)
    assert float(np.max(cycle.speed - oracle)) > 10 * KMH  # it really falls behind
    # within 1 km/h everywhere (the bound); solved to convergence, far closer: to the
    # resolution of the envelope's grid the check reads (the oracle reads the catalogue
    # entry's own envelope function)
    assert np.max(np.abs(check.driven.speed - oracle)) < 1 * KMH
    assert np.max(np.abs(check.driven.speed - oracle)) < 0.01 * KMH


def test_the_speed_driven_is_never_faster_than_asked_and_never_beyond_the_motor() -> None:
    _, _, train, cycle, check = _city_car_with("hpevs-ac-20")
    assert check.driven is not None
    assert np.all(check.driven.speed <= cycle.speed + 1e-12)
    assert np.all(check.driven.speed >= 0.0)
    tr = check.result.traces
    assert tr is not None
    # the run at the speed driven asks the motor no more than its envelope gives, the tyres
    # no more than they grip, the motor no faster than its maximum
    assert np.all(tr.demanded_torque[0] <= tr.peak_torque[0] * (1 + 1e-9))
    assert np.all(tr.force[0] <= tr.traction_limit[0] * (1 + 1e-9))
    assert np.max(tr.motor_speed[0]) <= train.motor.max_speed * (1 + 1e-3)
    # where it had to give up, it gave all it has: the envelope (or the tyres) binds there
    behind = check.driven.shortfall[1:] > 1e-6
    driving = tr.demanded_torque[0] > 0
    binding = np.minimum(
        tr.peak_torque[0] / np.where(driving, tr.demanded_torque[0], 1.0),
        tr.traction_limit[0] / np.where(tr.force[0] > 0, tr.force[0], 1.0),
    )
    accelerating = behind & (np.diff(check.driven.speed) > 0)
    assert accelerating.sum() > 50
    assert np.all(np.abs(binding[accelerating] - 1.0) < 1e-6)


def test_energy_distance_and_range_are_those_of_the_speed_driven() -> None:
    # the gap 1: energy and range were computed on the trace with the torque clipped,
    # over the trace's distance
    _, design, _, cycle, check = _city_car_with("hpevs-ac-20")
    assert check.driven is not None and check.asked is not None
    driven = check.driven.speed
    # the distance driven: the trapezoid of the speed driven, short of the cycle's
    distance = float(np.sum(0.5 * (driven[1:] + driven[:-1]) * np.diff(cycle.time)))
    assert check.result.distance == pytest.approx(distance, rel=1e-12)
    assert distance < 0.8 * cycle.distance
    # the energy per km over that distance, and the range from it
    per_km = float(check.result.battery[0]) / distance * 1000 / WATT_HOUR
    assert check.wh_per_km == pytest.approx(per_km, rel=1e-12)
    usable = design.pack.storage.usable_energy
    assert check.range == pytest.approx(usable / (float(check.result.battery[0]) / distance))
    # the clipped trace's figure is the old, wrong one: lower energy over a longer distance
    clipped = float(check.asked.battery[0]) / check.asked.distance * 1000 / WATT_HOUR
    assert check.wh_per_km > 1.05 * clipped
    # the drag energy is that of the speed driven: 1/2 rho Cd A sum(v_mean^3 dt), no wind
    v_ = load_spec(SPECS / "city-car.toml").vehicle
    drag = 0.5 * 1.18 * v_.drag_coefficient * v_.frontal_area  # the spec's air density
    mean = 0.5 * (driven[1:] + driven[:-1])
    expected = drag * float(np.sum(mean**3 * np.diff(cycle.time)))
    assert float(check.result.drag[0]) == pytest.approx(expected, rel=1e-12)


def test_an_underpowered_design_falls_behind_and_says_where() -> None:
    _, _, _, cycle, check = _city_car_with("hpevs-ac-20")
    behind = [v for v in check.violations if v.kind == "trace"]
    assert behind and all(v.worst > 2.0 and v.unit == "km/h" for v in behind)
    # what the trace asked beyond the motor stays a violation beside it
    assert any(v.kind == "motor_torque" for v in check.violations)
    found = [f for f in check.findings if f.code == "cycle.trace"]
    assert found == [v.finding for v in behind]
    for v, f in zip(behind, found, strict=True):
        assert f.value == pytest.approx(v.worst * KMH, rel=1e-12)
        assert f.limit == pytest.approx(2.0 * KMH, rel=1e-12)
        assert (f.facts["start"], f.facts["end"]) == pytest.approx((v.start, v.end), abs=1e-9)
    # the largest shortfall is the driven run's
    assert check.driven is not None
    worst = max(v.worst for v in behind)
    assert worst == pytest.approx(float(np.max(check.driven.shortfall)) / KMH, rel=1e-12)


def test_a_design_that_follows_the_cycle_drives_it_as_asked() -> None:
    path = SPECS / "city-car.toml"
    spec = load_spec(path)
    design = run(spec, str(path), SIZE_STEPS)
    assert design.cycle is not None
    assert design.cycle.driven is None and design.cycle.asked is None
    assert design.cycle.result.distance == pytest.approx(design.cycle.cycle.distance)


def test_the_trace_file_and_the_plot_show_what_the_violations_name() -> None:
    """A user trial could not find a violation's figures in the trace file (the run at the
    speed driven, clipped to the envelope): it holds what the trace as asked asks of each
    motor and its envelope there, and the plot marks those points past the envelope."""
    import csv
    import io

    from evcalc.report.cycle import plot_cycle, trace_csv

    _, _, train, _, check = _city_car_with("hpevs-ac-20")
    rows = list(csv.DictReader(io.StringIO(trace_csv(check))))
    time = np.array([float(r["time_s"]) for r in rows])
    asked = np.array([float(r["cycle_motor_torque_n_m"]) for r in rows])
    peak = np.array([float(r["cycle_peak_torque_n_m"]) for r in rows])
    torque = [v for v in check.violations if v.kind == "motor_torque"]
    assert torque
    for v in torque:  # each run's worst and its limit, at the run's worst step
        run_ = (time >= v.start - 1e-9) & (time <= v.end + 1e-9)
        worst = int(np.argmax(np.where(run_, asked, -np.inf)))
        assert asked[worst] == pytest.approx(v.worst, rel=1e-5)
        assert peak[worst] == pytest.approx(v.limit, rel=1e-5)
        assert asked[worst] > peak[worst]
    figure = plot_cycle(check, train.motor)
    plane = figure.axes[1]
    marked = [c for c in plane.collections if c.get_label() == "asked beyond the envelope"]
    assert len(marked) == 1
    assert len(marked[0].get_offsets()) == int(np.sum(asked > peak * (1 + 1e-9)))
    # and a mark above each run in the speed panel, where a one-step run's span is a pixel
    starts = [line.get_xdata() for line in figure.axes[0].lines if line.get_marker() == "v"]
    runs = [v.start for v in check.violations if v.kind != "rms_torque"]
    assert len(starts) == 1 and list(starts[0]) == pytest.approx(runs)
