"""The finding record and its code registry (the package :mod:`evcalc.findings` registers
every code with its sentence).

Findings: what the design steps conclude, as records.

Every step returns findings: a code (``pack.terminal-voltage``, ``cycle.range``, ...), the
figure and the limit it is judged against, in SI, the spec key it comes from and, once the
pipeline has read the spec's lines, that key's line. A finding's step, severity (``violation``,
``warning``, ``note``), unit and sense belong to its code (:data:`CODES`); its sentence is
written by the one function its code registers, for ``size``, ``check`` and ``sweep`` alike.
Rules (:mod:`evcalc.rules`) own codes and read the records, never the sentences;
renderers format the same records (as ruff's diagnostics are rendered by each output format).

What a sentence needs beyond the figure and the limit (a cycle's name, the times of a run of
steps, what limits an acceleration) is in ``facts``, named as the code's function reads it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any, Literal, NamedTuple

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


def writes(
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


def figure(value: float | None) -> float:
    return math.nan if value is None else value


def apart(value: float, limit: float, digits: int = 4) -> tuple[str, str]:
    """A figure and the limit it breaks, each with ``digits`` significant digits or as many
    more (up to 12) as it takes for them to read apart: never "270 km short of 270 km". [-]"""
    for shown in range(digits, 13):
        a, b = plain(value, shown), plain(limit, shown)
        if a != b or value == limit or not (math.isfinite(value) and math.isfinite(limit)):
            return a, b
    return a, b


def plain(value: float, digits: int = 4) -> str:
    """``value`` to ``digits`` significant digits as the report's tables write figures: no
    exponent from 10,000 up (13,660, not 1.366e+04), with a thousands separator there. [-]"""
    text = f"{value:.{digits}g}"
    rounded = float(text) if math.isfinite(value) else value
    if not math.isfinite(value) or not 1e4 <= abs(rounded) < 1e15:
        return text
    decimals = max(digits - 1 - math.floor(math.log10(abs(rounded))), 0)
    shown = f"{rounded:,.{decimals}f}"
    return shown.rstrip("0").rstrip(".") if "." in shown else shown  # as "g" drops them


def judged_at(f: Finding) -> str:
    """Where a pack's powers were judged: "the end of the usable range", or the state of
    charge ``battery.peak_power_soc`` sets (the finding's ``soc_power`` fact)."""
    return soc_words(f.facts.get("soc_power"))


def soc_words(soc_power: float | None) -> str:
    """:func:`judged_at` from the state of charge itself (None: the end of the usable
    range)."""
    if soc_power is None:
        return "the end of the usable range"
    return f"{soc_power * 100:.3g} % state of charge (battery.peak_power_soc)"


def when(f: Finding) -> str:
    """A run of steps: "from 10 s to 15 s", or "at 12 s" for a short one."""
    start, end = f.facts["start"], f.facts["end"]
    return f"from {start:.0f} s to {end:.0f} s" if end - start > 1.5 else f"at {end:.0f} s"
