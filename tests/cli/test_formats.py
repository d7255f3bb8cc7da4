"""``--format``: one option over one registry of renderers in every command that prints a
report; ``--json`` the same as ``--format json``; a format a command does not take is a usage
error that lists the ones it does."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evcalc.cli import app
from evcalc.report.formats import CHECK_FORMATS, RENDERERS, REPORT_FORMATS
from tests.conftest import ROOT

runner = CliRunner()
TRIKE = str(ROOT / "specs" / "delivery-trike.toml")
SCOOTER = str(ROOT / "specs" / "e-scooter.toml")
GEOMETRY = [
    "--layout",
    "three-wheeler-delta",
    "--wheelbase",
    "1.9 m",
    "--cg-to-front-axle",
    "1.2 m",
    "--cg-height",
    "0.75 m",
    "--track",
    "1.1 m",
]

# every command that prints a report, on a real spec or the built-in data
COMMANDS = {
    "size": ["size", SCOOTER],
    "demand": ["demand", TRIKE],
    "pack": ["pack", TRIKE, "--voltage", "48 V"],
    "cycle": ["cycle", SCOOTER],
    "rollover": ["rollover", TRIKE],
    "rollover-options": ["rollover", *GEOMETRY],
    "cycles": ["cycles", "wltc3b", "nedc"],
    "motors-list": ["motors", "list", "--max-power", "2 kW"],
    "motors-show": ["motors", "show", "ato-bldc-750r3"],
    "cells-list": ["cells", "list", "--chemistry", "LFP"],
    "cells-show": ["cells", "show", "samsung-inr18650-25r"],
    "check": ["check", SCOOTER, TRIKE],
}


def run(*args: str) -> tuple[int, str, str]:
    result = runner.invoke(app, list(args), env={"COLUMNS": "100", "NO_COLOR": "1"})
    return result.exit_code, result.stdout, result.stderr


def test_the_registry_holds_each_format_once() -> None:
    assert list(RENDERERS) == ["text", "json", "junit", "github", "markdown"]
    assert all(renderer.name == name for name, renderer in RENDERERS.items())
    assert REPORT_FORMATS == ("text", "json")
    assert CHECK_FORMATS == tuple(RENDERERS)


@pytest.mark.parametrize("args", COMMANDS.values(), ids=COMMANDS.keys())
def test_json_is_the_same_as_format_json_and_text_is_the_default(args: list[str]) -> None:
    default = run(*args)
    assert default[0] in (0, 1), default[2]
    assert run(*args, "--format", "text") == default
    as_json = run(*args, "--json")
    assert run(*args, "--format", "json") == as_json
    assert as_json[0] == default[0]
    json.loads(as_json[1])  # JSON, where the text report is not
    with pytest.raises(json.JSONDecodeError):
        json.loads(default[1])


def test_the_sweep_takes_format_too(tmp_path: Path) -> None:
    args = [
        "sweep",
        SCOOTER,
        "--vary",
        "battery.parallel=4:6:1",
        "--fix-sized",
        "--pareto",
        "mass,energy",
        "-o",
        str(tmp_path / "rows.csv"),
    ]
    code, text, _ = run(*args)
    assert code == 0 and text.startswith("Pareto front over ")
    assert run(*args, "--format", "text")[1].split("\n")[:4] == text.split("\n")[:4]
    by_option = json.loads(run(*args, "--format", "json")[1])
    by_flag = json.loads(run(*args, "--json")[1])
    for data in (by_option, by_flag):
        del data["seconds"]  # the only figure a rerun changes
    assert by_option == by_flag
    assert by_option["designs"] == 3 and len(by_option["front"]) >= 1


@pytest.mark.parametrize("args", COMMANDS.values(), ids=COMMANDS.keys())
def test_an_unknown_format_is_a_usage_error_listing_the_choices(args: list[str]) -> None:
    code, out, err = run(*args, "--format", "yaml")
    choices = CHECK_FORMATS if args[0] == "check" else REPORT_FORMATS
    assert code == 2 and out == ""
    assert f'--format: given "yaml"; expected one of {", ".join(choices)}' in err


def test_the_ci_formats_are_checks_alone() -> None:
    code, _, err = run("size", SCOOTER, "--format", "junit")
    assert code == 2
    assert 'given "junit"; expected one of text, json (junit is a format of evcalc check)' in err
    code, out, _ = run("check", SCOOTER, "--format", "junit")
    assert code == 0 and out.startswith("<?xml")


def test_json_beside_another_format_is_a_usage_error() -> None:
    code, out, err = run("demand", TRIKE, "--json", "--format", "text")
    assert code == 2 and out == ""
    assert '--json is --format json; given also --format "text"' in err
    code, _, _ = run("demand", TRIKE, "--json", "--format", "json")
    assert code == 0


def test_the_cells_format_filter_is_cell_format() -> None:
    code, _, err = run("cells", "list", "--format", "21700")
    assert code == 2 and "(cells of a format: --cell-format 21700)" in err
    code, out, _ = run("cells", "list", "--cell-format", "21700", "--json")
    cells = json.loads(out)
    assert code == 0 and cells and {c["format"] for c in cells} == {"21700"}


def test_format_json_to_a_file(tmp_path: Path) -> None:
    target = tmp_path / "demand.json"
    code, out, _ = run("demand", TRIKE, "--format", "json", "--output", str(target))
    assert code == 0 and out == ""
    assert target.read_text() == run("demand", TRIKE, "--json")[1]


@pytest.mark.parametrize(
    "command",
    [
        ["size"],
        ["demand"],
        ["pack"],
        ["cycle"],
        ["rollover"],
        ["cycles"],
        ["check"],
        ["sweep"],
        ["motors", "list"],
        ["motors", "show"],
        ["cells", "list"],
        ["cells", "show"],
    ],
    ids=" ".join,
)
def test_help_shows_format_and_its_json_alias(command: list[str]) -> None:
    code, out, _ = run(*command, "--help")
    assert code == 0
    choices = "text (the default) | json"
    if command == ["check"]:
        choices += " | junit | github (workflow annotations) | markdown"
    assert "--format FORMAT" in out and "--json" in out
    assert f"{choices}." in " ".join(out.split())
    assert "The same as --format json" in out
