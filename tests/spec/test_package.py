"""``evcalc.spec`` as a package: one module per TOML table, every name still imported from
``evcalc.spec`` itself."""

from __future__ import annotations

import importlib

import evcalc.spec
from evcalc.spec import Spec, load_spec
from tests.conftest import ROOT

# the names evcalc and its tests import from evcalc.spec (and the tables' models)
IMPORTED = [
    "CYCLE_NAMES",
    "Powertrain",
    "Spec",
    "StabilityOptions",
    "TrapezoidCycle",
    "Vehicle",
    "load_spec",
    "parse_spec",
    "parse_stability_options",
    "spec_json_schema",
    "with_overrides",
]
TABLES = ["vehicle", "environment", "requirements", "powertrain", "battery", "rules", "catalogue"]


def test_every_name_imported_today_comes_from_evcalc_spec() -> None:
    for name in IMPORTED:
        assert name in evcalc.spec.__all__, name
        assert getattr(evcalc.spec, name) is not None
    for name in evcalc.spec.__all__:  # each export is the object its module defines
        obj = getattr(evcalc.spec, name)
        home = getattr(obj, "__module__", None)
        if home is not None and home.startswith("evcalc.spec."):
            assert getattr(importlib.import_module(home), name) is obj, name


def test_each_table_is_modelled_in_its_own_module() -> None:
    for table in TABLES:
        model = Spec.model_fields[table].annotation
        assert isinstance(model, type)
        assert model.__module__ == f"evcalc.spec.{table}", table
    assert Spec.__module__ == "evcalc.spec.model"


def test_a_spec_read_through_the_package_holds_its_tables_in_si() -> None:
    spec = load_spec(ROOT / "specs" / "city-car.toml")
    assert spec.name == "City car (NEDC paper, Table I)"
    assert spec.vehicle.curb_mass == 1609.0  # "1609 kg"
    assert abs(spec.requirements.top_speed - 120 / 3.6) < 1e-12  # "120 km/h" in m/s
