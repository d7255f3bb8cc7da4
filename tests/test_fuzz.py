"""Bad input, everywhere: hypothesis generates specs, catalogue files, cycle CSVs, sweep files
and command lines for every command; each run must end with exit 0, 1 or 2, never a traceback,
and every exit 2 must name the file and the key, row or option at fault.

The starting points are the valid specs of specs/ (and the starter specs of ``evcalc init``), the
built-in catalogue's entries and the sweep files of sweeps/. They are mutated (keys deleted,
values of the wrong type, unit or size, NaN and infinity, unknown keys), broken as text
(duplicated keys and tables, truncated, stray characters, bytes that are not UTF-8), or varied
within reason and sized. Runs are in process (in typer's CliRunner isolation, on the command
built once), with numpy's RuntimeWarning raised as an error; a few run in a subprocess under
``-W error::RuntimeWarning``. Most cases fail at validation in a fraction of a millisecond; a
small share runs the whole pipeline.

``bench/fuzz.py`` runs the same tests with ``EVCALC_FUZZ_SCALE`` (20 there) times the examples,
collecting what fails instead of stopping at the first, and prints what ran and what it found.
"""

from __future__ import annotations

import atexit
import contextlib
import copy
import datetime as dt
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import traceback
import warnings
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
import typer
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from evcalc.cli import app
from evcalc.text import printable
from evcalc.units import unit_names

pytestmark = pytest.mark.fuzz  # property-based fuzzing, about 40 s

ROOT = Path(__file__).resolve().parent.parent
SCALE = float(os.environ.get("EVCALC_FUZZ_SCALE", "1"))
FOUND: list[str] | None = None
"""When a list (bench/fuzz.py), failures are appended to it instead of raised."""
STATS: Counter[tuple[str, int]] = Counter()
"""Runs per (test, exit code), for bench/fuzz.py."""

# built once: CliRunner.invoke builds it again on every run (15 ms, more than most cases take)
COMMAND = typer.main.get_command(app)
RUNNER = CliRunner()
ENV = {"NO_COLOR": "1", "COLUMNS": "100", "TERM": "dumb"}
WORK = Path(tempfile.mkdtemp(prefix="evcalc-fuzz-"))
atexit.register(shutil.rmtree, WORK, ignore_errors=True)


def examples(n: int) -> int:
    return max(1, round(n * SCALE))


def fuzz(n: int) -> Callable[[Callable[..., None]], Callable[..., None]]:
    """Hypothesis settings of a fuzz test: ``n`` examples (times the scale), no deadline; the
    same examples on every CI run (a red build is then a change, not luck), fresh ones in
    the bench's larger runs."""
    return settings(
        max_examples=examples(n),
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
        database=None,
        derandomize=SCALE == 1,
    )


# ---------------------------------------------------------------------------------------------
# TOML text from Python values (the inputs are parsed, mutated and written back)

_BARE = re.compile(r"[A-Za-z0-9_-]+")


def toml_string(text: str) -> str:
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def toml_key(key: object) -> str:
    text = str(key)
    return text if _BARE.fullmatch(text) else toml_string(text)


def toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return toml_string(value)
    if isinstance(value, dt.date | dt.time):
        return value.isoformat()
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        items = ", ".join(f"{toml_key(k)} = {toml_value(v)}" for k, v in value.items())
        return "{ " + items + " }" if items else "{}"
    raise TypeError(f"no TOML for {value!r}")


def toml_dumps(doc: dict[str, Any]) -> str:
    """A TOML document: top-level values, then one [table] per table and [[array]] entries."""
    lines: list[str] = []
    tables: list[tuple[str, dict[str, Any]]] = []
    arrays: list[tuple[str, list[dict[str, Any]]]] = []
    for key, value in doc.items():
        if isinstance(value, dict):
            tables.append((key, value))
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            arrays.append((key, value))
        else:
            lines.append(f"{toml_key(key)} = {toml_value(value)}")
    for key, table in tables:
        lines.append(f"\n[{toml_key(key)}]")
        lines.extend(f"{toml_key(k)} = {toml_value(v)}" for k, v in table.items())
    for key, entries in arrays:
        for entry in entries:
            lines.append(f"\n[[{toml_key(key)}]]")
            lines.extend(f"{toml_key(k)} = {toml_value(v)}" for k, v in entry.items())
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# Starting points


def _starters() -> dict[str, str]:
    import evcalc.starter as starter

    layouts = getattr(starter, "LAYOUTS", None)
    make = getattr(starter, "starter_spec", None)
    if layouts is None or make is None:
        return {"starter": starter.STARTER_SPEC}
    # a robot's starter is sized on its path (tests/cli/test_init.py, test_check_robot.py):
    # demand, rollover, pack and cycle refuse its layout by design, naming vehicle.layout
    from evcalc.spec.vehicle import ROBOT_LAYOUTS

    return {f"starter-{layout}": make(layout) for layout in layouts if layout not in ROBOT_LAYOUTS}


SPEC_TEXTS: dict[str, str] = {
    **{p.stem: p.read_text(encoding="utf-8") for p in sorted((ROOT / "specs").glob("*.toml"))},
    **_starters(),
}
SPECS: dict[str, dict[str, Any]] = {k: tomllib.loads(v) for k, v in SPEC_TEXTS.items()}
# the cheapest to size, for the cases that run the whole pipeline
QUICK_SPECS = [name for name in ("van", "e-scooter", "motorcycle") if name in SPECS]


def _entries(table: str) -> list[dict[str, Any]]:
    from evcalc.catalogue.loader import builtin_files

    found = []
    for path in builtin_files():
        found.extend(tomllib.loads(path.read_text(encoding="utf-8")).get(table, []))
    return found


MOTORS = _entries("motor")
CELLS = _entries("cell")
MOTOR_IDS = [m["id"] for m in MOTORS]
CELL_IDS = [c["id"] for c in CELLS]
SWEEP_FILES = sorted((ROOT / "sweeps").glob("*.toml"))

KINDS = (
    "mass length speed acceleration time power force force_per_speed force_per_speed2 torque "
    "angular_speed voltage current "
    "charge energy resistance area density inertia torque_constant angle slope"
).split()
UNITS = sorted({u for kind in KINDS for u in unit_names(kind)})
UNITS_NO_SPACE = {u.replace(" ", "") for u in UNITS}
JUNK_UNITS = ["furlong", "kg/s", "m/s/s", "%%", "N*m*m", "° C", "µm", "KG", "1", "m/s^3", "e3"]

# ---------------------------------------------------------------------------------------------
# Values

# what a quantity is scaled by: zero, negative, tiny and huge, and slips of a unit or two
FACTORS = [0.0, -1.0, -1e-9, 1e-300, 1e-12, 1e-6, 1e-3, 0.1, 0.5, 2.0, 10.0, 1e3, 1e6, 1e12, 1e300]
SPECIAL_NUMBERS = [0, -0.0, 1, -1, 5e-324, 1e-300, 1e-9, 1e9, 1e15, 1e300, 1.7976931348623157e308]
numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(2**63), 2**63 - 1),
    st.sampled_from(SPECIAL_NUMBERS),
)
# numbers as text that float() or TOML read differently, or not at all
NUMBER_TEXTS = "1e999 -1e999 .5 5. 1e-400 nan inf -0 +3 1,5 ½ 0x10 1_000".split()
number_texts = st.one_of(
    numbers.map(lambda n: repr(n) if isinstance(n, float) else str(n)),
    st.sampled_from(NUMBER_TEXTS),
)
quantities = st.builds(
    lambda n, space, unit: f"{n}{space}{unit}",
    number_texts,
    st.sampled_from([" ", "", "  "]),
    st.sampled_from(UNITS + JUNK_UNITS),
)
texts = st.text(
    alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
    max_size=12,
)
WORDS = ["auto", "", " ", "catalogue", "none", "null", "true", "front", "all", "wltc3b", "x.csv"]
scalars = st.one_of(
    st.booleans(),
    numbers,
    quantities,
    texts,
    st.sampled_from(WORDS),
    st.dates(),
    st.datetimes(),
    st.times(),
)
junk = st.one_of(
    scalars,
    st.lists(scalars, max_size=3),
    st.dictionaries(st.sampled_from(["a", "to", "speed", "x y", "trapezoid"]), scalars, max_size=2),
)
NONFINITE = [math.nan, math.inf, -math.inf, "1e999 kg", "-1e999 m", "1e999", "1e400 km/h"]

# ---------------------------------------------------------------------------------------------
# Mutations of parsed TOML documents

Path_ = tuple[str | int, ...]


def key_paths(node: object, prefix: Path_ = ()) -> list[Path_]:
    """Every key (and list index) of a document, tables and their contents alike."""
    items: Sequence[tuple[str | int, object]]
    if isinstance(node, dict):
        items = list(node.items())
    elif isinstance(node, list):
        items = list(enumerate(node))
    else:
        return []
    found: list[Path_] = []
    for key, value in items:
        found.append((*prefix, key))
        found.extend(key_paths(value, (*prefix, key)))
    return found


def get_at(doc: Any, path: Path_) -> Any:
    for part in path:
        doc = doc[part]
    return doc


def set_at(doc: Any, path: Path_, value: object) -> None:
    get_at(doc, path[:-1])[path[-1]] = value


def delete_at(doc: Any, path: Path_) -> None:
    del get_at(doc, path[:-1])[path[-1]]


def dotted(path: Sequence[str | int]) -> str:
    return ".".join(str(p) for p in path)


_NUMBER_AND_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def scaled(value: object, factor: float) -> object | None:
    """The value times a factor, its unit kept; None when it is not a quantity."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        with contextlib.suppress(OverflowError):
            return float(value) * factor
        return None
    if isinstance(value, str):
        found = _NUMBER_AND_UNIT.match(value)
        if found:
            number = float(found.group(1)) * factor
            unit = found.group(2)
            return f"{number!r} {unit}".strip() if unit else repr(number)
    return None


def _value_at(doc: Any, path: Path_) -> object:
    try:
        return get_at(doc, path)
    except (KeyError, IndexError, TypeError):
        return None


def _is_quantity(value: object) -> bool:
    """A number, or a number with one of evcalc's units: a quantity field's value."""
    if isinstance(value, bool):
        return False
    if isinstance(value, int | float):
        return True
    found = _NUMBER_AND_UNIT.match(value) if isinstance(value, str) else None
    return bool(found and found.group(2).replace(" ", "") in UNITS_NO_SPACE)


def typo(key: str, how: int) -> str:
    """A near miss of a key: last letter dropped, a letter doubled, an s added, capitalised."""
    if how == 0 and len(key) > 3:
        return key[:-1]
    if how == 1 and key:
        return key[0] + key
    if how == 2:
        return key.upper() if key.lower() == key else key.lower()
    return key + "s"


@dataclass
class Mutation:
    kind: str
    path: Path_
    value: object = None

    def __str__(self) -> str:
        shown = "" if self.kind == "delete" else f" = {self.value!r}"
        return f"{self.kind} {dotted(self.path)}{shown}"


MUTATION_KINDS = "delete junk scale scale unit nonfinite unknown retype swap".split()
# mutations whose result must be refused, and the key the error must name
MUST_FAIL = {"nonfinite", "unknown"}


@st.composite
def mutations(draw: st.DrawFn, doc: dict[str, Any], count: int) -> list[Mutation]:
    """Apply ``count`` random mutations to ``doc`` (in place); return what was done."""
    original = copy.deepcopy(doc)
    done: list[Mutation] = []
    for _ in range(count):
        paths = key_paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        old = get_at(doc, path)
        kind = draw(st.sampled_from(MUTATION_KINDS))
        if kind == "delete":
            delete_at(doc, path)
            done.append(Mutation(kind, path))
            continue
        if kind == "unknown":
            parent_path = path[:-1]
            parent = get_at(doc, parent_path)
            if isinstance(parent, dict):
                name = draw(
                    st.one_of(
                        st.builds(typo, st.just(str(path[-1])), st.integers(0, 3)),
                        st.sampled_from(["fuzz_key", "colour", "x-y", "speeds", "limit"]),
                    )
                )
                if name in parent or name.replace("-", "_") in parent:
                    continue
                parent[name] = draw(scalars)
                done.append(Mutation(kind, (*parent_path, name), parent[name]))
                continue
            kind = "junk"
        if kind == "scale":
            new = scaled(old, draw(st.sampled_from(FACTORS)))
            if new is None:
                kind, new = "junk", draw(junk)
        elif kind == "unit":
            found = _NUMBER_AND_UNIT.match(old) if isinstance(old, str) else None
            unit = draw(st.sampled_from(UNITS + JUNK_UNITS))
            if found:
                new = f"{found.group(1)} {unit}"
            elif isinstance(old, int | float) and not isinstance(old, bool):
                new = f"{old!r} {unit}"
            else:
                kind, new = "junk", draw(junk)
        elif kind == "nonfinite":
            new = draw(st.sampled_from(NONFINITE))
            if not isinstance(new, float) and not _is_quantity(_value_at(original, path)):
                kind = "junk"  # "1e999 kg" is a fine name, maker or format ("18650")
        elif kind == "retype":
            new = draw(
                st.sampled_from(
                    [[old], {"value": old}, str(old), 1, [], {}]
                    if not isinstance(old, dict | list)
                    else ["table", 1.5, True, list(old.values()) if isinstance(old, dict) else {}]
                )
            )
        elif kind == "swap":
            other = draw(st.sampled_from(paths))
            new = copy.deepcopy(get_at(doc, other))
        else:
            new = draw(junk)
        set_at(doc, path, new)
        done.append(Mutation(kind, path, new))
    return done


# ---------------------------------------------------------------------------------------------
# Running and judging


@dataclass
class Case:
    """What a test ran: the arguments, the files it wrote and what it did to them."""

    label: str
    args: list[str]
    files: dict[str, str] = field(default_factory=dict)
    mutations: list[Mutation] = field(default_factory=list)
    code: int = -1
    stdout: str = ""
    stderr: str = ""

    def describe(self) -> str:
        parts = [f"{self.label}: evcalc {' '.join(repr(a) if ' ' in a else a for a in self.args)}"]
        parts += [f"  mutation: {m}" for m in self.mutations]
        for name, text in self.files.items():
            shown = text if len(text) < 4000 else text[:4000] + "\n..."
            parts.append(f"--- {name} ---\n{shown}")
        parts.append(f"--- exit {self.code}; stdout ---\n{self.stdout[-3000:]}")
        parts.append(f"--- stderr ---\n{self.stderr[-3000:]}")
        return "\n".join(parts)


# Failures in code other engineers own, reported to them with the input: tolerated here (and
# counted, bench/fuzz.py prints them) until fixed there. (what, pattern in the failure text)
KNOWN: list[tuple[str, re.Pattern[str]]] = []
KNOWN_SEEN: Counter[str] = Counter()


def fail(case: Case, why: str) -> None:
    text = f"{why}\n{case.describe()}"
    known = next((what for what, pattern in KNOWN if pattern.search(text)), None)
    if known is not None:
        KNOWN_SEEN[known] += 1
        return
    if FOUND is not None:
        FOUND.append(text)
        return
    raise AssertionError(text)


_NONFINITE_TEXT = re.compile(r"(?<![\w.])[-+]?(nan|inf|infinity)(?![\w])", re.IGNORECASE)


def _no_nan(text: str) -> None:
    raise ValueError(f"{text} in the JSON")


def _run(args: list[str]) -> tuple[int, BaseException | None, str, str, str]:
    """``evcalc *args`` as CliRunner.invoke runs it, on the command built once: exit code, the
    exception that escaped (not SystemExit), its traceback, stdout and stderr."""
    code, exception, trace = 0, None, ""
    with RUNNER.isolation(env=ENV) as (stdout, stderr, _):
        try:
            COMMAND.main(args=args, prog_name="evcalc")
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except Exception as exc:  # what the user would see as a traceback
            code, exception, trace = 1, exc, traceback.format_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            out, err = stdout.getvalue(), stderr.getvalue()
    return code, exception, trace, out.decode(errors="replace"), err.decode(errors="replace")


def invoke(case: Case, folder: Path | None = None) -> Case:
    """Run ``evcalc *case.args`` in process and judge what any run must satisfy."""
    with contextlib.chdir(folder) if folder else contextlib.nullcontext():
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            code, exception, trace, out, err = _run(case.args)
    case.code, case.stdout, case.stderr = code, out, err
    STATS[(case.label, case.code)] += 1
    if exception is not None:
        fail(case, f"raised {type(exception).__name__} (a traceback):\n{trace}")
        return case
    if case.code not in (0, 1, 2):
        fail(case, f"exit {case.code}; expected 0, 1 or 2")
    if "Traceback" in case.stdout + case.stderr:
        fail(case, "a traceback in the output")
    echoed = any(  # the user's own text, shown back (a name "nan")
        isinstance(m.value, str) and re.search("nan|inf", m.value, re.IGNORECASE)
        for m in case.mutations
    )
    if case.code in (0, 1) and not echoed:
        shown = _NONFINITE_TEXT.search(case.stdout)
        if shown:
            fail(case, f"{shown.group(0)!r} in the output")
        if "--json" in case.args and not {"-o", "--output"} & set(case.args) and case.stdout:
            try:
                json.loads(case.stdout, parse_constant=_no_nan)
            except ValueError as exc:
                fail(case, f"--json printed no valid JSON: {exc}")
    if case.code == 2 and not (is_check(case) and re.search(r": error:\s", case.stdout)):
        if not case.stderr.strip():
            fail(case, "exit 2 with nothing on stderr")
        elif not re.match(r"evcalc: error: |Usage: ", case.stderr):
            fail(case, "exit 2 without an error message")
    return case


def is_check(case: Case) -> bool:
    """Whether the run is ``evcalc check``, which reports bad specs in its report."""
    return [a for a in case.args if a != "--"][:1] == ["check"]


# energies and figures that cannot be negative, whatever the design [key: (section, keys)]
NOT_NEGATIVE = {
    "mass": ("curb_kg", "payload_kg", "pack_kg", "total_kg", "effective_kg"),
    "pack": ("series", "parallel", "cells", "energy_wh", "usable_energy_wh", "mass_kg"),
    "cycle": (
        "duration_s",
        "distance_m",
        "drag_wh",
        "rolling_wh",
        "friction_brake_wh",
        "drivetrain_loss_wh",
        "undelivered_wh",
        "motor_loss_wh",
        "motor_input_wh",
        "regen_wh",
        "auxiliary_wh",
        "pack_loss_wh",
        "range_km",
    ),
}


def judge_physical(case: Case) -> None:
    """``evcalc size --json``: masses, counts, energies and losses that cannot be negative are
    not (a rounding's worth aside), and the masses add up."""
    if case.code not in (0, 1) or "--json" not in case.args or not case.stdout.strip():
        return
    data = json.loads(case.stdout)
    for section, keys in NOT_NEGATIVE.items():
        values = data.get(section) or {}
        scale = max((abs(v) for v in values.values() if isinstance(v, int | float)), default=1.0)
        for key in keys:
            value = values.get(key)
            if isinstance(value, int | float) and value < -1e-9 * max(scale, 1.0):
                fail(case, f"{section}.{key} is {value}: a figure that cannot be negative")
    mass = data.get("mass")
    if mass and not any("mass closure" in reason for reason in data["reasons"]):
        # (a closure that diverges reports the pack it sized beside the mass it assumed)
        pack = 0.0 if mass["pack_in_curb_mass"] else mass["pack_kg"]
        # the motors beyond those the curb mass holds (powertrain.curb_motor_mass), when stated
        total = mass["curb_kg"] + mass["payload_kg"] + pack + mass["motor_beyond_kg"]
        # the closure settles when the sized pack weighs what was assumed to within 0.1 %
        if abs(total - mass["total_kg"]) > 1e-3 * pack + 1e-9 * total:
            fail(case, f"total mass {mass['total_kg']} kg is not curb + payload (+ pack, motors)")


def error_text(case: Case) -> str:
    """The error after ``evcalc: error: ``; ``evcalc check`` reports a bad spec in its report
    instead (``FILE: error: KEY: ...``), with the other specs."""
    if case.stderr.startswith("evcalc: error: "):
        return case.stderr.removeprefix("evcalc: error: ")
    found = re.search(r"^(\S+): error:(.*(?:\n  .*)*)", case.stdout, re.MULTILINE)
    if found:  # the report wraps its lines
        return f"{found.group(1)}: {found.group(2).replace(chr(10) + '  ', ' ').strip()}"
    return case.stderr


def canonical(key: str) -> str:
    """A key path with list indices written as keys: motor[0].points[1] -> motor.0.points.1."""
    return re.sub(r"\[(\d+)\]", r".\1", key).replace('"', "")


# keys checked together: an error at one of them may name another
CROSS_CHECKED = [
    {"vehicle.wheelbase", "vehicle.cg_to_front_axle"},
    {"vehicle.layout", "vehicle.track", "vehicle.wheels"},
    {
        "requirements.top_speed",
        "requirements.grade",
        "requirements.acceleration",
        "requirements.turn",
    },
    {"rules.min_acceleration_margin", "rules.stability"},
    {"powertrain.motor", "catalogue.motors", "catalogue.cells", "battery.cell", "catalogue"},
]


def related(named: str, mutated: str, scope: int = 0) -> bool:
    """Whether an error at ``named`` may come from a change at ``mutated``: the same key, one
    inside the other, keys checked together, or (``scope``) the same first parts, such as one
    catalogue entry (``motor.0``)."""
    named, mutated = canonical(named), canonical(mutated)
    if named == mutated or named.startswith(mutated + ".") or mutated.startswith(named + "."):
        return True
    if scope and named.split(".")[:scope] == mutated.split(".")[:scope]:
        return True
    return any(
        any(named == k or named.startswith(k + ".") for k in group)
        and any(mutated == k or mutated.startswith(k + ".") for k in group)
        for group in CROSS_CHECKED
    )


_NOT_A_KEY = re.compile(
    r"^(TOML syntax error|file not found|is a directory|not UTF-8|cannot |empty|no such|given )"
)


def named_key(case: Case, file: str) -> str | None:
    """The key an evcalc error names after the file, or None (a file-level error)."""
    text = error_text(case)
    if not text.startswith(f"{file}: "):
        return None
    key = text[len(file) + 2 :].split(": ", 1)[0].split("\n", 1)[0]
    return None if _NOT_A_KEY.match(key) else key


def check_names_file(case: Case, file: str) -> bool:
    if not error_text(case).startswith(f"{file}: "):
        fail(case, f"exit 2 does not name the file {file}")
        return False
    return True


def check_lines(case: Case) -> None:
    """One or two lines per problem: the first problem, its hint, then one line per other."""
    if is_check(case):
        return  # in the report, wrapped to its width
    lines = error_text(case).rstrip("\n").split("\n")
    rest = [line for line in lines[1:] if not line.startswith("  also ")]
    if len(rest) > 1:
        fail(case, f"the error takes {len(lines)} lines; expected one or two per problem")


def judge_toml_error(case: Case, file: str, mutated: Sequence[Mutation], scope: int = 0) -> None:
    """An exit 2 from a TOML file built from mutations names the file and a mutated key."""
    if case.code != 2 or not check_names_file(case, file):
        return
    check_lines(case)
    text = error_text(case)
    key = named_key(case, file)
    if "TOML syntax error" in text:
        if not re.search(r"line \d+", text):
            fail(case, "a TOML syntax error without its line")
        return
    if key is None:
        fail(case, "exit 2 names no key")
        return
    if "duplicate id" in text and any(m.path[-1] == "id" or len(m.path) <= 2 for m in mutated):
        return  # an id made equal to another entry's: named where it is given the second time
    if mutated and not any(related(key, dotted(m.path), scope) for m in mutated):
        fail(case, f"exit 2 names {key}, which no mutation touched")


def judge_must_fail(case: Case, file: str, mutated: Sequence[Mutation]) -> None:
    """A NaN, an infinity or an unknown key must be refused, naming its key."""
    for i, m in enumerate(mutated):
        if m.kind not in MUST_FAIL:
            continue
        later = mutated[i + 1 :]
        if any(related(dotted(n.path), dotted(m.path)) for n in later):
            continue  # a later mutation replaced or deleted what this one did
        if case.code != 2:
            fail(case, f"{m} was accepted (exit {case.code}); expected exit 2")
            return
        # every problem is listed: the key must appear in the message, as a path or quoted
        # after its table's path (requirements.cycle: ... unknown key "trapezoi")
        want = canonical(dotted(m.path))
        text = canonical(error_text(case))
        name = re.escape(str(m.path[-1]))
        quoted = canonical(dotted(m.path[:-1])) in text and bool(
            re.search(rf"(?<![\w-]){name}(?![\w-])", error_text(case))
        )
        if len(mutated) == 1 and want not in text and not quoted:
            fail(case, f"{m} was refused without naming {dotted(m.path)}")


def write(path: Path, text: str | bytes) -> str:
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return str(path)


def validates(text: str) -> bool:
    """Whether a spec text is valid as far as ``evcalc.spec`` checks (cheap: no sizing)."""
    from evcalc.errors import EvcalcError
    from evcalc.spec import parse_spec

    try:
        parse_spec(tomllib.loads(text), "spec.toml")
    except (EvcalcError, tomllib.TOMLDecodeError):
        return False
    return True


# ---------------------------------------------------------------------------------------------
# Specs

SPEC_COMMANDS = ["size", "demand", "pack", "cycle", "rollover", "check"]
CHEAP_COMMANDS = ["demand", "rollover"]


@given(
    base=st.sampled_from(sorted(SPECS)),
    count=st.integers(1, 3),
    data=st.data(),
)
@fuzz(600)
def test_mutated_specs(base: str, count: int, data: st.DataObject) -> None:
    """Specs with keys deleted, values of the wrong type, unit or size, NaN, unknown keys."""
    doc = copy.deepcopy(SPECS[base])
    done = data.draw(mutations(doc, count))
    text = toml_dumps(doc)
    path = write(WORK / "spec.toml", text)
    command = data.draw(st.sampled_from(SPEC_COMMANDS))
    if command not in CHEAP_COMMANDS and validates(text):
        command = data.draw(st.sampled_from(CHEAP_COMMANDS))  # sizing: a later test's share
    options = data.draw(
        st.sampled_from([[], ["--json"] if command != "check" else ["--format", "json"]])
    )
    case = invoke(Case("spec", [command, path, *options], {"spec.toml": text}, done))
    judge_toml_error(case, path, done)
    judge_must_fail(case, path, done)


def _lines_with_keys(text: str) -> list[tuple[int, str, str]]:
    """(index, table, key) of each line that sets a key, outside multi-line values."""
    found = []
    table = ""
    depth = 0
    for i, line in enumerate(text.splitlines()):
        stripped = line.strip()
        if depth == 0 and stripped.startswith("["):
            table = stripped.strip("[]").strip()
            continue
        match = re.match(r"^([A-Za-z0-9_-]+)\s*=", stripped) if depth == 0 else None
        if match:
            found.append((i, table, match.group(1)))
        code = stripped.split("#", 1)[0]
        depth += code.count("[") + code.count("{") - code.count("]") - code.count("}")
    return found


_HEADER = re.compile(r"^\[([\w-]+)\]")


@given(base=st.sampled_from(sorted(SPEC_TEXTS)), data=st.data())
@fuzz(150)
def test_duplicated_keys_and_tables(base: str, data: st.DataObject) -> None:
    """A key set twice names the key; a table declared twice names the table."""
    lines = SPEC_TEXTS[base].splitlines()
    keyed = _lines_with_keys(SPEC_TEXTS[base])
    tables = [(i, f"[{m.group(1)}]") for i, m in enumerate(map(_HEADER.match, lines)) if m]
    if data.draw(st.booleans()) or not tables:
        index, table, key = data.draw(st.sampled_from(keyed))
        value = data.draw(st.sampled_from(["1", '"1 kg"', "true", lines[index].split("=", 1)[1]]))
        at = data.draw(st.integers(index + 1, index + 1 + 3))
        # the copy goes into the same table: before the next header
        nxt = next((i for i, _ in tables if i > index), len(lines))
        at = min(at, nxt)
        lines.insert(at, f"{key} = {value.strip()}")
        want = f"{table}.{key}" if table else key
        phrase = "set twice"
    else:
        index, header = data.draw(st.sampled_from(tables))
        lines.append(header)
        lines.append("x_dup = 1")
        want = header.strip("[]")
        phrase = "twice"
    text = "\n".join(lines) + "\n"
    path = write(WORK / "dup.toml", text)
    case = invoke(Case("duplicate", ["demand", path], {"dup.toml": text}))
    if case.code != 2:
        fail(case, f"a duplicated key or table was accepted (exit {case.code})")
        return
    check_names_file(case, path)
    if phrase not in error_text(case) or want not in error_text(case):
        fail(case, f'expected the error to say "{phrase}" and name {want}')


BREAKERS = list("[]{}\"'=#,.\n\\") + ["\t", "\r", "\x01", "\x7f", "é", "😀", '"""', "[[", "= ="]


@st.composite
def broken_text(draw: st.DrawFn, text: str) -> bytes:
    """A spec's text with characters deleted, inserted or replaced, lines duplicated or cut."""
    data = text
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.integers(0, max(0, len(data) - 1)))
        how = draw(st.sampled_from(["delete", "insert", "replace", "truncate", "line", "bytes"]))
        if how == "delete":
            data = data[:at] + data[at + draw(st.integers(1, 5)) :]
        elif how == "insert":
            data = data[:at] + draw(st.sampled_from(BREAKERS)) + data[at:]
        elif how == "replace":
            data = data[:at] + draw(st.sampled_from(BREAKERS)) + data[at + 1 :]
        elif how == "truncate":
            data = data[:at]
        elif how == "line":
            lines = data.splitlines()
            if lines:
                k = draw(st.integers(0, len(lines) - 1))
                lines.insert(k, lines[draw(st.integers(0, len(lines) - 1))])
                data = "\n".join(lines)
        else:
            raw = data.encode()
            junk_bytes = draw(st.sampled_from([b"\xff", b"\xc3", b"\x00", b"\xef\xbb\xbf"]))
            return raw[:at] + junk_bytes + raw[at:]
    return data.encode()


@given(base=st.sampled_from(sorted(SPEC_TEXTS)), data=st.data())
@fuzz(300)
def test_broken_toml(base: str, data: st.DataObject) -> None:
    """Spec text broken character by character: syntax errors name the line, not its text."""
    raw = data.draw(broken_text(SPEC_TEXTS[base]))
    path = write(WORK / "broken.toml", raw)
    shown = raw.decode("utf-8", errors="replace")
    try:
        tomllib.loads(raw.decode("utf-8-sig"))  # evcalc reads a byte-order mark
        syntax = False
    except (UnicodeDecodeError, tomllib.TOMLDecodeError):
        syntax = True
    command = "demand" if not syntax else data.draw(st.sampled_from(SPEC_COMMANDS))
    case = invoke(Case("broken", [command, path], {"broken.toml": shown}))
    if not syntax:
        if case.code == 2:
            check_names_file(case, path)
        return
    if case.code != 2:
        fail(case, f"a file TOML cannot read was accepted (exit {case.code})")
        return
    if check_names_file(case, path) and "UTF-8" not in error_text(case):
        where = r"TOML syntax error at (line \d+, column \d+|the end of the file \(line \d+\))"
        if not re.search(where, error_text(case)):
            fail(case, "a TOML syntax error without its line and column")
        elif "\n  " in error_text(case):
            fail(case, "a TOML syntax error that quotes the file's text")


# ---------------------------------------------------------------------------------------------
# Catalogue files

CATALOGUE_COMMANDS = [
    ["motors", "list"],
    ["motors", "list", "--json"],
    ["cells", "list"],
    ["cells", "list", "--json"],
    ["motors", "show", "{motor}"],
    ["motors", "show", "{motor}", "--json"],
    ["cells", "show", "{cell}"],
    ["cells", "show", "{cell}", "--json"],
]


@st.composite
def catalogue_doc(draw: st.DrawFn) -> dict[str, Any]:
    """A catalogue file of a few built-in entries under new ids (or a reused id)."""
    doc: dict[str, Any] = {}
    for table, pool in (("motor", MOTORS), ("cell", CELLS)):
        picked = draw(st.lists(st.sampled_from(range(len(pool))), max_size=2))
        entries = []
        for n, i in enumerate(picked):
            entry = copy.deepcopy(pool[i])
            entry["id"] = f"fuzz-{table}-{n}"
            entries.append(entry)
        if entries:
            doc[table] = entries
    if not doc:
        doc["motor"] = [dict(copy.deepcopy(MOTORS[0]), id="fuzz-motor-0")]
    return doc


@given(doc=catalogue_doc(), count=st.integers(1, 3), data=st.data())
@fuzz(500)
def test_mutated_catalogues(doc: dict[str, Any], count: int, data: st.DataObject) -> None:
    """--catalogue files with [[motor]] and [[cell]] tables broken as the specs are."""
    done = data.draw(mutations(doc, count))
    text = toml_dumps(doc)
    path = write(WORK / "catalogue.toml", text)
    args = list(data.draw(st.sampled_from(CATALOGUE_COMMANDS)))
    args = [a.format(motor="fuzz-motor-0", cell="fuzz-cell-0") for a in args]
    case = invoke(Case("catalogue", [*args, "--catalogue", path], {"catalogue.toml": text}, done))
    if re.match(r'evcalc: error: no (motor|cell) with id "fuzz-', case.stderr):
        return  # the id shown is no longer in the file: the error names it
    judge_toml_error(case, path, done, scope=2)
    judge_must_fail(case, path, done)
    for m in done:
        # an id that is not new is a duplicate of another file's, or of this file's
        if m.path[-1] == "id" and m.kind == "swap" and case.code == 0:
            value = get_at(doc, m.path) if _exists(doc, m.path) else None
            if isinstance(value, str) and value in MOTOR_IDS + CELL_IDS:
                fail(case, f"the duplicate id {value} was accepted")


def _exists(doc: Any, path: Path_) -> bool:
    try:
        get_at(doc, path)
    except (KeyError, IndexError, TypeError):
        return False
    return True


@given(table=st.sampled_from(["motor", "cell"]), data=st.data())
@fuzz(60)
def test_duplicate_catalogue_ids(table: str, data: st.DataObject) -> None:
    """An id of the built-in catalogue, or one given twice in the file, names both places."""
    pool, ids = (MOTORS, MOTOR_IDS) if table == "motor" else (CELLS, CELL_IDS)
    entry = copy.deepcopy(data.draw(st.sampled_from(pool)))
    twice = data.draw(st.booleans())
    if twice:
        entry["id"] = "fuzz-twice"
        entries = [entry, copy.deepcopy(entry)]
    else:
        entry["id"] = data.draw(st.sampled_from(ids))
        entries = [entry]
    text = toml_dumps({table: entries})
    path = write(WORK / "dup-catalogue.toml", text)
    case = invoke(
        Case("duplicate-id", [f"{table}s", "list", "--catalogue", path], {"dup.toml": text})
    )
    if case.code != 2:
        fail(case, f"a duplicate id was accepted (exit {case.code})")
    elif check_names_file(case, path) and f"{table}[{len(entries) - 1}].id" not in error_text(case):
        fail(case, f"the duplicate id's key {table}[{len(entries) - 1}].id is not named")


@given(base=st.sampled_from(["motor", "cell"]), data=st.data())
@fuzz(100)
def test_broken_catalogue_toml(base: str, data: st.DataObject) -> None:
    """Catalogue files broken as text: a syntax error in [[motor]] names the entry."""
    pool = MOTORS if base == "motor" else CELLS
    entry = dict(copy.deepcopy(data.draw(st.sampled_from(pool))), id="fuzz-0")
    raw = data.draw(broken_text(toml_dumps({base: [entry]})))
    path = write(WORK / "broken-catalogue.toml", raw)
    case = invoke(
        Case(
            "catalogue-broken",
            [f"{base}s", "list", "--catalogue", path],
            {"catalogue.toml": raw.decode("utf-8", errors="replace")},
        )
    )
    if case.code == 2:
        check_names_file(case, path)


# ---------------------------------------------------------------------------------------------
# Cycle CSVs

SPEED_COLUMNS = {"speed_m_per_s": 1.0, "speed_km_per_h": 3.6, "speed_mph": 2.2369362920544}


@dataclass
class CycleFile:
    text: str | bytes
    fault_line: int | None  # the line (from 1) of the one fault put in, or None: a valid file
    fault: str = ""


@st.composite
def cycle_files(draw: st.DrawFn) -> CycleFile:
    """A cycle CSV, valid or with one fault put in at a known line."""
    speed_column = draw(st.sampled_from(sorted(SPEED_COLUMNS)))
    extra = draw(st.sampled_from([None, "grade", "elevation_m"]))
    columns = ["time_s", speed_column] + ([extra] if extra else [])
    columns = draw(st.permutations(columns))
    header = [draw(st.sampled_from([c, c.upper(), f" {c} "])) for c in columns]
    n = draw(st.integers(2, 40))
    steps = draw(st.lists(st.floats(0.01, 600.0), min_size=n, max_size=n))
    start = draw(st.sampled_from([0.0, 10.0, -5.0, 1e6]))
    times = [start + sum(steps[:k]) for k in range(n)]
    speeds = draw(
        st.lists(
            st.one_of(st.just(0.0), st.floats(0.0, 40.0), st.floats(0.0, 1.0)),
            min_size=n,
            max_size=n,
        )
    )
    grades = draw(st.lists(st.floats(-0.3, 0.3), min_size=n, max_size=n))
    rows: list[list[str]] = []
    elevation = 0.0
    for k in range(n):
        value = {"time_s": repr(times[k]), speed_column: repr(speeds[k] * 1.0)}
        if extra == "grade":
            value["grade"] = repr(grades[k])
        elif extra == "elevation_m":
            if k:
                run = 0.5 * (speeds[k] + speeds[k - 1]) / SPEED_COLUMNS[speed_column] * steps[k - 1]
                elevation += 0.3 * grades[k] * run
            value["elevation_m"] = repr(elevation)
        rows.append([value[c] for c in columns])
    lines = [",".join(header)] + [",".join(r) for r in rows]
    fault = draw(
        st.sampled_from(
            [None, None, "number", "nonfinite", "empty", "width", "time", "speed", "grade"]
            + ["header", "column", "few"]
        )
    )
    fault_line: int | None = None
    data_lines = list(range(2, len(lines) + 1))
    if fault == "number" or fault == "nonfinite" or fault == "empty":
        k = draw(st.sampled_from(data_lines))
        j = draw(st.integers(0, len(columns) - 1))
        cells = lines[k - 1].split(",")
        cells[j] = {
            "number": draw(st.sampled_from(["abc", "1..2", "5 km/h", "0x1", "--1", "1e"])),
            "nonfinite": draw(st.sampled_from(["nan", "inf", "-inf", "1e999", "NaN"])),
            "empty": draw(st.sampled_from(["", " "])),
        }[fault]
        lines[k - 1] = ",".join(cells)
        fault_line = k
    elif fault == "width":
        k = draw(st.sampled_from(data_lines))
        lines[k - 1] += draw(st.sampled_from([",1", ",", ",,"]))
        fault_line = k
    elif fault == "time" and n >= 3:
        k = draw(st.sampled_from(data_lines[1:]))
        cells = lines[k - 1].split(",")
        j = columns.index("time_s")
        cells[j] = repr(times[k - 3] if k >= 3 else times[0])
        lines[k - 1] = ",".join(cells)
        fault_line = k
    elif fault == "speed":
        k = draw(st.sampled_from(data_lines))
        cells = lines[k - 1].split(",")
        cells[columns.index(speed_column)] = draw(st.sampled_from(["-1", "-0.001", "1e7"]))
        lines[k - 1] = ",".join(cells)
        fault_line = k
    elif fault == "grade" and extra == "grade":
        k = draw(st.sampled_from(data_lines))
        cells = lines[k - 1].split(",")
        cells[columns.index("grade")] = draw(st.sampled_from(["1.5", "-2", "10", "-1.0001"]))
        lines[k - 1] = ",".join(cells)
        fault_line = k
    elif fault == "header":
        bad = draw(st.sampled_from(["speed", "time", "speed_kmh", "grade_pct", "", "t"]))
        lines[0] = lines[0] + "," + bad
        lines = [lines[0]] + [line + ",0" for line in lines[1:]]
        fault_line = 1
    elif fault == "column":
        j = draw(st.integers(0, len(columns) - 1))
        cells = lines[0].split(",")
        cells[j] = cells[columns.index("time_s") if columns[j] != "time_s" else j]
        if columns[j] == "time_s":
            cells[j] = "speed_m_per_s" if speed_column != "speed_m_per_s" else "speed_mph"
        lines[0] = ",".join(cells)
        fault_line = 1
    elif fault == "few":
        lines = lines[: draw(st.integers(1, 2))]
        fault_line = 1
    if fault_line is None and not any(v / SPEED_COLUMNS[speed_column] >= 1e-6 for v in speeds):
        fault, fault_line = "still", 1  # never moves: refused at the speed column's header
    # decoration that changes nothing: comments, blank lines, CRLF, a byte-order mark
    if draw(st.booleans()):
        at = draw(st.integers(0, len(lines)))
        lines.insert(at, draw(st.sampled_from(["", "# a comment", " ", ",,"])))
        if fault_line is not None and at < fault_line:
            fault_line += 1
    newline = draw(st.sampled_from(["\n", "\r\n"]))
    text = newline.join(lines) + newline
    if draw(st.booleans()):
        text = "\ufeff" + text
    return CycleFile(text, fault_line, fault or "")


def judge_cycle_error(case: Case, path: str, cycle: CycleFile) -> None:
    if cycle.fault_line is None:
        if case.code == 2:
            fail(case, "a valid cycle file was refused")
        return
    if case.code != 2:
        fail(case, f"a cycle file with a {cycle.fault} fault was accepted (exit {case.code})")
        return
    if check_names_file(case, path):
        check_lines(case)
        line = re.search(r": line (\d+)", error_text(case))
        if line is None:
            fail(case, "the error names no line")
        elif int(line.group(1)) != cycle.fault_line:
            fail(case, f"the error names line {line.group(1)}, not line {cycle.fault_line}")


@given(cycle=cycle_files(), as_json=st.booleans())
@fuzz(500)
def test_cycle_files(cycle: CycleFile, as_json: bool) -> None:
    """evcalc cycles FILE.csv: every fault named by file and line (and column)."""
    path = write(WORK / "cycle.csv", cycle.text)
    args = ["cycles", path, *(["--json"] if as_json else [])]
    case = invoke(Case("cycles", args, {"cycle.csv": str(cycle.text)}))
    judge_cycle_error(case, path, cycle)


@given(cycle=cycle_files(), base=st.sampled_from(QUICK_SPECS))
@fuzz(150)
def test_cycle_option_files(cycle: CycleFile, base: str) -> None:
    """evcalc cycle SPEC --cycle FILE.csv with a faulty file (refused before any sizing)."""
    assume(cycle.fault_line is not None)
    path = write(WORK / "cycle-option.csv", cycle.text)
    spec = str(ROOT / "specs" / f"{base}.toml")
    case = invoke(
        Case("cycle --cycle", ["cycle", spec, "--cycle", path], {"c.csv": str(cycle.text)})
    )
    judge_cycle_error(case, path, cycle)


@given(cycle=cycle_files(), base=st.sampled_from(QUICK_SPECS))
@fuzz(20)
def test_valid_cycle_files_through_the_check(cycle: CycleFile, base: str) -> None:
    """Valid user cycles (long idles, never moving, one step) through the whole check."""
    assume(cycle.fault_line is None)
    path = write(WORK / "cycle-valid.csv", cycle.text)
    spec = str(ROOT / "specs" / f"{base}.toml")
    args = ["cycle", spec, "--cycle", path, "--json"]
    case = invoke(Case("cycle valid", args, {"c.csv": str(cycle.text)}))
    judge_cycle_error(case, path, cycle)
    judge_physical(case)


# ---------------------------------------------------------------------------------------------
# Valid specs, varied within reason, through the whole pipeline

CHOICES: dict[Path_, list[object]] = {
    ("vehicle", "driven_axle"): ["front", "rear", "all"],
    ("vehicle", "braked_axle"): ["front", "rear", "all"],
    ("powertrain", "objective"): ["energy", "mass", "cost", "power"],
    ("battery", "energy_method"): ["cycle", "constant-speed", "rated-power"],
    ("battery", "pack_in_curb_mass"): [True, False],
    ("requirements", "cycle"): ["udds", "hwfet", "us06", "wltc3b", "wmtc", "nedc", "ece15"],
    ("powertrain", "regen"): [0.0, 0.5, 1.0],
    ("vehicle", "payload"): [0, "0 kg"],
}


@st.composite
def varied_specs(draw: st.DrawFn, bases: Sequence[str]) -> tuple[dict[str, Any], list[Mutation]]:
    base = draw(st.sampled_from(list(bases)))
    doc = copy.deepcopy(SPECS[base])
    done = []
    quantity_paths = [
        p
        for p in key_paths(doc)
        if p[0] in ("vehicle", "environment", "requirements")
        and scaled(get_at(doc, p), 1.0) is not None
    ]
    for path in draw(st.lists(st.sampled_from(quantity_paths), max_size=3, unique=True)):
        factor = draw(st.floats(0.3, 3.0))
        set_at(doc, path, scaled(get_at(doc, path), factor))
        done.append(Mutation("vary", path, get_at(doc, path)))
    for path, options in draw(st.lists(st.sampled_from(sorted(CHOICES.items())), max_size=2)):
        if path[0] in doc:
            doc[path[0]][path[1]] = draw(st.sampled_from(options))
            done.append(Mutation("choose", path, doc[path[0]][path[1]]))
    return doc, done


@given(varied=varied_specs(QUICK_SPECS), command=st.sampled_from(["size", "pack", "check"]))
@fuzz(25)
def test_varied_specs_sized(varied: tuple[dict[str, Any], list[Mutation]], command: str) -> None:
    """Valid specs varied within reason: the whole pipeline, exit 0 or 1 (2 naming a key)."""
    doc, done = varied
    text = toml_dumps(doc)
    path = write(WORK / "varied.toml", text)
    args = [command, path] + (["--json"] if command == "size" else [])
    case = invoke(Case("varied", args, {"varied.toml": text}, done))
    judge_toml_error(case, path, done)
    judge_physical(case)


# ---------------------------------------------------------------------------------------------
# Command lines for every command

PATHS = {
    "spec": str(ROOT / "specs" / "van.toml"),
    "spec2": str(ROOT / "specs" / "e-scooter.toml"),
    "missing": "no-such-file.toml",
    "folder": ".",
    "csv": "trace.csv",
    "empty": "empty.toml",
    "not-toml": "notes.txt",
    "devnull": "/dev/null",
    "in-missing-folder": "no/such/folder/out.json",
    "sweep": str(SWEEP_FILES[0]) if SWEEP_FILES else "no-sweep.toml",
}
OUT_PATHS = ["out.txt", "out.json", "out.csv", "out.png", ".", "no/such/folder/out.txt", ""]
SKIPPED_OPTIONS = {"--dask", "--workers", "--help", "--version"}
VALUE_POOL = [
    "48 V",
    "60 kW",
    "0",
    "-1",
    "nan",
    "inf",
    "1e999 W",
    "abc",
    "",
    "5 kg",
    "two-wheeler",
    "four-wheeler",
    "front",
    "json",
    "junit",
    "github",
    "markdown",
    "text",
    "NMC",
    "18650",
    "bldc",
    "udds",
    "wmtc",
    "trace.csv",
    "35 deg",
    "90 deg",
    "0.8",
    "3",
    "2.5 m",
    "0.5 m",
    "1.2 m",
    "battery.parallel=20:60:5",
    "battery.cell=a,b",
    "powertrain.gear_ratio={from=6, to=10, steps=5}",
    "vehicle.payload=nan",
    "x=",
    "=",
    "mass,cost",
    "mass:min",
    "range:max,x",
]


def _commands() -> dict[str, Any]:
    """Every command of the CLI by its words (``motors list``), groups' subcommands included."""
    found: dict[str, Any] = {}

    def walk(command: Any, words: tuple[str, ...]) -> None:
        found[" ".join(words)] = command
        if hasattr(command, "commands"):
            for name, sub in command.commands.items():
                walk(sub, (*words, name))

    walk(COMMAND, ())
    return found


COMMANDS = _commands()
# the whole pipeline, or worker processes: these get a spec that fails validation
EXPENSIVE = {"size", "pack", "cycle", "check", "sweep"}


@st.composite
def command_lines(draw: st.DrawFn) -> tuple[str, list[str]]:
    words = draw(st.sampled_from(sorted(COMMANDS)))
    command = COMMANDS[words]
    args = words.split()
    for param in command.params:
        if param.param_type_name == "argument":
            count = 1 if param.nargs == 1 else draw(st.integers(0, 2))
            if not param.required and draw(st.booleans()):
                count = 0
            for _ in range(count):
                args.append(draw(_argument_values(param.name or "", words)))
    options = [p for p in command.params if p.param_type_name == "option"]
    options = [p for p in options if not set(p.opts) & SKIPPED_OPTIONS]
    for option in draw(st.lists(st.sampled_from(options), max_size=4)) if options else []:
        flag = draw(st.sampled_from(option.opts))
        if option.is_flag:
            args.append(flag)
        elif option.name in ("output", "plot", "trace"):
            args += [flag, draw(st.sampled_from(OUT_PATHS))]
        elif option.name == "catalogue":
            args += [flag, draw(st.sampled_from(list(PATHS.values()) + ["cat.toml"]))]
        elif option.name == "seed" or option.name == "sample":
            args += [flag, draw(st.sampled_from(["0", "2", "-1", "x", "1e3"]))]
        else:
            args += [flag, draw(st.one_of(st.sampled_from(VALUE_POOL), quantities, texts))]
    if words == "sweep":
        args += ["--workers", "1"]  # no process pool per case
    if draw(st.integers(0, 9)) == 0:
        args.insert(
            draw(st.integers(0, len(args))), draw(st.sampled_from(["--fuzz", "-x", "extra", "--"]))
        )
    return words, args


def _argument_values(name: str, words: str) -> st.SearchStrategy[str]:
    if name in ("motor_id",):
        return st.one_of(st.sampled_from(MOTOR_IDS[:3] + ["no-such-motor", ""]), texts)
    if name in ("cell_id",):
        return st.one_of(st.sampled_from(CELL_IDS[:3] + ["no-such-cell", ""]), texts)
    if name == "names":
        return st.sampled_from(["udds", "wmtc", "nedc", "wltc3b-low", "udd", "trace.csv", "x.csv"])
    if name == "path":
        return st.sampled_from(["new.toml", "empty.toml", ".", "no/such/folder/x.toml", ""])
    return st.sampled_from(list(PATHS.values()) + [""])


def _command_folder() -> Path:
    """The working folder of the command-line cases, with the files they name."""
    folder = WORK / "cli"
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir()
    (folder / "trace.csv").write_text("time_s,speed_m_per_s\n0,0\n1,2\n2,0\n")
    (folder / "empty.toml").write_text("")
    (folder / "notes.txt").write_text("not a spec at all [\n")
    (folder / "cat.toml").write_text(
        toml_dumps({"motor": [dict(copy.deepcopy(MOTORS[0]), id="fuzz-motor")]})
    )
    return folder


def _cheap(words: str, args: list[str]) -> list[str]:
    """The arguments with a spec that fails validation where the command would size a design."""
    if words not in EXPENSIVE:
        return args
    return [PATHS["not-toml"] if a in (PATHS["spec"], PATHS["spec2"]) else a for a in args]


def judge_usage(case: Case, args: list[str], words: str) -> None:
    """An exit 2 of a command line names the option, argument or file at fault (given, or
    one of the command's own: "give a spec, or at least --layout, ...")."""
    if case.code != 2:
        return
    text = case.stderr + (case.stdout if is_check(case) else "")
    if "Usage:" in text and "Error:" not in text:
        return  # a group without its command: its help
    flags = [o for p in COMMANDS[words].params for o in getattr(p, "opts", []) if o[:1] == "-"]
    named = any(re.search(rf"{re.escape(flag)}\b", text) for flag in flags)
    words = [a for a in args if a]
    named = named or any(a in text for a in words if a.startswith("-") or "/" in a or "." in a)
    named = named or bool(re.search(r"Missing (argument|option)|Got unexpected extra", text))
    named = named or "id, not an empty one" in text  # motors show "": the ID argument
    unknown = re.search(r"No such option: (\S+)", text)  # click reads -inf as -i nf
    if unknown:  # -x of "-xyz", as given or escaped ("-\x9d")
        letter = unknown.group(1).lstrip("-")
        named = named or any(a[:1] == "-" and letter in a + printable(a) for a in args)
    named = named or any(
        re.search(rf"(^|error: ){re.escape(printable(a))}: ", text, re.MULTILINE)
        for a in words + (["."] if "" in args else [])  # the path "" is "."
    )
    shown = [printable(a) for a in args]  # what the user gave, control characters escaped
    named = named or any(f'"{a}"' in text or f"'{a}'" in text for a in args + shown)
    named = named or bool(re.search(r"^evcalc: error: [^\s:]+: ", text))
    if not named:
        fail(case, "exit 2 names no option, argument or file")


@given(line=command_lines(), cheap=st.integers(0, 4))
@fuzz(600)
def test_command_lines(line: tuple[str, list[str]], cheap: int) -> None:
    """Every command with and without its options, good and bad values, stray arguments."""
    words, args = line
    if cheap:  # most cases: no sizing
        args = _cheap(words, args)
    folder = _command_folder()
    case = invoke(Case("command line", args), folder)
    judge_usage(case, args, words)


# ---------------------------------------------------------------------------------------------
# Sweep files (when the sweep command exists)


@pytest.mark.skipif("sweep" not in COMMANDS or not SWEEP_FILES, reason="no sweep command yet")
@given(count=st.integers(1, 3), data=st.data())
@fuzz(150)
def test_mutated_sweep_files(count: int, data: st.DataObject) -> None:
    """Sweep files broken as the specs are; their base spec is one that fails validation, so
    that no case sizes a design."""
    base = data.draw(st.sampled_from(SWEEP_FILES))
    doc = tomllib.loads(base.read_text(encoding="utf-8"))
    bad_spec = WORK / "sweep-base.toml"
    bad_spec.write_text('[vehicle]\nlayout = "four-wheeler"\n')
    done = data.draw(mutations(doc, count))
    if isinstance(doc.get("spec"), str):
        doc["spec"] = str(bad_spec)
    text = toml_dumps(doc)
    path = write(WORK / "sweep.toml", text)
    case = invoke(Case("sweep", ["sweep", path, "--workers", "1"], {"sweep.toml": text}, done))
    if case.code == 2:
        check_names_file(case, path) if str(bad_spec) not in case.stderr else None


# ---------------------------------------------------------------------------------------------
# Numerical robustness: tiny and huge vehicles, zero speeds and payloads, flat and steep grades


@st.composite
def extreme_specs(draw: st.DrawFn) -> dict[str, Any]:
    """A four- or two-wheeler from 5 g to 40 t, at walking pace to motorway speed."""
    layout = draw(st.sampled_from(["four-wheeler", "two-wheeler", "three-wheeler-delta"]))
    mass = draw(st.sampled_from([0.005, 0.5, 5.0, 50.0, 500.0, 1500.0, 12000.0, 40000.0]))
    scale = (mass / 1000.0) ** (1 / 3)
    wheelbase = max(0.05, 2.6 * scale)
    top = draw(st.sampled_from(["1 km/h", "6 km/h", "25 km/h", "90 km/h", "130 km/h"]))
    vehicle: dict[str, Any] = {
        "layout": layout,
        "curb_mass": f"{mass} kg",
        "payload": draw(st.sampled_from(["0 kg", f"{mass * 0.3} kg"])),
        "wheelbase": f"{wheelbase} m",
        "cg_to_front_axle": f"{wheelbase * draw(st.sampled_from([0.0, 0.3, 0.5, 0.9]))} m",
        "cg_height": f"{max(0.02, 0.6 * scale) * draw(st.sampled_from([0.5, 1.0, 3.0]))} m",
        "wheel_radius": f"{max(0.01, 0.3 * scale)} m",
        "frontal_area": f"{max(1e-3, 2.2 * scale**2)} m^2",
        "drag_coefficient": draw(st.sampled_from([0.2, 0.5, 1.2])),
        "rolling_resistance": draw(st.sampled_from([0.0, 0.01, 0.05])),
        "driven_axle": draw(st.sampled_from(["front", "rear", "all"])),
    }
    if layout != "two-wheeler":
        vehicle["track"] = f"{max(0.05, 1.5 * scale)} m"
    requirements: dict[str, Any] = {"top_speed": top}
    slope = draw(st.sampled_from([None, "0.1 %", "10 %", "60 %", "100 %"]))
    if slope is not None:
        requirements["grade"] = {"slope": slope, "speed": top}
        requirements["hill_start"] = {"slope": slope}
    if draw(st.booleans()):
        requirements["acceleration"] = {"rate": draw(st.sampled_from(["0.1 m/s^2", "3 m/s^2"]))}
    if draw(st.booleans()):
        requirements["cycle"] = {
            "trapezoid": {
                "speed": top,
                "acceleration": "0.5 m/s^2",
                "deceleration": "0.5 m/s^2",
                "idle": draw(st.sampled_from(["0 s", "600 s", "7200 s"])),
                "cruise_time": draw(st.sampled_from(["0 s", "60 s"])),
            }
        }
    doc: dict[str, Any] = {"vehicle": vehicle, "requirements": requirements}
    if draw(st.booleans()):
        doc["battery"] = {"pack_in_curb_mass": False}
    return doc


@given(doc=extreme_specs(), command=st.sampled_from(["size", "demand", "rollover"]))
@fuzz(30)
def test_extreme_vehicles(doc: dict[str, Any], command: str) -> None:
    """No NaN, infinity or numpy warning reaches the user, whatever the vehicle's size."""
    text = toml_dumps(doc)
    path = write(WORK / "extreme.toml", text)
    as_json = ["--json"] if command == "size" else []
    case = invoke(Case("extreme", [command, path, *as_json], {"extreme.toml": text}))
    judge_toml_error(case, path, [Mutation("extreme", (k,)) for k in doc])
    judge_physical(case)


# ---------------------------------------------------------------------------------------------
# A few runs as the user runs them: a subprocess, numpy's warnings as errors

ROBOT_5KG = """\
[vehicle]
layout = "four-wheeler"
curb_mass = "5 kg"
payload = 0
wheelbase = "0.3 m"
cg_to_front_axle = "0.15 m"
cg_height = "0.08 m"
track = "0.25 m"
wheel_radius = "0.05 m"
frontal_area = "0.04 m^2"
drag_coefficient = 1.0
rolling_resistance = 0.02

[requirements]
top_speed = "6 km/h"
grade = { slope = "5 %", speed = "3 km/h" }
cycle.trapezoid.speed = "6 km/h"
cycle.trapezoid.acceleration = "0.3 m/s^2"
cycle.trapezoid.deceleration = "0.5 m/s^2"
cycle.trapezoid.idle = "3600 s"
"""

TRUCK_40T = """\
[vehicle]
layout = "four-wheeler"
curb_mass = "15 t"
payload = "25 t"
wheelbase = "6 m"
cg_to_front_axle = "3.5 m"
cg_height = "1.6 m"
track = "2.1 m"
wheel_radius = "0.5 m"
frontal_area = "9 m^2"
drag_coefficient = 0.6
rolling_resistance = 0.006
driven_axle = "rear"
wheels = 10

[requirements]
top_speed = "85 km/h"
grade = { slope = "8 %", speed = "30 km/h" }
hill_start = { slope = "16 %" }
cycle = "hwfet"

[battery]
pack_in_curb_mass = false
"""

ONE_GRAM = ROBOT_5KG.replace('curb_mass = "5 kg"', 'curb_mass = "1 g"')
FLAT_AND_STEEP = ROBOT_5KG.replace('slope = "5 %"', 'slope = "100 %"').replace(
    "[requirements]", '[requirements]\nhill_start = { slope = "0.01 %" }'
)


@pytest.mark.parametrize(
    ("name", "args", "text"),
    [
        ("robot-5kg", ["size"], ROBOT_5KG),
        ("truck-40t", ["size", "--json"], TRUCK_40T),
        ("one-gram", ["size"], ONE_GRAM),
        ("steep", ["demand"], FLAT_AND_STEEP),
        ("still", ["cycle", "--cycle", "{still}"], ROBOT_5KG),
        ("one-step", ["cycle", "--cycle", "{step}", "--json"], ROBOT_5KG),
        ("cycles", ["cycles", "{still}", "{step}", "{idle}"], None),
        ("broken", ["size"], 'x = "\n'),
    ],
)
def test_subprocess_runs(name: str, args: list[str], text: str | None, tmp_path: Path) -> None:
    """As a user runs evcalc: exit 0, 1 or 2, no traceback, NaN or numpy warning."""
    files = {
        "still": "time_s,speed_m_per_s\n0,0\n3600,0\n",
        "step": "time_s,speed_km_per_h\n0,0\n1,5\n",
        "idle": "time_s,speed_km_per_h\n0,0\n10,20\n600,20\n610,0\n86400,0\n",
    }
    paths = {k: write(tmp_path / f"{k}.csv", v) for k, v in files.items()}
    argv = [a.format(**paths) for a in args]
    if text is not None:
        argv.insert(1, write(tmp_path / f"{name}.toml", text))
    done = subprocess.run(
        [sys.executable, "-W", "error::RuntimeWarning", "-m", "evcalc", *argv],
        capture_output=True,
        text=True,
        env={**os.environ, "NO_COLOR": "1", "COLUMNS": "100"},
        timeout=120,
    )
    case = Case(name, argv, {"spec": text or ""}, code=done.returncode)
    case.stdout, case.stderr = done.stdout, done.stderr
    assert done.returncode in (0, 1, 2), case.describe()
    assert "Traceback" not in done.stdout + done.stderr, case.describe()
    assert "Warning" not in done.stderr, case.describe()
    assert not _NONFINITE_TEXT.search(done.stdout), case.describe()


@contextlib.contextmanager
def collecting() -> Iterator[list[str]]:
    """Failures collected instead of raised (bench/fuzz.py)."""
    global FOUND
    FOUND = []
    try:
        yield FOUND
    finally:
        FOUND = None
