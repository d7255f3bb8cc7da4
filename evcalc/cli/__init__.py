"""The command line: thin typer commands that forward to the library, one module per group.

- :mod:`evcalc.cli.design`: ``size``, ``demand``, ``rollover``, ``pack``, ``cycle``
- :mod:`evcalc.cli.catalogue`: ``motors list|show``, ``cells list|show``
- :mod:`evcalc.cli.files`: ``cycles``, ``init``, ``schema``
- :mod:`evcalc.cli.check`: ``check``
- :mod:`evcalc.cli.sweep`: ``sweep``
- :mod:`evcalc.cli.options`: the arguments and options the commands share
- :mod:`evcalc.cli.io`: output to stdout or a file, evcalc's errors as exit codes

Start-up time is a feature: only typer is imported at module level; each command imports
what it needs when it runs.
"""

import os
from typing import Annotated

import typer

from evcalc.cli import catalogue, check, design, files, sweep

__all__ = ["app", "main"]

app = typer.Typer(
    name="evcalc",
    help="Design electric vehicles: from requirements in a TOML spec to a powertrain that "
    "meets them, and the proof.",
    rich_markup_mode=None,
    pretty_exceptions_enable=False,
    add_completion=True,
    no_args_is_help=True,
)

# in the order a designer meets them (the commands, then the catalogues' groups)
for command in (
    design.size,
    design.demand,
    design.rollover,
    design.pack,
    design.cycle,
    files.cycles,
    check.check,
    sweep.sweep,
    files.init,
    files.schema,
):
    app.command()(command)
app.add_typer(catalogue.motors_app, name="motors", help="The motor catalogue.")
app.add_typer(catalogue.cells_app, name="cells", help="The cell catalogue.")


def _version(value: bool) -> None:
    if value:
        from evcalc import __version__

        typer.echo(f"evcalc {__version__}")
        raise typer.Exit()


@app.callback()
def _options(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Design electric vehicles: from requirements in a TOML spec to a powertrain that meets
    them, and the proof."""


def main() -> None:
    """Run the command line (the ``evcalc`` console script and ``python -m evcalc``)."""
    # evcalc uses no pydantic plugins; pydantic's documented switch spares it the scan of
    # every installed package's metadata for them on each start
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    # evcalc's arrays are small (a chunk of designs by a cycle's steps): BLAS threads would
    # only cost start-up, where OpenBLAS starts one per core and they spin beside the main
    # thread. A user's own setting is kept.
    for threads in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(threads, "1")
    app()
