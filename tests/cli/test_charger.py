"""``powertrain.charger_efficiency``: the energy per km from the plug beside the energy drawn
from the cells, in the JSON and on the calculation sheet; refused outside (0, 1]."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evcalc.cli import app
from tests.conftest import ROOT

runner = CliRunner()
CITY = ROOT / "specs" / "city-car.toml"


def run(*args: str) -> tuple[int, str, str]:
    result = runner.invoke(app, list(args), env={"COLUMNS": "200", "NO_COLOR": "1"})
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return result.exit_code, result.stdout, result.stderr


def with_charger(tmp_path: Path, value: str) -> Path:
    text = CITY.read_text().replace(
        "[powertrain]\n", f"[powertrain]\ncharger_efficiency = {value}\n", 1
    )
    path = tmp_path / "charger.toml"
    path.write_text(text)
    return path


def test_plug_side_energy_is_the_cells_over_the_charger_efficiency(tmp_path: Path) -> None:
    code, out, err = run("cycle", str(with_charger(tmp_path, "0.88")), "--json")
    assert code == 0, err
    cycle = json.loads(out)["cycle"]
    # from the cells: battery_wh over the distance; from the plug: that over 0.88
    per_km = cycle["battery_wh"] / (cycle["distance_m"] / 1000)
    assert cycle["battery_wh_per_km"] == pytest.approx(per_km, rel=1e-12)
    assert cycle["charger_efficiency"] == 0.88
    assert cycle["plug_wh_per_km"] == pytest.approx(per_km / 0.88, rel=1e-12)


def test_without_a_charger_efficiency_there_is_no_plug_side_figure() -> None:
    code, out, err = run("size", str(CITY), "--json")
    assert code == 0, err
    cycle = json.loads(out)["cycle"]
    assert cycle["charger_efficiency"] is None and cycle["plug_wh_per_km"] is None
    cells = cycle["battery_wh_per_km"]
    code, out, _ = run("cycle", str(CITY))
    assert f"Energy per km {cells:.4g} Wh/km on nedc." in out and "plug" not in out


def test_the_sheet_shows_both_figures(tmp_path: Path) -> None:
    spec = str(with_charger(tmp_path, "0.88"))
    code, out, err = run("size", spec)
    assert code == 0, err
    cycle = json.loads(run("size", spec, "--json")[1])["cycle"]
    cells, plug = cycle["battery_wh_per_km"], cycle["plug_wh_per_km"]
    assert plug == pytest.approx(cells / 0.88, rel=1e-12)
    assert (
        f"Energy per km {cells:.4g} Wh/km from the cells on nedc, {plug:.4g} Wh/km from the plug "
        "(charger efficiency 0.88)." in " ".join(out.split())  # as one line, however wrapped
    )


def test_a_charger_efficiency_in_per_cent_is_the_same_fraction(tmp_path: Path) -> None:
    """ "88 %" is 0.88: the plug-side figure is the cells' over 0.88 (a fraction takes per cent)."""
    code, out, err = run("cycle", str(with_charger(tmp_path, '"88 %"')), "--json")
    assert code == 0, err
    cycle = json.loads(out)["cycle"]
    assert cycle["plug_wh_per_km"] == pytest.approx(cycle["battery_wh_per_km"] / 0.88, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "says"),
    [
        ("0", "positive and at most 1"),
        ("1.2", "at most 1"),
        ('"190 %"', "at most 1 (100 %)"),
        ('"90 kg"', "'kg' is a mass unit; expected a fraction"),
        ("nan", ""),
    ],
)
def test_a_charger_efficiency_outside_0_to_1_is_refused(
    tmp_path: Path, value: str, says: str
) -> None:
    spec = with_charger(tmp_path, value)
    code, _, err = run("cycle", str(spec))
    assert code == 2
    assert err.startswith(f"evcalc: error: {spec}: powertrain.charger_efficiency: ") and says in err


def test_the_schema_states_the_charger_efficiency_s_bounds() -> None:
    code, out, _ = run("schema")
    field = json.loads(out)["$defs"]["Powertrain"]["properties"]["charger_efficiency"]
    number = field["anyOf"][0]["anyOf"][0]
    assert number["exclusiveMinimum"] == 0 and number["maximum"] == 1
    assert field["default"] is None
