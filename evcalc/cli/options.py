"""The arguments and options several commands share, written once."""

from pathlib import Path
from typing import Annotated

import typer

from evcalc.report.formats import REPORT_FORMATS, format_help

SpecArg = Annotated[
    Path, typer.Argument(help="The vehicle spec (TOML).", metavar="SPEC", show_default=False)
]
CatalogueOpt = Annotated[
    list[Path] | None,
    typer.Option(
        "--catalogue",
        help="An extra catalogue file (TOML with [[motor]] and [[cell]] tables), merged with "
        "the built-in one; repeatable.",
        metavar="FILE",
        show_default=False,
    ),
]
FormatOpt = Annotated[
    str | None,
    typer.Option(
        "--format",
        help=f"The report's format: {format_help(REPORT_FORMATS)}.",
        metavar="FORMAT",
        show_default=False,
    ),
]
JsonOpt = Annotated[
    bool, typer.Option("--json", help="The same as --format json: machine-readable JSON.")
]
OutputOpt = Annotated[
    Path | None,
    typer.Option("--output", "-o", help="Write the report to FILE (atomically) instead."),
]
