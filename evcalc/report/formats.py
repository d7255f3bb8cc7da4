"""The formats a report prints in: one registry from a format's name to its renderer.

A command describes what it prints as a :class:`Report` (its text report, its JSON and, for
``evcalc check``, the outcomes the CI formats render); ``--format NAME`` picks
``RENDERERS[NAME]``, which turns the report into an :class:`Output` for the command line to
write. Every command that prints a report takes :data:`REPORT_FORMATS`; ``check`` takes
them all (:data:`CHECK_FORMATS`).

Light imports only: the command line reads the names on every start; a renderer imports
the report module it needs when it runs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, NamedTuple

from evcalc.errors import UsageError

if TYPE_CHECKING:
    from evcalc.checks import Outcome
    from evcalc.report.sheet import Printer

__all__ = [
    "CHECK_FORMATS",
    "RENDERERS",
    "REPORT_FORMATS",
    "Output",
    "Renderer",
    "Report",
    "choose_format",
    "format_help",
]

Draw = Callable[["Printer"], None]
"""A text report drawn on a page (:class:`evcalc.report.sheet.Page`)."""


class Report(NamedTuple):
    """What a command prints, in the forms the renderers read.

    ``sheet`` draws the text report as a calculation sheet (``width`` wide in a file), or
    ``lines`` gives it as plain lines (``evcalc sweep``'s summary); ``json`` gives the JSON
    text; ``outcomes`` are the specs ``evcalc check`` judged, for its CI formats.
    """

    json: Callable[[], str]
    sheet: Draw | None = None
    lines: Callable[[], str] | None = None
    width: int = 100
    outcomes: Sequence[Outcome] | None = None


class Output(NamedTuple):
    """What a renderer makes: ``text`` to write as it is, or a ``page`` to draw (colour on a
    terminal, plain text in a pipe; ``width`` wide in a file)."""

    text: str | None = None
    page: Draw | None = None
    width: int = 100


class Renderer(NamedTuple):
    """One format: its name, what it is (for ``--help``; empty when the name says it) and
    its function."""

    name: str
    note: str
    render: Callable[[Report], Output]


def _text(report: Report) -> Output:
    if report.sheet is not None:
        return Output(page=report.sheet, width=report.width)
    assert report.lines is not None, "a report has a sheet or lines"
    return Output(text=report.lines())


def _json(report: Report) -> Output:
    return Output(text=report.json())


def _outcomes(report: Report) -> Sequence[Outcome]:
    assert report.outcomes is not None, "the CI formats render evcalc check's outcomes"
    return report.outcomes


def _junit(report: Report) -> Output:
    from evcalc.report.rules import check_junit

    return Output(text=check_junit(_outcomes(report)))


def _github(report: Report) -> Output:
    from evcalc.report.rules import check_github

    return Output(text=check_github(_outcomes(report)))


def _markdown(report: Report) -> Output:
    from evcalc.report.rules import check_markdown

    return Output(text=check_markdown(_outcomes(report)))


RENDERERS: dict[str, Renderer] = {
    "text": Renderer("text", "the default", _text),
    "json": Renderer("json", "", _json),
    "junit": Renderer("junit", "", _junit),
    "github": Renderer("github", "workflow annotations", _github),
    "markdown": Renderer("markdown", "", _markdown),
}

REPORT_FORMATS: tuple[str, ...] = ("text", "json")
"""The formats of every command that prints a report."""

CHECK_FORMATS: tuple[str, ...] = tuple(RENDERERS)
"""The formats of ``evcalc check``: the report's and the CI's (junit, github, markdown)."""


def format_help(choices: Sequence[str]) -> str:
    """The ``--format`` choices as ``--help`` shows them: ``text (the default) | json``."""
    notes = (RENDERERS[name].note for name in choices)
    return " | ".join(
        f"{name} ({note})" if note else name for name, note in zip(choices, notes, strict=True)
    )


def choose_format(
    name: str | None,
    as_json: bool,
    choices: Sequence[str] = REPORT_FORMATS,
    hint: str = "",
) -> Renderer:
    """The renderer that ``--format NAME`` (or ``--json``, the same as ``--format json``)
    picks among ``choices``; text when neither is given. A name not among them, or ``--json``
    beside another format, is a usage error listing the choices (``hint`` added)."""
    if name is None:
        name = "json" if as_json else "text"
    elif name not in choices:
        if name in RENDERERS and not hint:
            hint = f" ({name} is a format of evcalc check)"
        raise UsageError(f'--format: given "{name}"; expected one of {", ".join(choices)}{hint}')
    elif as_json and name != "json":
        raise UsageError(f'--json is --format json; given also --format "{name}": give one')
    return RENDERERS[name]
