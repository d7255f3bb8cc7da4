"""Where each key of a TOML document is written: the line of a key path such as
``requirements.range`` or ``rules.mass.gross``, for reports that point at the spec.

``tomllib`` gives the values but not their positions. This is a small scanner of the same
grammar that records, for every key path, the line where it is first written: a table
header (``[requirements]``), a key (``range = "200 km"``), a dotted key
(``mass.gross = "3500 kg"`` inside ``[rules]``), a key of an inline table
(``acceleration = { to = "100 km/h", time = "12 s" }`` gives ``requirements.acceleration.to``)
and an element of an array (``motors[1]``, tables of an array ``[[motor]]`` as ``motor[0]``).
Quoted keys count as one part each, and paths are joined with dots, so
``"mass.gross" = 1`` and ``mass.gross = 1`` give the same path.

It reads documents that ``tomllib`` accepts, after a byte-order mark (which evcalc reads as
the editor meant it); on anything else it records what it can and skips the rest of the line,
never raising.
"""

from __future__ import annotations

import functools
import types
from collections.abc import Mapping
from pathlib import Path

__all__ = ["KeyLines", "key_lines", "key_parts", "spec_key_lines"]

_BARE = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-")


class KeyLines:
    """The line (1-based) of each key path of a document; :meth:`get` is None for a key it
    does not write."""

    def __init__(self, lines: dict[str, int] | None = None) -> None:
        # read-only: key_lines hands the same object to every caller of one text
        self.lines: Mapping[str, int] = types.MappingProxyType(dict(lines or {}))

    def get(self, key: str) -> int | None:
        return self.lines.get(key)

    def first(self, keys: tuple[str, ...] | list[str]) -> tuple[str, int] | None:
        """The first of ``keys`` the document writes, with its line."""
        for key in keys:
            line = self.lines.get(key)
            if line is not None:
                return key, line
        return None

    def __contains__(self, key: object) -> bool:
        return key in self.lines


def spec_key_lines(path: str | Path) -> KeyLines:
    """The key lines of a file; empty when it cannot be read as UTF-8 text."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError, ValueError):
        return KeyLines()
    return key_lines(text)


@functools.lru_cache(maxsize=32)
def key_lines(text: str) -> KeyLines:
    """Every key path of a TOML document with the line it is first written on.

    Kept per text (the result is read-only): a sweep judges the rules of every distinct
    design of a spec on the same file, and scanning it took a fifth of each run."""
    # a byte-order mark before line 1 ("UTF-8 with BOM") is not part of its key: evcalc reads
    # the spec without it (evcalc.validation.read_toml)
    scanner = _Scanner(text.removeprefix("\ufeff"))
    scanner.document()
    return KeyLines(scanner.found)


def key_parts(text: str) -> tuple[str, ...] | None:
    """The parts of one (dotted) key as TOML reads them (``a . "b c"`` -> ``("a", "b c")``),
    or None when ``text`` is not a key."""
    scanner = _Scanner(text.strip())
    parts = scanner.key()
    return None if parts is None or scanner.peek() else tuple(parts)


class _Scanner:
    def __init__(self, text: str) -> None:
        self.text = text
        self.i = 0
        self.line = 1
        self.found: dict[str, int] = {}
        self.arrays: dict[str, int] = {}  # array-of-tables path -> tables so far

    # -- characters ---------------------------------------------------------------------------

    def peek(self, offset: int = 0) -> str:
        j = self.i + offset
        return self.text[j] if j < len(self.text) else ""

    def advance(self, n: int = 1) -> None:
        for _ in range(n):
            if self.i < len(self.text):
                if self.text[self.i] == "\n":
                    self.line += 1
                self.i += 1

    def starts(self, token: str) -> bool:
        return self.text.startswith(token, self.i)

    def spaces(self) -> None:
        while self.peek() in (" ", "\t"):
            self.advance()

    def blank(self) -> None:
        """Spaces, newlines and comments (inside arrays and between statements)."""
        while True:
            c = self.peek()
            if c in (" ", "\t", "\r", "\n"):
                self.advance()
            elif c == "#":
                self.rest_of_line()
            else:
                return

    def rest_of_line(self) -> None:
        while self.peek() not in ("", "\n"):
            self.advance()

    def record(self, path: str, line: int) -> None:
        self.found.setdefault(path, line)

    # -- grammar ------------------------------------------------------------------------------

    def document(self) -> None:
        prefix = ""
        while self.i < len(self.text):
            self.blank()
            if self.i >= len(self.text):
                return
            start = self.i
            if self.peek() == "[":
                header = self.header()
                if header is not None:
                    prefix = header
            else:
                self.key_value(prefix)
            self.spaces()
            if self.peek() == "#":
                self.rest_of_line()
            if self.i == start or self.peek() not in ("", "\n", "\r"):
                self.rest_of_line()  # not understood: go on with the next line

    def header(self) -> str | None:
        line = self.line
        double = self.starts("[[")
        self.advance(2 if double else 1)
        self.spaces()
        parts = self.key()
        self.spaces()
        closing = "]]" if double else "]"
        if parts is None or not self.starts(closing):
            return None
        self.advance(len(closing))
        path = ".".join(parts)
        self._record_parents(parts, line)
        if double:
            n = self.arrays.get(path, 0)
            self.arrays[path] = n + 1
            self.record(path, line)
            path = f"{path}[{n}]"
        self.record(path, line)
        return path

    def key(self) -> list[str] | None:
        """A (dotted) key: bare or quoted parts separated by dots."""
        parts: list[str] = []
        while True:
            self.spaces()
            c = self.peek()
            if c == '"' or c == "'":
                part = self.quoted_key(c)
                if part is None:
                    return None
            elif c in _BARE and c:
                start = self.i
                while self.peek() in _BARE and self.peek():
                    self.advance()
                part = self.text[start : self.i]
            else:
                return None
            parts.append(part)
            self.spaces()
            if self.peek() != ".":
                return parts
            self.advance()

    def quoted_key(self, quote: str) -> str | None:
        self.advance()
        out: list[str] = []
        while True:
            c = self.peek()
            if c in ("", "\n"):
                return None
            if c == quote:
                self.advance()
                return "".join(out)
            if c == "\\" and quote == '"':
                out.append(self.peek(1))
                self.advance(2)
                continue
            out.append(c)
            self.advance()

    def key_value(self, prefix: str) -> None:
        line = self.line
        parts = self.key()
        if parts is None:
            return
        self.spaces()
        if self.peek() != "=":
            return
        self.advance()
        self.spaces()
        full = [prefix, *parts] if prefix else parts
        self._record_parents(full, line)
        path = ".".join(full)
        self.record(path, line)
        self.value(path)

    def _record_parents(self, parts: list[str], line: int) -> None:
        for n in range(1, len(parts)):
            self.record(".".join(parts[:n]), line)

    def value(self, path: str) -> None:
        c = self.peek()
        if c == "{":
            self.inline_table(path)
        elif c == "[":
            self.array(path)
        elif c in ('"', "'"):
            self.string()
        else:
            while self.peek() not in ("", "\n", "\r", ",", "]", "}", "#", " ", "\t"):
                self.advance()

    def string(self) -> None:
        quote = self.peek()
        triple = self.starts(quote * 3)
        self.advance(3 if triple else 1)
        while self.i < len(self.text):
            c = self.peek()
            if c == "\\" and quote == '"':
                self.advance(2)
                continue
            if triple and self.starts(quote * 3):
                self.advance(3)
                while self.peek() == quote:  # up to two quotes may end the content
                    self.advance()
                return
            if not triple and c == quote:
                self.advance()
                return
            if not triple and c == "\n":
                return
            self.advance()

    def inline_table(self, path: str) -> None:
        self.advance()  # {
        while True:
            self.spaces()
            c = self.peek()
            if c == "}":
                self.advance()
                return
            if c in ("", "\n"):
                return
            if c == ",":
                self.advance()
                continue
            before = self.i
            self.key_value(path)
            if self.i == before:
                return

    def array(self, path: str) -> None:
        self.advance()  # [
        index = 0
        while True:
            self.blank()
            c = self.peek()
            if c == "]":
                self.advance()
                return
            if c == "":
                return
            if c == ",":
                self.advance()
                continue
            element = f"{path}[{index}]"
            self.record(element, self.line)
            before = self.i
            self.value(element)
            if self.i == before:
                self.advance()
            index += 1
