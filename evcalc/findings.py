"""Findings: what the design steps conclude, as records.

Every step returns findings: a code (``pack.terminal-voltage``, ``cycle.range``, ...), the
figure and the limit it is judged against, in SI, the spec key it comes from and, once the
pipeline has read the spec's lines, that key's line. A finding's step, severity (``violation``,
``warning``, ``note``), unit and sense belong to its code (:data:`CODES`); its sentence is
written by the one function its code registers, for ``size``, ``check`` and ``sweep`` alike.
Rules (:mod:`evcalc.sizing.rules`) own codes and read the records, never the sentences;
renderers format the same records (as ruff's diagnostics are rendered by each output format).

What a sentence needs beyond the figure and the limit (a cycle's name, the times of a run of
steps, what limits an acceleration) is in ``facts``, named as the code's function reads it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Literal, NamedTuple

from evcalc.units import KMH, RPM

__all__ = ["CODES", "Code", "Finding", "Sense", "Severity", "messages", "violations"]

Severity = Literal["violation", "warning", "note"]
Sense = Literal["at most", "at least"]


class Code(NamedTuple):
    """What every finding of one code shares: the step that finds it, its severity, the unit
    of its figure and limit, how the figure must relate to the limit, the spec key it comes
    from by default, and the function that writes its sentence."""

    step: str
    severity: Severity
    unit: str
    sense: Sense | None
    key: str | None
    describe: Callable[[Finding], str]
    title: str


CODES: dict[str, Code] = {}
"""Every finding code, in the order of the steps."""


@dataclass(frozen=True, eq=False)
class Finding:
    """One conclusion of a step. [``value`` and ``limit`` in the code's SI ``unit``]"""

    code: str
    value: float | None = None
    limit: float | None = None
    facts: Mapping[str, Any] = field(default_factory=dict)
    key: str | None = None
    """The spec key it comes from (None: the code's own key)."""
    line: int | None = None
    """The line of ``key`` in the spec (None: not read, or the key is not written there)."""

    def __post_init__(self) -> None:
        if self.code not in CODES:
            raise ValueError(f"unknown finding code {self.code!r}")
        if self.key is None:
            object.__setattr__(self, "key", CODES[self.code].key)

    @property
    def step(self) -> str:
        return CODES[self.code].step

    @property
    def severity(self) -> Severity:
        return CODES[self.code].severity

    @property
    def unit(self) -> str:
        return CODES[self.code].unit

    @property
    def sense(self) -> Sense | None:
        return CODES[self.code].sense

    @property
    def margin(self) -> float | None:
        """Headroom as a ratio: limit / value ("at most"), value / limit ("at least"); below 1
        the figure is past its limit. None without both figures."""
        value, limit, sense = self.value, self.limit, self.sense
        if value is None or limit is None or sense is None:
            return None
        if sense == "at most":
            return limit / value if value > 0 else math.inf
        return value / limit if limit > 0 else math.inf

    @property
    def message(self) -> str:
        """The sentence, written by the code's one function."""
        return CODES[self.code].describe(self)

    def located(self, line_of: Callable[[str], int | None]) -> Finding:
        """The finding with the line of its key (``line_of`` gives a key's line)."""
        if self.key is None:
            return self
        return replace(self, line=line_of(self.key))

    def __repr__(self) -> str:
        return f"Finding({self.code!r}, value={self.value!r}, limit={self.limit!r})"


def violations(findings: Iterable[Finding]) -> list[Finding]:
    """The findings that make a design infeasible, in order."""
    return [f for f in findings if f.severity == "violation"]


def messages(findings: Iterable[Finding]) -> list[str]:
    """The sentences of the violations among ``findings`` (a design's ``reasons``)."""
    return [f.message for f in violations(findings)]


def _code(
    code: str,
    step: str,
    unit: str,
    sense: Sense | None,
    key: str | None,
    title: str,
    severity: Severity = "violation",
) -> Callable[[Callable[[Finding], str]], Callable[[Finding], str]]:
    def register(describe: Callable[[Finding], str]) -> Callable[[Finding], str]:
        CODES[code] = Code(step, severity, unit, sense, key, describe, title)
        return describe

    return register


def _fig(value: float | None) -> float:
    return math.nan if value is None else value


def _when(f: Finding) -> str:
    """A run of steps: "from 10 s to 15 s", or "at 12 s" for a short one."""
    start, end = f.facts["start"], f.facts["end"]
    return f"from {start:.0f} s to {end:.0f} s" if end - start > 1.5 else f"at {end:.0f} s"


# -- stability ---------------------------------------------------------------------------------

_FIXES = {
    "traction": "more friction, more weight on the driven axle, or all-wheel drive",
    "wheelie": "a lower or more forward CG, or a longer wheelbase",
    "tipping": "a lower or more forward CG",
    "rollover": "a wider track or a lower CG",
    "slide": "grippier tyres or a gentler requirement",
}


def _beyond_limit(words: str, unit: str, scale: str | None = None) -> Callable[[Finding], str]:
    """A requirement beyond a stability limit, in ``unit`` (the figures divided by the fact
    ``scale`` when given), with what would help."""

    def describe(f: Finding) -> str:
        by = f.facts["limited_by"]
        divide = 1.0 if scale is None else f.facts[scale]
        need, limit = _fig(f.value) / divide, _fig(f.limit) / divide
        margin = _fig(f.margin)
        fix = _FIXES.get(by.split(" ")[0], "a gentler requirement")
        shown = f" {unit}" if unit else ""
        return (
            f"{words} needs {need:.3g}{shown} but {by} limits it to {limit:.3g}{shown} "
            f"(margin {margin:.2f}); try {fix}"
        )

    return describe


_code(
    "stability.acceleration",
    "stability",
    "m/s^2",
    "at most",
    "requirements.acceleration",
    "the required acceleration beyond the tyres or the wheelie",
)(_beyond_limit("the required acceleration", "m/s^2"))
_code(
    "stability.hill-start",
    "stability",
    "m/s^2",
    "at most",
    "requirements.hill_start",
    "the hill start beyond the tyres",
)(_beyond_limit("the required hill start", "m/s^2"))
_code(
    "stability.grade",
    "stability",
    "",
    "at most",
    "requirements.grade",
    "the grade beyond traction or tipping",
)(_beyond_limit("the required grade", ""))
_code(
    "stability.lateral",
    "stability",
    "m/s^2",
    "at most",
    "requirements.turn",
    "the turn beyond rollover or slide",
)(_beyond_limit("the required turn", "g", scale="gravity"))


# -- demand ------------------------------------------------------------------------------------


@_code(
    "demand.acceleration-unreachable",
    "demand",
    "s",
    "at most",
    "requirements.acceleration",
    "no motor power reaches the target speed in time",
)
def _unreachable(f: Finding) -> str:
    return (
        f"no motor power below 1 GW reaches {f.facts['to'] / KMH:.0f} km/h in "
        f"{_fig(f.limit):g} s: the traction-limited launch and the road load leave too little "
        "force; relax the requirement"
    )


# -- motor -------------------------------------------------------------------------------------


@_code(
    "motor.none-feasible",
    "motor",
    "",
    None,
    "powertrain.motor",
    "no catalogue motor meets the demand",
)
def _no_motor(f: Finding) -> str:
    shown = "; ".join(f"{motor}: {why}" for motor, why in f.facts["closest"])
    return (
        f"no catalogue motor meets the demand ({f.facts['judged']} judged; {shown}); "
        "add a motor with --catalogue, use motor_count > 1, or relax the requirements"
    )


@_code(
    "motor.top-speed",
    "motor",
    "m/s",
    "at least",
    "requirements.top_speed",
    "the chosen motor sustains less than the top speed",
)
def _top_speed(f: Finding) -> str:
    return (
        f"the chosen motor sustains only {_fig(f.value) / KMH:.4g} km/h on the flat "
        f"(needs {_fig(f.limit) / KMH:.4g} km/h)"
    )


@_code(
    "motor.grade-speed",
    "motor",
    "m/s",
    "at least",
    "requirements.grade",
    "the chosen motor climbs the grade slower than required",
)
def _grade_speed(f: Finding) -> str:
    return (
        f"the chosen motor sustains the grade at only {_fig(f.value) / KMH:.4g} km/h "
        f"(needs {_fig(f.limit) / KMH:.4g} km/h)"
    )


@_code(
    "motor.acceleration-time",
    "motor",
    "s",
    "at most",
    "requirements.acceleration",
    "the chosen motor reaches the target speed too late",
)
def _accel_time(f: Finding) -> str:
    time = _fig(f.value)
    needs = (
        f"needs {time:.3g} s to"
        if math.isfinite(time)
        else "never reaches"  # the road load outgrows the motor's force on the way
    )
    return f"the chosen motor {needs} the target speed (allowed {_fig(f.limit):.3g} s)"


# -- pack --------------------------------------------------------------------------------------


def _pack(sentence: Callable[[Finding], str]) -> Callable[[Finding], str]:
    """A pack sentence; for a pack the spec fixes, it names the pack first."""

    def describe(f: Finding) -> str:
        label = f.facts.get("fixed")
        text = sentence(f)
        return text if label is None else f"the {label} pack of {f.facts['cell']}: {text}"

    return describe


@_code(
    "pack.max-voltage",
    "pack",
    "V",
    "at most",
    "battery.series",
    "the full pack above the controller's maximum",
)
@_pack
def _max_voltage(f: Finding) -> str:
    return (
        f"{f.facts['series']} in series reach {_fig(f.value):.4g} V when full, above the "
        f"controller's {_fig(f.limit):.4g} V"
    )


@_code(
    "pack.min-voltage",
    "pack",
    "V",
    "at least",
    "battery.series",
    "the nominal pack voltage below the controller's minimum",
)
@_pack
def _min_voltage(f: Finding) -> str:
    return (
        f"{f.facts['series']} in series give {_fig(f.value):.4g} V nominal, below the "
        f"controller's minimum {_fig(f.limit):.4g} V"
    )


@_code(
    "pack.controller-minimum",
    "pack",
    "V",
    "at least",
    "powertrain.motor",
    "the controller's minimum above the cells' cut-off",
    severity="warning",
)
def _controller_minimum(f: Finding) -> str:
    series, minimum = f.facts["series"], _fig(f.limit)
    return (
        f"the controller's minimum {minimum:.4g} V ({minimum / series:.3g} V per cell) lies "
        f"above the cells' {f.facts['cell_cutoff']:.3g} V cut-off ({_fig(f.value):.4g} V): the "
        "energy below it is not usable and is not counted"
    )


@_code(
    "pack.no-energy",
    "pack",
    "V",
    None,
    "battery.cell",
    "the cells hold no energy above the voltage limit",
)
@_pack
def _no_energy(f: Finding) -> str:
    return (
        f"the cells hold no energy above the {_fig(f.limit):.4g} V limit "
        f"({f.facts['cutoff']:.3g} V per cell): their open-circuit voltage never exceeds it"
    )


@_code(
    "pack.no-current",
    "pack",
    "V",
    "at least",
    "battery.usable_fraction",
    "no current at the end of the usable range",
)
@_pack
def _no_current(f: Finding) -> str:
    return (
        f"at the end of the usable range the open-circuit voltage ({_fig(f.value):.4g} V) is "
        f"at the {_fig(f.limit):.4g} V limit: no current can be drawn; lower "
        "battery.usable_fraction to keep a reserve"
    )


def _strings(what: str) -> Callable[[Finding], str]:
    def describe(f: Finding) -> str:
        return f"{what} needs {_fig(f.limit):.0f} in parallel, the spec fixes {_fig(f.value):.0f}"

    return _pack(describe)


_code(
    "pack.energy",
    "pack",
    "",
    "at least",
    "battery.parallel",
    "fewer strings than the range needs",
)(_strings("energy"))
_code(
    "pack.peak-current",
    "pack",
    "",
    "at least",
    "battery.parallel",
    "fewer strings than the peak current needs",
)(_strings("peak current"))
_code(
    "pack.regen-current",
    "pack",
    "",
    "at least",
    "battery.parallel",
    "fewer strings than the regen current needs",
)(_strings("regen current"))


@_code(
    "pack.terminal-voltage",
    "pack",
    "V",
    "at least",
    "battery.parallel",
    "the terminal voltage under the peak below the limit",
)
@_pack
def _sag(f: Finding) -> str:
    peak = f.facts["peak_power"] / 1000
    sag = _fig(f.value)
    if math.isfinite(sag):
        return (
            f"at peak power ({peak:.4g} kW) and the end of the usable range the terminal "
            f"voltage sags to {sag:.4g} V, below the {_fig(f.limit):.4g} V limit"
        )
    return (
        f"{f.facts['series']}s{f.facts['parallel']}p cannot deliver the peak {peak:.4g} kW at "
        "the end of the usable range at any current"
    )


@_code(
    "pack.curb-mass",
    "pack",
    "kg",
    "at most",
    "battery.pack_in_curb_mass",
    "the pack weighs as much as the curb mass said to include it",
)
@_pack
def _curb_mass(f: Finding) -> str:
    return (
        f"the pack ({_fig(f.value):.4g} kg) weighs as much as the curb mass "
        f"({_fig(f.limit):.4g} kg) said to include it; set battery.pack_in_curb_mass = false to "
        "add it instead"
    )


@_code(
    "pack.none-feasible",
    "pack",
    "",
    None,
    "battery.cell",
    "no cell gives a feasible pack",
)
def _no_pack(f: Finding) -> str:
    shown = "; ".join(f"{cell}: {why}" for cell, why in f.facts["closest"])
    return f"no cell gives a feasible pack ({shown})"


@_code(
    "pack.mass-closure-diverges",
    "pack",
    "kg",
    None,
    "battery.pack_in_curb_mass",
    "the pack cannot carry its own mass",
)
def _diverges(f: Finding) -> str:
    return (
        f"mass closure diverges: each kg of pack needs {f.facts['slope']:.3g} kg more pack "
        f"({_fig(f.value):.4g} kg in, {f.facts['mass_out']:.4g} kg out), so the pack cannot "
        "carry itself; a lighter or denser cell, or a shorter range, would help"
    )


@_code(
    "pack.mass-closure-unsettled",
    "pack",
    "kg",
    None,
    "battery.pack_in_curb_mass",
    "the mass closure did not settle",
)
def _unsettled(f: Finding) -> str:
    return (
        f"mass closure did not settle in {f.facts['iterations']} iterations (pack mass "
        f"{_fig(f.value):.4g} kg in, {f.facts['mass_out']:.4g} kg out)"
    )


# -- cycle -------------------------------------------------------------------------------------

_CYCLE_KEY = "requirements.cycle"


@_code(
    "cycle.motor-torque",
    "cycle",
    "N m",
    "at most",
    _CYCLE_KEY,
    "the cycle asks more torque than the peak envelope",
)
def _motor_torque(f: Finding) -> str:
    return (
        f"motor torque {_fig(f.value):.4g} N m needed, {_fig(f.limit):.4g} N m available "
        f"{_when(f)}: the design cannot follow the cycle there"
    )


@_code(
    "cycle.motor-speed",
    "cycle",
    "rad/s",
    "at most",
    _CYCLE_KEY,
    "the motor above its maximum speed",
)
def _motor_speed(f: Finding) -> str:
    return (
        f"motor speed {_fig(f.value) / RPM:.5g} rpm above its maximum "
        f"{_fig(f.limit) / RPM:.5g} rpm {_when(f)}"
    )


@_code(
    "cycle.rms-torque",
    "cycle",
    "N m",
    "at most",
    _CYCLE_KEY,
    "the RMS torque over the cycle above the continuous rating",
)
def _rms_torque(f: Finding) -> str:
    return (
        f"RMS motor torque over the cycle {_fig(f.value):.4g} N m is above the continuous "
        f"rating {_fig(f.limit):.4g} N m: the motor overheats on this cycle"
    )


@_code(
    "cycle.cell-current",
    "cycle",
    "A",
    "at most",
    _CYCLE_KEY,
    "the cell current above the cell's limit",
)
def _cell_current(f: Finding) -> str:
    return (
        f"cell current {_fig(f.value):.4g} A above the cell's {_fig(f.limit):.4g} A limit "
        f"{_when(f)} (at the end of the usable range)"
    )


@_code(
    "cycle.terminal-voltage",
    "cycle",
    "V",
    "at least",
    _CYCLE_KEY,
    "the terminal voltage on the cycle below the limit",
)
def _terminal_voltage(f: Finding) -> str:
    return (
        f"terminal voltage sags to {_fig(f.value):.4g} V, below the {_fig(f.limit):.4g} V limit "
        f"(controller minimum or cell cut-off) {_when(f)}, at the end of the usable range"
    )


@_code(
    "cycle.soc",
    "cycle",
    "",
    "at least",
    _CYCLE_KEY,
    "the state of charge below the usable floor",
)
def _soc(f: Finding) -> str:
    return (
        f"state of charge falls to {_fig(f.value) * 100:.3g} %, below the usable floor "
        f"{_fig(f.limit) * 100:.3g} % {_when(f)}: the pack empties within one cycle"
    )


@_code(
    "cycle.trace",
    "cycle",
    "m/s",
    "at most",
    _CYCLE_KEY,
    "the vehicle falls behind the cycle's speed",
)
def _trace(f: Finding) -> str:
    return (
        f"falls up to {_fig(f.value) / KMH:.3g} km/h behind the cycle {_when(f)} (tolerance "
        f"{_fig(f.limit) / KMH:.3g} km/h)"
    )


@_code(
    "cycle.range",
    "cycle",
    "m",
    "at least",
    "requirements.range",
    "the range on the cycle short of the requirement",
)
def _range(f: Finding) -> str:
    return (
        f"range {_fig(f.value) / 1000:.4g} km on {f.facts['cycle']} is short of the required "
        f"{_fig(f.limit) / 1000:.4g} km"
    )


KIND_CODES = {
    "motor_torque": "cycle.motor-torque",
    "motor_speed": "cycle.motor-speed",
    "rms_torque": "cycle.rms-torque",
    "cell_current": "cycle.cell-current",
    "terminal_voltage": "cycle.terminal-voltage",
    "soc": "cycle.soc",
    "trace": "cycle.trace",
}
"""The finding code of each kind of cycle violation (the JSON ``cycle.violations[].kind``)."""
