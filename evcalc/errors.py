"""The one exception family of evcalc. Only the CLI turns these into exit codes."""

from __future__ import annotations


class EvcalcError(Exception):
    """Base of every error evcalc raises on purpose."""

    exit_code = 2


class InputError(EvcalcError):
    """Bad input: a file, its syntax, a key, a unit or a value out of range (exit 2).

    The message names the file, the key path, what was given and what was expected; ``line``
    is the line of the file the error is on, when the error knows it (a TOML syntax error).
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        key: str | None = None,
        given: object = None,
        hint: str | None = None,
        line: int | None = None,
    ) -> None:
        self.file = file
        self.key = key
        self.line = line
        self.given = given
        self.hint = hint
        self.detail = message
        super().__init__(self.render())

    def render(self) -> str:
        where = ": ".join(part for part in (self.file, self.key) if part)
        given = "" if self.given is None else f"given {_show(self.given)}; "
        text = f"{where}: {given}{self.detail}" if where else f"{given}{self.detail}"
        if self.hint:
            text += f"\n  {self.hint}"
        return text


class UsageError(EvcalcError):
    """Bad usage of a command: conflicting or missing options (exit 2)."""


def _show(value: object) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "a list"
    return repr(value)
