"""The TOML key locator: the line each key path is written on, in every form TOML allows."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from evcalc.toml_lines import key_lines, spec_key_lines
from tests.conftest import SPECS

DOCUMENT = """\
# a comment = not a key
name = "x"  # a trailing comment

[vehicle]
curb_mass = "1609 kg"
"quoted key" = 1

[requirements]
acceleration = { to = "100 km/h", time = "12 s" }
cycle = { trapezoid = { speed = "20 km/h", repeat = 3 } }
notes = \"\"\"a multi-line string
fake = "not a key"
\"\"\"
literal = '''another
one = 1'''
list = [
  1,  # a comment in an array
  { a = "b" },
]

[rules]
mass.gross = "3500 kg"
"stability.acceleration" = 1.2

[rules.motor]
peak-torque = 1.1

[[motor]]
id = "first"

[[motor]]
id = "second"
"""


def test_the_document_is_valid_toml() -> None:
    tomllib.loads(DOCUMENT)


@pytest.mark.parametrize(
    ("key", "line"),
    [
        ("name", 2),
        ("vehicle", 4),
        ("vehicle.curb_mass", 5),
        ("vehicle.quoted key", 6),
        ("requirements", 8),
        ("requirements.acceleration", 9),  # an inline table
        ("requirements.acceleration.time", 9),
        ("requirements.cycle.trapezoid.repeat", 10),  # nested inline tables
        ("requirements.notes", 11),
        ("requirements.literal", 14),
        ("requirements.list", 16),
        ("requirements.list[0]", 17),
        ("requirements.list[1].a", 18),
        ("rules.mass", 22),  # the table a dotted key opens
        ("rules.mass.gross", 22),
        ("rules.stability.acceleration", 23),  # a quoted key with a dot reads the same
        ("rules.motor", 25),
        ("rules.motor.peak-torque", 26),
        ("motor[0].id", 29),  # an array of tables
        ("motor[1].id", 32),
    ],
)
def test_key_lines(key: str, line: int) -> None:
    assert key_lines(DOCUMENT).get(key) == line


def test_keys_inside_strings_and_comments_are_not_keys() -> None:
    lines = key_lines(DOCUMENT)
    for key in ("a comment", "requirements.fake", "requirements.one", "fake", "one"):
        assert lines.get(key) is None


def test_first_of_several_keys() -> None:
    lines = key_lines(DOCUMENT)
    assert lines.first(("requirements.range", "requirements.cycle")) == ("requirements.cycle", 10)
    assert lines.first(("requirements.range",)) is None


def test_a_key_set_in_a_later_table_header_keeps_its_first_line() -> None:
    text = "[a]\nx = 1\n[a.b]\ny = 2\n[c]\n[a.b.d]\nz = 3\n"
    lines = key_lines(text)
    assert (lines.get("a"), lines.get("a.b"), lines.get("a.b.d.z")) == (1, 3, 7)


def test_broken_text_never_raises() -> None:
    lines = key_lines('[vehicle\ncurb_mass = \n"unterminated = \n{ = }\n[ok]\nk = 1\n')
    assert lines.get("ok.k") == 6


@pytest.mark.parametrize("spec", SPECS, ids=[s.stem for s in SPECS])
def test_every_key_of_the_real_specs_is_found(spec: Path) -> None:
    # every leaf key tomllib reads has a line, and that line writes the key's last part
    path = spec
    text = path.read_text()
    lines = spec_key_lines(path)
    source = text.splitlines()

    def leaves(table: dict[str, object], prefix: str) -> list[str]:
        out = []
        for k, v in table.items():
            key = f"{prefix}.{k}" if prefix else k
            out += leaves(v, key) if isinstance(v, dict) else [key]
        return out

    for key in leaves(tomllib.loads(text), ""):
        line = lines.get(key)
        assert line is not None, key
        assert key.rsplit(".", 1)[-1] in source[line - 1], key


def test_an_unreadable_file_has_no_lines() -> None:
    assert spec_key_lines("/no/such/file.toml").get("name") is None


@pytest.mark.parametrize(
    ("text", "key"), [('name = "x"\n[vehicle]\n', "name"), ("[vehicle]\nlayout = 1\n", "vehicle")]
)
def test_a_byte_order_mark_is_not_part_of_the_first_key(text: str, key: str) -> None:
    # an editor that saves "UTF-8 with BOM" writes \ufeff before line 1; tomllib never sees it
    # (evcalc reads specs as utf-8-sig), so the key on line 1 is the same key
    plain, marked = key_lines(text), key_lines("\ufeff" + text)
    assert marked.get(key) == 1
    assert marked.lines == plain.lines


@pytest.mark.parametrize("spec", SPECS, ids=[s.stem for s in SPECS])
def test_a_spec_saved_with_a_byte_order_mark_has_the_same_lines(spec: Path, tmp_path: Path) -> None:
    text = spec.read_text(encoding="utf-8")
    first_key = "\n".join(line for line in text.splitlines() if not line.startswith("#"))
    for body in (text, first_key):  # line 1 a comment, as written; line 1 a key
        plain, marked = tmp_path / "plain.toml", tmp_path / "marked.toml"
        plain.write_text(body, encoding="utf-8")
        marked.write_bytes(b"\xef\xbb\xbf" + body.encode("utf-8"))
        assert spec_key_lines(marked).lines == spec_key_lines(plain).lines


def test_the_lines_of_a_text_are_scanned_once_and_cannot_be_changed() -> None:
    text = '[vehicle]\ncurb_mass = "1 kg"\n'
    first = key_lines(text)
    assert key_lines(text) is first  # a sweep asks for the same spec's lines per design
    assert first.get("vehicle.curb_mass") == 2
    with pytest.raises(TypeError):
        first.lines["vehicle.curb_mass"] = 9  # type: ignore[index]
    assert key_lines(text + "payload = 1\n") is not first
