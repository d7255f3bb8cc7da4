"""The design rules: each step's results judged as structured records.

Every rule of :data:`evcalc.rule_set.RULES` is evaluated from what the pipeline produced (the
stability margins, the motor's performance, the pack, the drive-cycle check and its traces);
nothing is recomputed. A result generalises :class:`evcalc.sizing.stability.Margin`: a value
of the design, the limit it is judged against, their unit, the margin (headroom as a ratio:
limit / value for a value that must stay at most the limit, value / limit for one that must
reach it), the minimum margin the rule asks, whether it passed and a one-sentence message;
and the spec key (and line) that sets the requirement or limit it judges.

A rule whose requirement the spec does not set (no ``requirements.turn``), whose limit it does
not give (``mass.gross``), or that ``[rules]`` switches off is *skipped*, with the reason. A
rule that cannot be judged because an earlier step found the design infeasible (no motor, so
no cycle) *fails*, naming that step's verdict. ``design.verdicts`` fails with the steps'
verdicts that no other failing rule accounts for, so a report of the rules never hides why a
design is infeasible.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Literal, NamedTuple, Protocol

import numpy as np

from evcalc.findings import Finding, violations
from evcalc.rule_set import RULES, RuleDef
from evcalc.toml_lines import KeyLines
from evcalc.units import KMH, RPM

if TYPE_CHECKING:
    from evcalc.cycles import Cycle
    from evcalc.sizing.cycle_check import CycleCheck
    from evcalc.sizing.demand import Demand
    from evcalc.sizing.motor_fit import Performance
    from evcalc.sizing.motor_select import MotorChoice
    from evcalc.sizing.pack import Pack
    from evcalc.sizing.stability import Margin, Stability
    from evcalc.spec import Spec

__all__ = ["RuleReport", "RuleResult", "SkippedRule", "evaluate_rules"]

Sense = Literal["at most", "at least"]


class RuleResult(NamedTuple):
    """One rule judged. [value and limit in ``unit``]

    ``sense`` says how the value must relate to the limit; ``margin`` is limit / value
    ("at most") or value / limit ("at least"), None when the rule could not be judged;
    ``min_margin`` is what the rule asks of it. ``key`` is the spec key the ``line`` is of
    (None: the rule points at the file as a whole). ``owns`` are the steps' findings this
    failure accounts for.
    """

    id: str
    step: str
    passed: bool
    value: float | None
    limit: float | None
    unit: str
    margin: float | None
    min_margin: float | None
    message: str
    key: str | None = None
    line: int | None = None
    sense: Sense = "at most"
    owns: tuple[Finding, ...] = ()
    findings: tuple[str, ...] = ()
    """The finding codes the rule owns (``design.verdicts``: those of the violations it
    accounts for in this design)."""


class SkippedRule(NamedTuple):
    """A rule not judged, and why (switched off, no such requirement or no limit given)."""

    id: str
    step: str
    reason: str


class RuleReport(NamedTuple):
    """Every rule of one design: the judged ones in rule order, and the skipped ones."""

    results: list[RuleResult]
    skipped: list[SkippedRule]

    @property
    def failed(self) -> list[RuleResult]:
        return [r for r in self.results if not r.passed]

    @property
    def passed(self) -> bool:
        return not self.failed


class DesignResults(Protocol):
    """What the rules read of a design (the pipeline's ``Design``)."""

    spec: Spec
    demand: Demand
    stability: Stability
    margins: dict[str, Margin]
    steps: tuple[str, ...]
    findings_by_step: dict[str, list[Finding]]
    motor: MotorChoice | None
    performance: Performance | None
    pack: Pack | None
    cycle: CycleCheck | None
    drive_cycle: Cycle | None

    @property
    def findings(self) -> list[Finding]: ...

    @property
    def reasons(self) -> list[str]: ...


class _Judged(NamedTuple):
    """What an evaluator found: the figures compared and the words for them."""

    value: float | None
    limit: float | None
    unit: str
    sense: Sense
    text: str
    owns: tuple[Finding, ...] = ()
    failure: str | None = None
    """The message when the requirement itself is not met (margin below 1)."""
    slack: float = 1e-9
    """Relative slack on the minimum margin (the step's own tolerance)."""


def _stated(
    value: float | None,
    limit: float | None,
    unit: str,
    sense: Sense,
    text: str,
    owns: tuple[Finding, ...],
    slack: float = 1e-9,
) -> _Judged:
    """A rule whose failure is stated by the step that owns it: its first finding's sentence
    is the message when the requirement is not met."""
    failure = owns[0].message if owns else None
    return _Judged(value, limit, unit, sense, text, owns=owns, failure=failure, slack=slack)


class _Skip(NamedTuple):
    reason: str


class _Blocked(NamedTuple):
    reason: str
    owns: tuple[Finding, ...]


_Outcome = _Judged | _Skip | _Blocked
_Owned = tuple[Finding, ...]
_Evaluator = Callable[["_Context", "float | None", _Owned], _Outcome]
_ORDER = ("demand", "motor", "pack", "cycle")
_NEEDS = {"stability": "stability", "demand": "demand", "motor": "motor", "pack": "pack"}


class _Context:
    """The design and what several rules share (the cycle's traces and step durations)."""

    def __init__(self, design: DesignResults) -> None:
        self.d = design
        self.spec = design.spec

    def blocked(self, upto: str) -> _Blocked:
        """The violations of the first step up to ``upto`` that found the design infeasible."""
        for step in _ORDER[: _ORDER.index(upto) + 1]:
            found = violations(self.d.findings_by_step.get(step) or [])
            if found:
                return _Blocked(
                    f"cannot be judged: the {step} step found the design infeasible: "
                    + "; ".join(f.message for f in found),
                    tuple(found),
                )
        return _Blocked(f"cannot be judged: the {upto} step gave no result", ())


def _fmt(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}" if abs(x) < 10**digits else f"{x:,.0f}"


def _when(t: float) -> str:
    return f"at {t:.0f} s"


# -- stability ---------------------------------------------------------------------------------


def _stability_margin(name: str, requirement: str) -> _Evaluator:
    def judge(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
        m = ctx.d.margins.get(name)
        if m is None:
            return _Skip(f"no requirements.{requirement} in the spec")
        scale, unit = (100.0, "%") if m.unit == "" else (1.0, m.unit)
        need, limit = m.need * scale, m.limit * scale
        return _stated(
            need,
            limit,
            unit,
            "at most",
            f"needs {_fmt(need, 3)} {unit}; {m.limited_by} limits it to {_fmt(limit, 3)} {unit}",
            owned,
        )

    return judge


def _braking(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    d = ctx.d
    if d.cycle is not None and d.cycle.result.traces is not None:
        cycle = d.cycle.cycle
        accel, end = d.cycle.result.traces.acceleration[0], d.cycle.result.traces.time[0]
    elif d.drive_cycle is not None:
        from evcalc.physics.cycle import steps

        cycle = d.drive_cycle
        st = steps(cycle.time, cycle.speed, cycle.grade)
        accel, end = st.acceleration, st.end
    else:
        return _Skip("no drive cycle in this command (evcalc size and check have one)")
    i = int(np.argmin(accel))
    decel = max(-float(accel[i]), 0.0)
    s = d.stability
    return _Judged(
        decel,
        s.brake_limit,
        "m/s^2",
        "at most",
        f"{cycle.name} brakes at up to {_fmt(decel, 3)} m/s^2 ({_when(float(end[i]))}); "
        f"{s.brake_limited_by} limits braking to {_fmt(s.brake_limit, 3)} m/s^2",
        failure=f"{cycle.name} brakes at {_fmt(decel, 3)} m/s^2 ({_when(float(end[i]))}), beyond "
        f"the {_fmt(s.brake_limit, 3)} m/s^2 that {s.brake_limited_by} allows; try all-wheel "
        "braking, grippier tyres, a lower CG, or a gentler cycle",
    )


# -- the motor's performance -------------------------------------------------------------------


def _motor_figure(
    pick: Callable[[Performance], tuple[float | None, float | None]],
    unit: str,
    sense: Sense,
    text: Callable[[float, float], str],
    missing: str = "",
) -> _Evaluator:
    """A rule on one figure of the chosen motor's performance.

    ``pick`` gives the figure and its requirement in ``unit`` (either None: the spec asks
    nothing, skipped for ``missing``); ``text`` words the two figures.
    """

    def judge(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
        perf = ctx.d.performance
        if perf is None:
            return ctx.blocked("motor")
        value, needed = pick(perf)
        if value is None or needed is None:
            return _Skip(missing)
        return _stated(
            value,
            needed,
            unit,
            sense,
            text(value, needed),
            owned,
            slack=1e-3,  # shortfalls' 0.1 % for the integration grids
        )

    return judge


def _kmh(speed: float | None) -> float | None:
    return None if speed is None else speed / KMH


_top_speed = _motor_figure(
    # a sustained requirement: judged on the continuous envelope when known
    lambda p: (
        _kmh(p.top_speed if p.sustained_top_speed is None else p.sustained_top_speed),
        _kmh(p.top_speed_needed),
    ),
    "km/h",
    "at least",
    lambda top, need: (
        f"the motor sustains {_fmt(top)} km/h on the flat; {_fmt(need)} km/h required"
    ),
)
_grade_speed = _motor_figure(
    lambda p: (_kmh(p.grade_speed), _kmh(p.grade_speed_needed)),
    "km/h",
    "at least",
    lambda speed, need: (
        f"the motor sustains the grade at {_fmt(speed)} km/h; {_fmt(need)} km/h required"
    ),
    missing="no requirements.grade in the spec",
)
_accel_time = _motor_figure(
    lambda p: (p.accel_time, p.accel_time_needed),
    "s",
    "at most",
    lambda time, allowed: (
        f"the motor reaches the target speed in {_fmt(time, 3)} s; {_fmt(allowed, 3)} s allowed"
    ),
    missing="no 0-to-v requirement (requirements.acceleration = { to, time })",
)


# -- the motor on the cycle --------------------------------------------------------------------


def _cycle_check(ctx: _Context) -> CycleCheck | _Blocked:
    c = ctx.d.cycle
    if c is None or c.result.traces is None:
        return ctx.blocked("cycle")
    return c


def _peak_torque(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    tr = c.result.traces
    assert tr is not None
    # what the cycle asks of the motor (what it delivers never exceeds its envelope)
    torque, available = tr.demanded_torque[0], tr.peak_torque[0]
    driving = np.flatnonzero(torque > 1e-12)
    if driving.size == 0:
        return _Judged(0.0, None, "N m", "at most", f"the motor never drives on {c.cycle.name}")
    i = int(driving[np.argmin(available[driving] / torque[driving])])
    speed = float(tr.motor_speed[0][i]) / RPM
    return _Judged(
        float(torque[i]),
        float(available[i]),
        "N m",
        "at most",
        f"{_fmt(float(torque[i]))} N m needed on {c.cycle.name} {_when(float(tr.time[0][i]))} "
        f"at {_fmt(speed)} rpm; the peak envelope gives {_fmt(float(available[i]))} N m there",
        owns=owned,
        failure=None if not owned else f"{owned[0].message} ({len(owned)} stretch(es) in all)",
    )


def _max_speed(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    from evcalc.sizing.cycle_batch import SPEED_TOLERANCE

    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    tr = c.result.traces
    choice = ctx.d.motor
    assert tr is not None and choice is not None and choice.motor is not None
    speed = tr.motor_speed[0]
    i = int(np.argmax(speed))
    top, limit = float(speed[i]) / RPM, choice.motor.max_speed / RPM
    return _stated(
        top,
        limit,
        "rpm",
        "at most",
        f"the motor turns at up to {_fmt(top, 5)} rpm on {c.cycle.name} "
        f"({_when(float(tr.time[0][i]))}); its maximum is {_fmt(limit, 5)} rpm",
        owned,
        slack=SPEED_TOLERANCE,
    )


def _rms_torque(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    rms, rated = float(c.result.rms_torque[0]), float(c.result.rated_torque[0])
    return _stated(
        rms,
        rated,
        "N m",
        "at most",
        f"RMS torque {_fmt(rms)} N m over {c.cycle.name}; continuous rating {_fmt(rated)} N m",
        owned,
    )


def _continuous_share(ctx: _Context, limit: float | None, owned: _Owned) -> _Outcome:
    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    from evcalc.sizing.cycle_batch import SPEED_TOLERANCE

    tr = c.result.traces
    choice = ctx.d.motor
    assert tr is not None and limit is not None and choice is not None and choice.motor
    dt = np.diff(np.asarray(c.cycle.time, dtype=np.float64))
    asked = np.maximum(tr.demanded_torque[0], np.abs(tr.motor_torque[0]))  # braking: delivered
    within = (asked <= tr.continuous_torque[0] * (1.0 + 1e-9)) & (
        tr.motor_speed[0] <= choice.motor.max_speed * (1.0 + SPEED_TOLERANCE)
    )
    total = float(dt.sum())
    share = float(dt[within].sum()) / total if total > 0 else 1.0
    return _Judged(
        share * 100.0,
        limit * 100.0,
        "%",
        "at least",
        f"{_fmt(share * 100.0, 3)} % of the {_fmt(total, 4)} s of {c.cycle.name} within the "
        f"continuous envelope; at least {_fmt(limit * 100.0, 3)} % asked",
        failure=f"only {_fmt(share * 100.0, 3)} % of {c.cycle.name}'s time within the motor's "
        f"continuous envelope, below the {_fmt(limit * 100.0, 3)} % asked: a motor with a higher "
        "continuous rating, or another gear ratio",
    )


# -- the pack ----------------------------------------------------------------------------------


def _pack(ctx: _Context) -> Pack | _Blocked:
    return ctx.d.pack if ctx.d.pack is not None else ctx.blocked("pack")


def _pack_traces(ctx: _Context) -> tuple[CycleCheck, np.ndarray, np.ndarray] | None:
    """The cycle check and its step-end times when it ran with the pack."""
    c = ctx.d.cycle
    if c is None or c.result.traces is None or ctx.d.pack is None:
        return None
    tr = c.result.traces
    if not np.isfinite(tr.low_cell_current[0]).any():
        return None
    return c, tr.time[0], tr.low_cell_current[0]


def _cell_current(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    p = _pack(ctx)
    if isinstance(p, _Blocked):
        return p
    peak_kind = p.peak_limit_kind.split(" ")[0]
    found = [
        (
            p.peak_cell_current,
            p.peak_limit_current,
            f"at the design's peak ({_fmt(p.peak_power / 1000, 3)} kW), {peak_kind} limit",
        )
    ]
    cycle = _pack_traces(ctx)
    if cycle is not None:
        c, end, current = cycle
        assert c.result.traces is not None
        limits = c.result.traces.cell_current_limit[0]
        drawn = np.flatnonzero(np.isfinite(current) & (current > 0))
        if drawn.size:
            # the step nearest its limit; never divided by a current that may be subnormal
            i = int(drawn[np.argmax(current[drawn] / limits[drawn])])
            kind = "continuous" if limits[i] == p.cell.max_discharge_current else "pulse"
            found.append(
                (
                    float(current[i]),
                    float(limits[i]),
                    f"on {c.cycle.name} {_when(float(end[i]))}, {kind} limit",
                )
            )
    value, limit, where = max(found, key=lambda f: f[0] / f[1] if f[1] > 0 else math.inf)
    return _Judged(
        value,
        limit,
        "A",
        "at most",
        f"{_fmt(value, 3)} A per cell {where} {_fmt(limit, 3)} A (at the end of the usable "
        f"range, {p.cell.id}, {p.series}s{p.parallel}p)",
        owns=owned,
    )


def _c_rate(ctx: _Context, limit: float | None, owned: _Owned) -> _Outcome:
    p = _pack(ctx)
    if isinstance(p, _Blocked):
        return p
    assert limit is not None
    return _Judged(
        p.peak_c_rate,
        limit,
        "C",
        "at most",
        f"peak discharge {_fmt(p.peak_c_rate, 3)} C ({_fmt(p.peak_current, 4)} A from "
        f"{p.series}s{p.parallel}p); ceiling {_fmt(limit, 3)} C",
        failure=f"peak discharge {_fmt(p.peak_c_rate, 3)} C from {p.series}s{p.parallel}p of "
        f"{p.cell.id}, above the {_fmt(limit, 3)} C ceiling: more cells in parallel, or cells of "
        "more capacity",
    )


def _terminal_voltage(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    p = _pack(ctx)
    if isinstance(p, _Blocked):
        return p
    window = p.window
    floor = (
        "the controller's minimum"
        if window is not None and window[0] >= p.series * p.cell.voltage_min
        else "the cells' cut-off"
    )
    if not math.isfinite(p.sag_voltage):
        return _Judged(
            None,
            p.voltage_limit,
            "V",
            "at least",
            f"the {p.series}s{p.parallel}p pack cannot deliver the design's peak "
            f"({_fmt(p.peak_power / 1000, 3)} kW) at the end of the usable range",
            owns=owned,
        )
    found = [(p.sag_voltage, f"under the design's peak ({_fmt(p.peak_power / 1000, 3)} kW)")]
    cycle = _pack_traces(ctx)
    if cycle is not None:
        c, end, _current = cycle
        assert c.result.traces is not None
        volts = c.result.traces.low_terminal_voltage[0]
        finite = np.flatnonzero(np.isfinite(volts))
        if finite.size:
            i = int(finite[np.argmin(volts[finite])])
            found.append((float(volts[i]), f"on {c.cycle.name} {_when(float(end[i]))}"))
    value, where = min(found)
    return _Judged(
        value,
        p.voltage_limit,
        "V",
        "at least",
        f"the terminal voltage sags to {_fmt(value)} V {where} at the end of the usable range; "
        f"{floor} is {_fmt(p.voltage_limit)} V",
        owns=owned,
    )


def _max_voltage(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    p = _pack(ctx)
    if isinstance(p, _Blocked):
        return p
    if p.window is None:
        return _Skip("the motor's controller gives no voltage window")
    return _Judged(
        p.voltage_max,
        p.window[1],
        "V",
        "at most",
        owns=owned,
        text=f"the full {p.series}s pack reaches {_fmt(p.voltage_max)} V; the controller "
        f"accepts up to {_fmt(p.window[1])} V",
    )


def _regen_current(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    p = _pack(ctx)
    if isinstance(p, _Blocked):
        return p
    limit = p.cell.max_charge_current * p.parallel
    if p.regen_current <= 0:
        motor = ctx.d.motor.motor if ctx.d.motor is not None else None
        why = (
            "the motor cannot regenerate"
            if motor is not None and not motor.regenerative
            else "no regenerative braking (powertrain.regen = 0 or the cycle never brakes)"
        )
        return _Judged(0.0, limit, "A", "at most", f"no regen current: {why}")
    return _Judged(
        p.regen_current,
        limit,
        "A",
        "at most",
        owns=owned,
        text=f"{_fmt(p.regen_current)} A fed back at the peak regeneration "
        f"({_fmt(p.regen_power / 1000, 3)} kW); the cells take {_fmt(limit)} A "
        f"({_fmt(p.cell.max_charge_current, 3)} A x {p.parallel})",
    )


# -- the cycle ---------------------------------------------------------------------------------


def _range(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    need = ctx.spec.requirements.range
    if need is None:
        return _Skip("no requirements.range in the spec")
    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    if ctx.d.pack is None:
        return ctx.blocked("pack")
    if c.range is None:
        return _Judged(
            None,
            need / 1000,
            "km",
            "at least",
            f"no range on {c.cycle.name}: the pack holds no usable energy or the cycle draws none",
            owns=owned,
        )
    return _stated(
        c.range / 1000,
        need / 1000,
        "km",
        "at least",
        f"{_fmt(c.range / 1000)} km on {c.cycle.name}; {_fmt(need / 1000)} km required",
        owned,
    )


def _soc(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    if ctx.d.pack is None or c.soc_low is None:
        return ctx.blocked("pack")
    assert c.result.traces is not None
    soc = c.result.traces.soc[0]
    finite = np.flatnonzero(np.isfinite(soc))
    if finite.size == 0:
        return _Skip("the cycle check ran without the pack")
    i = int(finite[np.argmin(soc[finite])])
    lowest, floor = float(soc[i]) * 100, c.soc_low * 100
    return _stated(
        lowest,
        floor,
        "%",
        "at least",
        f"one {c.cycle.name} from full leaves {_fmt(lowest, 3)} % state of charge at its lowest; "
        f"the usable range ends at {_fmt(floor, 3)} %",
        owned,
    )


def _trace(ctx: _Context, _: float | None, owned: _Owned) -> _Outcome:
    c = _cycle_check(ctx)
    if isinstance(c, _Blocked):
        return c
    behind = [v for v in c.violations if v.kind == "trace"]
    tolerance = behind[0].limit if behind else 2.0
    if c.driven is None:
        return _Judged(
            0.0, tolerance, "km/h", "at most", f"follows {c.cycle.name}: never short of torque"
        )
    worst = float(np.max(c.driven.shortfall)) / KMH
    return _Judged(
        worst,
        tolerance,
        "km/h",
        "at most",
        f"falls up to {_fmt(worst, 3)} km/h behind {c.cycle.name}; "
        f"{_fmt(tolerance, 3)} km/h tolerated",
        owns=owned,
        failure=None if not owned else f"{owned[0].message} ({len(owned)} stretch(es) in all)",
    )


# -- mass --------------------------------------------------------------------------------------


def _gross(ctx: _Context, limit: float | None, owned: _Owned) -> _Outcome:
    if limit is None:
        return _Skip("no limit given in [rules]")
    m = ctx.d.demand.mass
    pack = f" + pack {_fmt(m.pack)} kg" if m.pack else ""
    return _Judged(
        m.total,
        limit,
        "kg",
        "at most",
        f"{_fmt(m.total)} kg (curb {_fmt(m.curb)} kg + payload {_fmt(m.payload)} kg{pack}); "
        f"limit {_fmt(limit)} kg",
        failure=f"gross mass {_fmt(m.total)} kg (curb {_fmt(m.curb)} kg + payload "
        f"{_fmt(m.payload)} kg{pack}) is {_fmt(m.total - limit)} kg above the {_fmt(limit)} kg "
        "limit: lower the payload or the curb mass",
    )


def _pack_share(ctx: _Context, limit: float | None, owned: _Owned) -> _Outcome:
    if limit is None:
        return _Skip("no limit given in [rules]")
    p = _pack(ctx)
    if isinstance(p, _Blocked):
        return p
    total = ctx.d.demand.mass.total
    share = p.mass / total * 100
    return _Judged(
        share,
        limit * 100,
        "%",
        "at most",
        f"the pack's {_fmt(p.mass)} kg is {_fmt(share, 3)} % of {_fmt(total)} kg; "
        f"limit {_fmt(limit * 100, 3)} %",
        failure=f"the pack ({_fmt(p.mass)} kg) is {_fmt(share, 3)} % of the total mass, above "
        f"the {_fmt(limit * 100, 3)} % limit: a lighter cell, or less range",
    )


def _axle(index: int, name: str) -> _Evaluator:
    def judge(ctx: _Context, limit: float | None, owned: _Owned) -> _Outcome:
        if limit is None:
            return _Skip("no limit given in [rules]")
        loads = ctx.d.stability.axle_loads
        if loads is None:
            return _Skip("no axle loads: the stability step had no mass")
        load = loads[index] / ctx.d.stability.geometry.gravity
        return _Judged(
            load,
            limit,
            "kg",
            "at most",
            f"{name} axle carries {_fmt(load)} kg at rest at {_fmt(ctx.d.demand.mass.total)} kg; "
            f"rating {_fmt(limit)} kg",
            failure=f"the {name} axle carries {_fmt(load)} kg at rest, {_fmt(load - limit)} kg "
            f"above its {_fmt(limit)} kg rating: move the load (the CG) or lower the payload",
        )

    return judge


_EVALUATORS: dict[str, _Evaluator] = {
    "stability.acceleration": _stability_margin("acceleration", "acceleration"),
    "stability.hill-start": _stability_margin("hill_start", "hill_start"),
    "stability.grade": _stability_margin("grade", "grade"),
    "stability.braking": _braking,
    "stability.lateral": _stability_margin("turn", "turn"),
    "motor.top-speed": _top_speed,
    "motor.grade-speed": _grade_speed,
    "motor.acceleration-time": _accel_time,
    "motor.peak-torque": _peak_torque,
    "motor.max-speed": _max_speed,
    "motor.rms-torque": _rms_torque,
    "motor.continuous-share": _continuous_share,
    "pack.cell-current": _cell_current,
    "pack.c-rate": _c_rate,
    "pack.terminal-voltage": _terminal_voltage,
    "pack.max-voltage": _max_voltage,
    "pack.regen-current": _regen_current,
    "range": _range,
    "cycle.soc": _soc,
    "cycle.trace": _trace,
    "mass.gross": _gross,
    "mass.pack-share": _pack_share,
    "mass.front-axle": _axle(0, "front"),
    "mass.rear-axle": _axle(1, "rear"),
}


def _margin(value: float | None, limit: float | None, sense: Sense) -> float | None:
    if value is None:
        return None
    if limit is None:
        return math.inf
    if sense == "at most":
        return limit / value if value > 0 else math.inf
    return value / limit if limit > 0 else math.inf


def _settings(spec: Spec, r: RuleDef) -> tuple[bool, float | None]:
    """Whether the rule is on, and its threshold (the spec's, or the default)."""
    if not r.configurable:
        return True, r.default
    given = spec.rules.setting(r.id)
    if given is False:
        return False, None
    if given is None or given is True:
        return True, r.default
    return True, float(given)


def _line(spec: Spec, r: RuleDef, lines: KeyLines, threshold_only: bool) -> tuple[str | None, int]:
    """The spec key a result points at, and its line (0: the file as a whole)."""
    rules_key = spec.rules.key(r.id) if r.configurable else None
    if rules_key is not None and (r.threshold in ("mass", "share", "c-rate") or threshold_only):
        line = lines.get(rules_key)
        if line is not None:
            return rules_key, line
    found = lines.first(r.keys)
    if found is not None:
        return found
    if rules_key is not None and lines.get(rules_key) is not None:
        return rules_key, lines.get(rules_key) or 0
    return None, 0


def _needed(r: RuleDef, steps: tuple[str, ...]) -> bool:
    """Whether the command ran the step whose results the rule judges."""
    if r.step == "design":
        return True
    if r.step == "cycle":
        return "cycle" in steps
    return _NEEDS[r.step] in steps


def evaluate_rules(design: DesignResults, lines: KeyLines | None = None) -> RuleReport:
    """Judge every rule that the steps the design ran can give figures for.

    ``lines`` are the spec's key lines (:func:`evcalc.toml_lines.spec_key_lines`); without
    them the results carry keys but no lines.
    """
    lines = lines or KeyLines()
    ctx = _Context(design)
    spec = design.spec
    results: list[RuleResult] = []
    skipped: list[SkippedRule] = []
    for r in RULES:
        if r.id == "design.verdicts" or not _needed(r, design.steps):
            continue
        on, threshold = _settings(spec, r)
        if not on:
            skipped.append(SkippedRule(r.id, r.step, f"switched off (rules.{r.id} = false)"))
            continue
        limit_kind = r.threshold in ("mass", "share", "c-rate")
        owned = tuple(f for f in design.findings if f.code in r.findings)
        outcome = _EVALUATORS[r.id](ctx, threshold if limit_kind else None, owned)
        if isinstance(outcome, _Skip):
            skipped.append(SkippedRule(r.id, r.step, outcome.reason))
            continue
        min_margin = 1.0 if limit_kind or r.threshold == "switch" else threshold
        assert min_margin is not None
        if isinstance(outcome, _Blocked):
            key, line = _line(spec, r, lines, threshold_only=False)
            results.append(
                RuleResult(
                    r.id,
                    r.step,
                    False,
                    None,
                    None,
                    "",
                    None,
                    min_margin,
                    outcome.reason,
                    key,
                    line or None,
                    owns=outcome.owns,
                    findings=r.findings,
                )
            )
            continue
        margin = _margin(outcome.value, outcome.limit, outcome.sense)
        passed = margin is not None and margin >= min_margin * (1.0 - outcome.slack)
        threshold_only = not passed and margin is not None and margin >= 1.0 - outcome.slack
        key, line = _line(spec, r, lines, threshold_only)
        if passed:
            message = outcome.text
        elif outcome.failure is not None and not threshold_only:
            message = outcome.failure
        elif margin is None:
            message = outcome.text
        else:
            message = f"{outcome.text} (margin {margin:.3g}, at least {min_margin:g} asked)"
        results.append(
            RuleResult(
                r.id,
                r.step,
                passed,
                outcome.value,
                outcome.limit,
                outcome.unit,
                margin,
                min_margin,
                message,
                key,
                line or None,
                outcome.sense,
                outcome.owns if not passed else (),
                r.findings,
            )
        )
    results.append(_verdicts(design, results))
    return RuleReport(results, skipped)


def _verdicts(design: DesignResults, results: list[RuleResult]) -> RuleResult:
    """``design.verdicts``: the steps' verdicts that no failing rule accounts for."""
    owned = {id(f) for r in results if not r.passed for f in r.owns}
    found = [f for f in violations(design.findings) if id(f) not in owned]
    open_ = [f.message for f in found]
    return RuleResult(
        "design.verdicts",
        "design",
        not open_,
        None,
        None,
        "",
        None,
        None,
        "; ".join(open_)
        if open_
        else (
            "every step finds the design feasible"
            if not design.reasons
            else "every step's verdict is one of the failing rules above"
        ),
        sense="at least",
        owns=tuple(found),
        findings=tuple(dict.fromkeys(f.code for f in found)),
    )
