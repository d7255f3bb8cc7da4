"""``evcalc check``: the design rules of several specs, as a CI step. The work is
:func:`evcalc.check.check_specs`; the reports are :mod:`evcalc.report.rules`."""

from pathlib import Path
from typing import Annotated

import typer

from evcalc.cli.options import CatalogueOpt, OutputOpt


def check(
    specs: Annotated[
        list[Path],
        typer.Argument(
            help="Vehicle specs (TOML) to check.", metavar="SPEC...", show_default=False
        ),
    ],
    output_format: Annotated[
        str,
        typer.Option(
            "--format",
            help="text | json | junit | github (workflow annotations) | markdown.",
            metavar="FORMAT",
            show_default=False,
        ),
    ] = "text",
    catalogue: CatalogueOpt = None,
    output: OutputOpt = None,
) -> None:
    """The design rules, as a CI step: exit 0 when every rule of every spec passes, 1 when
    one fails or a design is infeasible, 2 on bad input (the other specs are still checked).

    Example: evcalc check specs/*.toml --format github
    """
    from evcalc.cli.io import reported_errors

    with reported_errors():
        code = _check(specs, output_format, catalogue or [], output)
    raise typer.Exit(code)


def _check(
    specs: list[Path], output_format: str, catalogue: list[Path], output: Path | None
) -> int:
    from evcalc.check import check_specs, exit_code
    from evcalc.cli.io import echo_error, emit, emit_report
    from evcalc.errors import UsageError
    from evcalc.report import rules as report

    if output_format not in report.FORMATS:
        raise UsageError(
            f'--format: given "{output_format}"; expected one of {", ".join(report.FORMATS)}'
        )
    outcomes = check_specs(specs, catalogue)
    for o in outcomes:  # on stderr as in every command; the report lists them too
        if o.error is not None:
            echo_error(o.error)
    if output_format == "text":
        emit_report(lambda console: report.render_check(outcomes, console), output, width=120)
    else:
        render = {
            "json": report.check_json,
            "junit": report.check_junit,
            "github": report.check_github,
            "markdown": report.check_markdown,
        }[output_format]
        emit(render(outcomes), output)
    return exit_code(outcomes)
