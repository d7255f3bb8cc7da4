"""The bank in the cycle's report: the plot's bank panels (a bank alone in the storage
panels, a hybrid's in a row of its own) and the hybrid's energy table, whose rows add up."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from typer.testing import CliRunner

from evcalc.cli import app
from evcalc.design import Design
from evcalc.pipeline import SIZE_STEPS, run
from evcalc.report.cycle import plot_cycle
from evcalc.spec import load_spec
from tests.conftest import ROOT

SHUTTLE = ROOT / "specs" / "supercap-shuttle.toml"
HYBRID = ROOT / "specs" / "hybrid-van.toml"


def _design(path: object) -> Design:
    return run(load_spec(path), str(path), SIZE_STEPS)  # type: ignore[arg-type]


def _titles(fig: object) -> list[str]:
    return [ax.get_title() for ax in fig.axes]  # type: ignore[attr-defined]


def _drawn(fig: object, title: str) -> list[np.ndarray]:
    """The y data of every line on the panel titled ``title`` and on its twin."""
    (ax,) = [a for a in fig.axes if a.get_title() == title]  # type: ignore[attr-defined]
    twins = [a for a in fig.axes if a is not ax and a.bbox.bounds == ax.bbox.bounds]  # type: ignore[attr-defined]
    return [np.asarray(line.get_ydata()) for a in (ax, *twins) for line in a.get_lines()]


def _has(lines: list[np.ndarray], values: np.ndarray) -> bool:
    return any(y.shape == values.shape and np.allclose(y, values) for y in lines)


def test_a_bank_alone_is_drawn_as_the_bank_with_its_current() -> None:
    design = _design(SHUTTLE)
    check, choice = design.cycle, design.motor
    assert check is not None and choice is not None and choice.motor is not None
    bank = check.result.bank
    assert bank is not None
    fig = plot_cycle(check, choice.motor)
    titles = _titles(fig)
    assert "Battery power and current" not in titles
    assert "Bank power and current" in titles and "Bank voltage against its window" in titles
    lines = _drawn(fig, "Bank power and current")
    assert _has(lines, bank.current[0]) and _has(lines, bank.power[0] / 1000)
    (power,) = [a for a in fig.axes if a.get_title() == "Bank power and current"]
    assert "bank terminals" in power.get_ylabel() and "pack" not in power.get_ylabel()


def test_a_hybrid_draws_the_battery_and_a_row_for_its_bank() -> None:
    design = _design(HYBRID)
    check, choice = design.cycle, design.motor
    assert check is not None and choice is not None and choice.motor is not None
    bank, b = check.result.bank, design.bank
    assert bank is not None and b is not None
    fig = plot_cycle(check, choice.motor)
    titles = _titles(fig)
    assert "Battery power and current" in titles
    assert "State of charge and terminal voltage" in titles
    assert "Bank power and current" in titles
    assert _has(_drawn(fig, "Bank power and current"), bank.current[0])
    voltage = _drawn(fig, "Bank voltage against its window")
    assert _has(voltage, bank.voltage[0])
    # the window's two ends drawn as lines across the run
    for end in (b.window.low, b.window.high):
        assert any(np.allclose(y, end) for y in voltage)


def test_the_hybrid_s_energy_rows_add_up() -> None:
    runner = CliRunner()
    env = {"COLUMNS": "100", "NO_COLOR": "1"}
    result = runner.invoke(app, ["size", str(HYBRID), "--json"], env=env)
    c = json.loads(result.stdout)["cycle"]
    bank = c["bank"]
    # motors in - regen + auxiliary - the bank's capacitance + its ESR heat = at the battery
    net = c["motor_input_wh"] - c["regen_wh"] + c["auxiliary_wh"]
    assert bank["loss_wh"] > 0.5  # the bank's ESR heat, which the rows must show
    at_pack = net - bank["drawn_wh"] + bank["loss_wh"]
    assert at_pack == pytest.approx(c["electrical_wh"], rel=1e-9)
    assert c["electrical_wh"] + c["pack_loss_wh"] == pytest.approx(c["battery_wh"], rel=1e-9)
    text = runner.invoke(app, ["size", str(HYBRID)], env=env).stdout
    row = re.search(r"bank ESR losses\s+([0-9.]+)", text)
    assert row is not None and float(row.group(1)) == pytest.approx(bank["loss_wh"], rel=1e-3)
    assert re.search(r"from the bank's capacitance\s+-?[0-9.]+", text)


def test_a_bank_alone_lists_its_esr_losses_and_its_rows_add_up() -> None:
    runner = CliRunner()
    env = {"COLUMNS": "100", "NO_COLOR": "1"}
    c = json.loads(runner.invoke(app, ["size", str(SHUTTLE), "--json"], env=env).stdout)["cycle"]
    bank = c["bank"]
    # the bank's terminals + its ESR heat = from its capacitance (+ what it could not give)
    assert c["pack_loss_wh"] == pytest.approx(bank["loss_wh"], rel=1e-12) and bank["loss_wh"] > 0
    total = bank["drawn_wh"] + bank["unmet_wh"]
    assert c["electrical_wh"] + c["pack_loss_wh"] == pytest.approx(total, rel=1e-9)
    text = runner.invoke(app, ["size", str(SHUTTLE)], env=env).stdout
    row = re.search(r"bank ESR losses\s+([0-9.]+)", text)
    assert row is not None and float(row.group(1)) == pytest.approx(bank["loss_wh"], rel=1e-3)
    assert "pack internal losses" not in text and "at the bank terminals" in text


def test_the_battery_panel_names_its_power_and_its_current() -> None:
    # a trial: the pack's power and current lay on top of each other with no legend
    pytest.importorskip("matplotlib")
    design = _design(ROOT / "specs" / "city-car.toml")
    check, choice = design.cycle, design.motor
    assert check is not None and choice is not None and choice.motor is not None
    tr = check.result.traces
    assert tr is not None
    fig = plot_cycle(check, choice.motor)
    (ax,) = [a for a in fig.axes if a.get_title() == "Battery power and current"]
    twins = [a for a in fig.axes if a is not ax and a.bbox.bounds == ax.bbox.bounds]
    legends = [a.get_legend() for a in (ax, *twins) if a.get_legend() is not None]
    assert len(legends) == 1
    names = [text.get_text() for text in legends[0].get_texts()]
    assert names == ["battery power", "pack current"]
    lines = _drawn(fig, "Battery power and current")
    assert _has(lines, tr.pack_current[0]) and _has(lines, tr.terminal_power[0] / 1000)
