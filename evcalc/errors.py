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


class InternalError(EvcalcError):
    """An error evcalc did not expect: a bug, not the user's input (exit 3, never 1, the
    code of an infeasible design).

    The message is one line naming the exception; ``original`` is the exception itself, whose
    traceback the command line prints behind ``--debug``.
    """

    exit_code = 3

    def __init__(self, original: BaseException) -> None:
        self.original = original
        lines = str(original).strip().splitlines()
        what = type(original).__name__ + (f": {lines[0]}" if lines else "")
        super().__init__(
            f"internal error: {what} (a bug in evcalc; run again with --debug for the "
            "traceback, and please report it)"
        )


def _show(value: object) -> str:
    """A value as the file spells it: a string quoted, a boolean as TOML's true or false."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "an empty list" if not value else "a list"
    return repr(value)
