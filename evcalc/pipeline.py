"""The design pipeline: runs the sizing steps in order and returns one result object.

No maths of its own: each step lives in ``evcalc.sizing``. Later steps read what earlier
steps produced from the :class:`Design` they fill in. Each step adds its findings
(:mod:`evcalc.findings`); its violations make the design infeasible, and a command reports
the findings of the steps it shows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from evcalc.errors import InputError
from evcalc.findings import Finding, messages, violations
from evcalc.sizing.closure import next_pack_mass, settled
from evcalc.sizing.demand import Demand, compute_demand, mass_breakdown
from evcalc.sizing.stability import (
    Geometry,
    Margin,
    Stability,
    infeasibility,
    requirement_margins,
    stability_limits,
)
from evcalc.spec import Spec

if TYPE_CHECKING:
    from evcalc.catalogue.loader import Catalogue
    from evcalc.cycles import Cycle
    from evcalc.sizing.cycle_check import CycleCheck
    from evcalc.sizing.motor_fit import Performance
    from evcalc.sizing.motor_select import MotorChoice
    from evcalc.sizing.pack import Pack
    from evcalc.sizing.rules import RuleReport


@dataclass
class Design:
    """What the pipeline found for one spec; its violations (``reasons``, their sentences)
    explain an infeasible design."""

    spec: Spec
    spec_file: str
    demand: Demand
    stability: Stability
    margins: dict[str, Margin]
    steps: tuple[str, ...]
    findings_by_step: dict[str, list[Finding]] = field(default_factory=dict)
    motor: MotorChoice | None = None
    performance: Performance | None = None
    pack: Pack | None = None
    packs: list[Pack] = field(default_factory=list)
    closure: list[float] = field(default_factory=list)
    cycle: CycleCheck | None = None
    drive_cycle: Cycle | None = None
    rules: RuleReport | None = None
    """The design rules judged on the steps that ran (``evcalc check``)."""

    @property
    def findings(self) -> list[Finding]:
        """The findings of the steps that ran, in step order."""
        return [f for step in self.steps for f in self.findings_by_step.get(step, [])]

    @property
    def reasons(self) -> list[str]:
        """The sentences of the violations."""
        return messages(self.findings)

    @property
    def feasible(self) -> bool:
        return not violations(self.findings)


SIZE_STEPS = ("stability", "demand", "motor", "pack", "cycle")
_CLOSURE_ITERATIONS = 30


def catalogue_files(spec: Spec, spec_file: str, extra: Sequence[Path] = ()) -> list[Path]:
    """The spec's ``[catalogue]`` files (relative to the spec) and extra ones; a listed file
    that does not exist is an input error naming the spec's key."""
    base = Path(spec_file).parent
    files = []
    for key in ("motors", "cells"):
        for i, name in enumerate(getattr(spec.catalogue, key)):
            path = base / name
            if not path.is_file():
                raise InputError(
                    f"no such file {path}; expected a catalogue file, relative to the spec",
                    file=spec_file,
                    key=f"catalogue.{key}[{i}]",
                    given=name,
                )
            files.append(path)
    return files + list(extra)


def run(
    spec: Spec,
    spec_file: str,
    steps: tuple[str, ...] = ("stability", "demand"),
    extra_catalogues: Sequence[Path] = (),
    cycle: str | None = None,
) -> Design:
    """Run the pipeline through the steps named in ``steps``; their verdicts count.

    The design is sized on the spec's ``requirements.cycle``, and the design rules
    (:mod:`evcalc.sizing.rules`) judged on what the steps found; ``cycle`` (a library name or
    a CSV file relative to the working folder) is another cycle to check the sized design on,
    whose verdict then counts instead. With ``battery.pack_in_curb_mass = false`` the sized
    pack's mass is added to the vehicle and everything is sized again, until the pack mass
    settles (mass closure).
    """
    drive_cycle = other = None
    if "motor" in steps:
        from evcalc.sizing.cycle_check import spec_cycle

        drive_cycle = spec_cycle(spec, spec_file)
        if cycle is not None:
            other = spec_cycle(spec, spec_file, cycle)
    design = _sized(spec, spec_file, steps, extra_catalogues, drive_cycle)
    if other is not None and "cycle" in steps and design.cycle is not None:
        _check_on(design, other)
    from evcalc.sizing.rules import evaluate_rules
    from evcalc.toml_lines import spec_key_lines

    lines = spec_key_lines(spec_file)
    design.findings_by_step = {
        step: [f.located(lines.get) for f in found]
        for step, found in design.findings_by_step.items()
    }
    design.rules = evaluate_rules(design, lines)
    return design


def _check_on(design: Design, cycle: Cycle) -> None:
    """Check the sized design on another cycle; that verdict replaces the sizing cycle's."""
    from evcalc.sizing.cycle_check import check_design

    choice, pack = design.motor, design.pack
    assert choice is not None and choice.motor is not None and choice.ratio is not None
    design.drive_cycle = cycle
    design.cycle = check_design(
        design.spec,
        cycle,
        design.demand.mass,
        choice.motor,
        choice.motor_count,
        choice.ratio,
        None if pack is None else pack.cell,
        None if pack is None else pack.series,
        None if pack is None else pack.parallel,
    )
    design.cycle = _driven(design, design.cycle)
    design.findings_by_step["cycle"] = design.cycle.findings


def _sized(
    spec: Spec,
    spec_file: str,
    steps: tuple[str, ...],
    extra_catalogues: Sequence[Path],
    drive_cycle: Cycle | None,
) -> Design:
    """The steps, repeated for the mass closure when the pack is not in the curb mass."""
    design = _run_once(spec, spec_file, steps, extra_catalogues, 0.0, drive_cycle)
    if "pack" not in steps or spec.battery.pack_in_curb_mass:
        return design
    inputs: list[float] = [0.0]
    outputs: list[float] = []
    for _ in range(_CLOSURE_ITERATIONS):
        if design.pack is None:
            break
        outputs.append(design.pack.mass)
        if settled(inputs[-1], outputs[-1]):
            design.closure = inputs
            return design
        step = next_pack_mass(inputs, outputs, design.pack.mass / design.pack.parallel)
        if isinstance(step, Finding):
            design.closure = inputs
            design.findings_by_step.setdefault("pack", []).append(step)
            return design
        inputs.append(step)
        design = _run_once(spec, spec_file, steps, extra_catalogues, step, drive_cycle)
    design.closure = inputs
    if design.pack is not None:
        facts = {"iterations": _CLOSURE_ITERATIONS, "mass_out": design.pack.mass}
        unsettled = Finding("pack.mass-closure-unsettled", inputs[-1], facts=facts)
        design.findings_by_step.setdefault("pack", []).append(unsettled)
    return design


def _run_once(
    spec: Spec,
    spec_file: str,
    steps: tuple[str, ...],
    extra_catalogues: Sequence[Path],
    pack_mass: float,
    drive_cycle: Cycle | None,
) -> Design:
    mass = mass_breakdown(spec, pack_mass)
    stability = stability_limits(Geometry.from_spec(spec, mass.total))
    demand = compute_demand(
        spec,
        pack_mass=pack_mass,
        traction_force=lambda slope: stability.traction_force(mass.total, slope),
    )
    margins = requirement_margins(stability, demand, spec)
    design = Design(spec, spec_file, demand, stability, margins, steps, drive_cycle=drive_cycle)
    design.findings_by_step["stability"] = infeasibility(margins, spec.environment.gravity)
    design.findings_by_step["demand"] = _demand_findings(spec, demand)
    if "motor" in steps:
        from evcalc.catalogue.loader import load_catalogue

        catalogue = load_catalogue(catalogue_files(spec, spec_file, extra_catalogues))
        _motor_step(design, catalogue)
        if "pack" in steps and design.motor is not None and design.motor.motor is not None:
            _pack_step(design, catalogue)
            if "cycle" in steps:
                _cycle_step(design)
    return design


def _pack_step(design: Design, catalogue: Catalogue) -> None:
    from evcalc.sizing.pack import choose_pack, fixed_pack_findings, no_pack

    spec = design.spec
    choice = design.motor
    assert choice is not None and choice.motor is not None
    if spec.battery.cell != "auto":
        catalogue.cell(spec.battery.cell, file=design.spec_file, key="battery.cell")
    best, packs = choose_pack(
        spec, design.demand, catalogue.cells, choice.motor, choice.ratio, choice.cycle
    )
    design.pack, design.packs = best, packs
    b = spec.battery
    fixed = b.cell != "auto" or (b.series != "auto" and b.parallel != "auto")
    if best is None and fixed and packs:
        # a pack the spec fixes is reported with its figures and what it falls short of
        design.pack = packs[0]
        design.findings_by_step["pack"] = fixed_pack_findings(packs[0])
    elif best is None:
        design.findings_by_step["pack"] = [no_pack(packs)]
    else:
        design.findings_by_step["pack"] = list(best.findings)


def _cycle_step(design: Design) -> None:
    from evcalc.sizing.cycle_check import check_and_resize, check_design

    choice, cycle = design.motor, design.drive_cycle
    assert choice is not None and choice.motor is not None and choice.ratio is not None
    assert cycle is not None
    spec = design.spec
    if design.pack is None:
        # no pack: the motor and ratio are still driven over the cycle
        design.cycle = check_design(
            spec, cycle, design.demand.mass, choice.motor, choice.motor_count, choice.ratio
        )
    else:
        design.pack, design.cycle = check_and_resize(
            spec,
            cycle,
            design.demand,
            choice.motor,
            choice.motor_count,
            choice.ratio,
            design.pack,
            choice.cycle,
        )
    design.cycle = _driven(design, design.cycle)
    design.findings_by_step["cycle"] = design.cycle.findings


def _driven(design: Design, check: CycleCheck) -> CycleCheck:
    """The check with the speed really driven where the motor falls short."""
    from evcalc.sizing.cycle_check import with_driven

    choice = design.motor
    assert choice is not None and choice.motor is not None and choice.ratio is not None
    mass = design.demand.mass.total
    return with_driven(
        check,
        design.spec,
        design.demand.mass,
        choice.motor,
        choice.motor_count,
        choice.ratio,
        lambda slope: design.stability.traction_force(mass, slope),
    )


def _motor_step(design: Design, catalogue: Catalogue) -> None:
    from evcalc.sizing.motor_select import candidate_motors, choose_motor

    spec, mass = design.spec, design.demand.mass.total
    motors = candidate_motors(spec, catalogue, design.spec_file)
    traction = design.stability.traction_force(mass, 0.0)
    choice = choose_motor(
        spec, design.demand, motors, traction, design.drive_cycle, catalogue.cells
    )
    _with_choices([design], [choice])


def _with_choices(designs: Sequence[Design], choices: Sequence[MotorChoice]) -> None:
    """The motor step's results for designs that share their vehicle (they differ in the
    motor's ratio at most): each design's choice, its demand on the motor and its performance,
    the performances of one motor at all the chosen ratios in one pass."""
    from evcalc.sizing.motor_fit import performances, shortfalls, with_motor
    from evcalc.sizing.motor_select import no_motor

    chosen: list[int] = []
    for k, (design, choice) in enumerate(zip(designs, choices, strict=True)):
        design.motor = choice
        if choice.motor is None or choice.ratio is None:
            design.findings_by_step["motor"] = [no_motor(choice)]
        else:
            chosen.append(k)
    if not chosen:
        return
    first = designs[chosen[0]]
    spec, demand, mass = first.spec, first.demand, first.demand.mass.total
    motor = choices[chosen[0]].motor
    count = choices[chosen[0]].motor_count
    assert motor is not None
    assert all(choices[k].motor is motor for k in chosen)  # one motor, one vehicle
    ratios = [r for k in chosen if (r := choices[k].ratio) is not None]
    found = performances(
        motor, count, ratios, spec, demand, lambda s: first.stability.traction_force(mass, s)
    )
    for k, ratio, perf in zip(chosen, ratios, found, strict=True):
        design = designs[k]
        design.demand = with_motor(design.spec, design.demand, motor, count, ratio)
        design.performance = perf
        design.findings_by_step["motor"] = shortfalls(perf)


def designs_at_ratios(
    spec: Spec, spec_file: str, ratios: Sequence[float], extra_catalogues: Sequence[Path] = ()
) -> list[Design]:
    """The stability, demand and motor steps of a spec that fixes its motor, at each of the
    gear ``ratios`` (each its own design): what :func:`run` gives through the motor step at
    each ratio, the stability and demand judged once and the motor at every ratio in one
    pass (the batch route of a sweep). The rules are not judged."""
    import numpy as np

    from evcalc.catalogue.loader import load_catalogue
    from evcalc.sizing.cycle_check import spec_cycle
    from evcalc.sizing.motor_select import candidate_motors, choose_at

    cycle = spec_cycle(spec, spec_file)
    base = _run_once(spec, spec_file, ("stability", "demand"), extra_catalogues, 0.0, cycle)
    catalogue = load_catalogue(catalogue_files(spec, spec_file, extra_catalogues))
    (motor,) = candidate_motors(spec, catalogue, spec_file).values()
    mass = base.demand.mass.total
    traction = base.stability.traction_force(mass, 0.0)
    at = np.asarray(ratios, dtype=np.float64)
    choices = choose_at(spec, base.demand, motor, at, traction, cycle, catalogue.cells)
    steps = ("stability", "demand", "motor")
    designs = []
    for ratio in at.tolist():
        powertrain = spec.powertrain.model_copy(update={"gear_ratio": ratio})
        designs.append(
            replace(
                base,
                spec=spec.model_copy(update={"powertrain": powertrain}),
                steps=steps,
                findings_by_step=dict(base.findings_by_step),
            )
        )
    _with_choices(designs, choices)
    return designs


def _demand_findings(spec: Spec, demand: Demand) -> list[Finding]:
    acc = demand.points.get("acceleration")
    req = spec.requirements.acceleration
    if acc is None or math.isfinite(acc.wheel_power) or req is None or req.to is None:
        return []
    return [Finding("demand.acceleration-unreachable", None, req.time, {"to": req.to})]
