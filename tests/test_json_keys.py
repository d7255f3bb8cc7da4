"""Every key the JSON reports write is in docs/json-output.md: the reports of every example
spec (size, cycle and demand; a robot's path), walked key by key."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from evcalc.cli import app
from tests.conftest import ROOT

SPECS = sorted((ROOT / "specs").glob("*.toml")) + sorted((ROOT / "specs" / "robots").glob("*.toml"))
DOCS = (ROOT / "docs" / "json-output.md").read_text(encoding="utf-8")
# every name inside a code span: `mass_kg`, `{id, feasible, chosen}`, `cycle.bank`
DOCUMENTED = {name for span in re.findall(r"`([^`]+)`", DOCS) for name in re.findall(r"\w+", span)}


def _keys(value: Any, path: str, found: dict[str, str]) -> None:
    """Each key name under ``value`` with the first path it is found at."""
    if isinstance(value, dict):
        for key, inner in value.items():
            found.setdefault(key, f"{path}.{key}")
            _keys(inner, f"{path}.{key}", found)
    elif isinstance(value, list):
        for inner in value:
            _keys(inner, f"{path}[]", found)


def _is_name(key: str) -> bool:
    """A key of the format's own, not a data label (a cycle's or a rule's id, a unit)."""
    return re.fullmatch(r"[a-z][a-z0-9_]*", key) is not None


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_every_key_of_the_json_reports_is_documented(spec: Path) -> None:
    robot = spec.parent.name == "robots"
    commands = [["path"]] if robot else [["size"], ["cycle"], ["demand"]]
    found: dict[str, str] = {}
    for command in commands:
        result = CliRunner().invoke(app, [*command, str(spec), "--json"])
        assert result.exit_code in (0, 1), result.output
        _keys(json.loads(result.stdout), command[0], found)
    assert len(found) > 40  # the walk reached the nested tables
    missing = {k: p for k, p in found.items() if _is_name(k) and k not in DOCUMENTED}
    assert missing == {}
