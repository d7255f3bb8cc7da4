"""``evcalc check``: the design rules of several specs, as a CI step. The work is
:func:`evcalc.checks.check_specs`; the reports are :mod:`evcalc.report.rules`."""

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from evcalc.cli.options import CatalogueOpt, JsonOpt, OutputOpt
from evcalc.report.formats import CHECK_FORMATS, Renderer, Report, choose_format, format_help

if TYPE_CHECKING:
    from evcalc.checks import Outcome
    from evcalc.report.sheet import Printer


def check(
    ctx: typer.Context,
    specs: Annotated[
        list[Path],
        typer.Argument(
            help="Vehicle and robot specs (TOML) to check.", metavar="SPEC...", show_default=False
        ),
    ],
    output_format: Annotated[
        str | None,
        typer.Option(
            "--format",
            help=f"The report's format: {format_help(CHECK_FORMATS)}.",
            metavar="FORMAT",
            show_default=False,
        ),
    ] = None,
    as_json: JsonOpt = False,
    catalogue: CatalogueOpt = None,
    output: OutputOpt = None,
) -> None:
    """The design rules, as a CI step: exit 0 when every rule of every spec passes, 1 when
    one fails or a design is infeasible, 2 on bad input, 3 on an internal error (the other
    specs are still checked).

    Example: evcalc check specs/*.toml --format github
    """
    from evcalc.cli.io import reported_errors

    with reported_errors():
        renderer = choose_format(output_format, as_json, CHECK_FORMATS)
        debug = bool(ctx.find_root().params.get("debug"))
        code = _check(specs, renderer, catalogue or [], output, debug)
    raise typer.Exit(code)


def _check(
    specs: list[Path],
    renderer: Renderer,
    catalogue: list[Path],
    output: Path | None,
    debug: bool = False,
) -> int:
    from evcalc.checks import check_specs, exit_code
    from evcalc.cli.io import echo_error, print_report
    from evcalc.errors import InternalError

    outcomes = check_specs(specs, catalogue)
    for o in outcomes:  # on stderr as in every command; the report lists them too
        if debug and isinstance(o.error, InternalError):
            import traceback

            traceback.print_exception(o.error.original, file=sys.stderr)
        if o.error is not None:
            echo_error(o.error)
    print_report(renderer, _check_report(outcomes), output)
    return exit_code(outcomes)


def _check_report(outcomes: list["Outcome"]) -> Report:
    def data() -> str:
        from evcalc.report.rules import check_json

        return check_json(outcomes)

    def sheet(console: "Printer") -> None:
        from evcalc.report.rules import render_check

        render_check(outcomes, console)

    return Report(json=data, sheet=sheet, width=120, outcomes=outcomes)
