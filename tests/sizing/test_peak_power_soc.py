"""``battery.peak_power_soc``: how low the pack must still deliver its powers.

By default the pack step and the cycle check judge every power at the end of the usable
range, where the open-circuit voltage is lowest; with 99 % of a Leaf's energy usable that is
1-5 % state of charge, where no maker promises full power, and the Leaf's own 96s2p pack was
judged to need 9 strings for its acceleration. With the key, the powers are judged at that
state of charge (never below the end of the usable range).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

import evcalc
from evcalc.catalogue.arrays import cell_arrays, motor_arrays
from evcalc.catalogue.loader import load_catalogue
from evcalc.cli import app
from evcalc.physics.cycle import steps
from evcalc.sizing.batch_inputs import PackBatch
from evcalc.sizing.cycle_batch import check_batch
from evcalc.spec import Spec
from tests.sizing.test_cycle_batch import city_trace, designs

ROOT = Path(__file__).resolve().parents[2]
LEAF = ROOT / "validation" / "nissan-leaf-40kwh.toml"


def _leaf(peak_power_soc: float | None, **battery: Any) -> Spec:
    """The 2018 Leaf with its own motor and ratio, its cell, the pack counts left to evcalc."""
    base = evcalc.load_spec(LEAF)
    update: dict[str, Any] = {"series": "auto", "parallel": "auto", **battery}
    update["peak_power_soc"] = peak_power_soc
    return base.model_copy(update={"battery": base.battery.model_copy(update=update)})


def _pack(spec: Spec) -> Any:
    design = evcalc.size(spec, spec_file=str(LEAF))
    assert design.pack is not None
    return design.pack


def test_the_peak_is_judged_at_the_state_of_charge_given() -> None:
    at_end = _pack(_leaf(None))
    at_20 = _pack(_leaf(0.2))
    soc, volts = at_20.cell.ocv_curve()
    # by default, at the end of the usable range; with the key, at 20 %, by hand on the curve
    assert at_end.soc_power == pytest.approx(at_end.soc_low)
    assert at_end.voltage_low == pytest.approx(
        at_end.series * np.interp(at_end.soc_low, soc, volts)
    )
    assert at_20.soc_power == pytest.approx(0.2)
    assert at_20.voltage_low == pytest.approx(at_20.series * np.interp(0.2, soc, volts))
    # the strings for the peak, by hand: a string at its cell limit x delivers V x - R x^2
    # (x below V / 2R); the pack needs ceil(P / that), V and R the string's
    v, r = at_20.voltage_low, at_20.cell.dc_resistance * at_20.series
    x = min(at_20.cell.max_discharge_current, v / (2 * r))
    sag_room = (v - at_20.voltage_limit) / r
    x = min(x, sag_room)
    assert at_20.n_current == max(1, math.ceil(at_20.peak_power / (v * x - r * x * x) - 1e-9))
    # the usable energy is the same: only where the powers are judged moves
    assert at_20.usable_energy / at_20.parallel == pytest.approx(
        at_end.usable_energy / at_end.parallel
    )
    assert at_20.n_current < at_end.n_current


def test_never_below_the_end_of_the_usable_range() -> None:
    # usable_fraction 0.5 ends the usable range far above 1 % state of charge
    pack = _pack(_leaf(0.01, usable_fraction=0.5))
    assert pack.soc_low > 0.3
    assert pack.soc_power == pytest.approx(pack.soc_low)


@pytest.mark.parametrize("low", [0.05, 0.3])
def test_a_higher_state_of_charge_never_needs_more_strings(low: float) -> None:
    lower, higher = _pack(_leaf(low)), _pack(_leaf(low + 0.3))
    assert higher.voltage_low > lower.voltage_low
    assert higher.n_current <= lower.n_current


def _batch(soc_low: float, soc_power: float | None) -> PackBatch:
    return PackBatch(
        cell=np.zeros(1, dtype=np.intp),
        series=np.full(1, 96.0),
        parallel=np.full(1, 32.0),
        voltage_limit=np.full(1, 250.0),
        soc_start=np.ones(1),
        soc_low=np.full(1, soc_low),
        soc_power=None if soc_power is None else np.full(1, soc_power),
    )


def test_the_cycle_judges_its_powers_at_the_same_state_of_charge() -> None:
    # a pack whose range ends at 5 %, judged at 50 %, draws the cycle's currents as the same
    # pack whose range ends at 50 % does; judged at the end of its range, more
    catalogue = load_catalogue([])
    motor, cell = catalogue.motor("nissan-leaf-em57-110kw"), catalogue.cell("lg-inr18650-mj1")
    t, v = city_trace()
    arrays, cells = motor_arrays([motor]), cell_arrays([cell])

    def low_current(packs: PackBatch) -> Any:
        result = check_batch(steps(t, v), designs(), arrays, packs, cells, traces=True)
        assert result.traces is not None
        return result.traces.low_cell_current

    at_power = low_current(_batch(0.05, 0.5))
    assert low_current(_batch(0.5, None)) == pytest.approx(at_power, rel=1e-12, nan_ok=True)
    assert np.nanmax(low_current(_batch(0.05, None))) > np.nanmax(at_power)


def test_the_sentences_say_where_the_powers_were_judged(tmp_path: Path) -> None:
    # the Leaf's own 96s2p judged at 50 %: the pack's peak row and the rules say 50 %, none
    # "the end of the usable range"
    text = LEAF.read_text(encoding="utf-8").replace(
        '"parts.toml"', f'"{ROOT / "validation" / "parts.toml"}"'
    )
    spec = tmp_path / "leaf.toml"
    spec.write_text(text.replace("peak_power_soc = 0.2", "peak_power_soc = 0.5"), "utf-8")
    result = CliRunner().invoke(app, ["size", str(spec)], env={"COLUMNS": "200"})
    words = " ".join(result.stdout.split())  # the table wraps its cells
    assert "at 50 % state of charge (battery.peak_power_soc)" in words
    assert "the end of the usable range" not in words


def test_a_state_of_charge_beyond_full_is_an_input_error(tmp_path: Path) -> None:
    text = LEAF.read_text(encoding="utf-8").replace("peak_power_soc = 0.2", "peak_power_soc = 1.5")
    assert "peak_power_soc = 1.5" in text
    spec = tmp_path / "leaf.toml"
    spec.write_text(text, encoding="utf-8")
    result = CliRunner().invoke(app, ["demand", str(spec)], env={"COLUMNS": "120"})
    assert result.exit_code == 2
    assert f"{spec}: battery.peak_power_soc" in result.stderr
    assert "1.5" in result.stderr


def test_a_swept_design_judged_at_the_state_of_charge_gives_size_s_rows(tmp_path: Path) -> None:
    # the sweep's batch judges the cycle's powers at the same state of charge as size does:
    # its rows equal size's, design by design
    from tests.sweep.helpers import FIXED, HELD, invoke, read_rows, write_spec
    from tests.sweep.test_equal_to_size import check_row, size_figures

    changes = FIXED | {"battery.peak_power_soc": "0.5"}
    base = write_spec(tmp_path, "base", changes)
    out = tmp_path / "rows.csv"
    code, _, err = invoke(
        "sweep", str(base), "--vary", "battery.parallel=8,12", "--workers", "1", "-o", str(out)
    )
    assert code in (0, 1), err
    rows = read_rows(out)
    assert [r["evaluated_by"] for r in rows] == ["batch"] * 2
    for i, parallel in enumerate(("8", "12")):
        spec = write_spec(tmp_path, f"p{parallel}", changes | HELD | {"battery.parallel": parallel})
        check_row(rows[i], size_figures(spec))
