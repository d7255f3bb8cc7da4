"""Benchmark the performance budgets of the design (README, "Benchmark"), as ratios against
baselines measured in the same run (medians of interleaved repeats, since the machines are
noisy). The budgets in absolute figures (one design in milliseconds, the batch in designs per
second) take the fastest of repeated runs, as Python's timeit advises, and print the median
beside it.

Usage: python bench/bench.py [--repeats N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable
_SCRIPT = Path(PY).with_name("evcalc")
EVCALC = [str(_SCRIPT)] if _SCRIPT.exists() else [PY, "-m", "evcalc"]


# As a user runs it: with bytecode caching (some sandboxes set PYTHONDONTWRITEBYTECODE, which
# would recompile evcalc's modules on every start while the baselines' come precompiled).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def wall(cmd: list[str]) -> float:
    start = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    elapsed = time.perf_counter() - start
    if done.returncode not in (0, 1):  # 1: an infeasible design is still a full run
        tail = done.stderr.decode(errors="replace").strip().splitlines()[-1:]
        raise SystemExit(f"bench: {' '.join(cmd)} failed ({done.returncode}): {tail}")
    return elapsed


def medians(cmds: list[list[str]], repeats: int) -> list[float]:
    """Median wall time of each command, the commands interleaved run by run."""
    for cmd in cmds:
        wall(cmd)  # warm the file and bytecode caches
    times: list[list[float]] = [[] for _ in cmds]
    for _ in range(repeats):
        for i, cmd in enumerate(cmds):
            times[i].append(wall(cmd))
    return [statistics.median(t) for t in times]


def compare(name: str, cmd: list[str], base: list[str], budget: float, repeats: int) -> bool:
    a, b = medians([cmd, base], repeats)
    ratio = a / b
    ok = ratio <= budget
    print(
        f"{name:<34} {a * 1000:7.1f} ms vs {b * 1000:7.1f} ms baseline  "
        f"ratio {ratio:4.2f} (budget <= {budget}) {'ok' if ok else 'OVER'}"
    )
    return ok


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--designs", type=int, default=20_000, help="batch size for the rate")
    args = parser.parse_args()
    check = subprocess.run([*EVCALC, "--help"], capture_output=True, env=ENV)
    if check.returncode != 0:
        raise SystemExit(
            f"bench: {' '.join(EVCALC)} does not run ({check.returncode}); run this script with "
            "the Python of the environment evcalc is installed in (.venv/bin/python)"
        )
    spec = str(ROOT / "specs" / "city-car.toml")
    results = [
        compare(
            "evcalc --help",
            [*EVCALC, "--help"],
            [PY, "-c", "import typer"],
            1.5,
            args.repeats,
        ),
        compare(
            "evcalc size specs/city-car.toml",
            [*EVCALC, "size", spec],
            [PY, "-c", "import numpy, pydantic, typer, rich.console"],
            2.0,
            args.repeats,
        ),
    ]
    results += cycle_budgets(args.designs)
    results += sweep_budgets(args.designs)
    return 0 if all(results) else 1


def in_process(*args: str) -> dict[str, float]:
    """Run bench/cycle_bench.py in a fresh interpreter; its JSON figures."""
    import json

    script = str(ROOT / "bench" / "cycle_bench.py")
    done = subprocess.run([PY, script, *args], capture_output=True, text=True, env=ENV)
    if done.returncode != 0:
        raise SystemExit(f"bench: cycle_bench.py {' '.join(args)} failed: {done.stderr[-400:]}")
    figures: dict[str, float] = json.loads(done.stdout)
    return figures


def cycle_budgets(designs: int) -> list[bool]:
    """The cycle-check budgets: one design on UDDS, the batch rate on WLTC 3b,
    and the peak memory of 100,000 designs."""
    one = in_process("one")
    ms = one["one_design_udds_ms"]
    ok_one = ms <= 0.3
    print(
        f"{'cycle check, one design, UDDS':<34} {ms:7.3f} ms ({one['steps']:.0f} steps)"
        f"{'':19}ratio {ms / 0.3:4.2f} of 0.3 ms {'ok' if ok_one else 'OVER'}"
        f"  (fastest burst; median {one['median_ms']:.3f} ms; FASTSim 3.1.0: about 60 ms here)"
    )
    batch = in_process("batch", str(designs))
    rate = batch["designs_per_s"]
    ok_rate = rate >= 10_000
    print(
        f"{'batch cycle check, WLTC 3b':<34} {rate:9,.0f} designs/s{'':17}ratio "
        f"{rate / 10_000:4.2f} of 10,000/s {'ok' if ok_rate else 'UNDER'}"
        f"  (fastest of 3; median {batch['median_per_s']:,.0f}/s)"
    )
    mem = in_process("memory", "100000")
    ok_mem = mem["peak_mb"] <= 1024
    print(
        f"{'batch of 100,000 designs, WLTC 3b':<34} {mem['peak_mb']:7.0f} MB peak in "
        f"{mem['seconds']:.1f} s{'':9}ratio {mem['peak_mb'] / 1024:4.2f} of 1 GB "
        f"{'ok' if ok_mem else 'OVER'}"
    )
    return [ok_one, ok_rate, ok_mem]


def sweep_budgets(designs: int) -> list[bool]:
    """The sweep budgets (README, "Benchmark"): the sized city car swept through the real
    ``evcalc sweep`` over 40 parallel counts x 81 gear ratios x 5 payloads on WLTC 3b (16,200
    designs over batchable keys) at 10,000 designs/s or more, the rate the command reports
    for its run (the fastest of 3, the median beside it; the whole command's wall time, its
    start-up and the sizing of the base spec included, beside them); 100,000 designs within
    1 GB; and the rate of a sweep over motors and cells."""
    import tempfile

    rates, walls = [], []
    with tempfile.TemporaryDirectory() as folder:
        cmd = [
            *EVCALC,
            "sweep",
            str(ROOT / "specs" / "city-car.toml"),
            "--fix-sized",
            "--set",
            "requirements.cycle=wltc3b",
            "--vary",
            "battery.parallel=21:60:1",
            "--vary",
            "powertrain.gear_ratio=8:12:0.05",
            "--vary",
            "vehicle.payload=0 kg:400 kg:100 kg",
            "--json",
            "-o",
            str(Path(folder) / "rows.csv"),
        ]
        for _ in range(3):
            start = time.perf_counter()
            done = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
            walls.append(time.perf_counter() - start)
            if done.returncode not in (0, 1):
                raise SystemExit(f"bench: the sweep failed ({done.returncode}): {done.stderr}")
            import json

            summary = json.loads(done.stdout)
            rates.append(summary["designs"] / summary["seconds"])
            count = summary["designs"]
    best, median = max(rates), statistics.median(rates)
    ok_rate = best >= 10_000
    print(
        f"{'sweep, 40 N x 81 ratios x 5 payloads':<34} {best:9,.0f} designs/s{'':17}ratio "
        f"{best / 10_000:4.2f} of 10,000/s {'ok' if ok_rate else 'UNDER'}  (evcalc sweep, "
        f"{count:,} designs on WLTC 3b; fastest of 3, median {median:,.0f}/s; whole command "
        f"{count / min(walls):,.0f}/s with start-up)"
    )
    mem = in_process("sweep-memory", "100000")
    ok_mem = mem["peak_mb"] <= 1024
    print(
        f"{'sweep of 100,000 batchable designs':<34} {mem['peak_mb']:7.0f} MB peak in "
        f"{mem['seconds']:.1f} s ({mem['designs_per_s']:,.0f}/s){'':3}ratio "
        f"{mem['peak_mb'] / 1024:4.2f} of 1 GB {'ok' if ok_mem else 'OVER'}"
    )
    motors = in_process("sweep-pipeline")
    print(
        f"{'sweep: motors x cells (pipeline)':<34} {motors['designs_per_s']:9,.0f} designs/s "
        f"({motors['designs']:.0f} designs, each sized by the pipeline)"
    )
    return [ok_rate, ok_mem]


if __name__ == "__main__":
    raise SystemExit(main())
