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
        return ChunkResult(chunk.number, _batch_columns(chunk), chunk.size)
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
            raw = [values[i] for _, values in chunk.items]
            # the items share the plan's value objects: each object is parsed once (and each
            # text once, whatever objects spell it)
            by_text: dict[str, Any] = {}
            by_object: dict[int, Any] = {}
            for value in {id(v): v for v in raw}.values():
                text = repr(value)
                if text not in by_text:
                    by_text[text] = parse(value)
                by_object[id(value)] = by_text[text]
            out[key] = list(map(by_object.__getitem__, map(id, raw)))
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
    b = spec.battery
    masses = np.asarray(bp.pack_mass(cell.mass, needs.series, counts, b.pack_mass_factor))
    # each kind of reason for every count that has it, kind by kind: a count's reasons come
    # in the order size_pack gives them
    for what, n in wanted.items():
        for k in np.flatnonzero(n > counts).tolist():
            reasons[k].append(f"{what} needs {n} in parallel, the spec fixes {parallel[k]}")
    if peak > 0:
        r_pack = bp.pack_resistance(cell.dc_resistance, needs.series, counts)
        sags = np.asarray(bp.terminal_voltage(v_low, r_pack, bp.pack_current(peak, v_low, r_pack)))
        for k in np.flatnonzero(~(sags >= limit_v * (1 - 1e-9))).tolist():
            sag = float(sags[k])
            reasons[k].append(
                f"at peak power ({peak / 1000:.4g} kW) and the end of the usable range the "
                f"terminal voltage sags to {sag:.4g} V, below the {limit_v:.4g} V limit"
                if math.isfinite(sag)
                else f"{needs.series}s{parallel[k]}p cannot deliver the peak "
                f"{peak / 1000:.4g} kW at the end of the usable range at any current"
            )
    if b.pack_in_curb_mass:
        for k in np.flatnonzero(masses >= spec.vehicle.curb_mass).tolist():
            reasons[k].append(
                f"the pack ({float(masses[k]):.4g} kg) weighs as much as the curb mass "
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


def _finite(values: NDArray[np.float64]) -> list[float | None]:
    """The values as floats, None where not finite (:func:`_num` of each)."""
    out: list[float | None] = values.tolist()
    for k in np.flatnonzero(~np.isfinite(values)).tolist():
        out[k] = None
    return out


def _scatter(values: list[Any], at: list[int], n: int) -> list[Any]:
    """A column of ``n`` rows: ``values`` at the rows ``at``, None elsewhere."""
    if len(at) == n:
        return values
    out: list[Any] = [None] * n
    for k, i in enumerate(at):
        out[i] = values[k]
    return out


def _cells(values: list[Any]) -> list[Any]:
    """:func:`column_value` of each value (numbers and text are their own cells)."""
    if set(map(type, values)) <= {int, float, str, bool, type(None)}:
        return values
    return [column_value(v) for v in values]


def _batch_columns(chunk: Chunk) -> dict[str, list[Any]]:
    """The columns of a batch chunk's rows: what depends on the payload and ratio once per
    distinct pair, the pack's needs once per (pair, series), the figures of every design
    on arrays."""
    from evcalc.physics import battery as bp

    group = _group(chunk)
    spec, cell, motor = group.spec, group.cell, group.motor
    b = spec.battery
    n = chunk.size
    inputs = _batch_inputs(chunk, spec)
    payload = np.asarray(inputs["vehicle.payload"], dtype=np.float64)
    ratio = np.asarray(inputs["powertrain.gear_ratio"], dtype=np.float64)
    series = np.fromiter(map(int, inputs["battery.series"]), dtype=np.int64, count=n)
    parallel = np.fromiter(map(int, inputs["battery.parallel"]), dtype=np.int64, count=n)
    # a pack not in the curb mass adds to the vehicle as the pipeline's mass closure does
    pack_mass = np.asarray(bp.pack_mass(cell.mass, series, parallel, b.pack_mass_factor))
    shifted = payload if b.pack_in_curb_mass else payload + pack_mass
    # the distinct (payload, ratio) pairs in order of first appearance; each row's number
    first: dict[tuple[float, float], int] = {}
    of_pair = [
        first.setdefault(k, len(first)) for k in zip(shifted.tolist(), ratio.tolist(), strict=True)
    ]
    by_pair = {key: _pair_design(group, *key) for key in first}
    pairs = list(by_pair.values())

    def spread(per_pair: list[Any]) -> list[Any]:
        return list(map(per_pair.__getitem__, of_pair))

    count = spec.powertrain.motor_count
    group_values = {k: column_value(value_at(spec, k)) for k, _ in chunk.group}
    columns: dict[str, list[Any]] = {"design": [index for index, _ in chunk.items]}
    for key in chunk.keys:
        in_batch = key in BATCH_KEYS
        columns[key] = _cells(inputs[key]) if in_batch else [group_values.get(key)] * n
    figures: dict[str, list[Any]] = {
        "evaluated_by": ["batch"] * n,
        "motor": [motor.id] * n,
        "motor_count": [count] * n,
        "gear_ratio": ratio.tolist(),
        "cycle": spread([None if p.drive_cycle is None else p.drive_cycle.name for p in pairs]),
        "mass_kg": spread([_num(p.demand.mass.total) for p in pairs]),
        "motor_mass_kg": [motor.mass * count] * n,
        "stability_margin": spread([_stability_margin(p) for p in pairs]),
    }
    # as in the pipeline, a pair whose motor step failed has no performance, pack or cycle
    sized = [
        p.motor is not None and p.motor.motor is not None and p.motor.ratio is not None
        for p in pairs
    ]
    performance = [
        _performance(p.performance) if ok and p.performance is not None else {}
        for p, ok in zip(pairs, sized, strict=True)
    ]
    for name in ("accel_time_s", "top_speed_m_per_s", "accel_margin"):
        figures[name] = spread([f.get(name) for f in performance])
    rows = np.flatnonzero(np.array(spread(sized), dtype=bool))
    more: dict[int, list[str]] = {}  # a row's reasons after its pair's, in the pipeline's order
    if rows.size:
        at = rows.tolist()
        checked = _pack_columns(group, by_pair, of_pair, rows, ratio, series, parallel, more)
        for name, values in checked.items():
            figures[name] = _scatter(values, at, n)
    reasons = [list(p.reasons) for p in pairs]
    figures["reasons"] = spread(["; ".join(r) for r in reasons])
    figures["feasible"] = spread([not r for r in reasons])
    for i, found in more.items():
        figures["reasons"][i] = "; ".join([*reasons[of_pair[i]], *found])
        figures["feasible"][i] = False
    for name in _EMPTY:
        columns[name] = figures[name] if name in figures else [None] * n
    return columns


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


def _pack_columns(
    group: _Group,
    pairs: dict[tuple[float, float], Design],
    of_pair: list[int],
    rows: NDArray[np.intp],
    ratio: NDArray[np.float64],
    series: NDArray[np.int64],
    parallel: NDArray[np.int64],
    more: dict[int, list[str]],
) -> dict[str, list[Any]]:
    """The pack and cycle figures of the chunk's ``rows`` whose motor step passed, a value
    per row (``of_pair``: each row's pair), and the drive-cycle check of them all in one
    batch; their reasons go to ``more``. ``pairs``: the pipeline's design of each (payload,
    ratio), in the order ``of_pair`` numbers them."""
    from evcalc.physics import battery as bp
    from evcalc.physics.cycle import steps
    from evcalc.sizing.cycle_batch import KINDS, PackBatch, check_batch
    from evcalc.sizing.cycle_check import design_batch

    spec, cell, motor = group.spec, group.cell, group.motor
    count = spec.powertrain.motor_count
    m = len(rows)
    at = rows.tolist()
    pair_rows = np.asarray(of_pair, dtype=np.intp)[rows]
    s_rows, p_rows = series[rows], parallel[rows]
    keys, designed = list(pairs), list(pairs.values())
    masses = np.empty(m)
    # per row: the usable energy per string as pack sizing and as the cycle check compute
    # it, the voltage limit, the state of charge where the usable energy runs out
    windows = np.empty((4, m))
    # the rows of one pair and series count (in row order) share their pack's needs
    order = np.lexsort((s_rows, pair_rows))
    u_sorted, s_sorted = pair_rows[order], s_rows[order]
    change = (u_sorted[1:] != u_sorted[:-1]) | (s_sorted[1:] != s_sorted[:-1])
    starts = [0, *(np.flatnonzero(change) + 1).tolist()]
    for a, z in zip(starts, [*starts[1:], m], strict=True):
        members = order[a:z]
        u, s = int(u_sorted[a]), int(s_sorted[a])
        needs = _pack_needs(group, designed[u], keys[u], s)
        counts = p_rows[members].tolist()
        reasons, group_masses = fixed_pack_reasons(spec, needs.pack, needs.reasons, counts)
        masses[members] = group_masses
        windows[:, members] = np.array(_usable(group, s))[:, None]
        for k, i in enumerate(members.tolist()):
            if reasons[k]:
                label = f"the {s}s{counts[k]}p pack of {cell.id}: "
                more.setdefault(at[i], []).extend(label + r for r in reasons[k])
    energy = np.asarray(bp.pack_energy(cell.voltage_nominal, cell.capacity, s_rows, p_rows))
    cost: list[Any] = [None] * m
    # as the pipeline's Python floats do: an overflow is inf, not a warning
    with np.errstate(over="ignore", invalid="ignore"):
        if cell.price_usd is not None and motor.price_usd is not None:
            cost = (motor.price_usd * count + cell.price_usd * s_rows * p_rows).tolist()
        out: dict[str, list[Any]] = {
            "cell": [cell.id] * m,
            "series": s_rows.tolist(),
            "parallel": p_rows.tolist(),
            "cells": (s_rows * p_rows).tolist(),
            "pack_mass_kg": masses.tolist(),
            "powertrain_mass_kg": (motor.mass * count + masses).tolist(),
            "cost_usd": cost,
            "pack_energy_wh": (energy / WATT_HOUR).tolist(),
            "usable_energy_wh": (windows[0] * p_rows / WATT_HOUR).tolist(),
            "voltage_nominal_v": (s_rows * cell.voltage_nominal).tolist(),
        }

    cycle = designed[int(pair_rows[0])].drive_cycle
    assert cycle is not None
    if group.steps is None:
        group.steps = steps(cycle.time, cycle.speed, cycle.grade)
    demand_masses = [p.demand.mass for p in designed]
    designs = design_batch(
        spec,
        [demand_masses[u] for u in pair_rows.tolist()],
        np.zeros(m, dtype=np.intp),
        ratio[rows],
        count,
    )
    packs = PackBatch(
        cell=np.zeros(m, dtype=np.intp),
        series=s_rows.astype(np.float64),
        parallel=p_rows.astype(np.float64),
        voltage_limit=windows[2],
        soc_start=np.ones(m),
        soc_low=windows[3],
    )
    result = check_batch(group.steps, designs, group.motors, packs, group.cells, workers=1)
    distance, needed = result.distance, spec.requirements.range
    violations = np.stack([result.violation_steps[kind] for kind in KINDS])
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        per_m = result.battery / distance if distance > 0 else np.zeros(m)
        reaches = per_m > 0
        reach = np.where(reaches, windows[1] * p_rows / np.where(reaches, per_m, 1.0), np.nan)
        km = reach / 1000
        out["energy_wh_per_km"] = _finite(per_m * 1000 / WATT_HOUR) if distance > 0 else [None] * m
        out["range_km"] = _finite(km)
        out["range_margin"] = (
            [None] * m if needed is None or needed == 0 else _finite(reach / needed)
        )
        out["rms_torque_margin"] = _finite(result.rated_torque / result.rms_torque)
        short = reaches & (reach < (np.inf if needed is None else needed * (1 - 1e-9)))
    out["violation_steps"] = violations.sum(axis=0).tolist()
    for kind, bad in zip(KINDS, violations, strict=True):
        words = _KIND_WORDS[kind]
        for k in np.flatnonzero(bad).tolist():
            more.setdefault(at[k], []).append(f"{words} at {int(bad[k])} steps of {cycle.name}")
    if needed is not None:
        shown = km.tolist()
        for k in np.flatnonzero(short).tolist():
            more.setdefault(at[k], []).append(
                f"range {shown[k]:.4g} km on {cycle.name} is short of the required "
                f"{needed / 1000:.4g} km"
            )
    return out
