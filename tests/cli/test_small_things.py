"""Smaller things a first-time user meets: --version, contradictions, every problem at once,
a schema whose bounds match the validators, powers in kW."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evcalc import __version__
from evcalc.cli import app
from tests.conftest import ROOT

runner = CliRunner()


def run(*args: str) -> tuple[int, str, str]:
    result = runner.invoke(app, list(args), env={"COLUMNS": "100", "NO_COLOR": "1"})
    return result.exit_code, result.stdout, result.stderr


def test_version() -> None:
    code, out, _ = run("--version")
    assert code == 0 and out.strip() == f"evcalc {__version__}"


def test_requirements_that_contradict_each_other_are_input_errors(tmp_path: Path) -> None:
    spec = (ROOT / "specs" / "city-car.toml").read_text()
    path = tmp_path / "slow.toml"
    path.write_text(spec.replace('top_speed = "120 km/h"', 'top_speed = "1 km/h"'))
    code, _, err = run("size", str(path))
    assert code == 2
    assert "requirements.grade.speed" in err and "20 km/h" in err and "1 km/h" in err


def test_a_burst_top_speed_below_the_sustained_one_is_an_input_error(tmp_path: Path) -> None:
    spec = (ROOT / "specs" / "city-car.toml").read_text()
    path = tmp_path / "burst.toml"
    path.write_text(
        spec.replace(
            'top_speed = "120 km/h"', 'top_speed = "120 km/h"\nburst_top_speed = "90 km/h"'
        )
    )
    code, out, err = run("size", str(path))
    assert code == 2 and "Traceback" not in out + err
    assert "requirements.burst_top_speed" in err and "90 km/h" in err and "120 km/h" in err
    # a 0-to-v target above the sustained top speed is fine when a burst reaches it ...
    path.write_text(
        spec.replace(
            'top_speed = "120 km/h"', 'top_speed = "90 km/h"\nburst_top_speed = "120 km/h"'
        )
    )
    code, _, err = run("demand", str(path))
    assert code in (0, 1), err
    # ... but a climb is sustained: its speed may not exceed the sustained top speed
    path.write_text(
        spec.replace(
            'top_speed = "120 km/h"', 'top_speed = "15 km/h"\nburst_top_speed = "120 km/h"'
        )
    )
    code, _, err = run("demand", str(path))
    assert code == 2 and "requirements.grade.speed" in err and "15 km/h" in err


def test_every_problem_of_a_spec_is_reported_at_once(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(
        '[vehicle]\nlayout = "four-wheeler"\ncurb_mass = "-5 kg"\nwheelbase = 2\n'
        "cg_to_front_axle = 1\ncg_height = -1\ntrack = 1\nwheel_radius = 0.3\n"
        'frontal_area = 2\ndrag_coefficient = 0.3\nrolling_resistance = 0.01\ncolour = "red"\n'
        '[requirements]\ntop_speed = "10 kg"\n'
    )
    code, _, err = run("size", str(path))
    assert code == 2 and "Traceback" not in err
    for key in (
        "vehicle.colour",
        "vehicle.curb_mass",
        "vehicle.cg_height",
        "requirements.top_speed",
    ):
        assert key in err
    assert err.count("also ") == 3


def test_the_schema_states_the_validators_bounds() -> None:
    code, out, _ = run("schema")
    vehicle = json.loads(out)["$defs"]["Vehicle"]["properties"]
    factor = vehicle["rotating_mass_factor"]
    assert factor["anyOf"][0]["minimum"] == 1
    assert "at least 1" in factor["description"]  # not the generic "e.g. 0.9"
    assert "estimated 1.03 applies" in factor["description"]  # not only the 1.0 default
    assert vehicle["curb_mass"]["anyOf"][0]["exclusiveMinimum"] == 0
    # optional beside a coastdown: the number's bounds one level down, beside null
    rolling = vehicle["rolling_resistance"]["anyOf"]
    assert rolling[0]["anyOf"][0]["exclusiveMaximum"] == 1 and rolling[1] == {"type": "null"}


def test_catalogue_errors_show_powers_in_kw(tmp_path: Path) -> None:
    motors = tmp_path / "m.toml"
    motors.write_text(
        '[[motor]]\nid = "x"\nname = "x"\ntype = "pmsm"\nvoltage = "400 V"\n'
        'rated_power = "15 kW"\npeak_power = "10 kW"\nrated_torque = "50 N m"\n'
        'peak_torque = "100 N m"\nbase_speed = "3000 rpm"\nmax_speed = "9000 rpm"\n'
        'mass = "30 kg"\nefficiency = 0.9\nsource = "test"\n'
    )
    code, _, err = run("motors", "list", "--catalogue", str(motors))
    assert code == 2
    assert "motor[0].peak_power" in err and "15 kW" in err and "e+04" not in err


def test_toml_syntax_errors_name_the_key_and_line_not_the_text(tmp_path: Path) -> None:
    spec = (ROOT / "specs" / "city-car.toml").read_text()
    twice = tmp_path / "twice.toml"
    twice.write_text(spec.replace('payload = "350 kg"', 'payload = "350 kg"\npayload = "400 kg"'))
    code, _, err = run("size", str(twice))
    line = (
        spec.splitlines().index(next(x for x in spec.splitlines() if x.startswith("payload"))) + 2
    )
    assert code == 2
    assert "vehicle.payload" in err and "set twice" in err and f"line {line}" in err
    assert "400 kg" not in err
    bare = tmp_path / "bare.toml"
    bare.write_text(spec.replace('layout = "four-wheeler"', "layout = four-wheeler"))
    code, _, err = run("size", str(bare))
    assert code == 2 and "vehicle.layout" in err and "four-wheeler" not in err


def test_shell_completion_is_there_when_asked_for() -> None:
    import os
    import subprocess
    import sys

    evcalc = str(Path(sys.executable).with_name("evcalc"))
    done = subprocess.run(
        [evcalc],
        capture_output=True,
        text=True,
        env={
            **os.environ,
            "_EVCALC_COMPLETE": "complete_bash",
            "COMP_WORDS": "evcalc cy",
            "COMP_CWORD": "1",
        },
    )
    assert done.stdout.split() == ["cycle", "cycles"]
    # typer finds the shell from the parent process: run it from bash, as a user does (a
    # second command keeps bash from exec'ing the first in its own place, which would leave
    # the test runner as the parent)
    shown = subprocess.run(
        ["bash", "-c", f"{evcalc} --show-completion; exit $?"], capture_output=True, text=True
    )
    assert "_evcalc_completion" in shown.stdout


@pytest.mark.parametrize(
    "command",
    [
        ["size"],
        ["demand"],
        ["pack"],
        ["cycle"],
        ["cycles"],
        ["check"],
        ["sweep"],
        ["rollover"],
        ["init"],
        ["schema"],
        ["motors", "list"],
        ["motors", "show"],
        ["cells", "list"],
        ["cells", "show"],
    ],
)
def test_every_command_says_what_it_does_with_an_example(command: list[str]) -> None:
    code, out, _ = run(*command, "--help")
    assert code == 0
    example = [line for line in out.splitlines() if "Example: evcalc" in line]
    assert example and command[0] in example[0]


def test_a_feasible_verdict_counts_the_warnings_the_report_shows() -> None:
    # the warnings (severity "warning" in --json) are printed as "Warning:" lines, and the
    # verdict counts them: a "Feasible" that rests on an assumption says so where it is read
    import re

    spec = str(ROOT / "specs" / "city-car.toml")
    code, out, _ = run("size", spec)
    assert code == 0
    shown = [line for line in out.splitlines() if line.startswith("Warning: ")]
    verdict = re.search(r"Feasible: every requirement is met by the design above, with (\d+)", out)
    assert verdict is not None and int(verdict.group(1)) == len(shown) >= 1
    assert any("battery.curb_pack_mass" in line for line in out.replace("\n  ", " ").split("\n"))
    code, js, _ = run("size", spec, "--json")
    warned = [f for f in json.loads(js)["findings"] if f["severity"] == "warning"]
    assert len(warned) == len(shown)
