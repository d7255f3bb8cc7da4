"""In-process figures of the cycle check, run by bench.py in a fresh interpreter each.

Usage: python bench/cycle_bench.py WHAT [N], WHAT one of one, batch, memory, sweep-memory,
sweep-pipeline.
Prints one JSON object.
"""

from __future__ import annotations

import json
import resource
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def _city_car() -> tuple[object, object]:
    from evcalc.pipeline import SIZE_STEPS, run
    from evcalc.spec import load_spec

    path = ROOT / "specs" / "city-car.toml"
    spec = load_spec(path)
    return spec, run(spec, str(path), SIZE_STEPS)


def one() -> dict[str, float]:
    """One design (the city car as sized) on UDDS: 15 bursts of 200 checks, the fastest burst
    (as Python's timeit advises: slower ones measure other processes) and the median. [ms]"""
    from evcalc.catalogue.arrays import cell_arrays, motor_arrays
    from evcalc.cycles import builtin_cycle
    from evcalc.physics.cycle import steps
    from evcalc.sizing.cycle_batch import check_batch
    from evcalc.sizing.cycle_check import design_batch, pack_batch

    spec, design = _city_car()
    motor, pack = design.motor, design.pack  # type: ignore[attr-defined]
    cycle = builtin_cycle("udds")
    st = steps(cycle.time, cycle.speed, cycle.grade)
    motors = motor_arrays([motor.motor])
    cells = cell_arrays([pack.cell])
    designs = design_batch(spec, design.demand.mass, [0], [motor.ratio], motor.motor_count)  # type: ignore[attr-defined,arg-type]
    packs = pack_batch([pack.storage], [0])
    runs = []
    for _ in range(15):
        start = time.perf_counter()
        for _ in range(200):
            check_batch(st, designs, motors, packs, cells)
        runs.append((time.perf_counter() - start) / 200)
    return {
        "one_design_udds_ms": min(runs) * 1000,
        "median_ms": statistics.median(runs) * 1000,
        "steps": len(st.dt),
    }


def _mixed(n: int) -> tuple[object, ...]:
    """n city-car designs as a trade study makes them: every motor that can serve the car,
    each at ratios across its feasible interval, with packs of the catalogue's cells sized
    around what the car needs (series from the motor's voltage, parallel 0.8-1.5 x the
    sized count), on WLTC 3b."""
    from evcalc.catalogue.arrays import cell_arrays, motor_arrays
    from evcalc.catalogue.loader import load_catalogue
    from evcalc.cycles import builtin_cycle
    from evcalc.physics.cycle import steps
    from evcalc.sizing.cycle_batch import PackBatch
    from evcalc.sizing.cycle_check import design_batch
    from evcalc.storage import soc_window, voltage_limit

    spec, design = _city_car()
    catalogue = load_catalogue()
    feasible = [c for c in design.motor.candidates if c.feasible]  # type: ignore[attr-defined]
    motors = [c.motor for c in feasible]
    cells = [c for c in catalogue.cells.values() if c.chemistry.upper() != "LFP"]
    rng = np.random.default_rng(1)
    rows = rng.integers(0, len(motors), n)
    low = np.array([feasible[r].gear_min for r in rows])
    high = np.array([feasible[r].gear_max for r in rows])
    ratios = low * (high / low) ** rng.uniform(0.0, 1.0, n)
    designs = design_batch(spec, design.demand.mass, rows, ratios, 1)  # type: ignore[attr-defined,arg-type]
    cell_rows = rng.integers(0, len(cells), n)
    pack = design.pack  # type: ignore[attr-defined]
    strings = pack.parallel * pack.cell.capacity
    series = np.array(
        [
            round(motors[r].voltage / cells[c].voltage_nominal)
            for r, c in zip(rows, cell_rows, strict=True)
        ],
        dtype=float,
    )
    parallel = np.array(
        [max(1, round(strings / cells[c].capacity * rng.uniform(0.8, 1.5))) for c in cell_rows],
        dtype=float,
    )
    limits, lows = [], []
    for r, c, m in zip(rows, cell_rows, series, strict=True):
        window = motors[r].voltage_range
        limits.append(voltage_limit(cells[c], int(m), window))
        lows.append(soc_window(cells[c], int(m), window, 0.9)[1])
    packs = PackBatch(
        cell=cell_rows.astype(np.intp),
        series=series,
        parallel=parallel,
        voltage_limit=np.array(limits),
        soc_start=np.ones(n),
        soc_low=np.array(lows),
    )
    cycle = builtin_cycle("wltc3b")
    st = steps(cycle.time, cycle.speed, cycle.grade)
    return st, designs, motor_arrays(motors), packs, cell_arrays(cells)


def batch(n: int) -> dict[str, float]:
    """Designs per second on WLTC 3b, mixed motors, ratios and packs (the fastest of 3 runs,
    as for :func:`one`, and their median), and the share of them without any violation."""
    from evcalc.sizing.cycle_batch import check_batch

    st, designs, motors, packs, cells = _mixed(n)
    runs = []
    for _ in range(3):
        start = time.perf_counter()
        result = check_batch(st, designs, motors, packs, cells)  # type: ignore[arg-type]
        runs.append(time.perf_counter() - start)
    return {
        "designs_per_s": n / min(runs),
        "median_per_s": n / statistics.median(runs),
        "designs": n,
        "feasible_share": float(np.mean(result.feasible)),
    }


def memory(n: int) -> dict[str, float]:
    """Peak resident memory of one batch of n designs on WLTC 3b. [MB]"""
    from evcalc.sizing.cycle_batch import check_batch

    st, designs, motors, packs, cells = _mixed(n)
    start = time.perf_counter()
    check_batch(st, designs, motors, packs, cells)  # type: ignore[arg-type]
    elapsed = time.perf_counter() - start
    # this process and the largest of the worker processes the batch was shared among
    peak_kb = (
        resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        + resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    )
    return {"peak_mb": peak_kb / 1024, "designs": n, "seconds": elapsed}


def _sweep(vary: list[str], settings: list[tuple[str, object]]) -> dict[str, float]:
    """An evcalc sweep of the city car as the command runs it (worker processes, one per
    core; rows streamed to a CSV file): designs per second and the peak memory of this
    process and its largest worker. [1/s], [MB]"""
    import tempfile

    from evcalc.sweeps.engine import run_sweep
    from evcalc.sweeps.model import parse_vary_option, parse_vary_values
    from evcalc.sweeps.output import open_writer
    from evcalc.sweeps.plan import build_plan
    from evcalc.sweeps.rows import FIGURES

    varied = []
    for text in vary:
        key, value = parse_vary_option(text)
        varied.append((key, parse_vary_values(key, value, key)))
    plan = build_plan(
        spec_path=ROOT / "specs" / "city-car.toml",
        sweep=None,
        sweep_file=None,
        vary=varied,
        settings=settings,
    )
    with tempfile.TemporaryDirectory() as folder:
        columns = [("design", "int"), *((k, "str") for k in plan.keys), *FIGURES]
        writer = open_writer(Path(folder) / "rows.csv", columns)
        outcome = run_sweep(plan, writer)
        writer.commit()
    peak_kb = (
        resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        + resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    )
    return {
        "designs_per_s": outcome.rate,
        "designs": outcome.written,
        "batch": outcome.batch,
        "seconds": outcome.seconds,
        "feasible_share": outcome.feasible / max(outcome.written, 1),
        "peak_mb": peak_kb / 1024,
    }


def _fixed() -> list[tuple[str, object]]:
    """The city car as sized (its motor, ratio, cell and counts, read from the sizing run), on
    the cycle of the batch check's budget."""
    _, design = _city_car()
    motor, pack = design.motor, design.pack  # type: ignore[attr-defined]
    return [
        ("requirements.cycle", "wltc3b"),
        ("powertrain.motor", motor.motor.id),
        ("powertrain.gear_ratio", round(motor.ratio, 4)),
        ("battery.cell", pack.cell.id),
        ("battery.series", pack.series),
        ("battery.parallel", pack.parallel),
    ]


def sweep_memory(n: int) -> dict[str, float]:
    """A sweep of n batchable designs (payload x ratio x series x parallel, 10 each and
    n / 1000 parallel counts)."""
    parallel = max(1, n // 1000)
    fixed = _fixed()
    ratio, series = float(fixed[2][1]), int(fixed[4][1])  # type: ignore[call-overload]
    return _sweep(
        [
            "vehicle.payload=0 kg:450 kg:50 kg",
            f"powertrain.gear_ratio={{from = {0.85 * ratio:.4g}, to = {ratio:.4g}, steps = 10}}",
            f"battery.series={series - 9}:{series}:1",
            f"battery.parallel=20:{19 + parallel}:1",
        ],
        # the keys not varied (a key is given once: set or varied)
        [s for s in fixed if s[0] in ("requirements.cycle", "powertrain.motor", "battery.cell")],
    )


def sweep_pipeline() -> dict[str, float]:
    """A sweep over motors and cells (every combination sized by the pipeline): the
    catalogue's motors of 60-200 kW peak x its NMC and NCA 21700 cells."""
    return _sweep(
        [
            'powertrain.motor={min_power = "60 kW", max_power = "200 kW"}',
            'battery.cell={chemistry = ["NMC", "NCA"], format = "21700"}',
        ],
        [],
    )


if __name__ == "__main__":
    what = sys.argv[1]
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 20_000
    result = {
        "one": lambda: one(),
        "batch": lambda: batch(count),
        "memory": lambda: memory(count),
        "sweep-memory": lambda: sweep_memory(count),
        "sweep-pipeline": lambda: sweep_pipeline(),
    }[what]()
    print(json.dumps(result))
