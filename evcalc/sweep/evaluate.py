"""The chunk function of a sweep: one row per design, the same in any process.

A **pipeline** chunk sizes each combination with :func:`evcalc.pipeline.run`, as
``evcalc size`` does. A **batch** chunk holds designs that the spec fixes (one motor, a
ratio, a cell, both counts) and that differ only in payload, ratio, series and parallel
count; their verdicts are the pipeline's, computed per distinct value instead of per design:

- per distinct (payload, ratio): the pipeline's stability, demand and motor steps (the motor
  judged at that ratio, its 0-to-v time and sustained speeds; a few milliseconds);
- per distinct (payload, ratio, series): the pack's needs (energy, peak and regen current) by
  :func:`evcalc.sizing.pack.size_pack`; each design's parallel count is then judged against
  them, and its voltage sag at peak power, with the same rules and words;
- every design: the drive-cycle check, all of the chunk's designs in one call of
  :func:`evcalc.sizing.cycle_batch.check_batch`, and the range.

Two things differ from ``evcalc size`` in the words only: a cycle violation is reported by kind
and count of steps (not by its run of times; the speed really driven is not simulated), and
with ``objective = "mass"`` or ``"cost"`` a fixed pack that falls short is reported by the pack
step rather than as "no cell gives a feasible pack" for the motor (the verdict is the same).
"""

from __future__ import annotations

import hashlib
import json
import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from evcalc.spec import Spec, parse_spec
from evcalc.sweep.plan import BATCH_KEYS, Chunk, substituted, value_at
from evcalc.units import WATT_HOUR

if TYPE_CHECKING:
    from evcalc.catalogue.arrays import CellArrays, MotorArrays
    from evcalc.catalogue.models import CellEntry, MotorEntry
    from evcalc.physics.cycle import Steps
    from evcalc.pipeline import Design
    from evcalc.sizing.pack import Pack

FIGURES: tuple[tuple[str, str], ...] = (
    ("feasible", "bool"),
    ("reasons", "str"),
    ("evaluated_by", "str"),
    ("motor", "str"),
    ("motor_count", "int"),
    ("gear_ratio", "float"),
    ("cell", "str"),
    ("series", "int"),
    ("parallel", "int"),
    ("cells", "int"),
    ("cycle", "str"),
    ("mass_kg", "float"),
    ("pack_mass_kg", "float"),
    ("motor_mass_kg", "float"),
    ("powertrain_mass_kg", "float"),
    ("cost_usd", "float"),
    ("pack_energy_wh", "float"),
    ("usable_energy_wh", "float"),
    ("voltage_nominal_v", "float"),
    ("energy_wh_per_km", "float"),
    ("range_km", "float"),
    ("accel_time_s", "float"),
    ("top_speed_m_per_s", "float"),
    ("range_margin", "float"),
    ("accel_margin", "float"),
    ("stability_margin", "float"),
    ("rms_torque_margin", "float"),
    ("violation_steps", "int"),
)
"""The figures of every row after the design index and the varied keys: name and type.
Masses in kg (``mass_kg`` the whole vehicle as driven; ``powertrain_mass_kg`` motors and
pack), energies in Wh, ``energy_wh_per_km`` from the cells on the cycle, margins as
limit / need (above 1 passes)."""


_EMPTY: dict[str, Any] = dict.fromkeys(name for name, _ in FIGURES)


class ChunkResult(NamedTuple):
    """A chunk's rows, by column: the design index, the plan's keys, then :data:`FIGURES`,
    each a list of one value per design in the chunk's order (lists travel between processes
    and are written far faster than a dict per row)."""

    number: int
    columns: dict[str, list[Any]]
    size: int

    @property
    def rows(self) -> list[dict[str, Any]]:
        """The rows, one dict per design, keys in column order."""
        names = list(self.columns)
        values = self.columns.values()
        return [dict(zip(names, row, strict=True)) for row in zip(*values, strict=True)]


def evaluate_chunk(chunk: Chunk) -> ChunkResult:
    """The rows of a chunk's designs, in the chunk's order."""
    if chunk.route == "batch":
        rows = _batch_rows(chunk)
        names = ["design", *chunk.keys, *_EMPTY]
        return ChunkResult(chunk.number, {n: [r[n] for r in rows] for n in names}, len(rows))
    from evcalc.pipeline import SIZE_STEPS, run

    rows = []
    extra = [Path(f) for f in chunk.catalogues]
    for index, values in chunk.items:
        spec = parse_spec(substituted(chunk.base, list(zip(chunk.keys, values, strict=True))))
        design = run(spec, chunk.spec_file, SIZE_STEPS, extra)
        row = {"design": index} | {k: column_value(value_at(spec, k)) for k in chunk.keys}
        rows.append(row | design_figures(design))
    names = ["design", *chunk.keys, *_EMPTY]
    return ChunkResult(chunk.number, {n: [r[n] for r in rows] for n in names}, len(rows))


def column_value(value: Any) -> Any:
    """A spec value as a table cell: numbers and text as they are, lists joined, tables as
    compact JSON."""
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, list | tuple):
        return ",".join(str(v) for v in value)
    if hasattr(value, "model_dump"):
        return json.dumps(value.model_dump(), sort_keys=True, separators=(",", ":"))
    return str(value)


def _num(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _ratio(limit: float | None, need: float | None) -> float | None:
    if limit is None or need is None or need == 0:
        return None
    return _num(limit / need)


def _stability_margin(design: Design) -> float | None:
    values = [m.margin for m in design.margins.values() if m.margin is not None]
    finite = [v for v in values if math.isfinite(v)]
    return min(finite) if finite else None


def _cost(motor: MotorEntry | None, count: int, pack_cost: float | None) -> float | None:
    if motor is None or motor.price_usd is None or pack_cost is None:
        return None
    return motor.price_usd * count + pack_cost


def design_figures(design: Design) -> dict[str, Any]:
    """A pipeline design's figures (the columns of :data:`FIGURES`)."""
    choice, pack, check, perf = design.motor, design.pack, design.cycle, design.performance
    motor = None if choice is None else choice.motor
    count = design.spec.powertrain.motor_count
    motor_mass = None if motor is None else motor.mass * count
    out: dict[str, Any] = dict(_EMPTY)
    out.update(
        feasible=design.feasible,
        reasons="; ".join(design.reasons),
        evaluated_by="pipeline",
        motor=None if motor is None else motor.id,
        motor_count=count,
        gear_ratio=None if choice is None else _num(choice.ratio),
        mass_kg=_num(design.demand.mass.total),
        motor_mass_kg=motor_mass,
    )
    cycle = design.drive_cycle if check is None else check.cycle
    out["cycle"] = None if cycle is None else cycle.name
    if pack is not None:
        out.update(
            cell=pack.cell.id,
            series=pack.series,
            parallel=pack.parallel,
            cells=pack.cells,
            pack_mass_kg=_num(pack.mass),
            powertrain_mass_kg=None if motor_mass is None else _num(motor_mass + pack.mass),
            cost_usd=_cost(motor, count, pack.cost_usd),
            pack_energy_wh=_num(pack.energy / WATT_HOUR),
            usable_energy_wh=_num(pack.usable_energy / WATT_HOUR),
            voltage_nominal_v=_num(pack.voltage_nominal),
        )
    if perf is not None:
        out.update(_performance(perf))
    out["stability_margin"] = _stability_margin(design)
    if check is not None:
        result = check.result
        out.update(
            energy_wh_per_km=_num(check.battery_per_m * 1000 / WATT_HOUR),
            range_km=None if check.range is None else _num(check.range / 1000),
            range_margin=_ratio(check.range, check.range_needed),
            rms_torque_margin=_ratio(float(result.rated_torque[0]), float(result.rms_torque[0])),
            violation_steps=int(sum(int(v[0]) for v in result.violation_steps.values())),
        )
    return out


def _performance(perf: Any) -> dict[str, Any]:
    top = perf.top_speed if perf.sustained_top_speed is None else perf.sustained_top_speed
    return {
        "accel_time_s": _num(perf.accel_time),
        "top_speed_m_per_s": _num(top),
        "accel_margin": _ratio(perf.accel_time_needed, perf.accel_time),
    }


# --- the batch route -------------------------------------------------------------------------


@dataclass
class _Group:
    """What every batch chunk of one group shares, kept per process."""

    spec: Spec
    spec_file: str
    extra: list[Path]
    motor: MotorEntry
    cell: CellEntry
    motors: MotorArrays
    cells: CellArrays
    steps: Steps | None = None
    pairs: dict[tuple[float, float], Design] = field(default_factory=dict)
    packs: dict[tuple[float, float, int], _PackNeeds] = field(default_factory=dict)
    windows: dict[int, tuple[float, float, float, float]] = field(default_factory=dict)


class _PackNeeds(NamedTuple):
    """What a pack of the group's cell with ``series`` in series must meet, for one (payload,
    ratio): size_pack's figures that do not depend on the parallel count."""

    pack: Pack
    reasons: tuple[str, ...]
    """The reasons that do not depend on the parallel count (the voltage window)."""


_GROUPS: OrderedDict[str, _Group] = OrderedDict()
_KEPT_GROUPS = 8
_KEPT_PAIRS = 4096


def _group(chunk: Chunk) -> _Group:
    text = json.dumps([chunk.base, chunk.group, chunk.spec_file, chunk.catalogues], default=str)
    key = hashlib.sha256(text.encode()).hexdigest()
    found = _GROUPS.get(key)
    if found is not None:
        _GROUPS.move_to_end(key)
        return found
    from evcalc.catalogue.arrays import cell_arrays, motor_arrays
    from evcalc.catalogue.loader import load_catalogue
    from evcalc.pipeline import catalogue_files

    spec = parse_spec(substituted(chunk.base, chunk.group), chunk.spec_file)
    extra = [Path(f) for f in chunk.catalogues]
    catalogue = load_catalogue(catalogue_files(spec, chunk.spec_file, extra))
    assert isinstance(spec.powertrain.motor, str)
    motor = catalogue.motor(spec.powertrain.motor, file=chunk.spec_file, key="powertrain.motor")
    cell = catalogue.cell(spec.battery.cell, file=chunk.spec_file, key="battery.cell")
    group = _Group(
        spec, chunk.spec_file, extra, motor, cell, motor_arrays([motor]), cell_arrays([cell])
    )
    _GROUPS[key] = group
    while len(_GROUPS) > _KEPT_GROUPS:
        _GROUPS.popitem(last=False)
    return group


def _batch_inputs(chunk: Chunk, spec: Spec) -> dict[str, list[Any]]:
    """The SI values of the batch keys for each item (the spec's own where not varied)."""
    from evcalc.spec import Powertrain, Vehicle
    from evcalc.validation import Q

    def parser(model: type[Any], name: str) -> Q:
        return next(m for m in model.model_fields[name].metadata if isinstance(m, Q))

    defaults = {
        "vehicle.payload": spec.vehicle.payload,
        "powertrain.gear_ratio": spec.powertrain.gear_ratio,
        "battery.series": spec.battery.series,
        "battery.parallel": spec.battery.parallel,
    }
    parsers: dict[str, Any] = {
        "vehicle.payload": parser(Vehicle, "payload")._parse,
        "powertrain.gear_ratio": parser(Powertrain, "gear_ratio")._parse,
        "battery.series": int,
        "battery.parallel": int,
    }
    out: dict[str, list[Any]] = {}
    for key in BATCH_KEYS:
        if key in chunk.keys:
            i = chunk.keys.index(key)
            parse = parsers[key]
            cache: dict[str, Any] = {}
            column = []
            for _, values in chunk.items:
                raw = values[i]
                text = repr(raw)
                if text not in cache:
                    cache[text] = parse(raw)
                column.append(cache[text])
            out[key] = column
        else:
            out[key] = [defaults[key]] * len(chunk.items)
    return out


def _pair_design(group: _Group, payload: float, ratio: float) -> Design:
    """The pipeline's stability, demand and motor steps for one payload and ratio."""
    key = (payload, ratio)
    found = group.pairs.get(key)
    if found is not None:
        return found
    from evcalc.pipeline import run

    s = group.spec
    spec = s.model_copy(
        update={
            "vehicle": s.vehicle.model_copy(update={"payload": payload}),
            "powertrain": s.powertrain.model_copy(
                update={"gear_ratio": ratio, "objective": "energy"}
            ),
        }
    )
    design = run(spec, group.spec_file, ("stability", "demand", "motor"), group.extra)
    if len(group.pairs) >= _KEPT_PAIRS:
        group.pairs.clear()
        group.packs.clear()
    group.pairs[key] = design
    return design


def _pack_needs(group: _Group, pair: Design, key: tuple[float, float], series: int) -> _PackNeeds:
    found = group.packs.get((*key, series))
    if found is not None:
        return found
    from evcalc.sizing.pack import energy_need, size_pack

    choice = pair.motor
    assert choice is not None and choice.motor is not None
    spec = pair.spec.model_copy(
        update={
            "battery": pair.spec.battery.model_copy(update={"series": series, "parallel": "auto"})
        }
    )
    need = energy_need(spec, pair.demand, choice.motor, choice.ratio, choice.cycle)
    pack = size_pack(spec, pair.demand, group.cell, choice.motor, need, choice.cycle)
    own = (
        "at peak power (",
        f"{pack.series}s{pack.parallel}p cannot deliver",
        "the pack (",
    )
    reasons = tuple(r for r in pack.reasons if not r.startswith(own))
    needs = _PackNeeds(pack, reasons)
    group.packs[(*key, series)] = needs
    return needs


def fixed_pack_reasons(
    spec: Spec, needs: Pack, series_reasons: Sequence[str], parallel: Sequence[int]
) -> tuple[list[list[str]], NDArray[np.float64]]:
    """The reasons packs with ``parallel`` strings fall short (as :func:`size_pack` words
    them for a fixed count), given their needs sized with the parallel count left free; and
    their masses, one per count. [kg]"""
    from evcalc.physics import battery as bp

    cell = needs.cell
    counts = np.asarray(parallel, dtype=np.float64)
    reasons = [list(series_reasons) for _ in parallel]
    wanted = {
        "energy": needs.n_energy,
        "peak current": needs.n_current,
        "regen current": needs.n_regen,
    }
    peak, v_low, limit_v = needs.peak_power, needs.voltage_low, needs.voltage_limit
    sags = np.full(len(counts), v_low)
    if peak > 0:
        r_pack = bp.pack_resistance(cell.dc_resistance, needs.series, counts)
        sags = bp.terminal_voltage(v_low, r_pack, bp.pack_current(peak, v_low, r_pack))
    b = spec.battery
    masses = np.asarray(bp.pack_mass(cell.mass, needs.series, counts, b.pack_mass_factor))
    for k, p in enumerate(parallel):
        out = reasons[k]
        for what, n in wanted.items():
            if n > p:
                out.append(f"{what} needs {n} in parallel, the spec fixes {p}")
        sag = float(sags[k])
        if peak > 0 and not sag >= limit_v * (1 - 1e-9):
            out.append(
                f"at peak power ({peak / 1000:.4g} kW) and the end of the usable range the "
                f"terminal voltage sags to {sag:.4g} V, below the {limit_v:.4g} V limit"
                if math.isfinite(sag)
                else f"{needs.series}s{p}p cannot deliver the peak {peak / 1000:.4g} kW "
                "at the end of the usable range at any current"
            )
        mass = float(masses[k])
        if b.pack_in_curb_mass and mass >= spec.vehicle.curb_mass:
            out.append(
                f"the pack ({mass:.4g} kg) weighs as much as the curb mass "
                f"({spec.vehicle.curb_mass:.4g} kg) said to include it; set "
                "battery.pack_in_curb_mass = false to add it instead"
            )
    return reasons, masses


_KIND_WORDS = {
    "motor_torque": "motor torque above the peak envelope",
    "motor_speed": "motor speed above its maximum",
    "rms_torque": "RMS motor torque above the continuous rating",
    "cell_current": "cell current above the cell's limit (at the end of the usable range)",
    "terminal_voltage": "terminal voltage below the limit (at the end of the usable range)",
    "soc": "state of charge below the usable floor",
}


def _batch_rows(chunk: Chunk) -> list[dict[str, Any]]:
    from evcalc.physics import battery as bp

    group = _group(chunk)
    spec, cell, motor = group.spec, group.cell, group.motor
    b = spec.battery
    inputs = _batch_inputs(chunk, spec)
    payload = np.asarray(inputs["vehicle.payload"], dtype=np.float64)
    ratio = np.asarray(inputs["powertrain.gear_ratio"], dtype=np.float64)
    series = [int(x) for x in inputs["battery.series"]]
    parallel = [int(x) for x in inputs["battery.parallel"]]
    # a pack not in the curb mass adds to the vehicle as the pipeline's mass closure does
    pack_mass = np.asarray(bp.pack_mass(cell.mass, series, parallel, b.pack_mass_factor))
    shifted = payload if b.pack_in_curb_mass else payload + pack_mass
    group_values = {k: column_value(value_at(spec, k)) for k, _ in chunk.group}
    count = spec.powertrain.motor_count
    rows: list[dict[str, Any]] = []
    varied = [k for k in BATCH_KEYS if k in chunk.keys]
    by_pack: dict[tuple[float, float, int], list[int]] = {}
    pairs: list[Design] = []
    for i in range(len(chunk.items)):
        key = (float(shifted[i]), float(ratio[i]))
        pair = _pair_design(group, *key)
        pairs.append(pair)
        row: dict[str, Any] = {"design": chunk.items[i][0]}
        row |= {k: group_values.get(k) for k in chunk.keys}
        row |= {k: column_value(inputs[k][i]) for k in varied}
        row |= _EMPTY
        row.update(
            evaluated_by="batch",
            motor=motor.id,
            motor_count=count,
            gear_ratio=key[1],
            mass_kg=_num(pair.demand.mass.total),
            motor_mass_kg=motor.mass * count,
            stability_margin=_stability_margin(pair),
            cycle=None if pair.drive_cycle is None else pair.drive_cycle.name,
            reasons=list(pair.reasons),
        )
        rows.append(row)
        choice = pair.motor
        if choice is None or choice.motor is None or choice.ratio is None:
            continue  # the motor step failed: as in the pipeline, no pack and no cycle step
        if pair.performance is not None:
            row.update(_performance(pair.performance))
        by_pack.setdefault((*key, series[i]), []).append(i)
    checked: list[int] = []
    for (load, i_ratio, s), members in by_pack.items():
        pair = pairs[members[0]]
        needs = _pack_needs(group, pair, (load, i_ratio), s)
        counts = [parallel[i] for i in members]
        reasons, masses = fixed_pack_reasons(spec, needs.pack, needs.reasons, counts)
        per_string = _usable(group, s)[0]
        energy = bp.pack_energy(cell.voltage_nominal, cell.capacity, s, np.asarray(counts))
        for k, i in enumerate(members):
            p, mass = counts[k], float(masses[k])
            cost = None if cell.price_usd is None else cell.price_usd * s * p
            rows[i]["reasons"] += [f"the {s}s{p}p pack of {cell.id}: {r}" for r in reasons[k]]
            rows[i].update(
                cell=cell.id,
                series=s,
                parallel=p,
                cells=s * p,
                pack_mass_kg=mass,
                powertrain_mass_kg=motor.mass * count + mass,
                cost_usd=_cost(motor, count, cost),
                pack_energy_wh=float(energy[k]) / WATT_HOUR,
                usable_energy_wh=per_string * p / WATT_HOUR,
                voltage_nominal_v=s * cell.voltage_nominal,
            )
        checked += members
    if checked:
        checked.sort()
        _cycle_checks(group, rows, pairs, checked)
    for row in rows:
        row["feasible"] = not row["reasons"]
        row["reasons"] = "; ".join(row["reasons"])
    return rows


def _usable(group: _Group, series: int) -> tuple[float, float, float, float]:
    """Per series count: the usable energy per string as pack sizing and as the cycle check
    compute it, the voltage limit and the state of charge where the usable energy runs
    out. [J], [J], [V], [-]"""
    found = group.windows.get(series)
    if found is not None:
        return found
    from evcalc.sizing.pack import soc_window, voltage_limit

    cell, b = group.cell, group.spec.battery
    window = group.motor.voltage_range
    limit = voltage_limit(cell, series, window)
    per_cell = cell.usable_energy(limit / series)
    values = (
        series * b.usable_fraction * per_cell,
        (b.usable_fraction * per_cell) * series,
        limit,
        soc_window(cell, series, window, b.usable_fraction)[1],
    )
    group.windows[series] = values
    return values


def _cycle_checks(
    group: _Group, rows: list[dict[str, Any]], pairs: list[Design], checked: list[int]
) -> None:
    """The drive-cycle check of the rows ``checked``, in one batch, and their range."""
    from evcalc.physics.cycle import steps
    from evcalc.sizing.cycle_batch import KINDS, PackBatch, check_batch
    from evcalc.sizing.cycle_check import design_batch

    spec = group.spec
    cycle = pairs[checked[0]].drive_cycle
    assert cycle is not None
    if group.steps is None:
        group.steps = steps(cycle.time, cycle.speed, cycle.grade)
    n = len(checked)
    series = [int(rows[j]["series"]) for j in checked]
    parallel = np.array([rows[j]["parallel"] for j in checked], dtype=np.float64)
    windows = [_usable(group, s) for s in series]
    designs = design_batch(
        spec,
        [pairs[j].demand.mass for j in checked],
        np.zeros(n, dtype=np.intp),
        np.array([rows[j]["gear_ratio"] for j in checked]),
        spec.powertrain.motor_count,
    )
    packs = PackBatch(
        cell=np.zeros(n, dtype=np.intp),
        series=np.array(series, dtype=np.float64),
        parallel=parallel,
        voltage_limit=np.array([w[2] for w in windows]),
        soc_start=np.ones(n),
        soc_low=np.array([w[3] for w in windows]),
    )
    result = check_batch(group.steps, designs, group.motors, packs, group.cells, workers=1)
    distance, needed = result.distance, spec.requirements.range
    violations = np.stack([result.violation_steps[kind] for kind in KINDS])
    for k, j in enumerate(checked):
        row = rows[j]
        per_m = float(result.battery[k]) / distance if distance > 0 else 0.0
        usable = windows[k][1] * int(parallel[k])
        reach = usable / per_m if per_m > 0 else None
        for kind, bad in zip(KINDS, violations[:, k], strict=True):
            if bad:
                row["reasons"].append(f"{_KIND_WORDS[kind]} at {int(bad)} steps of {cycle.name}")
        if reach is not None and needed is not None and reach < needed * (1 - 1e-9):
            row["reasons"].append(
                f"range {reach / 1000:.4g} km on {cycle.name} is short of the required "
                f"{needed / 1000:.4g} km"
            )
        row.update(
            energy_wh_per_km=_num(per_m * 1000 / WATT_HOUR) if distance > 0 else None,
            range_km=None if reach is None else _num(reach / 1000),
            range_margin=_ratio(reach, needed),
            rms_torque_margin=_ratio(float(result.rated_torque[k]), float(result.rms_torque[k])),
            violation_steps=int(violations[:, k].sum()),
        )
