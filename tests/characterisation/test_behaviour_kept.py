"""Behaviour kept: every figure ``size --json``, ``check --format json``, ``cycle --json`` and
the README's example sweeps gave when this test was written (``data/``, written by
``capture.py``) is given again, within a part in 10^9, with the same exit status.

Only figures and codes are compared: the sentences (messages, reasons, descriptions) may be
reworded, and new keys may appear; a key that goes, a figure or id that changes, a design that
turns feasible or not, fails. When a change of figures is intended, write ``data/`` again
(``python -m tests.characterisation.capture``) and say in the commit what changed and why.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any

import pytest

from tests.characterisation.capture import DATA, prepare, run, runs

pytestmark = pytest.mark.slow  # about 10 s: 26 runs of evcalc

TEXT = {"spec", "evcalc_version", "message", "reason", "description", "energy_note", "source"}
"""Keys whose values are sentences or paths: not compared."""
COUNTED = {"reasons", "warnings"}
"""Keys holding lists of sentences: only their number is compared."""


def _same(old: Any, new: Any, where: str) -> list[str]:
    """Where ``new`` differs from ``old`` (keys of ``old`` only)."""
    if isinstance(old, dict):
        if not isinstance(new, dict):
            return [f"{where}: a table became {type(new).__name__}"]
        out = []
        for key, value in old.items():
            if key in TEXT:
                continue
            if key not in new:
                out.append(f"{where}.{key}: gone")
            elif key in COUNTED:
                if len(value) != len(new[key]):
                    out.append(f"{where}.{key}: {len(value)} -> {len(new[key])} entries")
            else:
                out += _same(value, new[key], f"{where}.{key}")
        return out
    if isinstance(old, list):
        if not isinstance(new, list) or len(new) != len(old):
            return [f"{where}: a list of {len(old)} became {new!r:.80}"]
        return [
            e
            for i, (a, b) in enumerate(zip(old, new, strict=True))
            for e in _same(a, b, f"{where}[{i}]")
        ]
    if isinstance(old, bool) or old is None or isinstance(old, str):
        return [] if old == new else [f"{where}: {old!r} -> {new!r}"]
    if isinstance(old, int | float):
        if isinstance(new, bool) or not isinstance(new, int | float):
            return [f"{where}: {old!r} -> {new!r}"]
        if math.isclose(old, new, rel_tol=1e-9, abs_tol=1e-9):
            return []
        return [f"{where}: {old!r} -> {new!r}"]
    return [] if old == new else [f"{where}: {old!r} -> {new!r}"]


def _cell(text: str) -> Any:
    if text == "":
        return None
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


def _rows(text: str) -> list[dict[str, Any]]:
    rows = []
    for row in csv.DictReader(io.StringIO(text)):
        cells = {k: _cell(v) for k, v in row.items()}
        cells["reasons"] = [] if not row["reasons"] else [row["reasons"]]  # counted: any or none
        rows.append(cells)
    return rows


@pytest.mark.parametrize("name", [name for name, _ in runs(Path("."))])
def test_the_figures_are_those_evcalc_gave(tmp_path: Path, name: str) -> None:
    prepare(tmp_path)
    args = dict(runs(tmp_path))[name]
    status, text = run(args, tmp_path / name)
    expected_status = int((DATA / f"{name}.status").read_text())
    assert status == expected_status
    before = (DATA / name).read_text()
    if name.endswith(".csv"):
        differences = _same(_rows(before), _rows(text), name)
    else:
        differences = _same(json.loads(before), json.loads(text), name)
    assert not differences, "\n".join(differences[:20])
