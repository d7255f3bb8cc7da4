"""A spec that fixes its motor, ratio and pack is a design to analyse, not only to size
(issue 18, deliver 1): `evcalc cycle` and `size`'s cycle step drive it whatever the sizing
verdicts say; what it misses is named beside the cycle's figures."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.sweep.helpers import FIXED, invoke, write_spec

# the city car as sized, with a 20 kW motor in place of its own (the issue's "1200 kg car with
# a fixed 20 kW motor gets no US06 check at all"): HPEVS AC-20, geared for 120 km/h at its
# maximum speed, too slow to launch and to climb
SMALL = FIXED | {
    "powertrain.motor": '"hpevs-ac-20"',
    "powertrain.gear_ratio": "6.0",
    "requirements.cycle": '"us06"',
}


def test_cycle_drives_a_fixed_design_that_misses_its_requirements(tmp_path: Path) -> None:
    spec = write_spec(tmp_path, "small", SMALL)
    code, out, err = invoke("cycle", str(spec), "--json")
    assert code == 1, err
    data = json.loads(out)
    assert data["feasible"] is False
    cycle = data["cycle"]
    # driven: energies and range of the speed it really drives, which falls behind US06
    assert cycle["name"] == "us06"
    assert cycle["battery_wh_per_km"] > 0 and cycle["range_km"] > 0
    assert 0 < cycle["distance_m"] < 12887.5
    kinds = {v["kind"] for v in cycle["violations"]}
    assert {"motor_torque", "trace"} <= kinds
    codes = [f["code"] for f in data["findings"] if f["severity"] == "violation"]
    assert "motor.none-feasible" not in codes
    assert "motor.as-built" in codes and "motor.acceleration-time" in codes
    (as_built,) = [f for f in data["findings"] if f["code"] == "motor.as-built"]
    assert as_built["facts"]["motor"] == "hpevs-ac-20"
    assert as_built["key"] == "powertrain.gear_ratio" and as_built["line"] is not None
    # the reasons name what the design misses, not catalogue advice
    assert data["reasons"] and not any("--catalogue" in r for r in data["reasons"])


def test_size_reports_the_fixed_design_with_its_pack_and_cycle(tmp_path: Path) -> None:
    spec = write_spec(tmp_path, "small", SMALL)
    code, out, err = invoke("size", str(spec), "--json")
    assert code == 1, err
    data = json.loads(out)
    assert data["motor"]["id"] == "hpevs-ac-20"
    assert data["gear"]["ratio"] == 6.0
    assert (data["pack"]["series"], data["pack"]["parallel"]) == (100, 30)
    assert data["cycle"] is not None and data["cycle"]["battery_wh_per_km"] > 0
    # the same as `evcalc cycle`'s figures
    code, out, _ = invoke("cycle", str(spec), "--json")
    again = json.loads(out)["cycle"]["battery_wh_per_km"]
    assert again == pytest.approx(data["cycle"]["battery_wh_per_km"], rel=1e-12)


def test_the_mass_names_the_motor_rotors_counted_or_not(tmp_path: Path) -> None:
    """A user trial found the motor's rotor inertia left out without a word where the entry
    gives none: the mass says the rotors' share, n J i^2 / r^2 at the ratio, or that it is not
    counted (``rotors_kg`` null)."""
    radius = 0.3  # specs/city-car.toml's wheel_radius
    rotor = write_spec(
        tmp_path,
        "rotor",
        FIXED | {"powertrain.motor": '"emrax-228-hv"', "powertrain.gear_ratio": "4.0"},
    )
    code, out, err = invoke("size", str(rotor), "--json")
    assert code in (0, 1), err
    # EMRAX 228 HV: 0.0252 kg m^2 (its catalogue entry), one motor through 4 : 1
    assert json.loads(out)["mass"]["rotors_kg"] == pytest.approx(0.0252 * 4.0**2 / radius**2)
    code, out, err = invoke("size", str(rotor))
    assert "motor rotors at the ratio (J i^2 / r^2), added to it" in out
    unknown = write_spec(tmp_path, "unknown", FIXED)  # vw-app310: no rotor_inertia given
    code, out, err = invoke("size", str(unknown), "--json")
    assert code in (0, 1), err
    assert json.loads(out)["mass"]["rotors_kg"] is None
    code, out, err = invoke("size", str(unknown))
    assert "motor rotors (J i^2 / r^2): not counted, the entry gives no rotor_inertia" in out


def test_a_fixed_pack_short_of_regen_strings_says_on_what_it_was_judged(tmp_path: Path) -> None:
    """A user trial read "regen current needs 2 in parallel" under a cycle that found no
    violation: the pack step judges the peak regeneration of the spec's own cycle at the
    nominal voltage, and now says so, with the figures its count follows from."""
    spec = write_spec(tmp_path, "regen", FIXED | {"battery.parallel": "2"})
    code, out, err = invoke("size", str(spec), "--json")
    assert code == 1, err
    data = json.loads(out)
    (found,) = [f for f in data["findings"] if f["code"] == "pack.regen-current"]
    facts = found["facts"]
    pack = data["pack"]
    assert facts["cycle"] == "nedc"  # the city car's requirements.cycle
    assert facts["power"] == pytest.approx(pack["regen_power_w"])
    assert facts["voltage"] == pytest.approx(pack["voltage_nominal_v"])
    assert facts["current"] == pytest.approx(facts["power"] / facts["voltage"])
    # strings: the current over what one string of the cell takes, rounded up
    assert found["limit"] == math.ceil(facts["current"] / facts["cell_limit"])
    assert found["value"] == 2
    assert (
        f"regen current needs {found['limit']:.0f} in parallel, the spec fixes 2: "
        f"{facts['current']:.4g} A fed back at the peak regeneration on nedc" in found["message"]
    )
    assert f"at the nominal {facts['voltage']:.4g} V" in found["message"]


def test_a_single_string_no_need_binds_is_said_so() -> None:
    """A user trial's i3 took 115s1p of 94 Ah cells, "set by energy", where one string held
    twice the energy needed: the series count set it. A count of one that no need asks more
    of is "one string meets every need" (the city car's candidate packs of large cells)."""
    code, out, err = invoke("size", str(ROOT / "specs" / "city-car.toml"), "--json")
    assert code == 0, err
    candidates = json.loads(out)["pack"]["candidates"]
    single = [c for c in candidates if c["parallel"] == 1]
    assert single, "the city car's catalogue has cells of which one string suffices"
    assert {c["limited_by"] for c in single} == {"one string meets every need"}
    assert all(
        c["limited_by"] != "one string meets every need"
        for c in candidates
        if c["parallel"] and c["parallel"] > 1
    )
